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
The replay command line: ``replay offline|live|compare``.

offline  the node's loop over a bag, no DDS (tools.offline)
live     a bag published into a running node (tools.live)
compare  how far two outputs differ (tools.outputs.agreement)

Output bags hold the input topics as recorded and both output topics,
stamped with the tick times (offline) or arrival times (live).  See
docs/replay.md.
"""

import argparse
import math
import os
import sys
import time

from steer_feedback.tools import drives, streaming
from steer_feedback.tools.bag_io import remove_output, STORAGES
from steer_feedback.tools.errors import node_settings, run_command, ToolError
from steer_feedback.tools.live import LiveError, LiveReplay
from steer_feedback.tools.live import LOCKSTEP_MISSING, LOCKSTEP_TIMEOUT
from steer_feedback.tools.outputs import agreement, read_outputs
from steer_feedback.tools.progress import progress_bar
from steer_feedback.tools.stream_io import (BackgroundWriter, bag_duration,
                                            DriveSource)
from steer_feedback.tools.topic_map import ALL_INPUTS, INPUTS, OUTPUTS
from steer_feedback.tools.topic_map import parse_topic_map
from steer_feedback.topics import MOMENT_TOPIC, TORQUE_TOPIC


def _parser():
    parser = argparse.ArgumentParser(
        prog='replay', description='Replay a bag of steering/angle, '
        'steering/rate and wheel/speed (std_msgs/Float64), '
        'steering/joint_states and handwheel/joint_states '
        '(sensor_msgs/JointState), vehicle/odometry (nav_msgs/Odometry) and '
        'vehicle/twist (geometry_msgs/TwistStamped) through the '
        'steer_feedback loop.')
    commands = parser.add_subparsers(dest='command', metavar='COMMAND')

    def common(sub, many=False):
        if many:
            sub.add_argument('input', metavar='INPUT', nargs='+',
                             help='bag directory (metadata.yaml), .mcap or '
                             '.db3; or many: bags, directories of bags, '
                             'globs')
        else:
            sub.add_argument('input', metavar='INPUT',
                             help='bag directory (metadata.yaml), .mcap or '
                             '.db3')
        sub.add_argument('-o', '--output', metavar='OUTPUT',
                         help='output bag: a directory, or a bare file if '
                         'it ends in .mcap; with many inputs, the '
                         'directory for DIR/<input name> and the summary')
        sub.add_argument('--quiet', action='store_true',
                         help='no progress bar (none is drawn unless '
                         'stderr is a terminal)')
        sub.add_argument('--topic-map', action='append', default=[],
                         metavar='NAME=RECORDED',
                         help='feed input NAME (steering/angle, '
                         'steering/rate, wheel/speed, steering/joint_states, '
                         'handwheel/joint_states, vehicle/odometry, '
                         'vehicle/twist, or angle, rate, speed, joint, '
                         'hand_wheel, odometry, twist) from RECORDED; empty '
                         'RECORDED: do not use it. Repeatable')
        sub.add_argument('--storage', choices=STORAGES, default='mcap',
                         help='storage of an output bag directory '
                         '(default: mcap)')
        sub.add_argument('--force', action='store_true',
                         help='replace OUTPUT (and --csv) if they exist')

    _offline_parser(commands, common)

    live = commands.add_parser(
        'live', help='publish the bag into a running node, record outputs',
        description="Publish the bag's inputs with their recorded timing "
        'into a running steer_feedback node and record its outputs in '
        'OUTPUT; stop at the end of the bag.  Extra arguments after '
        '--ros-args go to rclpy (e.g. -r __ns:=/car1).')
    common(live)
    live.add_argument('--clock', action='store_true',
                      help='publish /clock (for a node with use_sim_time)')
    live.add_argument('--clock-hz', type=float, default=40.0, metavar='HZ',
                      help='/clock rate with --clock (default: %(default)g, '
                      'as ros2 bag play --clock)')
    live.add_argument('--lockstep', action='store_true',
                      help='with --clock: after each /clock message, wait '
                      'for the tick of the node (deterministic '
                      'on a loaded machine; for a node whose loop.rate_hz is '
                      'at least --clock-hz)')
    live.add_argument('--wait', type=float, default=10.0, metavar='S',
                      help='how long to wait for the node (default: '
                      '%(default)g s)')
    live.add_argument('--tail', type=float, default=0.3, metavar='S',
                      help='wall time to keep recording after the last '
                      'message (default: %(default)g s)')

    compare = commands.add_parser(
        'compare', help='print how far two outputs differ',
        description='Compare the outputs of OTHER with REFERENCE '
        "(interpolated at OTHER's stamps): max and RMS difference.")
    compare.add_argument('reference', metavar='REFERENCE',
                         help='output bag or CSV')
    compare.add_argument('other', metavar='OTHER', help='output bag or CSV')
    return parser


def _offline_parser(commands, common):
    """Add ``replay offline`` and its options to ``commands``."""
    offline = commands.add_parser(
        'offline', help="run the node's loop over the bag, no DDS",
        description="Run FeedbackLoop over the bag's messages in recorded "
        "time order, ticking every 1/loop.rate_hz s of the bag's time.")
    common(offline, many=True)
    offline.add_argument('--jobs', type=int, metavar='N',
                         help='with many inputs: drives at once on local '
                         'processes (default: the number of cores)')
    offline.add_argument('--scheduler', metavar='ADDRESS',
                         help='with many inputs: run each drive as a task '
                         'on this Dask scheduler (tcp://host:port; the '
                         'workers read the inputs from a path they share)')
    offline.add_argument('--params-file', metavar='YAML',
                         help="the node's ROS 2 parameter file (default: "
                         "the node's defaults, as config/steer_feedback.yaml)")
    offline.add_argument('--csv', metavar='FILE',
                         help='also write one row per tick to FILE')
    offline.add_argument('--clock-hz', type=float, metavar='HZ',
                         help='model a node with use_sim_time fed by a '
                         '/clock at HZ (as replay live --clock does)')


def _positive(parser, name, value, low=1e-3, high=1e6):
    if value is not None and not (math.isfinite(value)
                                  and low <= value <= high):
        parser.error(f'{name} must be in [{low:g}, {high:g}], got {value}')


def _prepare_output(path, force, what='OUTPUT'):
    if path is None:
        return
    if os.path.lexists(path):
        if not force:
            raise ToolError(f'{what} {path} exists already; remove it or '
                            'pass --force')
        remove_output(path)


def main(argv=None):
    """
    Run the replay command line (``ros2 run steer_feedback replay``).

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name; ``sys.argv[1:]`` if None.

    Returns
    -------
    int
        The exit status: 0 when done, 2 for bad input or arguments, 1
        for an internal error (each one line on stderr).

    """
    if argv is None:
        argv = sys.argv[1:]
    ros_args = []
    if '--ros-args' in argv:
        index = argv.index('--ros-args')
        argv, ros_args = argv[:index], argv[index + 1:]
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_usage(sys.stderr)
        print('replay: error: give a COMMAND: offline, live or compare',
              file=sys.stderr)
        return 2
    return run_command(
        'replay', lambda: _COMMANDS[args.command](parser, args, ros_args))


def _offline(parser, args, ros_args):
    if ros_args:
        parser.error('--ros-args is for replay live only')
    if not args.output and not args.csv:
        parser.error('offline needs -o OUTPUT and/or --csv FILE')
    _positive(parser, '--clock-hz', args.clock_hz, 0.1, 1e5)
    if args.jobs is not None and args.jobs < 1:
        parser.error(f'--jobs must be at least 1, got {args.jobs}')
    topic_map = parse_topic_map(args.topic_map)
    settings = node_settings(args.params_file)
    inputs, many = drives.expand_inputs(args.input)
    custom = {'steer_feedback.replay': 'offline',
              'steer_feedback.rate_hz': f'{settings[2]:g}',
              'steer_feedback.clock_hz': (f'{args.clock_hz:g}'
                                          if args.clock_hz else 'none')}
    if many:
        return _offline_many(parser, args, inputs, custom)
    if args.jobs is not None or args.scheduler is not None:
        parser.error('--jobs and --scheduler are for many inputs')
    (source,) = inputs
    _check_paths(source, (args.output, args.csv))
    for path, what in ((args.output, 'OUTPUT'), (args.csv, '--csv')):
        _prepare_output(path, args.force, what)
    began = time.perf_counter()
    if args.clock_hz is not None:  # the node on a /clock: not streamed
        contents, result, read_s, write_s = streaming.whole_drive(
            source, args.output, args.csv, settings, topic_map=topic_map,
            storage=args.storage, custom=custom, clock_hz=args.clock_hz)
        loop_s, messages, rejected = (result.seconds, result.messages,
                                      result.rejected)
        ticks = len(result.stamps)
        duration = (result.stamps[-1] - result.start) * 1e-9
    else:
        bar = progress_bar(bag_duration(source), quiet=args.quiet,
                           desc=os.path.basename(os.path.normpath(source)))
        with bar:
            summary = streaming.replay_drive(
                source, args.output, args.csv, settings, topic_map=topic_map,
                storage=args.storage, custom=custom,
                progress=bar.advance_to)
        contents, loop_s, read_s, write_s = (
            summary.contents, summary.loop_s, summary.read_s,
            summary.write_s)
        messages, rejected, ticks = (summary.messages, summary.rejected,
                                     summary.ticks)
        duration = summary.duration
    total = time.perf_counter() - began
    _report_inputs(contents)
    print(f'replay offline: {messages} messages, {ticks} '
          f'ticks over {duration:.3f} s of bag time; loop '
          f'{loop_s:.3f} s ({_speed(duration, loop_s)}), '
          f'read {read_s:.3f} s, write {write_s:.3f} s, total '
          f'{_speed(duration, total)}')
    _report_rejected(rejected)
    for path in (args.output, args.csv):
        if path:
            print(f'wrote {path}')
    return 0


def _offline_many(parser, args, inputs, custom):
    """Replay many inputs into -o DIR: each drive, then the summary."""
    if not args.output:
        parser.error('with many inputs, give -o DIR')
    if args.csv:
        parser.error('--csv takes one input; with many, each output bag '
                     'holds the ticks, and DIR/summary.csv the drives')
    if args.clock_hz is not None:
        parser.error('--clock-hz takes one input')
    for source in inputs:
        _check_paths(source, (args.output,))
    jobs = [{'input': source, 'output': output,
             'params_file': args.params_file,
             'topic_map': parse_topic_map(args.topic_map),
             'storage': args.storage, 'force': args.force, 'custom': custom}
            for source, output in drives.plan(inputs, args.output,
                                              args.force)]
    bar = progress_bar(sum(drives.durations(inputs)), quiet=args.quiet,
                       desc=f'{len(jobs)} drives')

    def done(row):
        bar.advance_to(bar.n + row['duration_s'])
        if not row['ok']:
            print(f'replay: {row["error"]}', file=sys.stderr)

    began = time.perf_counter()
    with bar:
        rows = drives.run_jobs(jobs, workers=args.jobs,
                               scheduler=args.scheduler, done=done)
    paths = drives.write_summary(args.output, rows)
    failed = sum(not row['ok'] for row in rows)
    duration = sum(row['duration_s'] for row in rows)
    print(f'replay offline: {len(rows)} drives, {len(rows) - failed} '
          f'replayed, {failed} failed; {duration:.3f} s of bag time in '
          f'{time.perf_counter() - began:.3f} s; wrote {paths[0]} and '
          f'{paths[1]}')
    return 2 if failed else 0


def _speed(duration, seconds):
    if seconds <= 0.0:
        return 'instant'
    return f'{duration / seconds:.0f}x real time'


def _check_paths(source, outputs):
    source = os.path.realpath(source)
    for path in outputs:
        if path and os.path.realpath(path) == source:
            raise ToolError(f'{path} is the input; write elsewhere')


def _report_inputs(contents):
    for topic in ALL_INPUTS:
        series = contents.series.get(topic) or contents.messages.get(topic)
        if series is None:
            if topic in INPUTS:  # the message inputs are optional alike
                print(f'note: {topic} is not in the bag', file=sys.stderr)
            continue
        if series.recorded.lstrip('/') != topic:
            print(f'note: {topic} fed from {series.recorded}',
                  file=sys.stderr)
        if series.reordered:
            print(f'note: {series.reordered} messages of {series.recorded} '
                  'were out of time order in the file; replayed in time '
                  'order', file=sys.stderr)


def _report_rejected(rejected):
    for topic, reasons in rejected.items():
        text = ', '.join(f'{n} {why}' for why, n in sorted(reasons.items()))
        print(f'warning: {topic}: messages rejected by the loop as by the '
              f'node (last good value held): {text}', file=sys.stderr)


def _live(parser, args, ros_args):
    if not args.output:
        parser.error('live needs -o OUTPUT')
    _positive(parser, '--clock-hz', args.clock_hz, 0.1, 1e5)
    _positive(parser, '--wait', args.wait, 0.0, 3600.0)
    _positive(parser, '--tail', args.tail, 0.0, 3600.0)
    topic_map = parse_topic_map(args.topic_map)
    _check_paths(args.input, (args.output,))
    if os.path.lexists(args.output) and not args.force:
        raise ToolError(f'OUTPUT {args.output} exists already; remove it '
                        'or pass --force')
    source = DriveSource(args.input, topic_map)
    try:
        _report_inputs(source.contents)
        if args.lockstep and not args.clock:
            parser.error('--lockstep needs --clock')
        live = _run_live(args, ros_args, source)
    finally:
        source.close()
    return _report_live(args, live)


def _run_live(args, ros_args, source):
    """Play the bag into the node, the output written meanwhile."""
    custom = {'steer_feedback.replay': 'live',
              'steer_feedback.clock_hz': (f'{args.clock_hz:g}' if args.clock
                                          else 'none'),
              'steer_feedback.lockstep': str(args.lockstep)}
    spec = streaming.writer_spec(source.contents, None, storage=args.storage,
                                 custom=custom)
    spec.update(late_typed=True, replace=args.force)
    # Its own process, started before rclpy (which runs threads).
    writer = BackgroundWriter(args.output, None, spec)
    try:
        bar = progress_bar(bag_duration(args.input), quiet=args.quiet,
                           desc=os.path.basename(os.path.normpath(
                               args.input)))
        live = LiveReplay(source, args.clock_hz if args.clock else None,
                          writer=writer, wait=args.wait, tail=args.tail,
                          ros_args=ros_args, lockstep=args.lockstep,
                          progress=bar.advance_to)
        with bar:
            live.run()
        lost = live.shortfall()
        live.finish({'steer_feedback.inputs_lost': (
            'unknown' if lost is None else str(sum(lost.values())))})
        writer.close()
        writer = None
    finally:
        if writer is not None:
            writer.abort()
    return live


def _report_live(args, live):
    """Print what the live replay did; return the exit status."""
    counts, lost = live.received, live.shortfall()
    print(f'replay live: published {live.published} messages'
          f'{" and /clock at %g Hz" % args.clock_hz if args.clock else ""};'
          f' received {counts[TORQUE_TOPIC]} torque and '
          f'{counts[MOMENT_TOPIC]} moment messages; publishing was at '
          f'most {live.late_max * 1e3:.1f} ms late; wrote {args.output}')
    crowded = {t: n for t, n in live.crowded.items() if n > live.queue_depth}
    if crowded:
        text = ', '.join(f'{n} of {t}' for t, n in crowded.items())
        print(f'note: up to {text} come between two /clock messages, more '
              f'than the node keeps of an input between its drains '
              f'(input.queue_depth {live.queue_depth}): it loses the older '
              'ones unless it drains them between its ticks; start it with '
              f'-p input.queue_depth:={max(crowded.values())}, or a faster '
              '--clock-hz, to keep them', file=sys.stderr)
    if lost is None:
        print('note: the node reported no input counts in /diagnostics: '
              'messages lost in transit cannot be counted', file=sys.stderr)
    elif any(lost.values()):
        text = ', '.join(f'{n} of {live.sent[t]} {t}'
                         for t, n in lost.items() if n)
        print(f'warning: the node did not get {text} (lost in DDS or its '
              'keep-last-10 queues on this machine): its output differs '
              'from replay offline accordingly', file=sys.stderr)
    if live.lockstep_misses:
        print(f'replay: warning: --lockstep: the node did not answer '
              f'{live.lockstep_misses} /clock messages (waiting '
              f'{LOCKSTEP_TIMEOUT:g} s, then {LOCKSTEP_MISSING:g} s while '
              'it stays silent)', file=sys.stderr)
    if live.interrupted:
        print('replay: interrupted: OUTPUT holds what was recorded so far',
              file=sys.stderr)
        return 130
    if not any(counts.values()):
        raise LiveError('the node published no output during the replay')
    return 0


def _compare(parser, args, ros_args):
    reference, _ = read_outputs(args.reference)
    other, _ = read_outputs(args.other)
    for topic in OUTPUTS:
        if topic not in reference or topic not in other:
            continue
        if not len(reference[topic][0]) or not len(other[topic][0]):
            print(f'{topic}: no messages in one of the two')
            continue
        stats = agreement(reference[topic], other[topic])
        share = stats['max'] / stats['peak'] if stats['peak'] else math.nan
        print(f'{topic}: |diff| max {stats["max"]:.4g}, 99th percentile '
              f'{stats["p99"]:.4g}, rms {stats["rms"]:.4g} N m; reference '
              f'peak {stats["peak"]:.4g} N m (max {share:.2%} of it), '
              f'{stats["count"]} samples')
    return 0


_COMMANDS = {'offline': _offline, 'live': _live, 'compare': _compare}


if __name__ == '__main__':
    sys.exit(main())
