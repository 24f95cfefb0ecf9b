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
Replay at fleet scale: memory against drive length, write time, --jobs.

The drives are as a user records the node's inputs: 100 Hz, the three
Float64 topics (Fig 7's sinusoid at 10 km/h), replayed with the shipped
parameters by `python -m steer_feedback.replay offline IN -o OUT`.

memory    peak RSS of the replay process and of its writer process (their
          VmHWM, summed: an upper bound of what they held at once), for
          each of DURATIONS s of drive; and the ratio of the longest but
          one to the shortest (600 s against 60 s).
parts     read, loop and write seconds of the default (60 s) drive, from
          streaming.replay_drive in this process: the writer runs in its
          own process while the loop runs, so write <= loop means the
          output costs no time of its own; wall is the whole.
jobs      JOB_DRIVES copies of the 60 s drive, `replay offline ... -o DIR
          --jobs 1` and `--jobs 2`, one after the other in one run, the
          order swapped at each repeat (a load that drifts then favours
          neither): the ratio of their wall times.  With each, the CPU
          seconds its processes used over its wall time (the cores it got:
          about 1 for --jobs 1; 2 for --jobs 2 only on a machine with two
          idle cores), and the load average, so that a speed-up short of 2
          is told from a machine that had no second core to give.
          Each drive takes about 10 s of loop; a worker's start (spawn, its
          imports) about 1 s, once per worker, so it does not dominate.
"""

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import benchlib
from benchlib import spread
from steer_feedback.tools import scenario as scenarios
from steer_feedback.tools.errors import node_settings
from steer_feedback.tools.streaming import replay_drive

RATE_HZ = 100.0
DURATIONS = (60.0, 600.0, 3600.0)  # s of drive
QUICK_DURATIONS = (20.0, 200.0)
DEFAULT = 60.0  # s, the default drive
JOB_DRIVES = 4
POLL_S = 0.05


def write_drive(path, duration):
    """Write a drive of ``duration`` s at RATE_HZ; return its path."""
    case = scenarios.sine_at_speed(f'drive-{duration:g}s', 10.0,
                                   duration=duration)
    return scenarios.write_scenario(case, path, rate_hz=RATE_HZ)


def _children(pid):
    try:
        with open(f'/proc/{pid}/task/{pid}/children') as stream:
            return [int(p) for p in stream.read().split()]
    except OSError:
        return []


def _hwm_kib(pid):
    try:
        with open(f'/proc/{pid}/status') as stream:
            for line in stream:
                if line.startswith('VmHWM:'):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def _machine_ticks():
    """/proc/stat's all-CPU line: {'busy', 'steal'} in clock ticks."""
    with open('/proc/stat') as stream:
        fields = [int(v) for v in stream.readline().split()[1:]]
    user, nice, system, idle, iowait, irq, softirq, steal = fields[:8]
    return {'busy': user + nice + system + irq + softirq, 'steal': steal}


def _children_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def cli_peak(args):
    """
    Run `replay offline ARGS`; return what it took.

    (wall s, {pid: peak RSS kiB}, its stdout, its pid, CPU s of it and
    of the processes it waited for).
    """
    cpu = _children_cpu_s()
    began = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, '-m', 'steer_feedback.replay', 'offline', *args],
        cwd=benchlib.REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        env=dict(os.environ, PYTHONPATH=benchlib.REPO))
    peaks = {}
    while process.poll() is None:
        for pid in [process.pid] + _children(process.pid):
            hwm = _hwm_kib(pid)
            if hwm is not None:
                peaks[pid] = max(hwm, peaks.get(pid, 0))
        time.sleep(POLL_S)
    out, err = process.communicate()
    wall = time.perf_counter() - began
    if process.returncode != 0:
        raise RuntimeError(f'replay offline {args}: {err.decode()[-500:]}')
    return wall, peaks, out.decode(), process.pid, _children_cpu_s() - cpu


