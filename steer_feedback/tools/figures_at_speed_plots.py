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
The plots of the tire-at-speed figures (``plot --paper``, docs/results.md).

figures_at_speed computes (FeedbackLoop at 1 kHz, one steered tire) and
prints; this module draws: ``figure_tire``, ``figure_speeds``,
``figure_centring``, ``figure_combined``, and ``at_speed_figure(name,
settings)`` returns one of them with its printed lines.
"""

import numpy as np

from steer_feedback.feedback import FeedbackLoop
from steer_feedback.tools.figure_style import COLOURS, pyplot
from steer_feedback.tools.figures_at_speed import (
    centring, centring_summary, combined_summary, combined_sweep,
    CURVE_SPEEDS_KMH, FIGURES, handover, LOAD_FACTORS, MEASURE, SETTLE,
    SHARES, SLIP_RANGE, speed_peaks, speeds_summary, STEER_AMPLITUDE,
    STEER_FREQUENCY, TABLE_SPEEDS_KMH, TICK, tire_curves, tire_summary,
    TURN_SETTLE, TURN_SLIP, TURN_SPEED, TURN_STEER, TWIST_AMPLITUDE,
    TWIST_FREQUENCY)
from steer_feedback.tools.units import MPS_PER_KMH, RAD_PER_DEG


# -- the figures ---------------------------------------------------------------
LOAD_COLOURS = ('#7fb3f0', '#1f4e9c', '#0b1f45')


def figure_tire(curves, tire_file, pressure):
    """F_y and M_z against slip angle at each load, side by side."""
    plt = pyplot()
    fig, (ax_force, ax_moment) = plt.subplots(1, 2, figsize=(13, 5.4))
    for curve, colour, factor in zip(curves, LOAD_COLOURS, LOAD_FACTORS):
        label = f'F_z = {curve.load:.0f} N ({factor:g} × tire.vertical_load)'
        slip_deg = curve.slip / RAD_PER_DEG
        ax_force.plot(slip_deg, curve.lateral_force, color=colour, lw=2,
                      label=label)
        ax_moment.plot(slip_deg, curve.aligning, color=colour, lw=2,
                       label=label)
        for ax, values, pick in ((ax_force, curve.lateral_force, np.argmin),
                                 (ax_force, curve.lateral_force, np.argmax),
                                 (ax_moment, curve.aligning, np.argmax),
                                 (ax_moment, curve.aligning, np.argmin)):
            value, at = curve.at_extreme(values, pick)
            ax.plot(at / RAD_PER_DEG, value, 'o', color=colour, ms=5)
    ax_force.plot([], [], 'o', color='0.4', ms=5, label='peaks')
    for ax in (ax_force, ax_moment):
        ax.axhline(0.0, color='0.5', lw=0.8)
        ax.axvline(0.0, color='0.5', lw=0.8)
        ax.set_xlim(-SLIP_RANGE / RAD_PER_DEG, SLIP_RANGE / RAD_PER_DEG)
        ax.set_xlabel('slip angle α [deg], ISO-W (> 0: the wheel moves to '
                      'its left)')
    ax_force.set_ylabel('side force F_y [N], ISO-W (y left)')
    ax_moment.set_ylabel('aligning moment M_z [N m], ISO-W (z up)')
    ax_force.set_title('Side force: a wheel moving left is pushed right')
    ax_moment.set_title('Aligning moment: turns the wheel toward its motion')
    ax_force.legend(loc='upper right')
    ax_moment.legend(loc='upper left')
    fig.suptitle(f'Shipped tire {tire_file}, pure side slip at '
                 f'{pressure / 1e3:g} kPa (Magic Formula, ISO-W = the '
                 "wheel's REP 103 axes)", fontsize=12.5)
    fig.tight_layout()
    return fig


def figure_speeds(table, traces, curve):
    """Per-speed traces of the steer sine, and the peaks against speed."""
    plt = pyplot()
    fig = plt.figure(figsize=(15, 12.5))
    grid = fig.add_gridspec(3, 4, height_ratios=(1.35, 1, 1), hspace=0.4,
                            wspace=0.42)
    ax_peak = fig.add_subplot(grid[0, :])
    speeds = np.array([p.speed for p in curve]) / MPS_PER_KMH
    for key, (colour, style, label) in SHARES.items():
        values = np.array([getattr(p, 'moment' if key == 'total' else key)
                           for p in curve])
        shown = values > 0.0  # zero at standstill: no point on a log axis
        ax_peak.semilogy(speeds[shown], values[shown], color=colour, ls=style,
                         lw=2.4 if key == 'total' else 1.8, label=label)
    ax_peak.semilogy([p.speed / MPS_PER_KMH for p in table],
                     [p.moment for p in table], 'o', color=SHARES['total'][0],
                     ms=6, label='the speeds below (table in results.md)')
    crossover, lowest_speed, lowest = handover(curve)
    ax_peak.axvline(crossover / MPS_PER_KMH, color='0.5', lw=0.9, ls=':')
    ax_peak.annotate(f'shares equal at {crossover / MPS_PER_KMH:.1f} km/h;\n'
                     f'smallest peak {lowest:.1f} N m at '
                     f'{lowest_speed / MPS_PER_KMH:g} km/h',
                     xy=(lowest_speed / MPS_PER_KMH, lowest),
                     xytext=(24.0, 30.0),
                     arrowprops={'arrowstyle': '->', 'color': '0.35'},
                     fontsize=10, color='0.25')
    ax_peak.set_xlim(0.0, speeds[-1])
    ax_peak.set_ylim(0.3, 120.0)
    ax_peak.set_xlabel('speed V [km/h]')
    ax_peak.set_ylabel('peak |moment| [N m], log')
    ax_peak.set_title('Peak moment about the steering axis against speed: '
                      'the contact patch hands over to the tire at speed')
    ax_peak.legend(loc='upper right', ncol=2)
    cells = [grid[1 + i // 4, i % 4] for i in range(8)]
    for cell, peak, trace in zip(cells, table, traces):
        ax = fig.add_subplot(cell)
        t = trace.t - trace.t[0]
        for key, (colour, style, label) in SHARES.items():
            ax.plot(t, getattr(trace, key), color=colour, ls=style,
                    lw=1.8 if key == 'total' else 1.3, label=label)
        twin = ax.twinx()
        twin.grid(False)
        twin.plot(t, trace.angle / RAD_PER_DEG, color=COLOURS['angle'],
                  lw=0.9, ls=':', label='steer angle δ (right axis)')
        twin.set_ylim(-2.6, 2.6)
        twin.set_yticks([-2, 0, 2])
        twin.tick_params(labelsize=8.5)
        span = 1.15 * peak.moment
        ax.set_ylim(-span, span)
        ax.set_xlim(0.0, t[-1])
        ax.set_title(f'{peak.speed / MPS_PER_KMH:g} km/h: peak '
                     f'{peak.moment:.1f} N m', fontsize=11)
        ax.set_xlabel(f'time after the {SETTLE:g} s settle [s]', fontsize=9.5)
        ax.set_ylabel('moment [N m]', fontsize=9.5)
        ax.tick_params(labelsize=8.5)
    legend_ax = fig.add_subplot(cells[7])
    legend_ax.axis('off')
    handles = ax.get_lines() + twin.get_lines()
    legend_ax.legend(handles, [h.get_label() for h in handles],
                     loc='center', fontsize=10, frameon=False,
                     title=f'δ = {STEER_AMPLITUDE / RAD_PER_DEG:g} deg '
                     f'sin(2π {STEER_FREQUENCY:g} Hz t)\nδ right axis [deg]')
    fig.suptitle(f'Road-wheel moment of a {STEER_AMPLITUDE / RAD_PER_DEG:g} '
                 f'deg, {STEER_FREQUENCY:g} Hz steer from parking to '
                 'motorway speed (FeedbackLoop, shipped parameters)',
                 fontsize=13.5, y=0.995)
    fig.subplots_adjust(left=0.06, right=0.96, top=0.94, bottom=0.05)
    return fig


def figure_centring(result, trace, trail):
    """Moment against steer angle at one speed, and the tire's own curve."""
    plt = pyplot()
    fig, (ax_loop, ax_slip) = plt.subplots(1, 2, figsize=(13.5, 5.8),
                                           gridspec_kw={'width_ratios':
                                                        (1.25, 1)})
    periods = int(round(len(trace.t) * TICK * STEER_FREQUENCY))
    one = slice(len(trace.t) - len(trace.t) // periods, None)  # last period
    angle = trace.angle[one] / RAD_PER_DEG
    parts = {'total': trace.total, 'contact_patch': trace.contact_patch,
             'at_speed': trace.at_speed}
    for key, (colour, style, label) in SHARES.items():
        ax_loop.plot(angle, parts[key][one], color=colour, ls=style,
                     lw=2.2 if key == 'total' else 1.5, label=label)
    _arrows(ax_loop, angle, trace.total[one], SHARES['total'][0])
    rising, falling = result.moment_at_zero
    ax_loop.plot([0.0, 0.0], [rising, falling], 's', color='k', ms=5,
                 label=f'at δ = 0: {rising:+.1f} N m steering left, '
                 f'{falling:+.1f} right')
    k = result.stiffness * RAD_PER_DEG
    span = STEER_AMPLITUDE / RAD_PER_DEG
    ax_loop.plot([-span, span], [k * span, -k * span], color='0.45', lw=1,
                 ls=':', label=f'centring stiffness {k:.2f} N m/deg')
    ax_loop.axhline(0.0, color='0.5', lw=0.8)
    ax_loop.axvline(0.0, color='0.5', lw=0.8)
    ax_loop.set_xlabel('steer angle δ [deg] (REP 103: > 0 left)')
    ax_loop.set_ylabel('moment about the steering axis [N m]')
    ax_loop.set_title(f'{result.speed / MPS_PER_KMH:g} km/h: a centring '
                      f'spring whose moment lags the angle '
                      f'{result.lag * 1e3:.0f} ms')
    ax_loop.legend(loc='upper right', fontsize=9)
    slip = -trace.slip_angle[one] / RAD_PER_DEG
    ax_slip.plot(slip, trace.aligning[one], color='#1f4e9c', lw=2,
                 label='M_z')
    ax_slip.plot(slip, -trail * trace.lateral_force[one], color='#8e24aa',
                 lw=2, ls='--', label=f'−trail·F_y (trail {trail * 1e3:g} '
                 'mm)')
    ax_slip.axhline(0.0, color='0.5', lw=0.8)
    ax_slip.axvline(0.0, color='0.5', lw=0.8)
    ax_slip.set_xlabel("front slip angle −α [deg] (the steer's sign)")
    ax_slip.set_ylabel('moment [N m]')
    ax_slip.set_title('The same period against the front slip: no loop')
    ax_slip.legend(loc='upper right', fontsize=9)
    fig.suptitle(f'Centring at {result.speed / MPS_PER_KMH:g} km/h: moment '
                 f'against steer angle, δ = '
                 f'{STEER_AMPLITUDE / RAD_PER_DEG:g} deg sin(2π '
                 f'{STEER_FREQUENCY:g} Hz t), one period after '
                 f'{SETTLE + MEASURE - 1.0 / STEER_FREQUENCY:g} s',
                 fontsize=12.5)
    fig.tight_layout()
    return fig


def _arrows(ax, x, y, colour, count=4):
    """Arrow heads along a closed curve, in its direction of travel."""
    n = len(x)
    for k in range(count):
        i = (n * k) // count + n // (2 * count)
        ax.annotate('', xy=(x[i + 1], y[i + 1]), xytext=(x[i - 1], y[i - 1]),
                    arrowprops={'arrowstyle': '-|>', 'color': colour,
                                'lw': 1.5, 'mutation_scale': 16})


def figure_combined(peaks, traces, moment_limit, turn_slip_deg):
    """Time traces of one turn with both switches; the peaks per turn."""
    plt = pyplot()
    fig, (ax_time, ax_sweep) = plt.subplots(1, 2, figsize=(14, 5.8),
                                            gridspec_kw={'width_ratios':
                                                         (1.3, 1)})
    with_limit, alone = traces[turn_slip_deg]
    t = with_limit.t - with_limit.t[0]
    ax_time.plot(t, alone.contact_patch, color='#1f4e9c', lw=1.8,
                 label='combined_friction false')
    ax_time.plot(t, with_limit.contact_patch, color='#c62828', lw=2,
                 label='combined_friction true')
    for sign in (1.0, -1.0):
        ax_time.axhline(sign * moment_limit, color='#1f4e9c', lw=1, ls=':')
        ax_time.plot(t, sign * with_limit.limit, color='#c62828', lw=1,
                     ls=':')
    ax_time.plot([], [], color='#1f4e9c', lw=1, ls=':',
                 label=f'±M_f,lim = {moment_limit:.1f} N m')
    ax_time.plot([], [], color='#c62828', lw=1, ls=':',
                 label='±limit of eq C1 (side force’s share removed)')
    ax_time.set_ylim(-1.45 * moment_limit, 1.45 * moment_limit)
    ax_time.set_xlim(0.0, t[-1])
    ax_time.set_xlabel(f'time after the {TURN_SETTLE:g} s settle [s]')
    ax_time.set_ylabel('contact-patch moment M [N m]')
    mean_force = float(np.mean(with_limit.lateral_force))
    ax_time.set_title(f'Turn slip {turn_slip_deg:g} deg: F_y ≈ '
                      f'{mean_force:.0f} N; the limit drops and M saturates '
                      'on it')
    ax_time.legend(loc='upper center', ncol=2, fontsize=9)
    slips = [p.turn_slip / RAD_PER_DEG for p in peaks]
    ax_sweep.plot(slips, [p.alone for p in peaks], 'o-', color='#1f4e9c',
                  lw=1.8, label='peak |M|, combined_friction false')
    ax_sweep.plot(slips, [p.combined for p in peaks], 'o-', color='#c62828',
                  lw=1.8, label='peak |M|, combined_friction true')
    ax_sweep.plot(slips, [p.limit for p in peaks], color='#c62828', lw=1,
                  ls=':', label='mean limit of eq C1')
    ax_sweep.axhline(moment_limit, color='#1f4e9c', lw=1, ls=':',
                     label='M_f,lim')
    ax_sweep.set_xlabel('turn slip of the front wheel [deg]')
    ax_sweep.set_ylabel('contact-patch moment [N m]')
    ax_sweep.set_ylim(0.0, 1.6 * moment_limit)
    ax_sweep.set_title("Peak against the turn's slip")
    twin = ax_sweep.twinx()
    twin.grid(False)
    twin.plot(slips, [p.lateral_force for p in peaks], color='0.45', lw=1.2,
              ls='--', label='mean F_y (right axis)')
    twin.set_ylabel('side force F_y [N]', color='0.35')
    twin.set_ylim(0.0, 2600.0)
    lines = ax_sweep.get_lines() + twin.get_lines()
    ax_sweep.legend(lines, [line.get_label() for line in lines],
                    loc='upper center', ncol=2, fontsize=9)
    fig.suptitle(f'Combined friction: creeping at {TURN_SPEED:g} m/s in a '
                 f'steady turn (δ = {TURN_STEER / RAD_PER_DEG:g} deg, front '
                 f'sliding, odometry) with a {TWIST_AMPLITUDE / RAD_PER_DEG:g}'
                 f' deg, {TWIST_FREQUENCY:g} Hz twist on top', fontsize=12.5)
    fig.tight_layout()
    return fig


def at_speed_figure(name, settings):
    """Return (figure, printed lines) of one of FIGURES."""
    tire, config, _ = settings
    if name == 'tire':
        curves = tire_curves(settings)
        return (figure_tire(curves, config.tire_file, tire.pressure),
                tire_summary(curves, tire.pressure))
    if name == 'speeds':
        curve, traces = speed_peaks(settings, CURVE_SPEEDS_KMH)
        kept = [i for i, p in enumerate(curve)
                if p.speed / MPS_PER_KMH in TABLE_SPEEDS_KMH]
        table = [curve[i] for i in kept]
        traces = [traces[i] for i in kept]
        return (figure_speeds(table, traces, curve),
                speeds_summary(table, curve))
    if name == 'centring80':
        result, trace = centring(settings)
        return (figure_centring(result, trace, config.mechanical_trail),
                centring_summary(result))
    if name == 'combined':
        peaks, traces = combined_sweep(settings)
        moment_limit = FeedbackLoop(tire, config).model.moment_limit
        return (figure_combined(peaks, traces, moment_limit,
                                TURN_SLIP / RAD_PER_DEG),
                combined_summary(peaks, moment_limit))
    raise ValueError(f'unknown figure {name!r}; one of {FIGURES}')
