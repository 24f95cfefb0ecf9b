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
The feel fitted to a measured drive: parameters, lag, and how well.

``fit_drive`` runs the node's loop over the drive once (at fit_rate_hz)
and records the parts of the torque that the fitted parameters do not
change (fit_model.record); the parameters and the lag are then fitted by
bounded least squares (scipy's trf) on the torque recomputed from those
parts, which costs milliseconds per evaluation instead of a loop run.  A
grid over the lag first picks its start (the residual is not convex in
the lag).  Then the loop runs once more at the node's loop.rate_hz with
the fitted values, and its command is compared with the fit's model (the
loop check): that covers what the fit leaves out (the output's slew-rate
limits, the lower loop rate).  The check (and --validate) runs in two
pieces of time side by side, each from a new loop, the second started
fit_model.WARM_UP_S early; test_fit.py bounds what that changes.
"""

from dataclasses import dataclass, field, replace
import math
import time

import numpy as np
from steer_feedback.tools.errors import ToolError
from steer_feedback.tools.fit_model import (AFTER_LOOP, ASSIST_SCALE,
                                            AssistArrays, feedback_torque,
                                            record, record_bare)
from steer_feedback.tools.fit_report import (BAND_EDGES, band_table,
                                             baseline_fits, r2_rms, summary)
from steer_feedback.tools.fit_slow import slow_part, term_ceiling

DEFAULT_FIT = ('output.gain', 'steering.friction_torque', 'steering.damping',
               'steering.mechanical_trail', ASSIST_SCALE)
# The fit's bounds: the parameter table's ranges, narrowed where those
# are far beyond a passenger car's steering (docs/fit.md).
BOUNDS = {'output.gain': (0.0, 10.0),
          'steering.friction_torque': (0.0, 5.0),
          'steering.damping': (0.0, 1.0),
          'steering.friction_smoothing_rate': (0.005, 1.0),
          'steering.mechanical_trail': (-0.1, 0.1),
          ASSIST_SCALE: (0.0, 10.0)}
LAG_BOUNDS = (-0.5, 0.5)  # s
OFFSET_BOUNDS = (-2.0, 2.0)  # N m
LAG_GRID_STEP = 0.01  # s


@dataclass
class FitResult:
    """A fit's values and figures (the report's content, unformatted)."""

    values: dict  # {name: value}
    lag: float  # s: the measured torque is behind the inputs by lag
    offset: float  # N m: the measured torque's zero (sensor, road crown)
    times: np.ndarray  # s, the samples judged
    measured: np.ndarray  # N m, driver's sign
    fitted: np.ndarray  # N m, the model's, driver's sign
    speed: np.ndarray  # m/s
    angle: np.ndarray  # rad, hand wheel
    rate: np.ndarray  # rad/s, hand wheel
    bounds_hit: dict = field(default_factory=dict)  # name -> 'lower'|'upper'
    evaluations: int = 0
    loop_check: dict = None
    timings: dict = field(default_factory=dict)  # s per phase
    ceiling: list = None  # fit_slow.term_ceiling's, as is and fast


def check_names(names):
    """
    Refuse names the fit cannot fit, in one line.

    Parameters
    ----------
    names : sequence of str
        The --fit names.

    Returns
    -------
    tuple
        The names, without repeats, in order.

    """
    from steer_feedback.parameters import PARAMETERS
    unique = tuple(dict.fromkeys(names))
    for name in unique:
        if name in AFTER_LOOP:
            continue
        if name in PARAMETERS:
            raise ToolError(
                f"--fit {name}: changes the loop's state, which this fit "
                f'does not rerun; fittable: {", ".join(AFTER_LOOP)}')
        raise ToolError(f'--fit {name}: not a parameter; fittable: '
                        f'{", ".join(AFTER_LOOP)}')
    if not unique:
        raise ToolError('--fit: no parameter named')
    return unique


def start_values(names, config):
    """
    Return the start of the fit from the car's settings, within BOUNDS.

    Parameters
    ----------
    names : sequence of str
        The parameters fitted.
    config : FeedbackConfig
        The car's settings (the --params-file).

    Returns
    -------
    dict
        {name: value}; the assist scale starts at 1 with the assist on,
        0 with it off.

    """
    values = {}
    for name in names:
        value = ((1.0 if config.assist else 0.0) if name == ASSIST_SCALE
                 else getattr(config, AFTER_LOOP[name]))
        low, high = BOUNDS[name]
        values[name] = min(max(value, low), high)
    return values


def _driver(recording, times, values, config, assist):
    """Return the driver's torque and the parts at times [s]."""
    parts = recording.at(times)
    return -feedback_torque(parts, values, config, assist), parts