def memory(workdir, durations, log):
    """Peak RSS [MB] of the replay for each drive length."""
    rows = []
    for duration in durations:
        bag = write_drive(os.path.join(workdir, f'in-{duration:g}'), duration)
        out = os.path.join(workdir, f'out-{duration:g}')
        wall, peaks, said, pid, _ = cli_peak([bag, '-o', out, '--quiet'])
        main = peaks.pop(pid)  # (pids wrap: the smallest is not the first)
        row = {'duration_s': duration, 'wall_s': wall,
               'x_realtime': duration / wall,
               'main_peak_mb': main / 1024,
               'writer_peak_mb': sum(peaks.values()) / 1024,
               'peak_mb': (main + sum(peaks.values())) / 1024,
               'summary_line': said.splitlines()[0]}
        rows.append(row)
        log(f'  fleet: {duration:g} s drive: peak RSS {row["peak_mb"]:.0f} MB '
            f'(replay {row["main_peak_mb"]:.0f}, writer {row["writer_peak_mb"]:.0f}), '
            f'{row["x_realtime"]:.1f}x real time')
        shutil.rmtree(out, ignore_errors=True)
        shutil.rmtree(bag, ignore_errors=True)
    return rows


def parts(workdir, repeats):
    """read, loop, write and wall [s] of the default drive, per repeat."""
    bag = write_drive(os.path.join(workdir, 'parts-in'), DEFAULT)
    settings = node_settings()
    found = {'read_s': [], 'loop_s': [], 'write_s': [], 'wall_s': []}
    for repeat in range(repeats):
        out = os.path.join(workdir, f'parts-out-{repeat}')
        summary = replay_drive(bag, out, None, settings)
        for key in ('read_s', 'loop_s', 'write_s'):
            found[key].append(getattr(summary, key))
        found['wall_s'].append(summary.seconds)
        shutil.rmtree(out, ignore_errors=True)
    return found


CONTROL_LOOP = 'x = 0\nfor i in range(12_000_000):\n    x += i * i\n'  # ~1 s of one core


def control_wall(count):
    """
    Wall [s] of JOB_DRIVES pure-Python loops run ``count`` at a time.

    The machine's own answer to --jobs: the same work in separate
    processes with nothing to share, so its speed-up from 1 to 2 at a
    time is the most the cores this run was given allow.
    """
    began = time.perf_counter()
    waiting = list(range(JOB_DRIVES))
    running = []
    while waiting or running:
        while waiting and len(running) < count:
            waiting.pop()
            running.append(subprocess.Popen([sys.executable, '-c', CONTROL_LOOP]))
        running[0].wait()
        running = [p for p in running if p.poll() is None]
    return time.perf_counter() - began


def jobs(workdir, repeats):
    """Wall [s], cores used and load of JOB_DRIVES drives, --jobs 1 and 2."""
    drives = os.path.join(workdir, 'drives')
    os.mkdir(drives)
    first = write_drive(os.path.join(drives, 'drive-0'), DEFAULT)
    for k in range(1, JOB_DRIVES):
        shutil.copytree(first, os.path.join(drives, f'drive-{k}'))
    walls, cores, loads = {1: [], 2: []}, {1: [], 2: []}, {1: [], 2: []}
    others, steal, control = {1: [], 2: []}, {1: [], 2: []}, {1: [], 2: []}
    tick_s = 1.0 / os.sysconf('SC_CLK_TCK')
    for repeat in range(repeats):
        for count in ((1, 2) if repeat % 2 == 0 else (2, 1)):
            control[count].append(control_wall(count))
            out = os.path.join(workdir, f'jobs{count}-{repeat}')
            loads[count].append(os.getloadavg()[0])
            before = _machine_ticks()
            wall, _, _, _, cpu = cli_peak([drives, '-o', out, '--jobs',
                                           str(count), '--quiet'])
            after = _machine_ticks()
            walls[count].append(wall)
            cores[count].append(cpu / wall)
            # the cores other processes took, and the hypervisor's steal
            others[count].append(max(0.0, (after['busy'] - before['busy']) * tick_s
                                     - cpu) / wall)
            steal[count].append((after['steal'] - before['steal']) * tick_s / wall)
            shutil.rmtree(out, ignore_errors=True)
    return walls, cores, loads, others, steal, control


