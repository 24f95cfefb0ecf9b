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
The fit command line: its errors, its JSON, its YAML, --validate, a bag.

The drive is test_fit's synthetic one, 12 s, written as a CSV in the
units a logger might use (ms, deg, km/h) with the torque the loop made at
known values, in the driver's sign.
"""

import json
import math

import numpy as np
import pytest
from steer_feedback.parameters import load_params_file, settings_from
from steer_feedback.tools.fit import main
from steer_feedback.tools.fit_model import record
from steer_feedback.tools.fit_solve import fitted_config
from test_fit import drive_of, synthetic_inputs, TRUE

RATE_HZ = 100.0
COLUMNS = ['--time', 't_ms:ms', '--angle', 'wheel_deg:deg', '--torque',
           'torque', '--speed', 'v_kmh:km/h']


def write_csv(path, rows, header='t_ms,wheel_deg,torque,v_kmh'):
    with open(path, 'w') as stream:
        stream.write(header + '\n')
        for row in rows:
            stream.write(','.join(str(value) for value in row) + '\n')
    return str(path)


@pytest.fixture(scope='module')
def drive_csv(tmp_path_factory):
    """Write the synthetic drive as a CSV, and the car's YAML."""
    folder = tmp_path_factory.mktemp('fit_cli')
    times, angle, speed = synthetic_inputs(duration=12.0)
    tire, config, _ = settings_from({'steering.assist.enabled': True})
    made = record(drive_of(times, angle, speed, np.zeros_like(times)), tire,
                  fitted_config(config, TRUE), RATE_HZ)
    torque = -np.interp(times, made.times, made.torque)
    rows = zip(np.round(times * 1e3).astype(int), np.degrees(angle),
               torque, speed * 3.6)
    car = folder / 'car.yaml'
    car.write_text('/**:\n  ros__parameters:\n    steering:\n'
                   '      assist:\n        enabled: true\n')
    return write_csv(folder / 'drive.csv', rows), str(car), folder


def run(argv, capsys):
    """Return (exit status, stdout, stderr lines) of the fit command."""
    try:
        status = main(argv)
    except SystemExit as stop:
        status = stop.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err.splitlines()


def one_error(argv, capsys, *words):
    status, _, err = run(argv, capsys)
    assert status == 2, err
    assert len(err) == 1, err
    assert err[0].startswith('fit: error: ')
    for word in words:
        assert word in err[0], err[0]
    return err[0]


def test_a_bad_column_is_one_line(drive_csv, capsys):
    path, _, _ = drive_csv
    argv = ['--csv', path, *COLUMNS]
    argv[argv.index('wheel_deg:deg')] = 'steer:deg'
    one_error(argv, capsys, "no column 'steer'", 'wheel_deg')


def test_a_bad_unit_is_one_line(drive_csv, capsys):
    path, _, _ = drive_csv
    argv = ['--csv', path, *COLUMNS]
    argv[argv.index('t_ms:ms')] = 't_ms:min'
    one_error(argv, capsys, "unknown unit 'min'", 'ms')
    argv = ['--csv', path, *COLUMNS]
    argv[argv.index('v_kmh:km/h')] = 'v_kmh:mph'
    one_error(argv, capsys, "unknown unit 'mph'")


@pytest.mark.parametrize('text, words', [
    ('', ('empty file',)),
    ('t_ms,wheel_deg,torque,v_kmh\n', ('0 data rows',)),
    ('t_ms,wheel_deg,torque,v_kmh\n0,1,0,10\n20,1,0,10\n20,1,0,10\n',
     ('not increasing', 'row 4')),
    ('t_ms,wheel_deg,torque,v_kmh\n0,1,0,10\n40,1,0,10\n20,1,0,10\n',
     ('not increasing',)),
    ('t_ms,wheel_deg,torque,v_kmh\n0,1,0,10\n20,x,0,10\n',
     ("'wheel_deg' row 3", 'not a number')),
    ('t_ms,wheel_deg,torque,v_kmh\n0,1,0,10\n20,1,nan,10\n',
     ('not finite',)),
])
def test_bad_files_are_one_line(tmp_path, capsys, text, words):
    path = tmp_path / 'bad.csv'
    path.write_text(text)
    one_error(['--csv', str(path), *COLUMNS], capsys, *words)


