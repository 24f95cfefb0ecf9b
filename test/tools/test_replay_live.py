# Copyright 2026 The steer_feedback authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Live replay over real DDS into the node, run as a separate process.

The bag is Fig 8 compressed to 3 s (pivot 0-1 s, accelerate to 10 km/h by
1.5 s, steer to 2.5 s, hold to 3 s), inputs at 1 kHz.  Tolerances, on the
contact-patch moment against replay offline of the same bag, as shares
of M_f,lim = 68.5 N m (docs/replay.md):

* use_sim_time with --lockstep (the replay waits for the node's tick
  after each /clock message): the node ticks once per clock message on the
  interval mean of that interval's inputs, whatever the load, and gets
  every input (the replay counts them from the node's /diagnostics) when
  a clock interval holds no more of an input than the node keeps between
  two ticks (10): /clock at 125 Hz agrees with offline --clock-hz 125,
  with 1 kHz offline ticks and with a 1 kHz /clock within 1 %, and a
  1 kHz /clock with 1 kHz offline ticks within 0.5 %.  At 40 Hz (25 of
  each input an interval) the replay says the node drops the older ones.
* In real time (/clock at 40 Hz as ros2 bag play --clock sends it) the
  node's clock and the replay's drift apart by DDS and scheduling delays
  (a few ms, at up to 262 N m/s of moment change while pivot steering;
  tens of ms when the shared 2-core machine stalls a process): each live
  moment is judged against the band the offline one spans within 0.25 s
  of it (``within_timing_band``), and the live peak must reach 90 % of
  M_f,lim.  A wrong unit, sign, topic or time base is off by the whole
  moment, 100 %.
* On wall time the node's ticks are its own: how many it gets in, and so
  how well it agrees, is the machine's (bench/wall_replay.py measures
  it).  Here each tick's moment is held within M_f,lim, and the pivot's
  saturated peak to the offline one's within 2 % of M_f,lim.
