# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The node over real DDS on loopback: topics, parameters, services, exit."""

import math
import os
import re
import signal
import tempfile
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import GetParameters, SetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_srvs.srv import SetBool, Trigger
from steer_feedback.model import contact_patch, friction_moment_limit
from steer_feedback.model import TireParameters
from steer_feedback.ros.node import SteerFeedbackNode
from support.dds import PARAMS, Peer, SimClock, Spinner, start_node
from support.dds import retire, stop_node

DEG = math.pi / 180.0
TIRE = TireParameters()
LIMIT = friction_moment_limit(TIRE)
HALF_LENGTH = contact_patch(TIRE).half_length
# s: how long a node may take to start and connect on a loaded machine;
# a bound for a failure, never a measure of the node.
CONNECT = 60.0


@pytest.fixture(scope='module')
def context():
    context = rclpy.Context()
    rclpy.init(context=context)
    yield context
    rclpy.try_shutdown(context=context)


def _sim_node(context, *overrides):
    """
    Run the node in this process on simulated time; give its /clock.

    One steered tire (model.steering_system false): these tests check the
    paper's closed forms through the node; test_axle_node the hand wheel.
    """
    node = SteerFeedbackNode(context=context, parameter_overrides=[
        Parameter('use_sim_time', value=True),
        Parameter('model.steering_system', value=False), *overrides])
    peer = Peer(context)
    spinner = Spinner(context, node, peer)
    clock = SimClock(peer, node)
    return node, peer, clock, spinner


@pytest.fixture
def sim_node(context):
    """Run on simulated time with no slew limit to speak of."""
    node, peer, clock, spinner = _sim_node(
        context, Parameter('output.slew_rate', value=1.0e5))
    yield node, peer, clock
    spinner.stop()
    node.destroy_node()
    peer.destroy_node()


@pytest.fixture
def shipped_sim_node(context):
    """Run on simulated time with the shipped limits, fade and timeout."""
    node, peer, clock, spinner = _sim_node(context)
    yield node, peer, clock
    spinner.stop()
    node.destroy_node()
    peer.destroy_node()


def test_sim_time_moment_follows_the_closed_forms(sim_node):
    node, peer, clock = sim_node
    rate = 5 * DEG
    # The clock's first value starts the node's time: a tick with no
    # input, which integrates nothing.
    clock.start(10.0)
    # 0.51 s of steering left at standstill in 10 ms clock steps.
    clock.steps(51, 0.01, rate=rate, speed=0.0)
    expected = -LIMIT * math.tanh(3000.0 * rate * 0.51 / LIMIT)
    assert peer.latest(peer.moment) == pytest.approx(expected, rel=1e-6)
    assert peer.latest(peer.torque) == pytest.approx(
        max(-5.0, 0.1 * expected), rel=1e-6)
    # Then roll at 3 m/s without steering: the twist decays as
    # exp(-V t / (5a/6)); 0.1 s in 10 ms steps.
    held = peer.latest(peer.moment)
    clock.steps(10, 0.01, rate=0.0, speed=3.0)
    decay = math.exp(-3.0 * 0.1 / (5 * HALF_LENGTH / 6))
    assert peer.latest(peer.moment) == pytest.approx(held * decay, rel=1e-6)


def test_coarse_clock_integrates_all_simulated_time(sim_node):
    node, peer, clock = sim_node
    clock.start(1.0)
    # 4 clock messages of 0.25 s each (4 Hz) at a 1 kHz timer: each tick
    # integrates its whole interval in sub-steps; none of it is lost.
    # Inputs are stamped at the clock value before each step, so they stay
    # fresh only if input.timeout covers a step: raise it for this test.
    node.loop.update_config(input_timeout=0.3)
    clock.steps(4, 0.25, rate=1 * DEG, speed=0.0)
    expected = -LIMIT * math.tanh(3000.0 * 1 * DEG * 1.0 / LIMIT)
    assert peer.latest(peer.moment) == pytest.approx(expected, rel=1e-6)


