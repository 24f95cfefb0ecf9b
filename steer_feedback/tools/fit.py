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
The 'fit' command line: the node's feel fitted to a measured drive.

    fit --csv DRIVE.csv --time timestamp:ns --angle angle --torque torque
        --speed speed --params-file car.yaml -o fitted.yaml
        --json report.json --plot fit.png
    fit --csv OTHER.csv ... --validate fitted.yaml

See docs/fit.md.  Bad input is one line on stderr and exit status 2.
"""

import argparse
import math
import sys
import time

from steer_feedback.tools.errors import node_settings, run_command
from steer_feedback.tools.errors import ToolError
from steer_feedback.tools.progress import progress_bar

PROG = 'fit'
DEFAULT_FIT_RATE_HZ = 200.0


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are one line and exit status 2."""

    def error(self, message):
        """Print the one-line error and exit with status 2."""
        print(f'{self.prog}: error: {message}', file=sys.stderr)
        sys.exit(2)


def _parser():
    from steer_feedback.tools.fit_solve import DEFAULT_FIT
    parser = _Parser(
        prog=PROG, description="Fit the node's steering feel to a drive "
        'with a measured steering torque, and report how well it fits.')
    source = parser.add_argument_group('the drive (one of --csv, --bag)')
    source.add_argument('--csv', metavar='FILE', help='a CSV with a header')
    source.add_argument('--time', metavar='COLUMN[:s|ms|us|ns]')
    source.add_argument('--angle', metavar='COLUMN[:rad|deg]')
    source.add_argument('--angle-is', default='hand_wheel',
                        choices=('hand_wheel', 'road_wheel'))
    source.add_argument('--torque', metavar='COLUMN',
                        help='the measured torque [N m]')
    source.add_argument('--torque-is', default='driver',
                        choices=('driver', 'feedback'),
                        help="driver: a column sensor (the driver's "
                        "torque); feedback: the node's sign")
    source.add_argument('--speed', metavar='COLUMN[:m/s|km/h]')
    source.add_argument('--yaw-rate', metavar='COLUMN',
                        help='optional, rad/s, positive left')
    source.add_argument('--bag', metavar='BAG', help='a rosbag2 bag with '
                        "the replay's inputs (docs/replay.md)")
    source.add_argument('--topic-map', action='append', default=[],
                        metavar='NAME=RECORDED', help='as replay offline')
    source.add_argument('--torque-topic', metavar='TOPIC',
                        help="the bag's std_msgs/Float64 measured torque "
                        '(a Dataspeed SteeringReport needs an adapter, '
                        'which does not exist yet)')
    parser.add_argument('--params-file', metavar='YAML',
                        help="the car: the node's parameters, the start "
                        "of the fit (default: the node's defaults)")
    parser.add_argument('--fit', default=','.join(DEFAULT_FIT),
                        metavar='NAME,...', help='parameters to fit '
                        '(default: %(default)s)')
    parser.add_argument('--no-offset', action='store_true',
                        help='no constant offset of the measured torque')
    parser.add_argument('--fit-rate-hz', type=float,
                        default=DEFAULT_FIT_RATE_HZ, metavar='HZ',
                        help="the loop rate of the fit's run (default "
                        '%(default)s); the check runs at loop.rate_hz')
    parser.add_argument('--no-check', action='store_true',
                        help='skip the loop check at loop.rate_hz')
    parser.add_argument('--validate', metavar='FITTED_YAML',
                        help='judge these settings on the drive, no fit')
    parser.add_argument('--lag', type=float, default=0.0, metavar='S',
                        help='with --validate: the lag to apply [s]')
    parser.add_argument('--offset', type=float, default=0.0, metavar='NM',
                        help='with --validate: the torque offset [N m]')
    parser.add_argument('-o', '--output', metavar='FITTED_YAML',
                        help='write the fitted parameters')
    parser.add_argument('--json', metavar='REPORT', help='write the report')
    parser.add_argument('--plot', metavar='PNG', help='draw the fit')
    parser.add_argument('--quiet', action='store_true',
                        help='no progress bar, no report on stdout')
    return parser


def _read_drive(args):
    from steer_feedback.tools.fit_data import CsvColumns, read_bag, read_csv
    if (args.csv is None) == (args.bag is None):
        raise ToolError('give the drive: --csv FILE or --bag BAG')
    if args.csv is not None:
        missing = [option for option, value in (
            ('--time', args.time), ('--angle', args.angle),
            ('--torque', args.torque), ('--speed', args.speed))
            if value is None]
        if missing:
            raise ToolError(f'--csv needs {", ".join(missing)}')
        return read_csv(args.csv, CsvColumns(
            args.time, args.angle, args.torque, args.speed, args.angle_is,
            args.torque_is, args.yaw_rate))
    from steer_feedback.tools.topic_map import parse_topic_map
    if args.torque_topic is None:
        raise ToolError('--bag needs --torque-topic TOPIC (a Float64)')
    return read_bag(args.bag, args.torque_topic,
                    parse_topic_map(args.topic_map), args.torque_is)


