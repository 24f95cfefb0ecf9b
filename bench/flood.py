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
Input flood: what the node's torque rate and memory do under a storm of input.

Three processes per run: the node as shipped (`python -m steer_feedback.node`
with config/steer_feedback.yaml, the executor under test), a flooder that
publishes the inputs at the asked rates from reliable publishers, and this
process, which counts the torque messages as they arrive and samples the
node's RSS from /proc.  The node is fed at an ordinary 1 kHz first (warm-up),
then flooded, and the figures are taken over the flood window only:

  torque rate      torque messages per second over the window, and the worst
                   1-s window, against loop.rate_hz (issue 9: >= 90 %)
  longest gap      between two torque messages
  RSS growth       node RSS at the end of the window minus at its start
                   (issue 9: < 5 MB)

Run alone: `python bench/flood.py [--executor events single] [--duration 10]`.
"""

import argparse
import json
import os
import subprocess
import sys
import threading
import time

import benchlib

TOPICS = {'angle': 'steering/angle', 'rate': 'steering/rate', 'speed': 'wheel/speed'}
# A still wheel at walking pace: every message is accepted by the node.
VALUES = {'angle': 0.01, 'rate': 0.0, 'speed': 1.0}
RATE_HZ = 1000.0  # loop.rate_hz of the shipped config
# (label, {input: messages per second})
SCENARIOS = (
    ('one input at 100k msg/s', {'angle': 100000.0}),
    ('three inputs at 10k msg/s each', {'angle': 10000.0, 'rate': 10000.0,
                                        'speed': 10000.0}),
)
EXECUTORS = ('events', 'single')


def run_flooder(args):
    """Publish the inputs at the asked rates until --duration has passed."""
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions
    from std_msgs.msg import Float64
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = Node('bench_flooder')
    reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    rates = json.loads(args.rates)
    pubs = [(node.create_publisher(Float64, TOPICS[key], reliable),
             Float64(data=VALUES[key]), float(rate)) for key, rate in rates.items()]
    deadline = time.monotonic() + 30.0
    while any(p.get_subscription_count() == 0 for p, _, _ in pubs):
        if time.monotonic() > deadline:
            raise SystemExit('flooder: no subscriber')
        time.sleep(0.01)
    # Steady inputs first (1 kHz), so the node runs before the flood.
    start = time.monotonic()
    sent = [0] * len(pubs)
    flood_at = start + args.warmup
    end = flood_at + args.duration
    flood_sent = [0] * len(pubs)
    while True:
        now = time.monotonic()
        if now >= end:
            break
        flooding = now >= flood_at
        for i, (pub, msg, rate) in enumerate(pubs):
            if flooding:
                due = int((now - flood_at) * rate) - flood_sent[i]
                # Bounded batches: catch up without starving the others.
                for _ in range(min(due, 200)):
                    pub.publish(msg)
                    flood_sent[i] += 1
            else:
                due = int((now - start) * RATE_HZ) - sent[i]
                for _ in range(min(due, 10)):
                    pub.publish(msg)
                    sent[i] += 1
        if not flooding:
            time.sleep(0.0005)
    # CLOCK_MONOTONIC: the same clock in every process of the machine.
    print(json.dumps({'flood_sent': dict(zip(rates, flood_sent)),
                      'flood_start': flood_at, 'flood_end': time.monotonic()}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


def _rss_kb(pid):
    with open(f'/proc/{pid}/status', encoding='utf-8') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    return None


def _cpu_seconds(pid):
    with open(f'/proc/{pid}/stat', encoding='utf-8') as stream:
        fields = stream.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


class TorqueMonitor:
    """
    Torque arrival times, spun in a thread of this process.

    With ``loop_rates``, also the node's own count of its ticks: each
    /diagnostics 'loop' status's 'rate achieved [Hz]' (the node's last
    steady second, ros/diagnostics.loop_status) with its arrival time,
    in ``self.loop_rates``, so a figure can tell the ticks the node ran
    from the torque messages that reached this process.
    """

    def __init__(self, loop_rates=False):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import Float64
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('bench_flood_monitor', context=self.context)
        self.times = []
        self.loop_rates = []  # (arrival time [s], node's ticks [Hz])
        self.node.create_subscription(
            Float64, 'steering/feedback_torque',
            lambda msg: self.times.append(time.monotonic()), 100)
        if loop_rates:
            from diagnostic_msgs.msg import DiagnosticArray
            self.node.create_subscription(
                DiagnosticArray, '/diagnostics', self._diagnostics, 10)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self.executor.spin, daemon=True)
        self._thread.start()

    def _diagnostics(self, message):
        arrived = time.monotonic()
        for status in message.status:
            if status.name == 'steer_feedback: loop':
                for pair in status.values:
                    if pair.key == 'rate achieved [Hz]':
                        self.loop_rates.append((arrived, float(pair.value)))

    def close(self):
        import rclpy
        self.executor.shutdown()
        self._thread.join(timeout=5)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def _window_figures(times, start, end):
    inside = [t for t in times if start <= t <= end]
    rate = len(inside) / (end - start)
    windows = []
    second = start
    while second + 1.0 <= end:
        windows.append(sum(1 for t in inside if second <= t < second + 1.0))
        second += 1.0
    edges = [start] + inside + [end]
    gap = max(b - a for a, b in zip(edges, edges[1:]))
    return {'torque_hz': rate, 'rate_ratio': rate / RATE_HZ,
            'worst_1s_hz': min(windows) if windows else None,
            'longest_gap_s': gap}


def run_once(executor, rates, warmup=3.0, duration=10.0, log=print):
    """One flood against a fresh node; the figures over the flood window."""
    monitor = TorqueMonitor()
    node = benchlib.start_node(*benchlib.parameter_arguments({'loop.executor': executor}))
    flooder = None
    try:
        benchlib.wait_for_torque(node, monitor, 'flood')
        flooder = subprocess.Popen(
            benchlib.child_command('flood.py', 'flooder', '--rates', json.dumps(rates),
                                   '--warmup', warmup, '--duration', duration),
            stdout=subprocess.PIPE, text=True)
        # Wait for the flooder to connect, then sample through warm-up,
        # flood and a recovery of 3 s.
        samples = []  # (time, rss kB, cpu s)
        began = time.monotonic()
        while flooder.poll() is None and time.monotonic() - began < warmup + duration + 60:
            samples.append((time.monotonic(), _rss_kb(node.pid), _cpu_seconds(node.pid)))
            time.sleep(0.1)
        output, _ = flooder.communicate(timeout=30)
        report = json.loads(output.strip().splitlines()[-1])
        flood_start, flood_end = report['flood_start'], report['flood_end']
        recovery_end = flood_end + 3.0
        while time.monotonic() < recovery_end:
            samples.append((time.monotonic(), _rss_kb(node.pid), _cpu_seconds(node.pid)))
            time.sleep(0.1)
    finally:
        benchlib.stop_processes(node, flooder)
        times = list(monitor.times)
        monitor.close()
    during = [s for s in samples if flood_start <= s[0] <= flood_end]
    figures = _window_figures(times, flood_start, flood_end)
    figures.update({
        'published_per_s': {key: sent / (flood_end - flood_start)
                            for key, sent in report['flood_sent'].items()},
        'rss_start_mb': during[0][1] / 1024.0,
        'rss_end_mb': during[-1][1] / 1024.0,
        'rss_growth_mb': (during[-1][1] - during[0][1]) / 1024.0,
        'rss_after_mb': samples[-1][1] / 1024.0,
        'cpu_share': (during[-1][2] - during[0][2]) / (during[-1][0] - during[0][0]),
        'recovered_hz': _window_figures(times, flood_end + 1.0, recovery_end)['torque_hz'],
    })
    log(f'  flood {executor}, {rates}: torque {figures["torque_hz"]:.0f} Hz (worst 1 s '
        f'{figures["worst_1s_hz"]}, gap {figures["longest_gap_s"] * 1e3:.0f} ms), RSS '
        f'{figures["rss_start_mb"]:.1f} -> {figures["rss_end_mb"]:.1f} MB, cpu '
        f'{figures["cpu_share"]:.0%}, published '
        + ', '.join(f'{k} {v:.0f}/s' for k, v in figures['published_per_s'].items()))
    return figures


FIGURES = ('torque_hz', 'rate_ratio', 'worst_1s_hz', 'longest_gap_s', 'rss_growth_mb',
           'cpu_share', 'recovered_hz')


def run(executors=EXECUTORS, scenarios=SCENARIOS, repeats=1, duration=10.0, log=print):
    """Every executor in every scenario, repeats side by side; logs a table."""
    found = {(e, label): [] for label, _ in scenarios for e in executors}
    for _ in range(repeats):
        for label, rates in scenarios:
            for executor in executors:
                found[executor, label].append(run_once(executor, rates, duration=duration,
                                                       log=log))
    results = []
    for (executor, label), runs in found.items():
        entry = {'executor': executor, 'scenario': label, 'repeats': len(runs),
                 'published_per_s': benchlib.spread(
                     [sum(r['published_per_s'].values()) for r in runs])}
        for name in FIGURES:
            entry[name] = benchlib.spread([r[name] for r in runs])
        results.append(entry)
    flood = {'configurations': results, 'window_s': duration, 'target_hz': RATE_HZ}
    log(markdown(flood))
    return flood


def markdown(flood):
    """Return the flood table: median (min-max) over the repeats."""
    from report import mmm, pct
    rows = ['| scenario | executor | published [msg/s] | torque [Hz] | of loop.rate_hz [%] '
            '| worst 1 s [Hz] | longest gap [ms] | RSS growth [MB] | node CPU [% of a core] '
            '| torque 1-3 s after [Hz] |', '|' + '---|' * 10]
    for c in flood['configurations']:
        rows.append(f'| {c["scenario"]} | {c["executor"]} | {mmm(c["published_per_s"])} '
                    f'| {mmm(c["torque_hz"])} | {pct(c["rate_ratio"])} '
                    f'| {mmm(c["worst_1s_hz"])} | {mmm(c["longest_gap_s"], 1e3)} '
                    f'| {mmm(c["rss_growth_mb"])} | {pct(c["cpu_share"])} '
                    f'| {mmm(c["recovered_hz"])} |')
    return (f'### Input flood\n\nThe node as shipped, {flood["window_s"]:g} s of flood from '
            'reliable publishers in another process after 3 s at 1 kHz; issue 9 asks, with '
            'the default executor, >= 90 % of loop.rate_hz and < 5 MB of RSS growth.\n\n'
            + '\n'.join(rows))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('role', nargs='?', choices=('bench', 'flooder'), default='bench')
    parser.add_argument('--rates', help='flooder: {"input": messages per second}')
    parser.add_argument('--warmup', type=float, default=3.0)
    parser.add_argument('--duration', type=float, default=10.0)
    parser.add_argument('--executor', nargs='*', default=list(EXECUTORS))
    parser.add_argument('--repeats', type=int, default=1)
    args = benchlib.run_role(parser, argv, {'flooder': run_flooder})
    if args is None:
        return 0
    run(args.executor, repeats=args.repeats, duration=args.duration)
    return 0


if __name__ == '__main__':
    sys.exit(main())