def _best_offset(model, measured, offset_fitted):
    return float(np.mean(measured - model)) if offset_fitted else 0.0


def _best_lag(recording, times, measured, values, config):
    """Return the lag of the grid where a linear fit of the parts is best."""
    best, best_ss = 0.0, math.inf
    smoothing = values.get('steering.friction_smoothing_rate',
                           config.friction_smoothing_rate)
    for lag in np.arange(LAG_BOUNDS[0], LAG_BOUNDS[1] + 1e-9,
                         LAG_GRID_STEP):
        parts = recording.at(times - lag)
        rate = parts['rate']
        design = np.column_stack([
            np.ones_like(rate), parts['fixed'] * parts['fade'],
            parts['trail'] * parts['fade'],
            np.tanh(rate / smoothing) * parts['fade'],
            rate * parts['fade']])
        coefficients, *_ = np.linalg.lstsq(design, measured, rcond=None)
        ss = float(np.sum((design @ coefficients - measured) ** 2))
        if ss < best_ss:
            best, best_ss = round(float(lag), 6), ss
    return best


def _speed(drive, recording):
    """Return each sample's speed: the drive's, else the loop's [m/s]."""
    if drive.speed is not None:
        return np.asarray(drive.speed, float)
    return recording.at(drive.times)['speed']


def fit_drive(drive, tire, config, names, fit_rate_hz, *, progress=None,
              offset=True):
    """
    Fit parameters and the lag to a measured drive.

    Parameters
    ----------
    drive : fit_data.Drive
        The measured drive (torque in the driver's sign).
    tire, config
        The car's TireParameters and FeedbackConfig: the start.
    names : sequence of str
        The parameters to fit (check_names).
    fit_rate_hz : float
        The loop's rate for the recording run [Hz].
    progress : callable or None
        Given the ticks done, as fit_model.record takes it.
    offset : bool
        Whether to fit a constant offset of the measured torque [N m]
        too (a torque sensor's zero); False: 0.

    Returns
    -------
    FitResult
        The fitted values, lag and offset, the samples and the figures'
        inputs.

    """
    from scipy.optimize import least_squares
    names = check_names(names)
    began = time.perf_counter()
    recording = record_bare(drive, tire, config, fit_rate_hz,
                            progress=progress)
    timings = {'loop_runs_s': time.perf_counter() - began}
    assist = AssistArrays.from_config(config)
    times, measured = drive.times, drive.torque
    x0 = start_values(names, config)
    lag0 = _best_lag(recording, times, measured, x0, config)
    model0, _ = _driver(recording, times - lag0, x0, config, assist)
    offset0 = _best_offset(model0, measured, offset)
    low = [BOUNDS[name][0] for name in names] + [LAG_BOUNDS[0],
                                                 OFFSET_BOUNDS[0]]
    high = [BOUNDS[name][1] for name in names] + [LAG_BOUNDS[1],
                                                  OFFSET_BOUNDS[1]]
    count = len(names)

    def residual(x):
        values = dict(zip(names, x[:count]))
        model, _ = _driver(recording, times - x[count], values, config,
                           assist)
        return model + (x[count + 1] if offset else 0.0) - measured

    solution = least_squares(
        residual, [*x0.values(), lag0, min(max(offset0, -2.0), 2.0)],
        bounds=(low, high), method='trf', x_scale='jac')
    values = {name: float(v) for name, v in zip(names, solution.x[:count])}
    lag = float(solution.x[count])
    shift = float(solution.x[count + 1]) if offset else 0.0
    fitted, parts = _driver(recording, times - lag, values, config, assist)
    fitted = fitted + shift
    speed = _speed(drive, recording)
    hit = {}
    for name, value, lo, hi in zip((*names, 'lag_s', 'offset_nm'),
                                   solution.x, low, high):
        if name == 'offset_nm' and not offset:
            continue
        span = 1e-6 * (hi - lo)
        if value <= lo + span:
            hit[name] = 'lower'
        elif value >= hi - span:
            hit[name] = 'upper'
    timings['solve_s'] = time.perf_counter() - began - timings['loop_runs_s']
    smoothing = values.get('steering.friction_smoothing_rate',
                           config.friction_smoothing_rate)
    return FitResult(values, lag, shift, times, measured, fitted, speed,
                     parts['angle'], parts['rate'], hit, solution.nfev,
                     timings=timings, ceiling=[term_ceiling(
                         times, parts, measured, speed, smoothing, fast=fast)
                         for fast in (False, True)])


