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
Parameter calls beside the ticks: what set_parameters costs the torque rate.

Issue 19 part 5: the parameter services ran on the executor that ticks,
and each set_parameters held it for about 5 ms; 20 calls/s cost 9-10 % of
the torque messages, 168/s (as fast as answered) 78 %.  One run, three
windows against the same node (the shipped config, steady inputs at 1 kHz
from another process):

  quiet        no call: the reference torque rate
  50/s         set_parameters 50 times a second
  as answered  the next call as soon as the last is answered

Each call sets road.friction_coefficient, alternating 0.8 and 0.79: a
road value, so the tire is rebuilt each time (the costly case).  Per
window: the torque rate over the quiet window's (issue: >= 95 % at 50/s,
>= 80 % as answered) and the 99th percentile of the interval between
torque messages (issue: <= 2.5 ms at 50/s).

Run alone: `python bench/parameter_calls.py [--duration 8] [--repeats 1]`.
"""

import argparse
import json
import subprocess
import sys
import time

import benchlib
from flood import TorqueMonitor

RATE_HZ = 1000.0  # loop.rate_hz of the shipped config
WINDOWS = (('quiet', None), ('50/s', 50.0), ('as answered', 0.0))


def run_caller(args):
    """Call set_parameters at --rate (0: as answered) for --duration."""
    import rclpy
    from rcl_interfaces.srv import SetParameters
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.signals import SignalHandlerOptions
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('bench_parameter_caller')
    executor = SingleThreadedExecutor()  # one for all calls: a light caller
    executor.add_node(node)
    client = node.create_client(SetParameters, '/steer_feedback/set_parameters')
    if not client.wait_for_service(timeout_sec=30.0):
        raise SystemExit('caller: no set_parameters service')
    requests = [SetParameters.Request(parameters=[Parameter(
        'road.friction_coefficient', value=mu).to_parameter_msg()])
        for mu in (0.8, 0.79)]
    start = time.monotonic()
    end, calls, refused = start + args.duration, 0, 0
    while time.monotonic() < end:
        if args.rate > 0.0:
            due = start + calls / args.rate
            while time.monotonic() < due:
                time.sleep(min(0.001, max(0.0, due - time.monotonic())))
        future = client.call_async(requests[calls % 2])
        executor.spin_until_future_complete(future, timeout_sec=5.0)
        result = future.result()
        refused += result is None or not result.results[0].successful
        calls += 1
    finish = time.monotonic()
    print(json.dumps({'start': start, 'end': finish, 'calls': calls,
                      'refused': refused}), flush=True)
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()


def _figures(times, start, end):
    inside = [t for t in times if start <= t <= end]
    gaps = sorted(b - a for a, b in zip(inside, inside[1:]))
    p99 = gaps[min(len(gaps) - 1, int(0.99 * len(gaps)))] if gaps else None
    return {'torque_hz': len(inside) / (end - start), 'p99_interval_s': p99,
            'longest_interval_s': gaps[-1] if gaps else None}


def _feeder(duration):
    """Steady inputs at 1 kHz each, from flood.py's flooder, for duration."""
    rates = json.dumps({'angle': RATE_HZ, 'rate': RATE_HZ, 'speed': RATE_HZ})
    return subprocess.Popen(
        benchlib.child_command('flood.py', 'flooder', '--rates', rates,
                               '--warmup', 0.0, '--duration', duration),
        stdout=subprocess.PIPE, text=True)


def run_once(duration=8.0, log=print):
    """Run the three windows against one fresh node; figures per window."""
    monitor = TorqueMonitor()
    node, feeder = benchlib.start_node(), None
    windows = {}
    try:
        benchlib.wait_for_torque(node, monitor, 'parameter_calls')
        feeder = _feeder(3 * duration + 40.0)
        time.sleep(3.0)  # the feeder connects; the node warms up
        for label, rate in WINDOWS:
            if rate is None:
                start = time.monotonic()
                time.sleep(duration)
                windows[label] = {'start': start, 'end': time.monotonic(), 'calls': 0}
                continue
            caller = subprocess.run(
                benchlib.child_command('parameter_calls.py', 'caller', '--rate', rate,
                                       '--duration', duration),
                stdout=subprocess.PIPE, text=True, timeout=duration + 90.0, check=True)
            windows[label] = json.loads(caller.stdout.strip().splitlines()[-1])
    finally:
        benchlib.stop_processes(node, feeder)
        times = list(monitor.times)
        monitor.close()
    found = {}
    for label, window in windows.items():
        figures = _figures(times, window['start'], window['end'])
        figures['calls_per_s'] = window['calls'] / (window['end'] - window['start'])
        figures['refused'] = window.get('refused', 0)
        found[label] = figures
    quiet = found['quiet']['torque_hz']
    for label, figures in found.items():
        figures['of_quiet'] = figures['torque_hz'] / quiet
        log(f'  {label}: {figures["calls_per_s"]:.0f} calls/s, torque '
            f'{figures["torque_hz"]:.0f} Hz ({figures["of_quiet"]:.1%} of quiet), '
            f'p99 interval {figures["p99_interval_s"] * 1e3:.2f} ms, longest '
            f'{figures["longest_interval_s"] * 1e3:.1f} ms')
    return found


FIGURES = ('calls_per_s', 'torque_hz', 'of_quiet', 'p99_interval_s', 'longest_interval_s')


def run(repeats=1, duration=8.0, log=print):
    """run_once, repeats times; median (min-max) per window and figure."""
    runs = [run_once(duration, log=log) for _ in range(repeats)]
    windows = benchlib.spread_windows(runs, [label for label, _ in WINDOWS], FIGURES)
    for entry in windows:
        entry['refused'] = sum(r[entry['window']]['refused'] for r in runs)
    results = {'windows': windows, 'window_s': duration, 'target_hz': RATE_HZ}
    log(markdown(results))
    return results


def markdown(results):
    """Return the table: median (min-max) over the repeats."""
    from report import mmm, pct
    rows = ['| window | set_parameters [calls/s] | torque [Hz] | of the quiet rate [%] '
            '| p99 interval [ms] | longest interval [ms] |', '|' + '---|' * 6]
    for w in results['windows']:
        rows.append(f'| {w["window"]} | {mmm(w["calls_per_s"])} | {mmm(w["torque_hz"])} '
                    f'| {pct(w["of_quiet"])} | {mmm(w["p99_interval_s"], 1e3)} '
                    f'| {mmm(w["longest_interval_s"], 1e3)} |')
    return (f'### Parameter calls\n\nThe node as shipped with steady inputs at 1 kHz; '
            f'{results["window_s"]:g} s windows of one run: no call, 50 set_parameters/s '
            'and calls as fast as they are answered, each a road value (the tire rebuilt). '
            'Issue 19 asks >= 95 % of the quiet rate and a p99 interval <= 2.5 ms at 50/s, '
            '>= 80 % as answered.\n\n' + '\n'.join(rows))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('role', nargs='?', choices=('bench', 'caller'), default='bench')
    parser.add_argument('--rate', type=float, default=0.0,
                        help='caller: calls per second (0: as answered)')
    parser.add_argument('--duration', type=float, default=8.0)
    parser.add_argument('--repeats', type=int, default=1)
    args = benchlib.run_role(parser, argv, {'caller': run_caller})
    if args is None:
        return 0
    run(repeats=args.repeats, duration=args.duration)
    return 0


if __name__ == '__main__':
    sys.exit(main())
