# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
/diagnostics that do not cry wolf: a steady input on a busy machine is OK.

The node as shipped (1 kHz) is fed at 1 kHz by a publisher in another
process while two busy loops (`while True: pass`) compete for both cores.
Before, most loop reports were WARN ('ticks overran') on such a machine,
however well the loop kept its rate, and some said a steady input was
stale.  Now the loop is judged by its achieved rate and its worst gap over
the window, and the inputs by what the ticks decided:

* every loop report's level follows that rule from the figures it states;
* every report whose worst gap between ticks is under half of
  input.timeout says OK for the inputs and the output, whatever the rate
  achieved, unless the publisher itself paused for over half of
  input.timeout in that window: a tick that comes within that gap finds
  a message younger than the timeout.

Beside two busy loops the node holds 90-97 % of its rate here; with the
load of other sessions on top it drops to 50-60 % in some windows (gaps
of 9-13 ms), and then the loop is rightly WARN, so the rate decides the
loop's level and the gaps decide which windows judge the inputs and the
output.  A stalled machine (gaps over 50 ms in every window) fails it.
"""

import os
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from support.dds import node_and_peer, Publisher, stop_node

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, \
    DiagnosticStatus.ERROR
RATE_HZ = 1000.0  # loop.rate_hz of the shipped config
TIMEOUT = 0.1  # input.timeout of the shipped config


@pytest.fixture
def busy_loops():
    # Two busy cores' worth of load: the loops this fixture starts, less
    # what is already running (a suite run beside two busy loops, as CI's
    # neighbours may be), so the node is judged on a loaded machine, not
    # on one with twice as many busy loops as cores.
    already = int(os.getloadavg()[0] + 0.5)
    loops = [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
             for _ in range(max(0, 2 - already))]
    yield
    for process in loops:
        process.kill()
        process.wait()


def _values(status):
    return {kv.key: kv.value for kv in status.values}


def _loop_level(status):
    """Return the level the documented rule gives the reported figures."""
    values = _values(status)
    ratio = float(values['rate achieved [Hz]']) / RATE_HZ
    gap = float(values['worst gap between ticks [ms]']) * 1e-3
    if ratio < 0.5 or gap > TIMEOUT:
        return ERROR
    if ratio < 0.8 or gap > 0.5 * TIMEOUT:
        return WARN
    return OK


def _paused(feed, start, end, longest):
    """Whether the feed paused for over `longest` s within [start, end]."""
    return any(b - a > longest and b > start and a < end
               for a, b in feed.pauses)


def test_steady_input_beside_two_busy_loops_reports_ok(context, busy_loops):
    with node_and_peer(context) as (node, peer):
        # A gentle steer while rolling: a small torque, not saturated.
        feed = Publisher(8.0, rate_hz=1000.0, rate=0.01, speed=1.0)
        feed.wait()
        code, output = stop_node(node)
        with peer.lock:
            received = [(stamp, {s.name: s for s in array.status})
                        for stamp, array in peer.diagnostics
                        if stamp >= feed.start]
    assert code == 0, output
    # The first report may cover the start and the fade-in; the one being
    # written when the feed ended may see its end.
    windows = [(a[0], b[0], b[1]) for a, b in zip(received, received[1:])]
    windows = windows[:-1]
    assert len(windows) >= 4, len(windows)
    held = 0
    for start, end, statuses in windows:
        loop = statuses['steer_feedback: loop']
        assert loop.level == _loop_level(loop), (loop.message, _values(loop))
        gap = float(_values(loop)['worst gap between ticks [ms]']) * 1e-3
        # A pause of the feed itself can make the input stale: not judged.
        if gap > 0.5 * TIMEOUT or _paused(feed, start - TIMEOUT, end,
                                          0.5 * TIMEOUT):
            continue
        held += 1
        for name in ('inputs', 'output'):
            status = statuses[f'steer_feedback: {name}']
            assert status.level == OK, (name, status.message,
                                        _values(status))
    assert held >= 1, [s['steer_feedback: loop'].message
                       for _, _, s in windows]