def test_bad_options_are_one_line(drive_csv, capsys, tmp_path):
    path, car, _ = drive_csv
    base = ['--csv', path, *COLUMNS]
    one_error(base + ['--fit', 'tire.width'], capsys, "loop's state")
    one_error(base + ['--fit', 'output.gian'], capsys, 'not a parameter')
    one_error(base[:-2], capsys, '--speed')
    one_error(COLUMNS, capsys, '--csv FILE or --bag BAG')
    one_error(['--bag', str(tmp_path)], capsys, '--torque-topic')
    one_error(base + ['--params-file', str(tmp_path / 'no.yaml')], capsys,
              'no.yaml')
    one_error(base + ['--validate', car, '-o', 'x.yaml'], capsys, '-o')
    one_error(base + ['--angle-is', 'column'], capsys, 'hand_wheel')
    one_error(['--csv', str(tmp_path / 'none.csv'), *COLUMNS], capsys,
              'none.csv')
    one_error(base + ['--fit-rate-hz', '0'], capsys, '--fit-rate-hz')


@pytest.fixture(scope='module')
def fitted_files(drive_csv):
    path, car, folder = drive_csv
    report, params = folder / 'report.json', folder / 'fitted.yaml'
    status = main(['--csv', path, *COLUMNS, '--params-file', car,
                   '--fit-rate-hz', str(RATE_HZ), '--no-check', '--quiet',
                   '--json', str(report), '-o', str(params),
                   '--plot', str(folder / 'fit.png')])
    assert status == 0
    return json.loads(report.read_text()), str(params), folder


def test_the_json_has_the_schema(fitted_files):
    report, _, _ = fitted_files
    for key, kind in (('r2', float), ('rms', float), ('lag_s', float),
                      ('samples', int), ('fitted', dict), ('bands', list)):
        assert isinstance(report[key], kind), key
    assert report['samples'] == 600
    assert set(report['fitted']) == set(TRUE)
    assert all(isinstance(v, float) for v in report['fitted'].values())
    edges = [(b['min_speed'], b['max_speed']) for b in report['bands']]
    assert edges == [(0.0, 3.0), (3.0, 10.0), (10.0, 20.0), (20.0, 30.0),
                     (30.0, None)]  # JSON has no infinity: null
    for band in report['bands']:
        assert isinstance(band['samples'], int)
        for key in ('r2', 'rms', 'baseline_r2_angle',
                    'baseline_r2_angle_rate'):
            assert band[key] is None or isinstance(band[key], float), key
    assert sum(b['samples'] for b in report['bands']) == report['samples']
    # 2 + 26 t / 12 m/s: below 3 m/s for t < 6/13 s, 24 samples at 50 Hz
    assert report['bands'][0]['samples'] == math.ceil(6 / 13 * 50)
    assert report['bands'][0]['judged'] is False
    assert report['bands'][4]['samples'] == 0


def test_the_fit_of_its_own_torque_is_near_exact(fitted_files):
    report, _, _ = fitted_files
    assert report['r2'] > 0.999
    assert abs(report['lag_s']) < 0.002
    assert abs(report['offset_nm']) < 0.005
    for name, value in TRUE.items():
        assert report['fitted'][name] == pytest.approx(value, rel=0.05)


def test_the_yaml_loads_as_the_node_loads_it(fitted_files):
    report, params, folder = fitted_files
    values = load_params_file(params)
    _, config, _ = settings_from(values)
    assert config.gain == pytest.approx(report['fitted']['output.gain'])
    assert config.friction_torque == pytest.approx(
        report['fitted']['steering.friction_torque'])
    assert config.steering_damping == pytest.approx(
        report['fitted']['steering.damping'])
    assert config.mechanical_trail == pytest.approx(
        report['fitted']['steering.mechanical_trail'])
    scale = report['fitted']['steering.assist.scale']
    _, default, _ = settings_from({})
    assert config.assist
    assert np.allclose(config.assist_torques,
                       np.array(default.assist_torques) * scale)
    assert (folder / 'fit.png').stat().st_size > 10000