def run(repeats=3, quick=False, log=print, durations=None):
    durations = durations or (QUICK_DURATIONS if quick else DURATIONS)
    with tempfile.TemporaryDirectory(prefix='bench-fleet-') as workdir:
        rows = memory(workdir, durations, log)
        timed = parts(workdir, repeats)
        walls, cores, loads, others, steal, control = jobs(
            workdir, 1 if quick else max(2, repeats))
    peaks = {row['duration_s']: row['peak_mb'] for row in rows}
    results = {'rate_hz': RATE_HZ, 'drives': rows,
               'peak_mb_longest': peaks[durations[-1]],
               'longest_s': durations[-1],
               'peak_ratio_second_to_first': (
                   peaks[durations[1]] / peaks[durations[0]]),
               'default_drive_s': DEFAULT,
               **{key: spread(values) for key, values in timed.items()},
               'write_over_loop': spread([w / loop for w, loop in zip(
                   timed['write_s'], timed['loop_s'])]),
               'job_drives': JOB_DRIVES,
               'jobs1_s': spread(walls[1]), 'jobs2_s': spread(walls[2]),
               'jobs1_cores': spread(cores[1]), 'jobs2_cores': spread(cores[2]),
               'jobs_load_average': spread(loads[1] + loads[2]),
               'jobs2_other_cores': spread(others[2]), 'jobs2_steal_cores': spread(steal[2]),
               'control_speedup': spread([a / b for a, b in zip(control[1], control[2])]),
               'jobs_speedup': spread([a / b for a, b in zip(walls[1],
                                                             walls[2])])}
    log(f'  fleet: peak {results["peak_mb_longest"]:.0f} MB at {durations[-1]:g} s, '
        f'{durations[1]:g} s / {durations[0]:g} s = '
        f'{results["peak_ratio_second_to_first"]:.2f}; default drive read '
        f'{results["read_s"]["median"]:.2f} s, loop {results["loop_s"]["median"]:.2f} s, '
        f'write {results["write_s"]["median"]:.2f} s (in parallel), wall '
        f'{results["wall_s"]["median"]:.2f} s; --jobs 2 vs 1: '
        f'{results["jobs_speedup"]["median"]:.2f}x, using '
        f'{results["jobs2_cores"]["median"]:.2f} cores (--jobs 1: '
        f'{results["jobs1_cores"]["median"]:.2f}) at load '
        f'{results["jobs_load_average"]["median"]:.1f}; meanwhile other processes took '
        f'{results["jobs2_other_cores"]["median"]:.2f} cores and the hypervisor stole '
        f'{results["jobs2_steal_cores"]["median"]:.2f}; {JOB_DRIVES} pure-Python loops, '
        f'2 at a time vs 1: {results["control_speedup"]["median"]:.2f}x')
    return results


def markdown(results):
    """Return the section's tables: memory per drive, parts, --jobs."""
    rows = [[f'{r["duration_s"]:g}', f'{r["peak_mb"]:.0f}', f'{r["main_peak_mb"]:.0f}',
             f'{r["writer_peak_mb"]:.0f}', f'{r["x_realtime"]:.1f}'] for r in results['drives']]
    text = ['### fleet', '', 'Peak RSS of `replay offline` (100 Hz drives, shipped parameters):',
            '', _table(['drive [s]', 'peak RSS [MB]', 'replay [MB]', 'writer [MB]',
                        'x real time'], rows), '']
    text.append(f'Default ({results["default_drive_s"]:g} s) drive: read '
                f'{results["read_s"]["median"]:.3f} s, loop {results["loop_s"]["median"]:.3f} s, '
                f'write {results["write_s"]["median"]:.3f} s (its own process, meanwhile), '
                f'wall {results["wall_s"]["median"]:.3f} s; {results["job_drives"]} drives '
                f'`--jobs 2` against `--jobs 1`: {results["jobs_speedup"]["median"]:.2f}x'
                + (f' on {results["jobs2_cores"]["median"]:.2f} cores (`--jobs 1`: '
                   f'{results["jobs1_cores"]["median"]:.2f}) at load average '
                   f'{results["jobs_load_average"]["median"]:.1f}'
                   if 'jobs2_cores' in results else '')
                + (f'; during `--jobs 2` other processes took '
                   f'{results["jobs2_other_cores"]["median"]:.2f} cores and the '
                   f'hypervisor stole {results["jobs2_steal_cores"]["median"]:.2f} '
                   '(/proc/stat)' if 'jobs2_steal_cores' in results else '')
                + (f'; the machine\'s own speed-up, {results["job_drives"]} pure-Python '
                   f'loops in separate processes 2 at a time against 1, beside each run: '
                   f'{results["control_speedup"]["median"]:.2f}x'
                   if 'control_speedup' in results else '') + '.')
    return '\n'.join(text) + '\n'


def _table(headings, rows):
    import report
    return report.table(headings, rows)


if __name__ == '__main__':  # PYTHONPATH=. python bench/fleet_replay.py [--quick]
    import json
    benchlib.setup()
    print(json.dumps(run(quick='--quick' in sys.argv), indent=1))
