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
Large JointStates: the node's torque rate under 10000-joint messages.

Issue 20 item 8: a JointState of 10000 joints on steering/joint_states at
500 Hz took the loop down to 13-217 Hz, since each message was
deserialised (about 2.4 ms) before it could be judged.  The node now reads
the joint count from the serialised bytes and refuses a message over
input.max_joints (256 by default) unread.  Three processes: the node as
shipped (config/steer_feedback.yaml, with the -p overrides asked), a
publisher of one pre-serialised 10000-joint JointState at --rate Hz
(reliable), and this process, which counts the torque messages, as
bench/flood.py does, over two windows of one run side by side: with no
JointState, then with the flood; the figure is their ratio.  First, in this process, the CPU time a
tick spends on 10 such messages waiting (the most it takes of an input;
after a refusal unread it takes no more of that input), which the
machine's load does not change.

Run alone: `python bench/joint_flood.py [--joints 10000] [--rate 500]
[--duration 10] [--repeats 1]`, or as `bench/run.py joints`; it runs the
shipped limit and then input.max_joints raised above the message (every
message read: the old behaviour).
"""

import argparse
import json
import subprocess
import sys
import time

import benchlib
from flood import _cpu_seconds, _window_figures, RATE_HZ, TorqueMonitor


def run_publisher(args):
    """Publish the large JointState at --rate until --duration is over."""
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from rclpy.signals import SignalHandlerOptions
    from sensor_msgs.msg import JointState
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = Node('bench_joint_publisher')
    pub = node.create_publisher(
        JointState, 'steering/joint_states',
        QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    names = [f'joint_{i}' for i in range(args.joints - 1)] + ['steering_joint']
    nan = float('nan')
    data = serialize_message(JointState(  # as joint_state_broadcaster fills it
        name=names, position=[0.01] * args.joints,
        velocity=[nan] * args.joints, effort=[nan] * args.joints))
    deadline = time.monotonic() + 30.0
    while pub.get_subscription_count() == 0:
        if time.monotonic() > deadline:
            raise SystemExit('publisher: no subscriber')
        time.sleep(0.01)
    start = time.monotonic()
    end, sent = start + args.warmup + args.duration, 0
    while time.monotonic() < end:
        due = int((time.monotonic() - start) * args.rate) - sent
        for _ in range(min(due, 10)):
            pub.publish(data)  # bytes: published as serialised
            sent += 1
        time.sleep(0.0005)
    print(json.dumps({'start': start + args.warmup, 'end': time.monotonic(),
                      'sent': sent, 'bytes': len(data)}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


def tick_cost(joints, max_joints, repeats=15, log=print):
    """
    Return the CPU time [s] of a tick with 10 such messages waiting.

    10 is the most a tick takes of an input.  In this process: a node and
    a publisher, the messages let arrive, then take_inputs timed on the
    thread's CPU clock (time.thread_time): the machine's load does not
    count.
    """
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    from steer_feedback.ros.node import INPUT_DEPTH, SteerFeedbackNode
    context = rclpy.Context()
    rclpy.init(context=context)
    node = SteerFeedbackNode(context=context, parameter_overrides=[
        Parameter('input.max_joints', value=max_joints)])
    peer = rclpy.create_node('bench_joint_peer', context=context)
    pub = peer.create_publisher(JointState, 'steering/joint_states', QoSProfile(
        depth=INPUT_DEPTH, reliability=ReliabilityPolicy.RELIABLE))
    names = [f'joint_{i}' for i in range(joints - 1)] + ['steering_joint']
    data = serialize_message(JointState(name=names, position=[0.01] * joints))
    costs = []
    try:
        while pub.get_subscription_count() == 0:
            time.sleep(0.01)
        for _ in range(repeats):
            for _ in range(INPUT_DEPTH):
                pub.publish(data)
            time.sleep(0.3)  # loopback delivery
            began = time.thread_time()
            taken = node.take_inputs(1.0)
            costs.append(time.thread_time() - began)
            # all of them when read; one when refused unread
            assert taken == (INPUT_DEPTH if joints <= max_joints else 1), taken
            node.take_inputs(1.0)  # what a refusal left for the next tick
    finally:
        node.destroy_node()
        peer.destroy_node()
        rclpy.try_shutdown(context=context)
    cost = benchlib.percentile(costs, 50)
    log(f'  {joints} joints, input.max_joints {max_joints}: a tick with {INPUT_DEPTH} '
        f'messages waiting costs {cost * 1e3:.3f} ms of CPU (median of {repeats})')
    return cost


def _flood_window(node, monitor, joints, rate, duration, warmup):
    """Publish the large JointState against node; its window and figures."""
    cpu_start = (time.monotonic(), _cpu_seconds(node.pid))
    publisher = subprocess.Popen(
        benchlib.child_command('joint_flood.py', 'publisher', '--joints', joints,
                               '--rate', rate, '--warmup', warmup, '--duration', duration),
        stdout=subprocess.PIPE, text=True)
    try:
        output, _ = publisher.communicate(timeout=warmup + duration + 90)
    finally:
        if publisher.poll() is None:
            publisher.kill()
            publisher.wait()
    report = json.loads(output.strip().splitlines()[-1])
    cpu_share = (_cpu_seconds(node.pid) - cpu_start[1]) / (time.monotonic() - cpu_start[0])
    return report, cpu_share


def run_once(overrides, joints, rate, duration, *, warmup=2.0, log=print):
    """
    One node, two windows side by side: no JointState, then the flood.

    Returns {'quiet': figures, 'flood': figures}: the torque rate
    (flood._window_figures) over each window of ``duration`` [s], the
    node's CPU share, and in the flood the published rate and the torque
    rate over the quiet window's (of_quiet).
    """
    monitor = TorqueMonitor(loop_rates=True)
    node = benchlib.start_node(*benchlib.parameter_arguments(overrides))
    try:
        benchlib.wait_for_torque(node, monitor, 'joint_flood')
        time.sleep(warmup)  # the node warms up, as before the flood
        quiet_start, cpu_start = time.monotonic(), _cpu_seconds(node.pid)
        time.sleep(duration)
        quiet_end = time.monotonic()
        quiet_cpu = (_cpu_seconds(node.pid) - cpu_start) / (quiet_end - quiet_start)
        report, cpu_share = _flood_window(node, monitor, joints, rate, duration, warmup)
    finally:
        benchlib.stop_processes(node)
        times, loop_rates = list(monitor.times), list(monitor.loop_rates)
        monitor.close()
    quiet = _window_figures(times, quiet_start, quiet_end)
    flood = _window_figures(times, report['start'], report['end'])
    quiet.update(cpu_share=quiet_cpu, published_hz=0.0, of_quiet=1.0,
                 node_tick_hz=node_tick_rate(loop_rates, quiet_start, quiet_end))
    flood.update(cpu_share=cpu_share, of_quiet=flood['torque_hz'] / quiet['torque_hz'],
                 published_hz=report['sent'] / (report['end'] - report['start'] + warmup),
                 node_tick_hz=node_tick_rate(loop_rates, report['start'], report['end']))
    log(f'  {overrides or "shipped"}: no JointState -> torque {quiet["torque_hz"]:.0f} Hz; '
        f'{joints} joints ({report["bytes"]} B) at {flood["published_hz"]:.0f} Hz -> torque '
        f'{flood["torque_hz"]:.0f} Hz ({flood["of_quiet"]:.0%} of the quiet window), worst 1 s '
        f'{flood["worst_1s_hz"]} Hz, longest gap {flood["longest_gap_s"] * 1e3:.0f} ms, '
        f'node CPU {quiet_cpu:.0%} -> {cpu_share:.0%} of a core; the node ticked '
        f'{quiet["node_tick_hz"]:.0f} -> {flood["node_tick_hz"]:.0f} Hz')
    return {'quiet': quiet, 'flood': flood}


FIGURES = ('published_hz', 'torque_hz', 'of_quiet', 'rate_ratio', 'worst_1s_hz',
           'longest_gap_s', 'cpu_share', 'node_tick_hz')
WINDOWS = ('quiet', 'flood')


def node_tick_rate(loop_rates, start, end):
    """
    Return the node's own tick rate [Hz] over [start, end] (monotonic s).

    The mean of its /diagnostics 'rate achieved [Hz]' that arrived in the
    window after its first second (each covers the second before it);
    NaN when none did.  Beside the torque messages this process received,
    it tells ticks the node did not run from messages the transport did
    not deliver.
    """
    inside = [rate for arrived, rate in loop_rates if start + 1.0 <= arrived <= end]
    return sum(inside) / len(inside) if inside else float('nan')


def configurations(joints):
    """(label, parameter overrides): as shipped, and every message read."""
    return (('shipped (input.max_joints 256)', {}),
            (f'every message read (input.max_joints {joints})',
             {'input.max_joints': joints}))


def run(repeats=1, duration=10.0, joints=10000, rate=500.0, warmup=2.0, log=print):
    """
    Both configurations, repeats side by side; the tick's CPU cost once.

    Returns {'configurations': [{'configuration', 'windows'}], 'tick_cpu_ms'
    {configuration: ms}, 'joints', 'rate_hz', 'window_s', 'target_hz'}.
    """
    found = {label: [] for label, _ in configurations(joints)}
    for _ in range(repeats):
        for label, overrides in configurations(joints):
            found[label].append(run_once(overrides, joints, rate, duration, warmup=warmup,
                                         log=log))
    costs = {label: tick_cost(joints, overrides.get('input.max_joints', 256), log=log) * 1e3
             for label, overrides in configurations(joints)}
    results = {'configurations': [
        {'configuration': label, 'windows': benchlib.spread_windows(runs, WINDOWS, FIGURES)}
        for label, runs in found.items()],
        'tick_cpu_ms': costs, 'joints': joints, 'rate_hz': rate, 'window_s': duration,
        'target_hz': RATE_HZ}
    log(markdown(results))
    return results


def markdown(results):
    """Return the table: median (min-max) over the repeats."""
    from report import mmm, pct, table
    header = ['configuration', 'window', 'JointStates [msg/s]', 'torque received [Hz]',
              'of the quiet window [%]', 'worst 1 s [Hz]', 'longest gap [ms]',
              'node CPU [% of a core]', "the node's ticks [Hz]"]
    rows = [[c['configuration'], w['window'], mmm(w['published_hz']), mmm(w['torque_hz']),
             pct(w['of_quiet']), mmm(w['worst_1s_hz']), mmm(w['longest_gap_s'], 1e3),
             pct(w['cpu_share']),
             mmm(w['node_tick_hz']) if 'node_tick_hz' in w else '']
            for c in results['configurations'] for w in c['windows']]
    costs = '; '.join(f'{label}: {ms:.2f} ms' for label, ms in results['tick_cpu_ms'].items())
    return (f'### Large JointStates\n\nThe node as shipped, a {results["window_s"]:g} s window '
            f'with no JointState, then one of {results["joints"]}-joint JointStates at '
            f'{results["rate_hz"]:g} Hz from another process (issue 20 item 8: the rate held). '
            f'CPU of a tick with 10 such messages waiting: {costs}.  *Torque received*: '
            'the torque messages that reached the subscriber of the bench (the judged '
            "figure); *the node's ticks*: the ticks the node counted itself (its "
            "/diagnostics), so a gap between the two is the transport's, not the loop's.\n\n"
            + table(header, rows))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('role', nargs='?', choices=('bench', 'publisher'),
                        default='bench')
    parser.add_argument('--joints', type=int, default=10000)
    parser.add_argument('--rate', type=float, default=500.0)
    parser.add_argument('--warmup', type=float, default=2.0)
    parser.add_argument('--duration', type=float, default=10.0)
    parser.add_argument('--repeats', type=int, default=1)
    args = benchlib.run_role(parser, argv, {'publisher': run_publisher})
    if args is None:
        return 0
    run(args.repeats, args.duration, args.joints, args.rate, args.warmup)
    return 0


if __name__ == '__main__':
    sys.exit(main())
