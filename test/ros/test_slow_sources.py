# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
A 10 Hz ros2_control joint state and a 10 Hz speed, over real DDS.

Issue 20's done-when: "a ros2_control-style joint state at 10 Hz gives a
live, unstepped torque".  The node runs in this process with the shipped
parameters (config/steer_feedback.yaml) on a stepped /clock, one 1 ms
tick a step (SimClock): every wait is for a state (the tick, its torque
message), never for a time, so load only slows the test.  The steering
is a JointState built as joint_state_broadcaster builds it (position
only, velocity and effort NaN, 'steering_joint'), published every 100th
tick with a Float64 speed: a 2 deg, 0.5 Hz road-wheel sine at 60 km/h.
Each tick's torque is compared with

* a twin FeedbackLoop fed the same numbers at the times the node took
  them: equal to the bit (the node adds nothing of its own);
* a reference FeedbackLoop fed the same drive at every tick (1 kHz):
  the node's torque never fades nor is exactly zero after 0.5 s, its
  largest tick-to-tick change is at most twice the reference's, and its
  peak within 25 % of it (issue 20, item 4).

Then /diagnostics reports each input's observed rate: 10.0 Hz for both,
which is also the rate of the arrival times the node recorded.
"""

import math
import time

import pytest
from rclpy.parameter import Parameter
from steer_feedback.feedback import FeedbackLoop
from steer_feedback.parameters import settings_from
from steer_feedback.parameters.files import load_params_file
from steer_feedback.ros.node import SteerFeedbackNode
from support import PARAMS
from support.dds import Peer, SimClock, Spinner
from test_messages_in_out import Messages
from test_stack_inputs import broadcaster_joint_state

START = 10.0  # s, the first /clock value: the node's time 0
TICKS = 1700  # 1 ms ticks: over half a period (a peak) after 0.5 s
EVERY = 100  # ticks between two inputs: 10 Hz
SPEED = 60 / 3.6  # m/s
AMPLITUDE = math.radians(2.0)  # rad


def _angle(t):
    """Return the road-wheel angle [rad] at t [s]: a 0.5 Hz sine."""
    return AMPLITUDE * math.sin(math.pi * t)


@pytest.fixture
def shipped(context):
    """Give the node with the shipped parameters on /clock and a peer."""
    values = load_params_file(PARAMS)
    overrides = [Parameter('use_sim_time', value=True)] + [
        Parameter(name, value=value) for name, value in values.items()]
    node = SteerFeedbackNode(context=context, parameter_overrides=overrides)
    peer = Peer(context)
    messages = Messages(peer)
    spinner = Spinner(context, node, peer)
    try:
        yield node, peer, messages, settings_from(values)[:2]
    finally:
        spinner.stop()
        node.destroy_node()
        peer.destroy_node()


def _drive(node, peer, messages, settings):
    """Run the drive; return the node's, the twin's and the reference's."""
    clock = SimClock(peer, node)
    twin, reference = FeedbackLoop(*settings), FeedbackLoop(*settings)
    messages.connected(node)
    clock.start(START)
    twin.tick(0.0)
    reference.tick(0.0)
    joint, speed = (node.input_counts[topic]
                    for topic in ('steering/joint_states', 'wheel/speed'))
    got, expected, fed, arrivals = [], [], [], []
    angles = []  # published, not yet taken by the node
    for k in range(1, TICKS + 1):
        t = (k - 1) / 1000  # the inputs are published before the tick
        if (k - 1) % EVERY == 0:
            messages.joint.publish(broadcaster_joint_state(t, {
                'steering_joint': {'position': _angle(t)}}))
            peer.send(speed=SPEED)
            angles.append(_angle(t))
        joints, speeds = joint.accepted, speed.accepted
        clock.step(0.001)
        now = round((clock.now - START) * 1e9) * 1e-9
        # The twin takes what the node took, at the time it took it (a
        # message DDS hands over late is taken at a later tick).
        for _ in range(joint.accepted - joints):
            arrivals.append(joint.time)
            twin.on_steering_joint(angles.pop(0), None, joint.time)
        for _ in range(speed.accepted - speeds):
            twin.on_speed(SPEED, speed.time)
        reference.on_steering_joint(_angle(t), None, now)
        reference.on_speed(SPEED, now)
        got.append(node.loop.last)
        expected.append(twin.tick(now).torque)
        fed.append(reference.tick(now).torque)
    return got, expected, fed, arrivals


def _largest_step(torques):
    return max(abs(b - a) for a, b in zip(torques, torques[1:]))


def _rates_reported_since(peer, since, timeout=30.0):
    """Wait for an inputs status after ``since``; return its rates."""
    found = {}

    def arrived():
        for statuses in peer.statuses(since):
            status = statuses.get('steer_feedback: inputs')
            if status is not None:
                found.update((kv.key, kv.value) for kv in status.values
                             if kv.key.endswith('observed rate [Hz]'))
                return True
        return False
    peer.wait_for(arrived, timeout, 'an inputs status after the drive')
    return found


def test_a_10_hz_ros2_control_joint_state_gives_a_live_unstepped_torque(
        shipped):
    node, peer, messages, settings = shipped
    got, expected, fed, arrivals = _drive(node, peer, messages, settings)
    torque = [result.torque for result in got]
    assert torque == expected  # the node is the loop, message for message
    after = slice(500, None)  # past the first half second
    assert all(result.stale == () and result.fade == 1.0
               for result in got[after])
    assert 0.0 not in torque[after]
    reference = fed[after]
    assert max(map(abs, reference)) > 1.0  # N m: the drive is felt
    assert _largest_step(torque[after]) <= 2.0 * _largest_step(reference)
    peak, reference_peak = max(map(abs, torque[after])), max(
        map(abs, reference))
    assert abs(peak - reference_peak) <= 0.25 * reference_peak
    # the shipped input.timeout (0.1 s), scaled to 2.5 periods of 10 Hz
    # (a message DDS hands over a tick late moves the period's mean)
    assert node.loop.inputs['angle'].timeout == pytest.approx(0.25, rel=0.01)
    count = node.input_counts['steering/joint_states']
    assert count.accepted == TICKS // EVERY and not count.rejected
    # /diagnostics: each input's observed rate, as the arrivals give it
    rates = _rates_reported_since(peer, time.monotonic())
    own = (len(arrivals) - 1) / (arrivals[-1] - arrivals[0])
    assert f'{own:.1f}' == '10.0'
    assert rates['steering/joint_states observed rate [Hz]'] == '10.0'
    assert rates['wheel/speed observed rate [Hz]'] == '10.0'
    assert rates['steering/angle observed rate [Hz]'] == 'unknown'