def fitted_config(config, values):
    """
    Return config with fitted values in place.

    Parameters
    ----------
    config : FeedbackConfig
        The car's settings.
    values : dict
        {name: value} of AFTER_LOOP names.

    Returns
    -------
    FeedbackConfig
        The settings the node would run with (the assist scale multiplies
        steering.assist.torques and turns the assist on when above 0).

    """
    changes = {AFTER_LOOP[name]: value for name, value in values.items()
               if name != ASSIST_SCALE}
    if ASSIST_SCALE in values:
        scale = values[ASSIST_SCALE]
        changes['assist'] = scale > 0.0
        changes['assist_torques'] = tuple(
            scale * v for v in config.assist_torques) if scale > 0.0 else (
            config.assist_torques)
    return replace(config, **changes)


def loop_check(drive, tire, config, rate_hz, result, *, progress=None):
    """
    Run the loop with the fitted values and judge its own command.

    Parameters
    ----------
    drive : fit_data.Drive
        The drive fitted.
    tire, config
        The fitted settings (fitted_config).
    rate_hz : float
        The node's loop.rate_hz [Hz].
    result : FitResult
        The fit (its lag and its model's torque).
    progress : callable or None
        As fit_model.record takes it.

    Returns
    -------
    dict
        rate_hz, r2, rms [N m] of the loop's own command (driver's sign,
        at the fitted lag and offset), band_r2 (R^2 per speed band of
        fit_report.BAND_EDGES), and max_difference, rms_difference [N m]
        from the fit's model.

    """
    began = time.perf_counter()
    recording = record(drive, tire, config, rate_hz, progress, pieces=2)
    result.timings['check_run_s'] = time.perf_counter() - began
    command = -np.interp(result.times - result.lag, recording.times,
                         recording.torque)
    command = command + result.offset
    r2, rms = r2_rms(result.measured, command)
    speed = np.abs(result.speed)
    bands = [r2_rms(result.measured[inside], command[inside])[0]
             for inside in ((speed >= low) & (speed < high)
                            for low, high in zip(BAND_EDGES, BAND_EDGES[1:]))]
    return {'rate_hz': rate_hz, 'r2': r2, 'rms': rms, 'band_r2': bands,
            'max_difference': float(np.max(np.abs(command - result.fitted))),
            'rms_difference': float(np.sqrt(np.mean(
                (command - result.fitted) ** 2)))}


def validate(drive, tire, config, rate_hz, *, lag=0.0, offset=0.0,
             progress=None):
    """
    Judge settings on a drive without fitting them.

    Parameters
    ----------
    drive : fit_data.Drive
        The measured drive.
    tire, config
        The settings (a fitted YAML's).
    rate_hz : float
        The loop's rate [Hz].
    lag : float
        The lag to apply [s] (the measured torque behind the inputs).
    offset : float
        The measured torque's zero [N m] to add to the model's.
    progress : callable or None
        As fit_model.record takes it.

    Returns
    -------
    FitResult
        The loop's own command as the fitted torque; no values.

    """
    recording = record(drive, tire, config, rate_hz, progress, pieces=2)
    parts = recording.at(drive.times - lag)
    return FitResult({}, lag, offset, drive.times, drive.torque,
                     offset - parts['torque'], _speed(drive, recording),
                     parts['angle'], parts['rate'])


def report(result, source, **extra):
    """
    Return the fit's report: the JSON's fields.

    Parameters
    ----------
    result : FitResult
        A fit or a validation.
    source : str
        The drive's name.
    **extra
        Further fields to add (rates, timings).

    Returns
    -------
    dict
        r2, rms [N m], lag_s [s], samples, fitted, bands, the overall
        baselines, bounds_hit, loop_check, slow (fit_slow.slow_part),
        source, and extra.

    """
    slow = slow_part(result.times, result.speed, result.measured,
                     result.fitted, (result.angle, result.rate))
    slow['term_ceiling'], slow['fast_term_ceiling'] = (
        result.ceiling or (None, None))
    baselines = baseline_fits(result.measured, result.angle, result.rate)
    overall = summary(result.measured, result.fitted, baselines,
                      result.angle, result.rate)
    return {'r2': overall['r2'], 'rms': overall['rms'],
            'lag_s': result.lag, 'offset_nm': result.offset,
            'samples': overall['samples'],
            'fitted': dict(result.values),
            'bands': band_table(result.speed, result.measured,
                                result.fitted, baselines,
                                (result.angle, result.rate)),
            'baseline_r2_angle': overall['baseline_r2_angle'],
            'baseline_r2_angle_rate': overall['baseline_r2_angle_rate'],
            'bounds_hit': dict(result.bounds_hit),
            'loop_check': result.loop_check, 'source': source,
            'slow': slow,
            'evaluations': result.evaluations,
            'timings': dict(result.timings), **extra}
