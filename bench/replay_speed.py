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
Replay throughput, as a multiple of real time, for 60 s of 1 kHz inputs.

loop      FeedbackLoop driven directly: each millisecond on_angle, on_rate,
          on_speed, then tick (no bag, no arrays out): what any replay
          built on the node's loop pays at least.
offline   the offline replay through the tools' functions: the bag read
          (bag_io.read_inputs), the loop (offline.replay), the output bag
          written (outputs.write_output, with the tires' wrenches, as the
          CLI writes it).
cli       `python -m steer_feedback.replay offline IN -o OUT`, wall time
          of the whole process, interpreter start included.

Each for every configuration of benchlib.MODEL_CONFIGURATIONS (FeedbackConfig
keyword arguments; the CLI gets them as a --params-file override), and
offline and cli on two bag paths: with bag_fastpath (the default for MCAP
with the rosbags release it knows) and on rosbags' public Reader and Writer
alone (STEER_FEEDBACK_BAG_FASTPATH=0).  Within a repeat every configuration
and path runs once, one after the other, so that they are compared side by
side in time.
"""

import contextlib
import os
import subprocess
import sys
import tempfile
import time

import benchlib
from benchlib import feedback_config, MODEL_CONFIGURATIONS, spread
from steer_feedback.feedback import FeedbackLoop
from steer_feedback.tools import scenario as scenarios
from steer_feedback.tools.bag_fastpath import SWITCH
from steer_feedback.tools.bag_io import read_inputs
from steer_feedback.tools.errors import node_settings
from steer_feedback.tools.offline import replay
from steer_feedback.tools.outputs import wrench_messages, write_output

DURATION = 60.0  # s of bag time
RATE_HZ = 1000.0
# The two bag paths: the value of the fast path's switch, and what
# BagContents.read_by then says.
PATHS = {'fastpath': '1', 'public': '0'}
READ_BY = {'fastpath': 'fastpath', 'public': 'rosbags'}


def inputs():
    """Return the 60 s scenario (Fig 7's sinusoid at 10 km/h) and samples."""
    case = scenarios.sine_at_speed('bench-60s', 10.0, duration=DURATION)
    return case, case.sample(RATE_HZ)


def loop_seconds(samples, config=None):
    """Wall time of FeedbackLoop over the samples, fed and ticked at 1 kHz."""
    t, angle, rate, speed = (x.tolist() for x in samples)
    loop = FeedbackLoop(config=config)
    on_angle, on_rate, on_speed, tick = loop.on_angle, loop.on_rate, loop.on_speed, loop.tick
    start = time.perf_counter()
    for now, a, r, v in zip(t, angle, rate, speed):
        on_angle(a, now)
        on_rate(r, now)
        on_speed(v, now)
        tick(now)
    return time.perf_counter() - start


@contextlib.contextmanager
def bag_path_switch(path):
    """Set the fast path's switch for ``path`` ('fastpath' or 'public')."""
    before = os.environ.get(SWITCH)
    os.environ[SWITCH] = PATHS[path]
    try:
        yield
    finally:
        if before is None:
            del os.environ[SWITCH]
        else:
            os.environ[SWITCH] = before


def offline_seconds(bag_path, out_path, path='fastpath', config=None):
    """(read, loop, write) wall seconds of the offline replay's functions."""
    tire, default, rate_hz = node_settings()
    config = default if config is None else config
    with bag_path_switch(path):
        start = time.perf_counter()
        contents = read_inputs(bag_path, None, config.rate_source)
        read = time.perf_counter() - start
        start = time.perf_counter()
        result = replay(contents, tire, config, rate_hz)
        loop = time.perf_counter() - start
        start = time.perf_counter()
        write_output(out_path, contents, result.outputs(),  # as the CLI
                     messages=wrench_messages(result.wrenches()))
        write = time.perf_counter() - start
    if contents.read_by != READ_BY[path]:
        raise RuntimeError(f'the bag was read by {contents.read_by}, not {path}')
    return read, loop, write, len(result.stamps), result.messages


def cli_seconds(bag_path, out_path, path='fastpath', params_file=None, env=None):
    """Wall seconds of the `replay offline` process (with a params file)."""
    override = ['--params-file', params_file] if params_file else []
    start = time.perf_counter()
    subprocess.run([sys.executable, '-m', 'steer_feedback.replay', 'offline', bag_path,
                    '-o', out_path, *override], check=True, cwd=benchlib.REPO,
                   capture_output=True,
                   env=dict(os.environ, **(env or {}), **{SWITCH: PATHS[path]}))
    return time.perf_counter() - start


PARTS = ('read', 'loop', 'write', 'total', 'cli')


def run(repeats=3, log=print):
    case, samples = inputs()
    names = list(MODEL_CONFIGURATIONS)
    configs = {name: feedback_config(name) for name in names}
    alone = {name: [] for name in names}
    for _ in range(repeats):
        for name in names:
            alone[name].append(DURATION / loop_seconds(samples, configs[name]))
    parts = {(name, path, part): [] for name in names for path in PATHS for part in PARTS}
    counts = {}
    with tempfile.TemporaryDirectory(prefix='bench-replay-') as workdir:
        bag_path = os.path.join(workdir, 'in-60s')
        scenarios.write_scenario(case, bag_path, rate_hz=RATE_HZ)
        params = {name: benchlib.write_params_file(
            os.path.join(workdir, f'{name}.yaml'), name) for name in names}
        for repeat in range(repeats):
            for name in names:
                for path in PATHS:  # side by side in time
                    out = os.path.join(workdir, f'{name}-{path}-{repeat}')
                    read, loop, write, ticks, messages = offline_seconds(
                        bag_path, out, path, configs[name])
                    cli = cli_seconds(bag_path, out + '-cli', path, params[name])
                    for part, seconds in (('read', read), ('loop', loop), ('write', write),
                                          ('total', read + loop + write), ('cli', cli)):
                        parts[name, path, part].append(DURATION / seconds)
                    counts[name] = ticks, messages
    results = {'duration_s': DURATION, 'input_rate_hz': RATE_HZ,
               'scenario': case.name, 'configurations': {}}
    for name in names:
        entry = {'kwargs': dict(MODEL_CONFIGURATIONS[name]),
                 'params_override': benchlib.params_override(name),
                 'loop_x_realtime': spread(alone[name]),
                 'offline_ticks': counts[name][0], 'offline_messages': counts[name][1]}
        for path in PATHS:
            prefix = 'offline' if path == 'fastpath' else 'public'
            for part in PARTS:
                entry[f'{prefix}_{part}_x_realtime'] = spread(parts[name, path, part])
        results['configurations'][name] = entry
        log(f'  replay {name}: FeedbackLoop {entry["loop_x_realtime"]["median"]:.0f}x; '
            f'bag to bag {entry["offline_total_x_realtime"]["median"]:.0f}x (its loop '
            f'{entry["offline_loop_x_realtime"]["median"]:.0f}x, read '
            f'{entry["offline_read_x_realtime"]["median"]:.0f}x, write '
            f'{entry["offline_write_x_realtime"]["median"]:.0f}x), cli '
            f'{entry["offline_cli_x_realtime"]["median"]:.0f}x; public path: bag to bag '
            f'{entry["public_total_x_realtime"]["median"]:.0f}x, cli '
            f'{entry["public_cli_x_realtime"]["median"]:.0f}x real time')
    return results


if __name__ == '__main__':  # PYTHONPATH=. python bench/replay_speed.py
    import json
    benchlib.setup()
    print(json.dumps(run(), indent=1))