def test_validate_applies_the_yaml_without_fitting(fitted_files, drive_csv,
                                                   capsys):
    report, params, folder = fitted_files
    path, _, _ = drive_csv
    out = folder / 'validate.json'
    status, _, err = run(['--csv', path, *COLUMNS, '--validate', params,
                          '--quiet', '--json', str(out)], capsys)
    assert status == 0, err
    judged = json.loads(out.read_text())
    assert judged['fitted'] == {}
    # the loop at loop.rate_hz (1 kHz) with the fitted values, against a
    # torque made at 100 Hz: 0.992 (the tick rate is all that differs)
    assert judged['r2'] > 0.98
    assert math.isclose(judged['lag_s'], 0.0)


def test_a_bag_fits_as_its_csv(drive_csv, tmp_path, capsys):
    """The same drive as a bag and as a CSV: the same fit."""
    from steer_feedback.tools.bag_io import write_bag
    path, car, _ = drive_csv
    rows = np.loadtxt(path, delimiter=',', skiprows=1)
    stamps = 1_700_000_000 * 10 ** 9 + rows[:, 0].astype(np.int64) * 10 ** 6
    road = np.radians(rows[:, 1]) / 15.2  # the default ratio
    csv = write_csv(tmp_path / 'road.csv', zip(
        rows[:, 0].astype(int), np.degrees(road), rows[:, 2], rows[:, 3]))
    bag = write_bag(tmp_path / 'drive', [
        ('steering/angle', stamps, road),
        ('wheel/speed', stamps, rows[:, 3] / 3.6),
        ('measured/torque', stamps, rows[:, 2])])
    reports = []
    for source in (['--csv', csv, *COLUMNS, '--angle-is', 'road_wheel'],
                   ['--bag', str(bag), '--torque-topic', 'measured/torque']):
        out = tmp_path / f'{len(reports)}.json'
        status, _, err = run([*source, '--params-file', car,
                              '--fit-rate-hz', str(RATE_HZ), '--no-check',
                              '--quiet', '--json', str(out)], capsys)
        assert status == 0, err
        reports.append(json.loads(out.read_text()))
    by_csv, by_bag = reports
    assert by_bag['samples'] == by_csv['samples'] == 600
    assert by_bag['r2'] == pytest.approx(by_csv['r2'], abs=1e-9)
    for name, value in by_csv['fitted'].items():
        assert by_bag['fitted'][name] == pytest.approx(value, rel=1e-6)
    assert by_csv['r2'] > 0.99
    one_error(['--bag', str(bag), '--torque-topic', 'no/torque'], capsys,
              'no/torque')


def on_a_terminal(argv):
    """Return what the fit command writes on a 100-column terminal."""
    import fcntl
    import os
    import pty
    import struct
    import sys
    import termios
    from steer_feedback.tools.fit_docs import REPO
    pid, fd = pty.fork()
    if pid == 0:  # the child: the command on the terminal, then exit
        fcntl.ioctl(1, termios.TIOCSWINSZ, struct.pack('HHHH', 40, 100, 0, 0))
        os.environ['PYTHONPATH'] = os.pathsep.join(
            [REPO, os.environ.get('PYTHONPATH', '')])
        os.execv(sys.executable, [sys.executable, '-m', 'steer_feedback.fit',
                                  *argv])
    out = b''
    while True:
        try:
            data = os.read(fd, 4096)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        out += data
    os.waitpid(pid, 0)
    return out.decode(errors='replace')


def test_a_progress_bar_on_a_terminal_only(drive_csv, capsys):
    path, _, _ = drive_csv
    argv = ['--csv', path, *COLUMNS, '--fit', 'output.gain',
            '--fit-rate-hz', str(RATE_HZ), '--no-check']
    drawn = on_a_terminal(argv)
    # tools.progress's bar, as replay's: bag time, real-time factor.
    assert 'fit runs' in drawn and 's of bag time' in drawn, drawn
    quiet = on_a_terminal(argv + ['--quiet'])
    assert 'fit runs' not in quiet and 'R^2' not in quiet
    status, out, err = run(argv, capsys)  # stderr not a terminal
    assert status == 0 and 'R^2' in out
    assert not any('fit runs' in line for line in err)
