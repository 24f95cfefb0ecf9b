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
The slow part of a measured torque (fit_slow), on signals built by hand.

The drive of the last test is what docs/fit.md says of the MKZ's, made
on purpose: a torque that centres the wheel on its quick motions, and a
slow torque that the driver holds against a slow angle.  A line fitted
to it gets a negative angle coefficient; on the torque and the angle
less their running means it gets the centring back.
"""

import numpy as np
import pytest
from steer_feedback.tools.fit_report import line_fit, r2_rms
from steer_feedback.tools.fit_slow import (centring_line, running_mean,
                                           slow_part)


def test_running_mean_by_brute_force_on_uneven_times():
    rng = np.random.default_rng(5)
    times = np.cumsum(rng.uniform(0.01, 0.03, 3000))
    values = rng.normal(size=3000)
    got = running_mean(times, values, window=4.0)
    for i in (0, 1, 700, 1500, 2999):
        inside = np.abs(times - times[i]) <= 2.0
        assert got[i] == pytest.approx(values[inside].mean(), abs=1e-12)


def test_running_mean_keeps_a_line_away_from_the_ends():
    times = np.arange(0.0, 200.0, 1.0 / 64.0)  # exact in binary
    values = 0.3 + 0.01 * times
    got = running_mean(times, values, window=50.0)
    middle = (times > 25.0) & (times < 175.0)
    assert np.allclose(got[middle], values[middle], atol=1e-9)
    # at the first sample the window is cut to [0, 25] s: its mean, 12.5 s
    assert got[0] == pytest.approx(0.3 + 0.01 * 12.5, abs=1e-12)


def _motion(count=20000):
    rng = np.random.default_rng(9)
    return rng.normal(0.0, 0.05, count), rng.normal(0.0, 0.06, count)


def test_the_centring_line_is_the_line_when_it_centres():
    angle, rate = _motion()
    torque = 0.2 + 1.5 * angle + 0.7 * rate
    fitted, coefficients = centring_line(torque, angle, rate)
    assert coefficients == pytest.approx((0.2, 1.5, 0.7), abs=1e-9)
    assert np.allclose(fitted, torque)


def test_the_centring_line_drops_a_negative_angle_coefficient():
    angle, rate = _motion()
    torque = 0.2 - 1.5 * angle + 0.7 * rate
    fitted, (a, b, c) = centring_line(torque, angle, rate)
    assert b == pytest.approx(0.0, abs=1e-12)
    # what is left is the line in the rate alone (angle and rate are
    # independent here)
    assert np.allclose(fitted, line_fit([rate], torque), atol=1e-9)
    assert (a, c) == pytest.approx((0.2, 0.7), abs=0.01)


def _held_drive():
    """Return a drive: a feel on quick motions, a hold against slow ones."""
    times = np.arange(0.0, 1200.0, 0.02)
    slow = np.radians(5.0) * np.sin(2 * np.pi * times / 600.0)
    quick = np.radians(2.0) * np.sin(2 * np.pi * 0.5 * times)
    angle = slow + quick
    rate = np.gradient(angle, times)
    stiffness, damping, held = 4.0, 1.0, 10.0  # N m/rad, N m s/rad
    torque = stiffness * quick + damping * rate - held * slow
    speed = np.where(times < 600.0, 5.0, 15.0)  # the 3-10 and 10-20 bands
    return times, speed, angle, rate, torque


def test_a_held_torque_turns_the_lines_angle_coefficient_negative():
    times, speed, angle, rate, torque = _held_drive()
    part = slow_part(times, speed, torque, torque, (angle, rate))
    _, b, _ = part['line_coefficients']
    assert b < 0.0
    _, b_fast, c_fast = part['fast_line_coefficients']
    # the running mean takes sin(pi 50/600) / (pi 50/600) = 0.989 of the
    # slow sine out, so the centring comes back to within a few per cent
    assert b_fast == pytest.approx(4.0, rel=0.05)
    assert c_fast == pytest.approx(1.0, rel=0.05)
    assert part['centring_coefficients'][1] == pytest.approx(0.0, abs=1e-12)


def test_biases_and_shares_of_a_band():
    times, speed, angle, rate, torque = _held_drive()
    fitted = torque + np.where(speed < 10.0, 0.1, 0.0)
    part = slow_part(times, speed, torque, fitted, (angle, rate))
    bands = {band['min_speed']: band for band in part['bands']}
    low, high = bands[3.0], bands[10.0]
    assert low['samples'] == high['samples'] == 30000
    assert low['bias'] == pytest.approx(0.1)
    assert high['bias'] == pytest.approx(0.0, abs=1e-12)
    inside = speed < 10.0
    total = np.sum((torque[inside] - torque[inside].mean()) ** 2)
    assert low['bias_share'] == pytest.approx(30000 * 0.01 / total)
    # what an offset for the band alone would remove: 1 - R^2 of a biased
    # copy is its bias share
    assert 1.0 - r2_rms(torque[inside], fitted[inside])[0] == (
        pytest.approx(low['bias_share']))
    # half a slow sine per band, its running mean most of the band's
    assert 0.5 < low['slow_share'] < 1.0
    assert low['mean_angle'] == pytest.approx(np.mean(angle[inside]))
    assert bands[0.0]['samples'] == 0
    assert np.isnan(bands[0.0]['baseline_r2_centring'])
