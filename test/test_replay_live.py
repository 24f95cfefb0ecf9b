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
1.5 s, steer to 2.5 s, hold to 3 s), inputs at 1 kHz.  Tolerances (on the
contact-patch moment, against replay offline of the same bag, as a share
of M_f,lim = 68.5 N m), stated in docs/replay.md:

* use_sim_time, /clock at 40 Hz: the node ticks once per clock message on
  the interval mean of the inputs; offline --clock-hz 40 models exactly
  that, and live agrees with it and with 1 kHz offline ticks within 2 %.
* use_sim_time, /clock at 1 kHz, and wall time: the node's clock and the
  replay's drift apart by DDS and scheduling delays (a few ms, at up to
  262 N m/s of moment change while pivot steering; a stall of the loaded
  machine is tens of ms): RMS within 3 %, 99 % of samples within 8 %, the
  worst within 30 %.
"""

import os
import subprocess
import sys

from dds_harness import start_node, stop_node
import numpy as np
import pytest
from steer_feedback import bag
from steer_feedback import replay
from steer_feedback import scenario
from steer_feedback.model import SteeringMomentModel

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARAMS = os.path.join(REPO, 'config', 'steer_feedback.yaml')
SETTINGS = replay.load_settings(PARAMS)
LIMIT = SteeringMomentModel(SETTINGS[0]).moment_limit


@pytest.fixture(scope='module')
def short_bag(tmp_path_factory):
    spec = scenario.pivot_accelerate_hold('short', pivot_end=1.0,
                                          ramp_end=1.5, steer_end=2.5,
                                          duration=3.0)
    return scenario.write_scenario(
        spec, tmp_path_factory.mktemp('live') / 'short')


@pytest.fixture(scope='module')
def offline(short_bag):
    contents = replay.read_inputs(short_bag)
    return {hz: replay.replay(contents, *SETTINGS, clock_hz=hz)
            for hz in (None, 40.0)}


def live_replay(bag_path, output, *args, wait=30):
    """Run `python -m steer_feedback.replay live`; return the process."""
    return subprocess.run(
        [sys.executable, '-m', 'steer_feedback.replay', 'live',
         str(bag_path), '-o', str(output), '--wait', str(wait)]
        + list(args), cwd=REPO, capture_output=True, text=True, timeout=90)


def run_with_node(bag_path, output, node_args, replay_args):
    """Start the node, replay into it, stop it; return the replay run."""
    node = start_node(*node_args)
    try:
        done = live_replay(bag_path, output, *replay_args)
    finally:
        code, log = stop_node(node)
    assert 'Traceback' not in done.stderr + log
    assert done.returncode == 0, done.stdout + done.stderr + log
    return done


def moment_agreement(result, output):
    series, _ = replay.read_outputs(output)
    return replay.agreement((result.stamps, result.moment),
                            series[bag.MOMENT_TOPIC]), series


def within_timing_tolerance(stats):
    assert stats['rms'] < 0.03 * LIMIT
    assert stats['p99'] < 0.08 * LIMIT
    assert stats['max'] < 0.30 * LIMIT


def test_no_node_is_a_clear_error(short_bag, tmp_path):
    done = live_replay(short_bag, tmp_path / 'out', wait=0.5)
    assert done.returncode == 1
    assert 'no steer_feedback node found within 0.5 s' in done.stderr
    assert 'Traceback' not in done.stderr
    assert not (tmp_path / 'out').exists()


def test_wall_time_node_agrees_with_offline(short_bag, offline, tmp_path):
    output = tmp_path / 'wall'
    node = start_node()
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
    # Most of the node's 1 kHz ticks arrive; the inputs are in the bag too.
    assert stats['count'] > 1500
    assert len(series[bag.RATE_TOPIC][0]) == 3001
    within_timing_tolerance(stats)


def test_sim_time_coarse_and_fine_clock_agree(short_bag, offline, tmp_path):
    coarse, fine = tmp_path / 'clock40', tmp_path / 'clock1k'
    sim = ['-p', 'use_sim_time:=true']
    run_with_node(short_bag, coarse, sim, ['--clock'])
    run_with_node(short_bag, fine, sim, ['--clock', '--clock-hz', '1000'])

    modelled, series = moment_agreement(offline[40.0], coarse)
    measured, _ = moment_agreement(offline[None], coarse)
    print('40 Hz clock vs offline 40 Hz:', modelled, 'vs 1 kHz:', measured)
    stamps = series[bag.MOMENT_TOPIC][0]
    # One tick per clock message, stamped with it (a message twice when
    # rcl's timer fires again at the same clock value).
    clocks = replay.clock_times(int(offline[None].start),
                                int(offline[None].stamps[-1]), 40.0)
    assert set(stamps.tolist()) <= set(clocks.tolist())
    assert len(set(stamps.tolist())) > 0.9 * len(clocks)
    assert modelled['max'] < 0.02 * LIMIT
    assert measured['max'] < 0.02 * LIMIT

    stats, _ = moment_agreement(offline[None], fine)
    print('1 kHz clock vs offline:', stats)
    assert stats['count'] > 1500
    within_timing_tolerance(stats)
    fine_series, _ = replay.read_outputs(fine)
    both = replay.agreement(fine_series[bag.MOMENT_TOPIC],
                            series[bag.MOMENT_TOPIC])
    print('40 Hz vs 1 kHz clock, live:', both)
    within_timing_tolerance(both)
    assert np.max(np.abs(series[bag.MOMENT_TOPIC][1])) > 0.9 * LIMIT
