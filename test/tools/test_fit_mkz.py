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
The fit on the real MKZ drive: issue 22's must-hold, and docs/fit.md.

One fit per test session (the fit command's code at its default 200 Hz,
without the loop check at 1 kHz, which docs/fit.md's generator runs and
reports): about 10-20 s on an idle 2-core machine.  What it checks:

* the fitted model beats the angle-line baseline in every judged band;
* it is not worse than the angle-and-rate line by more than 0.05 in R^2
  in any judged band: on this drive it is (docs/fit.md gives the figures),
  so that test is an expected failure, strict: if the model ever meets
  it, the test fails and docs/fit.md's findings must be rewritten;
* the band of 20-30 m/s (the drive's first 4 s) is reported, not judged;
* why the second fails (fit_slow): the line's angle coefficient is the
  drive's slow hold, and no values of the model's terms reach it at
  3-10 m/s even in that band alone;
* docs/fit.md's generated tables are this fit's.
"""

import os

import numpy as np
import pytest
from steer_feedback.tools.errors import node_settings
from steer_feedback.tools.fit_data import CsvColumns, read_csv
from steer_feedback.tools.fit_docs import (BEGIN, CAR, DRIVE, END,
                                           fit_tables, MARGIN, PAGE, REPO,
                                           slow_tables)
from steer_feedback.tools.fit_solve import DEFAULT_FIT, fit_drive, report

COLUMNS = CsvColumns('timestamp:ns', 'angle', 'torque', 'speed')


@pytest.fixture(scope='module')
def mkz():
    drive = read_csv(os.path.join(REPO, DRIVE), COLUMNS)
    tire, config, _ = node_settings(os.path.join(REPO, CAR))
    result = fit_drive(drive, tire, config, DEFAULT_FIT, 200.0)
    return drive, report(result, DRIVE, fit_rate_hz=200.0)


def judged(bands):
    return [band for band in bands if band['judged']]


def test_the_drive_is_the_documented_one(mkz):
    drive, fitted = mkz
    assert fitted['samples'] == 16033
    assert drive.times[-1] == pytest.approx(321.18, abs=0.01)
    assert np.median(np.diff(drive.times)) == pytest.approx(0.02, abs=1e-4)
    # the driver's torque in steps of 1/16 N m (test/data/README.md)
    assert np.allclose(drive.torque * 16, np.round(drive.torque * 16))


def test_the_fast_band_is_reported_not_judged(mkz):
    _, fitted = mkz
    bands = {band['min_speed']: band for band in fitted['bands']}
    assert bands[20.0]['samples'] == 199  # the first 4 s
    assert not bands[20.0]['judged']
    assert bands[30.0]['samples'] == 0
    assert [band['min_speed'] for band in judged(fitted['bands'])] == [
        0.0, 3.0, 10.0]


def test_the_model_beats_the_angle_line_in_every_judged_band(mkz):
    _, fitted = mkz
    for band in judged(fitted['bands']):
        assert band['r2'] > band['baseline_r2_angle'], band
    assert fitted['r2'] > fitted['baseline_r2_angle']


@pytest.mark.xfail(strict=True, reason='on the MKZ drive the model is '
                   'more than 0.05 below the angle-and-rate line at 0-3 '
                   'and 3-10 m/s: a torque held for tens of seconds '
                   'against the angle, which no centring feel gives '
                   '(docs/fit.md, the tests below)')
def test_the_model_is_within_005_of_the_angle_rate_line(mkz):
    _, fitted = mkz
    for band in judged(fitted['bands']):
        assert band['r2'] >= band['baseline_r2_angle_rate'] - MARGIN, band


def test_the_lines_angle_coefficient_is_the_drives_slow_hold(mkz):
    # Over the whole drive the angle-and-rate line pushes the wheel away
    # from the centre; without the slow parts it centres it.
    _, fitted = mkz
    slow = fitted['slow']
    assert slow['line_coefficients'][1] < 0.0
    assert slow['fast_line_coefficients'][1] > 0.0
    # damping-like in both: the driver's torque grows with the rate
    assert slow['line_coefficients'][2] > 0.0
    assert slow['fast_line_coefficients'][2] > 0.0


def test_no_values_of_the_terms_meet_the_must_hold_at_3_to_10(mkz):
    # Why the expected failure above is the data's, not the fit's: the
    # model's terms fitted to the 3-10 m/s band alone, with its own
    # offset, stay more than 0.05 below the angle-and-rate line; without
    # the slow parts they beat that band's own line.
    _, fitted = mkz
    bands = {band['min_speed']: band for band in fitted['bands']}
    index = [band['min_speed'] for band in fitted['bands']].index(3.0)
    best = fitted['slow']['term_ceiling'][index]
    assert best['r2'] < bands[3.0]['baseline_r2_angle_rate'] - MARGIN
    # ... by leaving the road side's torque out (docs/fit.md: about zero)
    assert best['gain'] < 0.1
    quick = fitted['slow']['fast_term_ceiling'][index]
    part = fitted['slow']['bands'][index]
    assert quick['r2'] > part['fast_band_line_r2_angle_rate']


def test_the_docs_carry_this_fit(mkz):
    _, fitted = mkz
    with open(os.path.join(REPO, PAGE)) as stream:
        text = stream.read()
    block = text.split(BEGIN, 1)[1].split(END, 1)[0]
    for line in fit_tables(fitted) + slow_tables(fitted):
        assert line in block, line