def _run(args, drive, label, rate_hz, work, *, runs=1):
    """
    Run work(progress) under a progress bar of the drive's time.

    progress(ticks) is called with the loop's ticks done since the last
    call; the bar (tools.progress, on a terminal only and not with
    --quiet) shows them as bag time, ``runs`` times the drive's.
    """
    from steer_feedback.tools.fit_model import tick_times
    ticks = len(tick_times(drive, rate_hz))
    bar = progress_bar(runs * ticks / rate_hz, desc=label, quiet=args.quiet)

    def update(count):
        bar.advance_to(bar.n + count / rate_hz)
    with bar:
        return work(update)


def _fit(args, drive):
    from steer_feedback.tools import fit_solve
    tire, config, rate_hz = node_settings(args.params_file)
    names = [name.strip() for name in args.fit.split(',') if name.strip()]
    fit_solve.check_names(names)
    result = _run(args, drive, 'fit runs', args.fit_rate_hz,
                  lambda update: fit_solve.fit_drive(
                      drive, tire, config, names, args.fit_rate_hz,
                      progress=update, offset=not args.no_offset), runs=2)
    fitted = fit_solve.fitted_config(config, result.values)
    if not args.no_check:
        result.loop_check = _run(
            args, drive, 'loop check', rate_hz,
            lambda update: fit_solve.loop_check(drive, tire, fitted, rate_hz,
                                                result, progress=update))
    return result, config, rate_hz


def _validate(args, drive):
    from steer_feedback.tools import fit_solve
    tire, config, rate_hz = node_settings(args.validate)
    result = _run(args, drive, 'validate', rate_hz,
                  lambda update: fit_solve.validate(
                      drive, tire, config, rate_hz, lag=args.lag,
                      offset=args.offset, progress=update))
    return result, config, rate_hz


def fitted_values(params_file, config, values):
    """
    Return the parameter file's values with the fitted ones in place.

    Parameters
    ----------
    params_file : str or None
        The --params-file of the start (None: the node's defaults).
    config : FeedbackConfig
        Its settings (the assist map that the scale multiplies).
    values : dict
        The fitted {name: value}.

    Returns
    -------
    dict
        {parameter name: value}, each with the node's type.

    """
    from steer_feedback.parameters import load_params_file
    from steer_feedback.tools.fit_model import ASSIST_SCALE
    written = dict(load_params_file(params_file)) if params_file else {}
    for name, value in values.items():
        if name == ASSIST_SCALE:
            written['steering.assist.enabled'] = value > 0.0
            if value > 0.0:
                written['steering.assist.torques'] = tuple(
                    float(value * v) for v in config.assist_torques)
        else:
            written[name] = float(value)
    return written


def _write(args, result, report, config):
    from steer_feedback.tools import fit_report
    if args.output:
        header = (f'steer_feedback fit of {report["source"]}: R^2 '
                  f'{report["r2"]:.3f}, RMS {report["rms"]:.3f} N m, lag '
                  f'{report["lag_s"]:+.3f} s, offset '
                  f'{report["offset_nm"]:+.3f} N m\n'
                  f'start: {args.params_file or "the node defaults"}; '
                  f'fitted: {", ".join(report["fitted"]) or "nothing"}')
        fit_report.write_params(args.output, fitted_values(
            args.params_file, config, result.values), header)
    if args.json:
        fit_report.write_json(args.json, report)
    if args.plot:
        fit_report.plot(args.plot, result.times, result.speed,
                        result.measured, result.fitted)


def _command(args):
    from steer_feedback.tools import fit_report, fit_solve
    if not math.isfinite(args.fit_rate_hz) or not (
            1.0 <= args.fit_rate_hz <= 10000.0):
        raise ToolError(f'--fit-rate-hz must be within [1, 10000], got '
                        f'{args.fit_rate_hz:g}')
    if args.validate and args.params_file:
        raise ToolError('--validate takes the settings from its file: '
                        'give no --params-file')
    if args.validate and args.output:
        raise ToolError('--validate fits nothing: no -o')
    began = time.perf_counter()
    drive = _read_drive(args)
    if args.validate:
        result, config, rate_hz = _validate(args, drive)
    else:
        result, config, rate_hz = _fit(args, drive)
    report = fit_solve.report(
        result, drive.source, loop_rate_hz=rate_hz,
        fit_rate_hz=None if args.validate else args.fit_rate_hz,
        seconds=time.perf_counter() - began)
    _write(args, result, report, config)
    if not args.quiet:
        print(fit_report.format_report(report))
        print(f'{report["seconds"]:.1f} s')
    return 0


def main(argv=None):
    """
    Run the fit command line.

    Parameters
    ----------
    argv : list of str or None
        The arguments (None: sys.argv[1:]).

    Returns
    -------
    int
        The exit status: 0, 2 for bad input, 1 for an internal error.

    """
    args = _parser().parse_args(sys.argv[1:] if argv is None else argv)
    return run_command(PROG, lambda: _command(args))