def _call(context, service_type, name, request, timeout=5.0):
    """Call a service of the node under test and return the response."""
    helper = rclpy.create_node('service_client', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(helper)
    try:
        client = helper.create_client(service_type, name)
        assert client.wait_for_service(timeout_sec=timeout), name
        future = client.call_async(request)
        executor.spin_until_future_complete(future, timeout_sec=timeout)
        assert future.done(), f'no answer from {name}'
        return future.result()
    finally:
        executor.shutdown()
        helper.destroy_node()


def _set(context, name, value):
    """Set a parameter through the node's service, as `ros2 param set`."""
    request = SetParameters.Request(
        parameters=[Parameter(name, value=value).to_parameter_msg()])
    return _call(context, SetParameters, '/steer_feedback/set_parameters',
                 request).results[0]


def _get(context, name):
    response = _call(context, GetParameters, '/steer_feedback/get_parameters',
                     GetParameters.Request(names=[name]))
    return Parameter.from_parameter_msg(ParameterMsg(
        name=name, value=response.values[0])).value


@pytest.fixture
def yaml_node(context):
    """Start the node as `ros2 run` would, from a YAML of our own."""
    with tempfile.TemporaryDirectory() as folder:
        params = os.path.join(folder, 'params.yaml')
        with open(params, 'w') as stream:
            stream.write(
                'steer_feedback:\n  ros__parameters:\n'
                '    road:\n      friction_coefficient: 0.35\n'
                '    output:\n      gain: 0.2\n      max_torque: 4.0\n'
                '      slew_rate: 1000.0\n'
                '    loop:\n      rate_hz: 500.0\n')
        process = start_node(params=params)
        peer = Peer(context)
        spinner = Spinner(context, peer)
        try:
            peer.wait_connected(CONNECT)
            yield process, peer
        finally:
            code, output = stop_node(process)
            spinner.stop()
            peer.destroy_node()
            print(output)


def _drive_until(peer, done, what, timeout=30.0, **inputs):
    """
    Send the inputs every 5 ms until done() holds (a subprocess node).

    The node's torque follows from its ticks, which a loaded machine may
    delay: wait for the state the node must reach, not for a time.
    """
    deadline = time.monotonic() + timeout
    while not done():
        if time.monotonic() > deadline:
            raise AssertionError(
                f'timed out after {timeout} s driving until {what}: torque '
                f'{peer.latest(peer.torque)}, moment {peer.latest(peer.moment)}')
        peer.send(**inputs)
        time.sleep(0.005)


def _near(value, expected, rel):
    return value is not None and math.isclose(value, expected, rel_tol=rel)


def test_yaml_parameters_take_effect_and_bad_changes_are_refused(
        context, yaml_node):
    process, peer = yaml_node
    half_limit = friction_moment_limit(
        TireParameters(friction_coefficient=0.35))
    assert half_limit == pytest.approx(LIMIT / 2)
    _drive_until(peer, lambda: _near(peer.latest(peer.moment), -half_limit,
                                     1e-4)
                 and _near(peer.latest(peer.torque), -4.0, 1e-9),
                 'the moment saturates at mu = 0.35', rate=20 * DEG,
                 speed=0.0)
    assert peer.latest(peer.moment) == pytest.approx(-half_limit, rel=1e-4)
    # gain 0.2 x 34.3 N m = 6.9 N m, clamped to max_torque 4 N m
    assert peer.latest(peer.torque) == pytest.approx(-4.0)
    assert min(peer.values(peer.torque)) >= -4.0

    # Refused at run time, with a reason; the value stays as it was.
    result = _set(context, 'output.max_torque', 20.0)
    assert not result.successful and 'hard' in result.reason
    result = _set(context, 'tire.width', -1.0)
    assert not result.successful
    result = _set(context, 'output.hard_max_torque', 50.0)
    assert not result.successful and 'read-only' in result.reason
    result = _set(context, 'tire.construction', 'tubeless')
    assert not result.successful and 'radial' in result.reason
    assert _get(context, 'output.max_torque') == 4.0
    assert _get(context, 'tire.width') == 0.145

    # Accepted: full friction doubles the limit before the next step.
    result = _set(context, 'road.friction_coefficient', 0.7)
    assert result.successful
    _drive_until(peer, lambda: _near(peer.latest(peer.moment), -LIMIT, 1e-3),
                 'the moment saturates at mu = 0.7', rate=20 * DEG, speed=0.0)


def test_namespaced_node_takes_the_shipped_yaml_and_relative_topics(
        context, tmp_path):
    # The shipped YAML is keyed '/**', so it applies under a namespace too.
    # A copy with another gain proves it was read; topics are relative.
    # One steered tire, so that the torque is gain x the patch's moment.
    text = open(PARAMS).read()
    assert 'gain: 1.0 ' in text and 'steering_system: true ' in text
    params = tmp_path / 'params.yaml'
    params.write_text(text.replace('gain: 1.0 ', 'gain: 0.02 ').replace(
        'steering_system: true ', 'steering_system: false '))
    process = start_node('-r', '__ns:=/front_left', params=str(params))
    peer = Peer(context, namespace='front_left')
    spinner = Spinner(context, peer)
    try:
        peer.wait_connected(CONNECT)
        _drive_until(peer, lambda: _near(peer.latest(peer.moment), -LIMIT,
                                         1e-3)
                     and _near(peer.latest(peer.torque), -0.02 * LIMIT, 1e-3),
                     'the torque reaches gain 0.02 x M_f,lim', rate=20 * DEG,
                     speed=0.0)
        names = peer.get_node_names_and_namespaces()
        assert ('steer_feedback', '/front_left') in names
    finally:
        stop_node(process)
        spinner.stop()
        peer.destroy_node()


@pytest.mark.parametrize('args, message', [
    (['-p', 'tire.width:=-1.0'], 'tire.width'),
    (['-p', 'output.max_torque:=50.0'], 'hard'),
    (['-p', 'tire.construction:=tubeless'], 'tire.construction'),
    (['-p', 'loop.rate_hz:=0.0'], 'loop.rate_hz'),
])
def test_bad_parameter_at_start_up_is_refused_with_a_reason(args, message):
    process = start_node(*args)
    try:
        output, _ = process.communicate(timeout=CONNECT)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 2
    assert message in output
    assert 'Traceback' not in output


def test_realtime_priority_is_taken_or_refused_with_a_warning(context):
    process = start_node('-p', 'loop.realtime_priority:=10')
    peer = Peer(context)
    spinner = Spinner(context, peer)
    try:
        peer.wait_connected(CONNECT)
        policy = os.sched_getscheduler(process.pid)
    finally:
        code, output = stop_node(process)
        spinner.stop()
        peer.destroy_node()
    assert code == 0, output
    if 'SCHED_FIFO priority 10' in output:
        assert policy == os.SCHED_FIFO
    else:
        assert 'not granted' in output and policy == os.SCHED_OTHER


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_shutdown_commands_zero_torque_last(context, sig):
    process = start_node('-p', 'output.slew_rate:=1000.0')
    peer = Peer(context)
    spinner = Spinner(context, peer)
    try:
        peer.wait_connected(CONNECT)
        _drive_until(peer, lambda: peer.latest(peer.torque) == -5.0,
                     'the torque saturates', rate=20 * DEG, speed=0.0)
        code, output = stop_node(process, sig)
        assert code == 0, output
        assert 'zero torque commanded' in output
        # The process has gone: what it sent is in the peer's queue.
        peer.wait_for(lambda: peer.latest(peer.torque) == 0.0, 10.0,
                      'the zero torque')
        time.sleep(0.2)  # the fade's last zero and the stop's, both in
        received = peer.count(peer.torque)
        time.sleep(0.2)
        assert peer.count(peer.torque) == received
        assert peer.latest(peer.torque) == 0.0
    finally:
        retire(process, peer)
        spinner.stop()
        peer.destroy_node()


def _live_node(context, *overrides):
    node = SteerFeedbackNode(context=context, parameter_overrides=[
        Parameter('loop.rate_hz', value=500.0), *overrides])
    peer = Peer(context)
    spinner = Spinner(context, node, peer)
    peer.wait_connected(CONNECT)
    return node, peer, spinner


@pytest.fixture
def live_node(context):
    """Run the node in this process on wall time, defaults as shipped."""
    node, peer, spinner = _live_node(context)
    yield node, peer
    spinner.stop()
    node.destroy_node()
    peer.destroy_node()


@pytest.fixture
def patient_live_node(context):
    """
    Run on wall time, with inputs stale only after 5 s of silence.

    For tests about what the node reports while input flows: a loaded
    machine may hold this process's sender for longer than the shipped
    0.1 s, which would (rightly) report the input stale.
    """
    node, peer, spinner = _live_node(
        context, Parameter('input.timeout', value=5.0))
    yield node, peer
    spinner.stop()
    node.destroy_node()
    peer.destroy_node()


def _saturate(clock):
    """
    Steer left at standstill until the torque holds at -max_torque.

    Shipped limits, 10 ms clock steps: the output fades in over 0.2 s and
    moves at most output.max_step (1 N m) a tick; 0.4 s is well past both.
    """
    clock.start(10.0)
    torques = clock.steps(40, 0.01, rate=20 * DEG, speed=0.0)
    assert all(abs(b - a) <= 1.0 + 1e-12 for a, b in zip(torques,
                                                         torques[1:]))
    assert torques[-1] == -5.0


def test_services_reset_and_enable(context, shipped_sim_node):
    node, peer, clock = shipped_sim_node
    # On simulated time the steady-clock watchdog fades the torque out
    # after input.timeout (0.1 s) without a tick or an input
    # (test_clock_stall): a service call between two clock steps can take
    # that long on a loaded machine, and the fade would then be the
    # watchdog's, not the service's.  At its maximum (60 s) the timeout is
    # a bound for a failure; the inputs come every step, so nothing else
    # here depends on it.
    assert node.set_parameters([Parameter('input.timeout', value=60.0)])[
        0].successful
    _saturate(clock)
    held = peer.latest(peer.moment)
    assert held == pytest.approx(-LIMIT, rel=1e-3)

    # ~/enable false: the output fades out over output.fade_time (0.2 s),
    # 5 % of it per 10 ms tick, while the model runs on.
    response = _call(context, SetBool, '/steer_feedback/enable',
                     SetBool.Request(data=False))
    assert response.success
    fading = clock.steps(20, 0.01, rate=0.0, speed=0.0)
    assert fading == pytest.approx(
        [-5.0 * (1.0 - 0.05 * k) for k in range(1, 21)], abs=1e-9)
    assert fading[-1] == 0.0
    assert peer.latest(peer.moment) == pytest.approx(held, rel=1e-12)
    # ~/enable true: back in over the same 0.2 s.
    response = _call(context, SetBool, '/steer_feedback/enable',
                     SetBool.Request(data=True))
    assert response.success
    rising = clock.steps(20, 0.01, rate=0.0, speed=0.0)
    assert rising == pytest.approx(
        [-5.0 * 0.05 * k for k in range(1, 21)], abs=1e-9)

    # ~/reset: the twist is zero at the next tick, and the torque follows
    # at output.slew_rate (200 N m/s): 0.4 N m per 2 ms tick, no jump.
    response = _call(context, Trigger, '/steer_feedback/reset',
                     Trigger.Request())
    assert response.success
    ramp = clock.steps(15, 0.002, rate=0.0, speed=0.0)
    assert peer.latest(peer.moment) == 0.0
    assert ramp == pytest.approx(
        [-5.0 + 0.4 * k for k in range(1, 13)] + [0.0] * 3, abs=1e-9)


def test_bad_input_is_rejected_and_stale_input_fades(context,
                                                     shipped_sim_node):
    node, peer, clock = shipped_sim_node
    _saturate(clock)
    # Each bad value is rejected on arrival (SimClock waits for that), the
    # last good one is held, and the tick after it is the saturated torque.
    for bad in (float('nan'), float('inf'), -float('inf'), 1e9):
        clock.send(rate=bad, speed=bad, angle=bad)
        assert clock.step(0.01) == -5.0
    for key in ('rate', 'speed', 'angle'):
        assert node.loop.inputs[key].rejected == {
            'not finite': 3, 'out of range': 1}, key
    torques = clock.steps(5, 0.01, rate=0.0, speed=0.0)
    assert torques == [-5.0] * 5
    assert all(math.isfinite(x) and abs(x) <= 5.0
               for x in peer.values(peer.torque))

    # Silence.  The last input was taken at the clock before the last of
    # those ticks, or at that tick (a node that takes inputs at its ticks):
    # ages below are from the first, and one step is left either side.
    # Fresh up to input.timeout (0.1 s), then the output fades by 5 % of
    # 5 N m a tick, and is zero input.timeout + output.fade_time (0.3 s)
    # after the last input.
    tail = clock.steps(40, 0.01)
    ages = [0.01 * (j + 1) for j in range(1, 41)]
    assert all(x == -5.0 for x, age in zip(tail, ages) if age < 0.09 + 1e-9)
    steps = [b - a for a, b in zip([-5.0] + tail, tail)]
    assert all(0.0 <= step <= 0.25 + 1e-9 for step in steps), steps
    assert all(x == 0.0 for x, age in zip(tail, ages) if age > 0.31 - 1e-9)
    assert sum(1 for step in steps if step > 0.0) >= 19  # a fade, no jump


def test_a_burst_of_messages_is_averaged_into_the_ticks(shipped_sim_node):
    # A burst costs O(1) a message: each interval's mean drives its tick,
    # a bounded DDS queue drops what the node cannot take, and the timer
    # still serves every /clock step with exactly one tick (SimClock
    # checks that).  Which messages fold into which tick depends on the
    # machine, so the bounds are those of any mix of the burst's values.
    node, peer, clock = shipped_sim_node
    low, high = 0.5 * DEG, 1.0 * DEG
    clock.start(10.0)
    clock.step(0.01, rate=low, speed=0.0)
    accepted = node.loop.inputs['rate'].accepted
    rates = []
    for _ in range(10):
        for i in range(500):
            peer.send(rate=high if i % 2 else low, speed=0.0)
        clock.step(0.01)
        rates.append(node.loop.last.steer_rate)
    clock.step(0.01, rate=high, speed=0.0)
    rates.append(node.loop.last.steer_rate)
    taken = node.loop.inputs['rate'].accepted - accepted
    assert 2 <= taken <= 5001
    assert all(low <= rate <= high for rate in rates), rates
    # 0.12 s of steering at rates between low and high: the twist lies
    # between the closed forms of the two (eq 25 at standstill is a
    # function of the steered angle alone).
    moment = peer.latest(peer.moment)
    bound = [-LIMIT * math.tanh(3000.0 * rate * 0.12 / LIMIT)
             for rate in (high, low)]
    assert bound[0] - 1e-9 <= moment <= bound[1] + 1e-9, (moment, bound)
    torques = peer.values(peer.torque)
    assert all(math.isfinite(x) and -5.0 <= x <= 0.0 for x in torques)


def test_rejections_are_logged_at_a_throttled_rate(context):
    process = start_node()
    peer = Peer(context)
    spinner = Spinner(context, peer)
    try:
        peer.wait_connected(CONNECT)
        # over 3 s, so that a throttle shorter than 1 s shows in the count
        for _ in range(30):
            for _ in range(34):
                peer.send(rate=float('nan'))
            time.sleep(0.1)
        time.sleep(0.2)
        code, output = stop_node(process)
    finally:
        retire(process, peer)
        spinner.stop()
        peer.destroy_node()
    stamps = [float(re.search(r'\[(\d+\.\d+)\]', line).group(1))
              for line in output.splitlines()
              if 'rejected steering/rate' in line]
    # 1020 rejections, logged at most once a second by the node's own log
    # stamps: a slow machine spreads them over more seconds, not more lines
    # a second.  (Log stamps are system time and the node's throttle steady
    # time, and a line is stamped after its throttle check: a process
    # preempted in between shortens the next gap by as much.)
    assert stamps, output
    assert all(b - a >= 0.5 for a, b in zip(stamps, stamps[1:])), output
    assert len(stamps) <= 2 + (stamps[-1] - stamps[0]) / 0.99


def test_diagnostics_report_inputs_loop_output_and_model(
        context, patient_live_node):
    node, peer = patient_live_node
    arrays = []
    listener = rclpy.create_node('diag_listener', context=context)
    listener.create_subscription(DiagnosticArray, '/diagnostics',
                                 arrays.append, 10)
    spinner = Spinner(context, listener)
    try:
        end = time.monotonic() + 30.0  # 1 Hz: two arrays, then on
        while time.monotonic() < end and len(arrays) < 2:
            peer.send(rate=0.0, speed=2.0)
            peer.send(rate=float('nan'))
            time.sleep(0.005)
    finally:
        spinner.stop()
        listener.destroy_node()
    assert len(arrays) >= 2
    statuses = {s.name: s for s in arrays[-1].status}
    assert set(statuses) == {
        'steer_feedback: inputs', 'steer_feedback: loop',
        'steer_feedback: output', 'steer_feedback: model',
        'steer_feedback: sources'}
    values = {s.name: {kv.key: kv.value for kv in s.values}
              for s in arrays[-1].status}
    model = values['steer_feedback: model']
    assert float(model['contact patch half length a [m]']) == \
        pytest.approx(HALF_LENGTH, abs=1e-5)
    assert float(model['friction moment limit [N m]']) == \
        pytest.approx(LIMIT, abs=1e-3)
    inputs = statuses['steer_feedback: inputs']
    # NaNs are arriving: rejected and reported as a warning
    assert inputs.level == DiagnosticStatus.WARN
    assert int(values['steer_feedback: inputs'][
        'steering/rate rejected: not finite']) > 0
    loop = values['steer_feedback: loop']
    assert float(loop['rate target [Hz]']) == 500
    # The level follows the stated rule from the figures it reports
    # (ros/diagnostics.py loop_status: the window's rate and worst gap,
    # against the node's input.timeout, 5 s here; overruns are reported,
    # not judged).
    timeout = node.loop.config.input_timeout
    assert timeout == 5.0
    ratio = float(loop['rate achieved [Hz]']) / 500
    gap = float(loop['worst gap between ticks [ms]']) * 1e-3
    expected = (DiagnosticStatus.ERROR if ratio < 0.5 or gap > timeout else
                DiagnosticStatus.WARN if ratio < 0.8 or gap > 0.5 * timeout
                else DiagnosticStatus.OK)
    assert statuses['steer_feedback: loop'].level == expected
    assert 0.0 < ratio < 1.2


def test_wall_time_loop_runs_on_the_steady_clock(context, live_node):
    # A step of the system clock (NTP) must not look like a clock reset.
    node, _ = live_node
    steady = node._steady.now().nanoseconds * 1e-9
    assert abs(steady - time.monotonic()) < 0.5
    assert abs(node._now() - (steady - node._time_base * 1e-9)) < 0.5


def test_descriptors_carry_units_and_ranges(context, live_node):
    node, _ = live_node
    descriptor = node.describe_parameter('tire.vertical_load')
    assert '[N]' in descriptor.description
    assert descriptor.floating_point_range[0].from_value > 0.0
    assert node.describe_parameter('output.hard_max_torque').read_only
    construction = node.describe_parameter('tire.construction')
    assert construction.type == ParameterType.PARAMETER_STRING
    assert 'radial' in construction.additional_constraints