"""

import numpy as np
import pytest
from steer_feedback.model import SteeringMomentModel
from steer_feedback.tools.offline import replay
from steer_feedback.tools.outputs import agreement, read_outputs
from steer_feedback.tools.outputs import timing_band_excess
from steer_feedback.tools.timeline import clock_times
from steer_feedback.topics import MOMENT_TOPIC, RATE_TOPIC
from support import PAPER_PARAMS
from support.bags import inputs_lost
from support.dds import start_node, stop_node
from support.live import live_replay, run_with_node

LIMIT = SteeringMomentModel().moment_limit  # the shipped parameters
SIM = ['-p', 'use_sim_time:=true']


@pytest.fixture(scope='module')
def short_bag(scenario_bags):
    return scenario_bags['short']


@pytest.fixture(scope='module')
def offline(inputs, replays, paper_settings):
    """Offline replays of the short bag: 1 kHz ticks, a 40 Hz /clock."""
    return {None: replays['short'],
            40.0: replay(inputs['short'], *paper_settings, clock_hz=40.0),
            125.0: replay(inputs['short'], *paper_settings, clock_hz=125.0)}


def moment_agreement(result, output):
    series, _ = read_outputs(output)
    return agreement((result.stamps, result.moment),
                     series[MOMENT_TOPIC]), series


def within_timing_band(reference, live, window=0.25):
    """
    Hold a real-time replay's moment to the offline one, late or early.

    reference and live: (stamps [ns], values).  In real time the node's
    clock and the replay's drift apart by delivery and scheduling delays,
    so each live value is judged against the band the reference spans
    within ``window`` s of its stamp: 99 % of them within 2 % of M_f,lim
    of that band, every one within 25 %.  A wrong unit, sign, gain, topic
    or time base (seconds for milliseconds) is off by the whole moment,
    outside any band; a delay up to the window passes by design: about
    80 ms (6.2 N m RMS) was seen beside two busy loops, and the lag of a
    correct node is the machine's, not the node's.
    """
    outside = timing_band_excess(reference, live, window)
    assert len(outside) > 100, len(outside)
    assert np.count_nonzero(outside > 0.02 * LIMIT) <= 0.01 * len(outside), (
        np.max(outside), np.count_nonzero(outside > 0.02 * LIMIT),
        len(outside))
    assert np.max(outside) < 0.25 * LIMIT, np.max(outside)


def test_no_node_is_a_clear_error(short_bag, tmp_path):
    done = live_replay(short_bag, tmp_path / 'out', wait=0.5)
    assert done.returncode == 1
    assert 'no steer_feedback node found within 0.5 s' in done.stderr
    assert 'Traceback' not in done.stderr
    assert not (tmp_path / 'out').exists()


def test_wall_time_node_agrees_with_offline(short_bag, offline, tmp_path):
    # On wall time the node ticks on its own steady clock, so how many
    # ticks it gets in and how late the inputs reach it are the machine's
    # (about 500 of 3000 ticks beside two busy loops, and then the band
    # below is missed by a third of M_f,lim): that agreement is a
    # wall-clock budget, measured by bench/wall_replay.py.  What holds at
    # any load is judged here: each tick's moment is one the model can
    # give, and the pivot reaches the offline replay's saturated moment.
    output = tmp_path / 'wall'
    node = start_node(params=PAPER_PARAMS)
    try:
        done = live_replay(short_bag, output)
        # A node without use_sim_time has no /clock subscription.
        mismatch = live_replay(short_bag, tmp_path / 'x', '--clock',
                               wait=1.0)
    finally:
        stop_node(node)
    assert done.returncode == 0, done.stderr
    assert mismatch.returncode == 1
    assert 'use_sim_time:=true' in mismatch.stderr
    stats, series = moment_agreement(offline[None], output)
    print('wall time:', stats, done.stdout)
    # The node's ticks arrive; the inputs are in the output bag too.
    assert stats['count'] > 0
    assert len(series[RATE_TOPIC][0]) == 3001
    moments = series[MOMENT_TOPIC][1]
    assert np.all(np.abs(moments) <= LIMIT * (1.0 + 1e-9)), np.max(
        np.abs(moments))
    # A wrong sign, gain or topic misses the peak; 2 % is the band's.
    reference = offline[None].moment
    peak, live_peak = (m[np.argmax(np.abs(m))] for m in (reference, moments))
    assert np.max(np.abs(reference)) > 0.9 * LIMIT
    assert abs(live_peak - peak) < 0.02 * LIMIT, (live_peak, peak)


def test_sim_time_40_hz_clock_in_real_time(short_bag, offline, tmp_path):
    # As ros2 bag play --clock: inputs and a 40 Hz /clock on the bag's
    # timing, the node ticking once per clock message when it gets to it.
    coarse = tmp_path / 'clock40'
    run_with_node(short_bag, coarse, SIM, ['--clock'])
    modelled, series = moment_agreement(offline[40.0], coarse)
    measured, _ = moment_agreement(offline[None], coarse)
    print('40 Hz clock vs offline 40 Hz:', modelled, 'vs 1 kHz:', measured)
    # Every tick is at a clock value.  At most one tick per clock message:
    # a node that spins late takes two clock messages as one (rcl runs a
    # late timer once), 102 of 121 seen on this machine at load 8 under
    # coverage, so the count is only bounded below by half.
    clocks = clock_times(int(offline[None].start),
                         int(offline[None].stamps[-1]), 40.0)
    stamps = set(series[MOMENT_TOPIC][0].tolist())
    assert stamps <= set(clocks.tolist())
    assert len(stamps) > 0.5 * len(clocks)
    for result in (offline[40.0], offline[None]):
        within_timing_band((result.stamps, result.moment),
                           series[MOMENT_TOPIC])
    assert np.max(np.abs(series[MOMENT_TOPIC][1])) > 0.9 * LIMIT


def test_sim_time_coarse_and_fine_clock_in_lockstep(
        short_bag, offline, tmp_path):
    # --lockstep waits for the node's tick after each clock message: the
    # node's inputs are exactly those of each interval, whatever the load,
    # and every one reaches it: a clock interval holds at most 8 of each
    # 1 kHz input, fewer than the node keeps between two ticks (10).
    coarse, fine = tmp_path / 'lock125', tmp_path / 'lock1k'
    done = run_with_node(short_bag, coarse, SIM,
                         ['--clock', '--clock-hz', '125', '--lockstep'])
    assert 'between two /clock messages' not in done.stderr
    run_with_node(short_bag, fine, SIM, ['--clock', '--clock-hz', '1000',
                                         '--lockstep'])
    assert inputs_lost(coarse) == 0
    assert inputs_lost(fine) == 0
    modelled, coarse_series = moment_agreement(offline[125.0], coarse)
    measured, _ = moment_agreement(offline[None], coarse)
    exact, fine_series = moment_agreement(offline[None], fine)
    both = agreement(fine_series[MOMENT_TOPIC], coarse_series[MOMENT_TOPIC])
    print('lockstep: 125 Hz vs offline 125 Hz:', modelled, 'vs 1 kHz:',
          measured, '1 kHz vs offline:', exact, '125 Hz vs 1 kHz:', both)
    assert len(set(coarse_series[MOMENT_TOPIC][0].tolist())) == 376
    assert len(set(fine_series[MOMENT_TOPIC][0].tolist())) == 3001
    for stats in (modelled, measured, both):
        assert stats['max'] < 0.01 * LIMIT
    assert exact['max'] < 0.005 * LIMIT


def test_a_coarse_lockstep_clock_says_the_node_drops_inputs(
        short_bag, tmp_path):
    # 40 Hz against 1 kHz inputs: 25 of each input per clock interval,
    # more than the node keeps of one between its drains (keep last 10):
    # the replay says so, and counts what the node did not take.
    output = tmp_path / 'lock40'
    done = run_with_node(short_bag, output, SIM, ['--clock', '--lockstep'])
    assert ('up to 25 of steering/angle, 25 of steering/rate, 25 of '
            'wheel/speed come between two /clock messages') in done.stderr
    lost = inputs_lost(output)  # counted: inf would be 'unknown'
    assert lost < 3 * 3001
    if lost:
        assert 'warning: the node did not get' in done.stderr
    assert '-p input.queue_depth:=25' in done.stderr


def test_a_deeper_input_queue_keeps_a_coarse_clock_s_inputs(
        short_bag, offline, tmp_path):
    # The note's remedy: input.queue_depth 25 keeps the 25 of each input
    # a 40 Hz clock step holds, so every input reaches the node, which
    # reports the depth it was started with, and the ticks see the
    # interval means offline --clock-hz 40 models.
    output = tmp_path / 'deep40'
    done = run_with_node(short_bag, output, SIM + [
        '-p', 'input.queue_depth:=25'], ['--clock', '--lockstep'])
    assert 'between two /clock messages' not in done.stderr
    assert inputs_lost(output) == 0
    modelled, _ = moment_agreement(offline[40.0], output)
    assert modelled['max'] < 0.01 * LIMIT, modelled
