# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
A tire file that is not a file, or not a tire, over DDS (issue 19 part 5).

Before: a FIFO as tire.property_file froze the node with torque on the
wheel (deaf to SIGINT and SIGTERM; at start-up too), and PDY1 = 0 passed
validation and then raised in the callback that applied it (exit 1).  And
each set_parameters held the ticks while it ran.  Now only regular files
are read, a refusal names the parameter and the file's key, the old tire
stays, and the parameter services run on a thread of their own.
"""

import math
import os
import pathlib
import signal
import threading

import pytest
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
import steer_feedback.ros.node as node_module
from steer_feedback.ros.node import SteerFeedbackNode
from support import REPO
from support.dds import node_and_peer, Peer, SimClock, Spinner, start_node
from support.dds import stepped_node
from support.dds import stop_node

DEG = math.pi / 180.0
SHIPPED = pathlib.Path(REPO) / 'config' / 'tires' / 'paper_145_60R13.tir'


def _edited(tmp_path, key, value):
    lines = [f'{key} = {value}' if line.split('=')[0].strip() == key
             else line for line in SHIPPED.read_text().splitlines()]
    path = tmp_path / f'{key}_{value}.tir'
    path.write_text('\n'.join(lines) + '\n')
    return str(path)


def _one_line(output):
    # the refusal in one line; before it, at most the reader's notes on
    # the file (the shipped tire's: a default used)
    lines = output.strip().splitlines()
    assert 'Traceback' not in output
    assert all('not in the file, defaults used' in line
               for line in lines[:-1]), output
    return lines[-1]


def test_a_fifo_at_start_up_is_refused_in_one_line(tmp_path):
    fifo = tmp_path / 'tire.tir'
    os.mkfifo(fifo)  # no writer: opening it to read would wait for ever
    process = start_node('-p', f'tire.property_file:={fifo}')
    code, output = process.wait(timeout=60.0), process.stdout.read()
    assert code == 2, output
    line = _one_line(output)
    assert line.startswith('steer_feedback: parameter refused: ')
    assert f"tire.property_file = '{fifo}'" in line and 'FIFO' in line


def test_a_zero_peak_friction_at_start_up_names_the_key(tmp_path):
    path = _edited(tmp_path, 'PDY1', '0')
    process = start_node('-p', f'tire.property_file:={path}')
    code, output = process.wait(timeout=60.0), process.stdout.read()
    assert code == 2, output
    line = _one_line(output)
    assert f"tire.property_file = '{path}'" in line
    assert 'PDY1 = 0.0' in line and 'Traceback' not in output


def _saturate(peer, torque):
    peer.wait_for(lambda: peer.send(rate=20 * DEG, speed=0.0) or
                  peer.latest(peer.torque) == torque, 10.0,
                  f'the torque to saturate at {torque}')


def test_a_fifo_and_a_bad_tire_at_run_time_are_refused_and_sigint_stops(
        context, tmp_path):
    fifo = tmp_path / 'tire.tir'
    os.mkfifo(fifo)
    bad = _edited(tmp_path, 'PDY1', '-1.0')
    with node_and_peer(context) as (process, peer):
        _saturate(peer, -5.0)
        result, = peer.set_parameters(tire__property_file=str(fifo))
        assert not result.successful
        assert 'FIFO' in result.reason and str(fifo) in result.reason
        # the torque keeps coming, on the old tire
        count = peer.count(peer.torque)
        _saturate(peer, -5.0)
        peer.wait_for(lambda: peer.count(peer.torque) > count + 50, 10.0,
                      'torque messages after the refusal')
        result, = peer.set_parameters(tire__property_file=bad)
        assert not result.successful and 'PDY1 = -1.0' in result.reason
        # two steps: combined friction off, the file, combined friction on
        result, = peer.set_parameters(model__combined_friction=False)
        assert result.successful
        result, = peer.set_parameters(tire__property_file=bad)
        assert not result.successful and 'PDY1' in result.reason
        result, = peer.set_parameters(model__combined_friction=True)
        assert result.successful
        _saturate(peer, -5.0)
        assert process.poll() is None
        code, output = stop_node(process, signal.SIGINT)
        peer.wait_for(lambda: peer.latest(peer.torque) == 0.0, 10.0,
                      'the zero torque')
    assert code == 0, output
    assert 'zero torque commanded' in output
    assert 'Traceback' not in output


def test_a_parameter_call_in_progress_does_not_hold_the_ticks(
        context, monkeypatch, tmp_path):
    # The validation of one call is held (as a slow tire file would hold
    # it); /clock steps must still give one tick each, and the change is
    # applied at the first tick after the call returns.
    entered, release = threading.Event(), threading.Event()
    settings_from = node_module.settings_from

    def held(values, *args):
        if values.get('output.gain') == 0.5:
            entered.set()
            assert release.wait(30.0)
        return settings_from(values, *args)
    monkeypatch.setattr(node_module, 'settings_from', held)
    node = SteerFeedbackNode(context=context, parameter_overrides=[
        Parameter('use_sim_time', value=True)])
    peer = Peer(context)
    spinner = Spinner(context, node, peer)
    clock = SimClock(peer, node)
    client = peer.create_client(SetParameters,
                                '/steer_feedback/set_parameters')
    try:
        clock.start()
        clock.steps(20, 0.001, rate=20 * DEG, speed=0.0)
        assert client.wait_for_service(timeout_sec=10.0)
        future = client.call_async(SetParameters.Request(parameters=[
            Parameter('output.gain', value=0.5).to_parameter_msg()]))
        peer.wait_for(entered.is_set, 10.0, 'the call to be validated')
        ticks = node.loop.ticks
        clock.steps(20, 0.001, rate=20 * DEG, speed=0.0)  # one tick each
        assert node.loop.ticks == ticks + 20 and not future.done()
        assert node.loop.config.gain == 1.0
        release.set()
        peer.wait_for(future.done, 10.0, 'the call to return')
        assert future.result().results[0].successful
        clock.step(0.001, rate=20 * DEG, speed=0.0)
        assert node.loop.config.gain == 0.5
    finally:
        release.set()
        peer.destroy_client(client)
        spinner.stop()
        node.destroy_node()
        peer.destroy_node()


@pytest.mark.parametrize('case', ['fifo', 'pdy1'])
def test_a_refused_tire_keeps_the_old_one_in_lockstep(
        context, tmp_path, case):
    if case == 'fifo':
        path = str(tmp_path / 'tire.tir')
        os.mkfifo(path)
    else:
        path = _edited(tmp_path, 'PDY1', '0')
    with stepped_node(context) as (node, peer, clock):
        clock.start()
        before = clock.steps(30, 0.001, rate=20 * DEG, speed=5.0)
        tire = node.loop.config.front_tire
        result, = peer.set_parameters(tire__property_file=path)
        assert not result.successful
        assert ('FIFO' if case == 'fifo' else 'PDY1 = 0.0') in result.reason
        after = clock.steps(30, 0.001, rate=20 * DEG, speed=5.0)
        assert node.loop.config.front_tire is tire
        assert all(math.isfinite(t) for t in before + after)
        assert after[-1] != 0.0
