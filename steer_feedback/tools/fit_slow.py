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
The slow part of a measured torque: what a feel cannot follow.

A feel is a torque that centres the wheel: at rest on an angle it pushes
back towards zero, so the driver's torque that holds it has the angle's
sign.  A line fitted to a drive has no such constraint, and a torque
that the driver holds for tens of seconds (a road's crown, the hands'
own hold, a sensor's drifting zero) can make its angle coefficient
negative: a wheel that pushes away from the centre, which no steering
has and which a feel must not be.  This module measures that, per speed
band, beside the fit's report (docs/fit.md):

* the slow part: the measured torque smoothed over SLOW_WINDOW_S
  (slow_of), and its share of each band's sum of squares (about the
  band's mean);
* each band's bias (mean of fitted - measured) of the model and of the
  angle-and-rate line, and its share of the band's sum of squares (the
  part of 1 - R^2 that an offset for the band alone would remove);
* the angle-and-rate line's coefficients over the whole drive, as
  measured and on the torque and angle less their slow parts, and the
  R^2 of each band's own line on those;
* the model's terms fitted to each band alone (term_ceiling), as
  measured and less the slow parts;
* the same line with its angle coefficient held at or above zero (a
  centring, the line a feel can be), judged per band.
"""

import math

import numpy as np
from scipy.optimize import lsq_linear
from steer_feedback.tools.fit_report import BAND_EDGES, line_fit, r2_rms

SLOW_WINDOW_S = 20.0  # s: the slow part's window, at its base (slow_of)
PASSES = 3  # running means of SLOW_WINDOW_S / PASSES: a bell-shaped window
TRAIL_MAX = 0.1  # m: the parameter table's bound on the mechanical trail
# output.gain under which term_ceiling gives no trail (it has no effect)
GAIN_FLOOR = 1e-6


def running_mean(times, values, window=SLOW_WINDOW_S):
    """
    Return the mean of values over the window centred on each sample.

    Parameters
    ----------
    times : numpy.ndarray
        Sample times [s], increasing (any spacing).
    values : numpy.ndarray
        One value per sample.
    window : float
        The window's length [s]; near the ends it is cut to the drive.

    Returns
    -------
    numpy.ndarray
        The mean of the samples within window / 2 of each time.

    """
    sums = np.concatenate([[0.0], np.cumsum(values, dtype=float)])
    first = np.searchsorted(times, times - 0.5 * window, side='left')
    end = np.searchsorted(times, times + 0.5 * window, side='right')
    return (sums[end] - sums[first]) / (end - first)


def slow_of(times, values):
    """
    Return the slow part of values: PASSES running means in a row.

    Parameters
    ----------
    times : numpy.ndarray
        Sample times [s], increasing.
    values : numpy.ndarray
        One value per sample.

    Returns
    -------
    numpy.ndarray
        values smoothed by running means of SLOW_WINDOW_S / PASSES, one
        after the other: a bell-shaped window SLOW_WINDOW_S wide at its
        base, which keeps the periods much longer than SLOW_WINDOW_S and
        takes out those shorter than SLOW_WINDOW_S / PASSES.

    """
    for _ in range(PASSES):
        values = running_mean(times, values, SLOW_WINDOW_S / PASSES)
    return values


def centring_line(measured, angle, rate):
    """
    Return the angle-and-rate line with its angle coefficient >= 0.

    Parameters
    ----------
    measured : numpy.ndarray
        The driver's torque [N m].
    angle, rate : numpy.ndarray
        Hand-wheel angle [rad] and rate [rad/s] per sample.

    Returns
    -------
    tuple
        (fitted torque [N m] per sample, coefficients (a [N m], b
        [N m/rad], c [N m s/rad])) of the least squares a + b angle +
        c rate with b >= 0.

    """
    design = np.column_stack([np.ones_like(measured), angle, rate])
    solution = lsq_linear(design, measured, method='bvls',
                          bounds=([-np.inf, 0.0, -np.inf], np.inf))
    return design @ solution.x, tuple(float(v) for v in solution.x)


def _coefficients(measured, angle, rate):
    design = np.column_stack([np.ones_like(measured), angle, rate])
    solution, *_ = np.linalg.lstsq(design, measured, rcond=None)
    return tuple(float(v) for v in solution)


def _band(measured, fitted, line, centring, slow):
    """Return the slow part's figures over one band's samples."""
    count = len(measured)
    if count == 0:
        return {'samples': 0, 'mean_torque': math.nan, 'slow_share': math.nan,
                'bias': math.nan, 'bias_share': math.nan,
                'baseline_bias_angle_rate': math.nan,
                'baseline_bias_share_angle_rate': math.nan,
                'baseline_r2_centring': math.nan}
    mean = float(measured.mean())
    total = float(np.sum((measured - mean) ** 2))

    def share(value):
        return count * value ** 2 / total if total > 0.0 else math.nan

    bias = float(np.mean(fitted - measured))
    line_bias = float(np.mean(line - measured))
    return {'samples': int(count), 'mean_torque': mean,
            'slow_share': float(np.sum((slow - mean) ** 2)) / total
            if total > 0.0 else math.nan,
            'bias': bias, 'bias_share': share(bias),
            'baseline_bias_angle_rate': line_bias,
            'baseline_bias_share_angle_rate': share(line_bias),
            'baseline_r2_centring': r2_rms(measured, centring)[0]}


def slow_part(times, speed, measured, fitted, motion):
    """
    Return the slow part's figures of a fit, overall and per speed band.

    Parameters
    ----------
    times : numpy.ndarray
        Sample times [s], increasing.
    speed : numpy.ndarray
        Vehicle speed per sample [m/s] (|speed| picks the band).
    measured, fitted : numpy.ndarray
        The driver's torque [N m], measured and the model's.
    motion : tuple
        (hand-wheel angle [rad], rate [rad/s]) per sample, as the
        baselines take them.

    Returns
    -------
    dict
        window_s [s]; line_coefficients and fast_line_coefficients (a, b,
        c of the angle-and-rate line over the whole drive, as measured
        and less the slow parts of torque and angle);
        centring_coefficients (the line with b >= 0); bands: per band of
        fit_report.BAND_EDGES min_speed, max_speed [m/s], samples,
        mean_angle [rad], fast_band_line_r2_angle_rate (the band's own
        angle-and-rate line, on the torque and angle less their slow
        parts), mean_torque [N m], slow_share, bias and bias_share (the
        model's), baseline_bias_angle_rate and its share,
        baseline_r2_centring.

    """
    angle, rate = motion
    slow = slow_of(times, measured)
    line = line_fit([angle, rate], measured)
    centring, centring_coefficients = centring_line(measured, angle, rate)
    fast_torque = measured - slow
    fast_angle = angle - slow_of(times, angle)
    fast = _coefficients(fast_torque, fast_angle, rate)
    speed = np.abs(speed)
    bands = []
    for low, high in zip(BAND_EDGES, BAND_EDGES[1:]):
        inside = (speed >= low) & (speed < high)
        bands.append({'min_speed': low, 'max_speed': high,
                      'mean_angle': float(angle[inside].mean())
                      if inside.any() else math.nan,
                      'fast_band_line_r2_angle_rate': r2_rms(
                          fast_torque[inside], line_fit(
                              [fast_angle[inside], rate[inside]],
                              fast_torque[inside]))[0], **_band(
                          measured[inside], fitted[inside], line[inside],
                          centring[inside], slow[inside])})
    return {'window_s': SLOW_WINDOW_S,
            'line_coefficients': _coefficients(measured, angle, rate),
            'fast_line_coefficients': fast,
            'centring_coefficients': centring_coefficients,
            'bands': bands}


def term_ceiling(times, parts, measured, speed, smoothing, *, fast=False):
    """
    Return per band the best R^2 of the model's terms fitted to it alone.

    The model's driver torque is, with the assist left out, a line in
    its terms: fade x (gain (-fixed) + gain trail (-trail part) + gain
    friction tanh(rate / smoothing) + gain damping rate), plus the
    offset.  Fitted to each band alone, with gain, friction and damping
    at zero or above (a centring road side, friction and damping that
    resist), the trail from 0 to TRAIL_MAX (behind the steering axis, at
    most the table's bound) and the band's own offset, it is at least
    what any such values give there: a
    ceiling of the fit, which has one set of values for the whole drive
    (the assist's map, which reshapes the road side's torque, aside).

    Parameters
    ----------
    times : numpy.ndarray
        Sample times [s], increasing.
    parts : dict
        fit_model.Recording.at(...)'s arrays at the samples (fixed,
        trail [N m, N m/m], rate [rad/s], fade).
    measured : numpy.ndarray
        The driver's torque [N m].
    speed : numpy.ndarray
        Vehicle speed per sample [m/s] (|speed| picks the band).
    smoothing : float
        steering.friction_smoothing_rate [rad/s].
    fast : bool
        Fit the torque less its slow part (slow_of) with each term less
        its own: what is left when the slow part is out.

    Returns
    -------
    list of dict
        Per band of fit_report.BAND_EDGES: r2, and the values: gain
        (output.gain), trail [m] (nan at a gain under GAIN_FLOOR), and as
        felt at the hand wheel friction [N m] and damping [N m s/rad]
        (times the gain); nan without samples.

    """
    fade, rate = parts['fade'], parts['rate']
    # gain (-fixed) + gain trail (-trail part) with 0 <= trail <= TRAIL_MAX
    # is u (-fixed / TRAIL_MAX - trail part) + v (-fixed / TRAIL_MAX) with
    # u = gain trail >= 0 and v = gain (TRAIL_MAX - trail) >= 0: box bounds
    centring = -parts['fixed'] * fade / TRAIL_MAX
    terms = [centring - parts['trail'] * fade, centring,
             np.tanh(rate / smoothing) * fade, rate * fade]
    if fast:
        measured = measured - slow_of(times, measured)
        terms = [term - slow_of(times, term) for term in terms]
    design = np.column_stack([np.ones_like(measured), *terms])
    speed = np.abs(speed)
    ceiling = []
    for low, high in zip(BAND_EDGES, BAND_EDGES[1:]):
        inside = (speed >= low) & (speed < high)
        if not inside.any():
            ceiling.append(dict.fromkeys(
                ('r2', 'gain', 'friction', 'damping', 'trail'), math.nan))
            continue
        solution = lsq_linear(design[inside], measured[inside],
                              method='bvls', bounds=(
                                  [-np.inf, 0.0, 0.0, 0.0, 0.0], np.inf))
        _, u, v, friction, damping = (float(x) for x in solution.x)
        gain = (u + v) / TRAIL_MAX
        ceiling.append({'r2': r2_rms(measured[inside],
                                     design[inside] @ solution.x)[0],
                        'gain': gain, 'friction': friction,
                        'damping': damping,
                        'trail': u / gain if gain > GAIN_FLOOR
                        else math.nan})
    return ceiling
