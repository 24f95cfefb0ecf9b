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
Compiled against source: the hot tick and the replay, side by side.

make builds the hot modules with Cython (steer_feedback/compiled.py); the
rest of the bench runs on that build.  This section times the same work
from source as well (STEER_FEEDBACK_PURE=1), in child processes that take
turns within each repeat, so that the ratio of the two is measured under
the same load:
tick      FeedbackLoop.tick, hot, per configuration (model_cost.hot_ticks)
replay    `replay offline` of the 60 s, 1 kHz bag, the whole process, bag
          to bag on the fast path (replay_speed.cli_seconds)
"""

import json
import os
import subprocess
import sys
import tempfile

import benchlib
from benchlib import MODEL_CONFIGURATIONS, spread
import replay_speed
from report import mmm, REPLAY_KEEP_X, table, TICK_SHARE, yes
from steer_feedback import compiled
from steer_feedback.tools import scenario as scenarios

CODES = {'compiled': {compiled.PURE_VARIABLE: '0'},
         'source': {compiled.PURE_VARIABLE: '1'}}
PERIOD_NS = 1e6


def _child_ticks(code):
    """Return {configuration: hot tick ns} from a child on one code."""
    child = subprocess.run(
        [sys.executable, os.path.join(benchlib.BENCH_DIR, 'model_cost.py'), '--ticks'],
        check=True, capture_output=True, text=True, cwd=benchlib.REPO,
        env=dict(os.environ, **CODES[code]))
    return json.loads(child.stdout)


def _child_summary(code):
    child = subprocess.run(
        [sys.executable, '-c', 'import steer_feedback.feedback; '
         'from steer_feedback import compiled; print(compiled.summary())'],
        check=True, capture_output=True, text=True, cwd=benchlib.REPO,
        env=dict(os.environ, **CODES[code]))
    return child.stdout.strip()


def run(repeats=3, log=print):
    names = list(MODEL_CONFIGURATIONS)
    summaries = {code: _child_summary(code) for code in CODES}
    if not summaries['compiled'].startswith('model code compiled'):
        log(f'  compiled: no build to compare ({summaries["compiled"]})')
        return {'summaries': summaries}
    ticks = {(name, code): [] for name in names for code in CODES}
    replays = {(name, code): [] for name in names for code in CODES}
    case, _ = replay_speed.inputs()
    with tempfile.TemporaryDirectory(prefix='bench-compiled-') as workdir:
        bag_path = os.path.join(workdir, 'in-60s')
        scenarios.write_scenario(case, bag_path, rate_hz=replay_speed.RATE_HZ)
        params = {name: benchlib.write_params_file(
            os.path.join(workdir, f'{name}.yaml'), name) for name in names}
        for repeat in range(repeats):
            for code in CODES:  # turn and turn about, under the same load
                for name, ns in _child_ticks(code).items():
                    ticks[name, code].append(ns)
                for name in names:
                    out = os.path.join(workdir, f'{name}-{code}-{repeat}')
                    seconds = replay_speed.cli_seconds(
                        bag_path, out, 'fastpath', params[name], env=CODES[code])
                    replays[name, code].append(replay_speed.DURATION / seconds)
    results = {'summaries': summaries, 'configurations': {}}
    for name in names:
        entry = {'kwargs': dict(MODEL_CONFIGURATIONS[name])}
        for code in CODES:
            entry[f'tick_ns_{code}'] = spread(ticks[name, code])
            entry[f'tick_share_{code}'] = spread(
                [ns / PERIOD_NS for ns in ticks[name, code]])
            entry[f'replay_cli_x_{code}'] = spread(replays[name, code])
        # the same repeat's pair, so that both saw the same load
        entry['tick_speedup'] = spread(
            [s / c for s, c in zip(ticks[name, 'source'], ticks[name, 'compiled'])])
        entry['replay_speedup'] = spread(
            [c / s for s, c in zip(replays[name, 'source'], replays[name, 'compiled'])])
        results['configurations'][name] = entry
        log(f'  compiled {name}: tick {entry["tick_ns_compiled"]["median"] / 1e3:.1f} us '
            f'(source {entry["tick_ns_source"]["median"] / 1e3:.1f} us, '
            f'{entry["tick_speedup"]["median"]:.2f}x); replay cli '
            f'{entry["replay_cli_x_compiled"]["median"]:.0f}x real time (source '
            f'{entry["replay_cli_x_source"]["median"]:.0f}x)')
    return results


def markdown(section):
    """Return the table of a results JSON's 'compiled' section."""
    text = ('### Compiled against source\n\n'
            f'Compiled: {section["summaries"]["compiled"]}; source: '
            f'{section["summaries"]["source"]}.')
    configurations = section.get('configurations')
    if not configurations:
        return text
    rows = []
    for name, c in configurations.items():
        rows.append([
            f'`{name}`', mmm(c['tick_ns_compiled'], 1e-3), mmm(c['tick_ns_source'], 1e-3),
            mmm(c['tick_speedup']),
            yes(c['tick_share_compiled']['max'] < TICK_SHARE),
            mmm(c['replay_cli_x_compiled']), mmm(c['replay_cli_x_source']),
            mmm(c['replay_speedup']),
            yes(c['replay_cli_x_compiled']['min'] >= REPLAY_KEEP_X)])
    return text + (
        '  Child processes take turns within each repeat; the speed-ups are the '
        "ratios of the same repeat's pair.  Targets judged on the worst repeat.\n\n"
        + table(['configuration', 'tick hot, compiled [us]', 'source [us]',
                 'tick speed-up', 'compiled tick < 5 % of 1 ms',
                 'replay offline, whole process, compiled [x real time]',
                 'source [x]', 'replay speed-up', 'compiled replay >= 100x'], rows))


if __name__ == '__main__':  # PYTHONPATH=. python bench/compiled.py
    benchlib.setup()
    print(json.dumps(run(repeats=1, log=lambda text: print(text, file=sys.stderr)), indent=1))
