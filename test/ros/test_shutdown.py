# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
Stopping the node over real DDS: every stop signal fades the wheel out.

Saturated at -5 N m, a signal must not step the torque to zero: the node
fades it out within output.max_step per message, ends on 0.0 and exits 0.
The assertions are on the node's own message sequence, not on when the
messages arrive, so a late tick on a loaded machine cannot fail them.
"""

import math
import os
import signal
import subprocess
import sys
import time

import pytest
from steer_feedback.ros.stop_signals import STOP_SIGNALS
from support.dds import node_and_peer, start_node, stop_node

DEG = math.pi / 180.0
MAX_STEP = 1.0  # output.max_step of the shipped config
# Every named stop signal, and the first and last real-time one.
SIGNALS = [s for s in STOP_SIGNALS if s < signal.SIGRTMIN] + [
    signal.SIGRTMIN, signal.SIGRTMAX]


def _name(signum):
    try:
        return signal.Signals(signum).name
    except ValueError:
        return f'SIGRT{signum}'


def _saturate(peer, torque):
    peer.wait_for(lambda: peer.send(rate=20 * DEG, speed=0.0) or
                  peer.latest(peer.torque) == torque, 10.0,
                  f'the torque to saturate at {torque}')


def _steps(values):
    return [abs(b - a) for a, b in zip(values, values[1:])]


@pytest.mark.parametrize('signum', SIGNALS, ids=_name)
def test_stop_signal_fades_out_within_max_step_then_zero(context, signum):
    with node_and_peer(context) as (node, peer):
        _saturate(peer, -5.0)
        code, output = stop_node(node, signum)
        # the node has exited: its last messages are on their way, or here
        peer.wait_for(lambda: peer.latest(peer.torque) == 0.0, 10.0,
                      'the zero torque')
        time.sleep(0.2)  # anything still in flight lands: it must be 0 too
        torques = peer.values(peer.torque)
    assert code == 0, output
    assert 'zero torque commanded' in output
    assert 'Traceback' not in output
    assert torques[-1] == 0.0
    # From -5 N m to 0 within max_step per message: a fade, not a step
    # (before: -5.0 then 0.0).  Every message of the run is checked.
    assert max(_steps(torques)) <= MAX_STEP + 1e-9, max(_steps(torques))
    last_saturated = len(torques) - 1 - torques[::-1].index(-5.0)
    fade = [x for x in torques[last_saturated:] if -5.0 < x < 0.0]
    assert len(fade) >= 4, torques[last_saturated:]


def test_second_signal_goes_straight_to_zero(context):
    # A slow fade (0.5 N m/s from -0.5 N m: about a second) leaves time
    # for the second signal; it must not wait for the fade to finish.
    with node_and_peer(context, '-p', 'output.max_torque:=0.5',
                       '-p', 'output.slew_rate:=0.5',
                       '-p', 'output.fade_time:=1.0') as (node, peer):
        _saturate(peer, -0.5)
        node.send_signal(signal.SIGINT)
        peer.wait_for(lambda: -0.5 < peer.latest(peer.torque) < 0.0, 5.0,
                      'the fade to begin')
        code, output = stop_node(node, signal.SIGTERM)
        # the node has exited: its last messages are on their way, or here
        peer.wait_for(lambda: peer.latest(peer.torque) == 0.0, 10.0,
                      'the zero torque')
        time.sleep(0.2)  # anything still in flight lands: it must be 0 too
        torques = peer.values(peer.torque)
    assert code == 0, output
    assert torques[-1] == 0.0
    # The fade had 0.4 N m or more left, well over a second's worth.
    assert torques[-2] < -0.1, torques[-10:]
    assert 'second signal' in output


def _caught(pid):
    """Return the signals a process catches, from /proc/PID/status."""
    with open(f'/proc/{pid}/status', encoding='utf-8') as stream:
        for line in stream:
            if line.startswith('SigCgt:'):
                mask = int(line.split()[1], 16)
                return {n for n in range(1, 65) if mask >> (n - 1) & 1}
    return set()


def test_signal_during_the_imports_exits_quietly():
    # The node catches its stop signals before it imports rclpy (a few
    # hundred ms): SIGHUP caught is the sign, since Python leaves it at
    # its default.  A SIGINT then, in the imports, must not print a
    # KeyboardInterrupt traceback (before: 15 lines).
    process = start_node()
    try:
        deadline = time.monotonic() + 10.0
        while signal.SIGHUP not in _caught(process.pid):
            assert time.monotonic() < deadline, 'SIGHUP never caught'
            assert process.poll() is None
            time.sleep(0.0005)
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=20)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode in (0, 128 + signal.SIGINT), output
    assert 'Traceback' not in output
    if 'M_f,lim' not in output:  # stopped before the node had started
        assert len(output.splitlines()) <= 1, output


def _ends_the_process(signum):
    """Whether a signal's default action ends a process (Term or Core)."""
    child = subprocess.Popen(
        [sys.executable, '-S', '-c',
         'import os, signal, time\n'
         f'signal.signal({signum}, signal.SIG_DFL)\n'
         f'os.kill(os.getpid(), {signum})\n'
         'time.sleep(1.0)\n'], stderr=subprocess.DEVNULL)
    # WUNTRACED: a stop signal (SIGTSTP ...) stops the child; see it.
    _, status = os.waitpid(child.pid, os.WUNTRACED)
    if os.WIFSTOPPED(status):
        child.kill()
        child.wait()
        return False
    child.returncode = 0  # reaped above
    return os.WIFSIGNALED(status) and os.WTERMSIG(status) == signum


def test_stop_signals_are_every_catchable_terminating_signal():
    # Tried, not looked up: each signal at its default action, in a child.
    faults = {signal.SIGABRT, signal.SIGBUS, signal.SIGFPE, signal.SIGILL,
              signal.SIGSEGV, signal.SIGSYS, signal.SIGTRAP}
    ignored_by_python = {signal.SIGPIPE, signal.SIGXFSZ}
    uncatchable = {signal.SIGKILL, signal.SIGSTOP}
    ending = {s for s in signal.valid_signals() if s not in uncatchable
              and _ends_the_process(s)}
    assert ending - faults - ignored_by_python == set(STOP_SIGNALS)
