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
PNG figures from replay outputs, and the figures of docs/results.md.

plot OUTPUT... -o FILE.png [--figure time|loop]
    time: inputs, contact-patch moment and feedback torque versus time
    (several OUTPUTs: one moment panel each); loop: moment versus steer
    angle, the hysteresis loops of Fig 9 of [P].
plot --paper fig7|fig8|fig9|wvlow -o FILE.png
    Writes the paper's scenario bags, replays them offline with the paper's
    model alone (model.aligning false) and plots them (wvlow: the
    comparison with Pacejka's weighting, from the models).
plot --paper tire|speeds|centring80|combined|parking|weave|lanechange|grip
    The tire at speed, the steering system at the hand wheel and the road's
    grip (tools.figures_at_speed, figures_steering, figures_grip).

Every moment panel also shows Pacejka's alternative (eq 26 of [P]): the
van der Jagt moment without decay, weighted by w_Vlow(V), computed with
model.jagt.WeightedJagtModel from the same inputs, V_low 2.5 m/s
(9 km/h) unless --v-low says otherwise.
"""

import argparse
from dataclasses import replace
import math
import os
from pathlib import Path
import sys
import tempfile

import numpy as np

from steer_feedback.model import decay_rate, SteeringMomentModel
from steer_feedback.model.jagt import low_speed_weight, WeightedJagtModel
from steer_feedback.tools import figures_at_speed, figures_at_speed_plots
from steer_feedback.tools import figures_grip, figures_steering
from steer_feedback.tools import scenario as scenario_mod
from steer_feedback.tools.bag_io import read_inputs
from steer_feedback.tools.errors import node_settings, run_command, ToolError
from steer_feedback.tools.figure_style import (COLOURS, label_sections,
                                               legend_two, pyplot,
                                               shade_sections)
from steer_feedback.tools.offline import replay
from steer_feedback.tools.outputs import input_series, read_outputs
from steer_feedback.tools.units import MPS_PER_KMH, RAD_PER_DEG
from steer_feedback.topics import ANGLE_TOPIC, MOMENT_TOPIC, RATE_TOPIC
from steer_feedback.topics import SPEED_TOPIC, TORQUE_TOPIC

V_LOW = 2.5  # m/s, Pacejka's V_low of eq 26 used here (9 km/h)
PAPER = (('fig7', 'fig8', 'fig9', 'wvlow') + figures_at_speed.FIGURES
         + figures_steering.FIGURES + figures_grip.FIGURES)
FIG8_SECTIONS = ((0.0, 2.0, 'pivot steering'), (2.0, 3.5, 'accelerating'),
                 (3.5, 4.5, 'steering at 10 km/h'),
                 (4.5, 6.0, 'steer and speed held'))


class Run:
    """One replay output, as arrays on seconds since its first input."""

    def __init__(self, series, start, label=''):
        self.label = label

        def pick(topic):
            if topic not in series or not len(series[topic][0]):
                return None
            stamps, values = series[topic]
            return (np.asarray(stamps) - start) * 1e-9, np.asarray(values)
        self.angle = pick(ANGLE_TOPIC)
        self.rate = pick(RATE_TOPIC)
        self.speed = pick(SPEED_TOPIC)
        self.moment = pick(MOMENT_TOPIC)
        self.torque = pick(TORQUE_TOPIC)
        if self.moment is None:
            raise ToolError(f'{label}: no {MOMENT_TOPIC} to plot')

    @classmethod
    def load(cls, path, label=None):
        """Read an output bag or CSV."""
        series, start = read_outputs(path)
        return cls(series, start, label or Path(path).name)

    @classmethod
    def from_replay(cls, contents, result, label=''):
        """Return the run of an offline replay (inputs, ReplayResult)."""
        series = {t: (s, v) for t, s, v in input_series(contents)}
        series.update(result.outputs())
        return cls(series, result.start, label)

    def steer_angle_at(self, t):
        """Return the steer angle [rad] at t: recorded, else integrated."""
        if self.angle is not None:
            return np.interp(t, *self.angle)
        if self.rate is not None:
            rt, rv = self.rate
            integral = np.concatenate(([0.0], np.cumsum(
                rv[1:] * np.diff(rt))))
            return np.interp(t, rt, integral)
        return np.full_like(t, np.nan)

    def steer_rate_series(self):
        """Return (t, rate [rad/s]): recorded, else from the angle."""
        if self.rate is not None:
            return self.rate
        t, angle = self.angle
        return t, (np.gradient(angle, t) if len(t) > 1
                   else np.zeros_like(angle))

    def weighted_jagt(self, tire=None, low_speed=V_LOW):
        """
        Return Pacejka's w_Vlow x Jagt moment at the moment's stamps.

        Inputs are held as the loop holds them: over (t_k-1, t_k] the
        latest sample at or before t_k.
        """
        t = self.moment[0]
        rate_t, rate_v = self.steer_rate_series()
        if self.speed is not None:
            speed_t, speed_v = self.speed
        else:
            speed_t, speed_v = t[:1], np.zeros(1)
        model = WeightedJagtModel(tire, low_speed=low_speed)
        out = np.zeros_like(t)
        rates = _held(rate_t, rate_v, t)
        speeds = _held(speed_t, speed_v, t)
        for k in range(1, len(t)):
            out[k] = model.step(rates[k], speeds[k], t[k] - t[k - 1])
        return out


def _held(sample_t, sample_v, t):
    index = np.searchsorted(sample_t, t, side='right') - 1
    return np.where(index >= 0, sample_v[np.clip(index, 0, None)], 0.0)


def figure_time(run, tire=None, low_speed=V_LOW, *, title=None,
                sections=(), decay_panel=None):
    """
    Plot inputs, moment (with w_Vlow) and torque versus time, one run.

    decay_panel: (begin [s], expected rate [1/s]) adds a log-scale panel
    of |M| with the expected exponential decay from begin on.
    """
    plt = pyplot()
    ratios = [1, 0.7, 1.6, 1] + ([0.9] if decay_panel else [])
    fig, axes = plt.subplots(len(ratios), 1, sharex=True,
                             figsize=(10, 10.5 + (2 if decay_panel else 0)),
                             gridspec_kw={'height_ratios': ratios})
    ax_angle, ax_speed, ax_moment, ax_torque = axes[:4]
    shade_sections(axes, sections)
    t = run.moment[0]
    angle = run.steer_angle_at(t) / RAD_PER_DEG
    ax_angle.plot(t, angle, color=COLOURS['angle'], lw=1.6,
                  label='steer angle δ')
    ax_angle.set_ylabel('steer angle δ [deg]')
    ax_rate = ax_angle.twinx()
    ax_rate.grid(False)
    rate_t, rate_v = run.steer_rate_series()
    ax_rate.plot(rate_t, rate_v / RAD_PER_DEG, color=COLOURS['rate'],
                 lw=1.2, ls='--', label='steer rate dδ/dt')
    ax_rate.set_ylabel('steer rate [deg/s]', color=COLOURS['rate'])
    ax_rate.tick_params(axis='y', colors=COLOURS['rate'])
    legend_two(ax_angle, ax_rate)
    if run.speed is not None:
        ax_speed.plot(run.speed[0], run.speed[1] / MPS_PER_KMH,
                      color=COLOURS['speed'], lw=1.6)
    ax_speed.set_ylabel('speed V [km/h]')
    top = max(1.0, float(np.nanmax(run.speed[1])) / MPS_PER_KMH * 1.15
              if run.speed is not None else 1.0)
    ax_speed.set_ylim(-0.05 * top, top)
    limit = SteeringMomentModel(tire).moment_limit
    ax_moment.plot(t, run.moment[1], color=COLOURS['moment'], lw=1.8,
                   label='this node: Jagt + exponential decay (eq 27)')
    ax_moment.plot(t, run.weighted_jagt(tire, low_speed),
                   color=COLOURS['wvlow'], lw=1.5, ls='--',
                   label=f'Pacejka: w_Vlow × Jagt (eq 26, V_low = '
                   f'{low_speed / MPS_PER_KMH:g} km/h)')
    for sign in (1, -1):
        ax_moment.axhline(sign * limit, color='0.5', lw=0.8, ls=':')
    ax_moment.text(t[0], limit, f' ±M_f,lim = {limit:.1f} N m',
                   va='bottom', fontsize=9, color='0.35')
    ax_moment.set_ylim(-1.25 * limit, 1.25 * limit)
    ax_moment.set_ylabel('contact-patch moment M [N m]')
    ax_moment.legend(loc='lower right')
    if decay_panel is not None:
        _decay_panel(axes[4], t, run.moment[1], *decay_panel)
    if run.torque is not None:
        ax_torque.plot(run.torque[0], run.torque[1], color=COLOURS['torque'],
                       lw=1.5)
    ax_torque.set_ylabel('feedback torque [N m]')
    axes[-1].set_xlabel('time since the first input [s]')
    ax_torque.set_xlim(t[0], t[-1])
    if sections:
        label_sections(ax_angle, sections)
    fig.suptitle(title or f'Steering moment: {run.label}', fontsize=13)
    fig.tight_layout()
    return fig


def _decay_panel(ax, t, moment, begin, rate):
    ax.semilogy(t, np.maximum(np.abs(moment), 1e-300),
                color=COLOURS['moment'], lw=1.8, label='|M| (this node)')
    after = t >= begin
    m0 = abs(moment[after][0])
    ax.semilogy(t[after], m0 * np.exp(-rate * (t[after] - begin)),
                color='k', lw=1.2, ls=':',
                label=f'M(4.5 s) exp(-V t / (5a/6)), V/(5a/6) = '
                f'{rate:.1f} 1/s')
    ax.set_ylim(1e-9, 300)
    ax.set_yticks([1e-8, 1e-5, 1e-2, 1e1])
    ax.set_ylabel('|M| [N m], log')
    ax.legend(loc='lower left')


def figure_moments(runs, tire=None, low_speed=V_LOW, title=None):
    """One moment-versus-time panel per run, steer angle on a right axis."""
    plt = pyplot()
    columns = 2 if len(runs) > 1 else 1
    rows = math.ceil(len(runs) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(6.4 * columns,
                                                     3.9 * rows + 0.8),
                             squeeze=False)
    for ax, run in zip(axes.flat, runs):
        t, moment = run.moment
        weighted = run.weighted_jagt(tire, low_speed)
        ax.plot(t, moment, color=COLOURS['moment'], lw=1.8,
                label='Jagt + exp. decay (this node)')
        ax.plot(t, weighted, color=COLOURS['wvlow'], lw=1.5, ls='--',
                label='w_Vlow × Jagt (Pacejka)')
        span = max(float(np.max(np.abs(moment))),
                   float(np.max(np.abs(weighted))), 1e-9)
        ax.set_ylim(-1.3 * span, 1.3 * span)
        ax.set_ylabel('moment M [N m]')
        ax.set_xlabel('time [s]')
        ax.set_xlim(t[0], t[-1])
        twin = ax.twinx()
        twin.grid(False)
        twin.plot(t, run.steer_angle_at(t) / RAD_PER_DEG,
                  color=COLOURS['angle'], lw=1.0, ls=':',
                  label='steer angle δ (right axis)')
        twin.set_ylabel('steer angle δ [deg]')
        peak = float(np.max(np.abs(moment)))
        ax.set_title(f'{run.label}: peak |M| = {peak:.3g} N m')
    lines = list(axes.flat[0].get_lines()) + [twin.get_lines()[0]]
    fig.legend(lines, [line.get_label() for line in lines], ncol=3,
               loc='upper center', bbox_to_anchor=(0.5, 0.955),
               frameon=False, fontsize=10.5)
    for ax in list(axes.flat)[len(runs):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig


def figure_loop(runs, tire=None, title=None):
    """Moment versus steer angle (Fig 9 of [P]), coloured by speed."""
    plt = pyplot()
    from matplotlib.collections import LineCollection
    columns = 2 if len(runs) > 1 else 1
    rows = math.ceil(len(runs) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(
        6.4 * columns + (1.2 if columns == 1 else 0), 5.2 * rows + 0.6),
        squeeze=False)
    top = max((float(np.max(r.speed[1])) / MPS_PER_KMH for r in runs
               if r.speed is not None), default=1.0) or 1.0
    norm = plt.Normalize(0.0, top)
    from matplotlib.colors import ListedColormap
    # viridis without its pale yellow end, which vanishes on white
    cmap = ListedColormap(plt.get_cmap('viridis')(np.linspace(0.0, 0.82, 256)))
    for ax, run in zip(axes.flat, runs):
        t, moment = run.moment
        angle = run.steer_angle_at(t) / RAD_PER_DEG
        speed = (_held(run.speed[0], run.speed[1], t) / MPS_PER_KMH
                 if run.speed is not None else np.zeros_like(t))
        points = np.column_stack([angle, moment]).reshape(-1, 1, 2)
        lines = LineCollection(np.concatenate([points[:-1], points[1:]],
                                              axis=1), cmap=cmap,
                               norm=norm, linewidths=1.8)
        lines.set_array(speed[:-1])
        ax.add_collection(lines)
        pad_x = 0.05 * (np.nanmax(angle) - np.nanmin(angle) or 1.0)
        pad_y = 0.08 * (np.max(moment) - np.min(moment) or 1.0)
        ax.set_xlim(np.nanmin(angle) - pad_x, np.nanmax(angle) + pad_x)
        ax.set_ylim(np.min(moment) - pad_y, np.max(moment) + pad_y)
        ax.plot(angle[0], moment[0], 'o', color='k', ms=5, label='start')
        ax.plot(angle[-1], moment[-1], 's', color='crimson', ms=6,
                label='end')
        ax.set_xlabel('steer angle δ [deg]')
        ax.set_ylabel('contact-patch moment M [N m]')
        ax.set_title(run.label)
        ax.legend(loc='upper right')
        fig.colorbar(lines, ax=ax, label='speed V [km/h]')
    for ax in list(axes.flat)[len(runs):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=13)
    fig.tight_layout()
    return fig


def figure_wvlow(tire=None, low_speed=V_LOW, step=1e-3):
    """
    Compare the exponential decay with Pacejka's w_Vlow weighting.

    Left: peak |M| under the Fig 7 steering versus speed.  Right: the
    moment after the steering stops, at constant speed.
    """
    plt = pyplot()
    fig, (ax_peak, ax_hold) = plt.subplots(1, 2, figsize=(13, 5.2))
    speeds = np.concatenate([np.linspace(0.0, 3.0, 31),
                             np.linspace(3.5, 30.0, 54)])
    peaks = peak_moments(speeds * MPS_PER_KMH, tire, low_speed, step)
    ax_peak.plot(speeds, peaks[0], color=COLOURS['moment'], lw=2,
                 label='Jagt + exponential decay (this node)')
    ax_peak.plot(speeds, peaks[1], color=COLOURS['wvlow'], lw=2, ls='--',
                 label='w_Vlow × Jagt (Pacejka, eq 26)')
    ax_peak.axvline(low_speed / MPS_PER_KMH, color='0.5', lw=0.8, ls=':')
    ax_peak.text(low_speed / MPS_PER_KMH, 0.5 * max(peaks[0]),
                 f'  V_low = {low_speed / MPS_PER_KMH:g} km/h',
                 fontsize=9.5, color='0.3')
    ax_peak.set_xlabel('speed V [km/h]')
    ax_peak.set_ylabel('peak |M| [N m]')
    ax_peak.set_title('Peak |M| in the 2nd period of the Fig 7 input, '
                      '5 sin(πt) deg/s')
    ax_peak.legend(loc='upper right')
    ax_peak.set_xlim(0, speeds[-1])
    ax_peak.set_ylim(0, 1.1 * max(max(peaks[0]), max(peaks[1])))
    hold_speeds = (0.5, 1.0, 3.0)
    shades = ('#0b2a5c', '#1f6fd1', '#7fb3f0')
    for speed_kmh, colour in zip(hold_speeds, shades):
        t, decay, weighted = release(speed_kmh * MPS_PER_KMH, tire,
                                     low_speed, step)
        ax_hold.plot(t, decay, color=colour, lw=2,
                     label=f'exp. decay, {speed_kmh:g} km/h')
        ax_hold.plot(t, weighted, color=colour, lw=1.5, ls='--',
                     label=f'w_Vlow × Jagt, {speed_kmh:g} km/h')
    ax_hold.axvline(0.0, color='0.5', lw=0.8, ls=':')
    ax_hold.set_xlabel('time since the steering stopped [s]')
    ax_hold.set_ylabel('moment |M| [N m]')
    ax_hold.set_title('Steer 5 deg/s for 0.5 s, then hold, at constant V')
    ax_hold.legend(loc='center right', ncol=1)
    fig.suptitle('Why the exponential decay differs from w_Vlow weighting: '
                 'the twist decays with distance rolled, not with speed',
                 fontsize=12.5)
    fig.tight_layout()
    return fig


def peak_moments(speeds, tire=None, low_speed=V_LOW, step=1e-3):
    """Return peak |M| in the 2nd period of 5 sin(πt) deg/s per speed."""
    steering = scenario_mod.sine_at_speed('sweep', 0.0)
    t = np.arange(0.0, 4.0 + step / 2, step)
    rates = steering.rate(t)
    decay, weighted = [], []
    for speed in speeds:
        model = SteeringMomentModel(tire)
        other = WeightedJagtModel(tire, low_speed=low_speed)
        a = b = 0.0
        for k in range(1, len(t)):
            m = model.step(rates[k], speed, step)
            w = other.step(rates[k], speed, step)
            if t[k] >= 2.0:
                a, b = max(a, abs(m)), max(b, abs(w))
        decay.append(a)
        weighted.append(b)
    return np.array(decay), np.array(weighted)


def release(speed, tire=None, low_speed=V_LOW, step=1e-3, *, steer=0.5,
            hold=1.5):
    """Return t (0 at release), |M| of both models: steer, then hold."""
    rate = scenario_mod.RATE_AMPLITUDE * RAD_PER_DEG
    model = SteeringMomentModel(tire)
    other = WeightedJagtModel(tire, low_speed=low_speed)
    n_steer, n_hold = int(round(steer / step)), int(round(hold / step))
    t = (np.arange(n_steer + n_hold + 1) - n_steer) * step
    decay, weighted = [0.0], [0.0]
    for k in range(1, len(t)):
        r = rate if k <= n_steer else 0.0
        decay.append(abs(model.step(r, speed, step)))
        weighted.append(abs(other.step(r, speed, step)))
    return t, np.array(decay), np.array(weighted)


# -- the paper's figures -------------------------------------------------
# output.gain for the paper's figures: the road wheel's moment as a hand
# wheel feels it through a steering ratio of about 10 (test/support/
# paper.yaml takes the same).
PAPER_GAIN = 0.1


def paper_config(config):
    """Return config (FeedbackConfig) as the paper's figures run it."""
    return replace(config, aligning=False, steering_system=False,
                   gain=PAPER_GAIN)


def paper_runs(names, settings, work=None):
    """
    Write the scenarios' bags and replay them offline, as the CLIs do.

    The loop runs the paper's model alone (model.aligning false, one tire:
    model.steering_system false), whatever the settings say: these are the
    paper's figures.  Its torque is the road wheel's moment, so the output
    takes PAPER_GAIN, a hand wheel's share of it, in place of the shipped
    feel scale (output.gain 1.0 applies to the hand-wheel torque).
    """
    tire, config, rate_hz = settings
    config = paper_config(config)
    runs = []
    with tempfile.TemporaryDirectory(dir=work) as tmp:
        for name in names:
            source = scenario_mod.write_scenario(scenario_mod.SCENARIOS[name],
                                                 Path(tmp) / name)
            contents = read_inputs(source, None, config.rate_source)
            result = replay(contents, tire, config, rate_hz)
            runs.append(Run.from_replay(contents, result, _paper_label(name)))
    return runs


def _paper_label(name):
    if name.startswith('fig7-'):
        speed = name[5:].replace('kmh', ' km/h')
        amplitude = '1 deg steer' if speed == '100 km/h' else '5 deg/s'
        return f'V = {speed}, {amplitude}'
    return name


def paper_figure(name, settings, low_speed=V_LOW):
    """Return (figure, summary lines) for a name of PAPER."""
    if name in figures_at_speed.FIGURES:
        return figures_at_speed_plots.at_speed_figure(name, settings)
    if name in figures_steering.FIGURES:
        return figures_steering.steering_figure(name, settings)
    if name in figures_grip.FIGURES:
        return figures_grip.grip_figure(name, settings)
    tire = settings[0]
    if name == 'wvlow':
        fig = figure_wvlow(tire, low_speed)
        peaks = peak_moments(np.array([0.0, 1.0, 5.0, 10.0]) * MPS_PER_KMH,
                             tire, low_speed)
        lines = [f'peak |M| at {v:g} km/h: exp. decay {a:.2f} N m, w_Vlow '
                 f'{b:.2f} N m' for v, a, b in zip((0, 1, 5, 10), *peaks)]
        for speed_kmh in (0.5, 1.0, 3.0):
            t, decay, weighted = release(speed_kmh * MPS_PER_KMH, tire,
                                         low_speed)
            at_release, after = np.searchsorted(t, [0.0, 1.0])
            kept = decay[after] / decay[at_release]
            kept_w = weighted[after] / max(weighted[at_release], 1e-12)
            lines.append(
                f'{speed_kmh:g} km/h, 1 s after the steering stops: exp. '
                f'decay keeps {kept:.1%} of M, w_Vlow keeps {kept_w:.1%}')
        weight = low_speed_weight(MPS_PER_KMH, low_speed)
        lines.append(f'V_low = {low_speed:g} m/s = '
                     f'{low_speed / MPS_PER_KMH:g} km/h; '
                     f'w_Vlow(1 km/h) = {weight:.3f}')
        return fig, lines
    if name == 'fig7':
        runs = paper_runs(['fig7-0kmh', 'fig7-1kmh', 'fig7-10kmh',
                           'fig7-100kmh'], settings)
        fig = figure_moments(runs, tire, low_speed, title=(
            'Fig 7: contact-patch moment for a sinusoidal steer input at '
            'four speeds'))
        lines = [f'{run.label}: peak |M| = '
                 f'{np.max(np.abs(run.moment[1])):.3f} N m (w_Vlow x Jagt: '
                 f'{np.max(np.abs(run.weighted_jagt(tire, low_speed))):.3f}'
                 ' N m)' for run in runs]
        return fig, lines
    runs = paper_runs(['fig8'], settings)
    run = runs[0]
    if name == 'fig8':
        fig = figure_time(run, tire, low_speed, title=(
            'Fig 8: pivot steering, acceleration to 10 km/h, steering at '
            'constant speed, then hold'), sections=FIG8_SECTIONS,
            decay_panel=(4.5, _fig8_decay_rate(tire)))
    else:
        run.label = ('Fig 9: moment vs steer angle for the Fig 8 run '
                     '(colour: speed)')
        fig = figure_loop([run], tire)
    return fig, fig8_summary(run, tire)


def _fig8_decay_rate(tire):
    """V/(5a/6) [1/s] at Fig 8's 10 km/h, eq 21 (model.decay_rate)."""
    return decay_rate(10.0 * MPS_PER_KMH,
                      SteeringMomentModel(tire).patch.half_length)


def fig8_summary(run, tire=None):
    """Return text lines: peak per section, decay rate, final moment."""
    t, moment = run.moment
    lines = []
    for begin, end, text in FIG8_SECTIONS:
        inside = (t >= begin) & (t <= end)
        lines.append(f'{begin:g}-{end:g} s ({text}): peak |M| = '
                     f'{np.max(np.abs(moment[inside])):.3f} N m')
    expected = _fig8_decay_rate(tire)
    window = (t > 4.52) & (t < 4.8) & (np.abs(moment) > 1e-12)
    fitted = -np.polyfit(t[window], np.log(np.abs(moment[window])), 1)[0]
    lines.append(f'decay after 4.5 s: fitted {fitted:.2f} 1/s, V/(5a/6) = '
                 f'{expected:.2f} 1/s; |M| at {t[-1]:.1f} s = '
                 f'{abs(moment[-1]):.1e} N m')
    return lines


# -- command line --------------------------------------------------------
def _parser():
    parser = argparse.ArgumentParser(
        prog='plot', description='PNG figures of replay outputs (bags or '
        'CSVs): moment versus time with the inputs, and moment versus steer '
        "angle; each moment also as Pacejka's w_Vlow-weighted Jagt model "
        f'(eq 26, V_low = {V_LOW:g} m/s by default).')
    parser.add_argument('inputs', nargs='*', metavar='OUTPUT',
                        help='output bag(s) or CSV(s) of replay')
    parser.add_argument('-o', '--output', required=True, metavar='FILE.png',
                        help='the PNG to write')
    parser.add_argument('--figure', choices=('time', 'loop'), default='time',
                        help='time (default) or loop (moment vs steer angle)')
    parser.add_argument('--paper', choices=PAPER,
                        help='regenerate a figure of docs/results.md from '
                        'the scenario bags (no OUTPUT needed)')
    parser.add_argument('--params-file', metavar='YAML',
                        help='tire parameters for the w_Vlow model and '
                        "--paper replays (default: the node's defaults)")
    parser.add_argument('--v-low', type=float, default=V_LOW, metavar='M_S',
                        help="Pacejka's V_low [m/s] (default: %(default)g)")
    parser.add_argument('--title', help='figure title')
    return parser


def main(argv=None):
    """
    Run the plot command line (``ros2 run steer_feedback plot``).

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (None: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 done, 2 bad input, 1 an internal error.

    """
    parser = _parser()
    args = parser.parse_args(argv)
    if bool(args.paper) == bool(args.inputs):
        parser.error('give OUTPUT bag(s)/CSV(s) or --paper NAME (not both)')
    if not (math.isfinite(args.v_low) and args.v_low > 0):
        parser.error(f'--v-low must be positive, got {args.v_low}')
    if not args.output.lower().endswith('.png'):
        parser.error(f'-o must name a .png file, got {args.output!r}')
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        parser.error(f'-o: directory {out_dir} does not exist')
    return run_command('plot', lambda: _plot(args))


def _plot(args):
    settings = node_settings(args.params_file)
    if args.paper:
        fig, lines = paper_figure(args.paper, settings, args.v_low)
    else:
        tire = settings[0]
        runs = [Run.load(path) for path in args.inputs]
        lines = [f'{run.label}: peak |M| = '
                 f'{np.max(np.abs(run.moment[1])):.3f} N m' for run in runs]
        if args.figure == 'loop':
            fig = figure_loop(runs, tire, args.title)
        elif len(runs) == 1:
            fig = figure_time(runs[0], tire, args.v_low, title=args.title)
        else:
            fig = figure_moments(runs, tire, args.v_low, args.title)
    try:
        fig.savefig(args.output)
    except OSError as error:
        raise ToolError(f'{args.output}: cannot write: '
                        f'{error.strerror}') from None
    for line in lines:
        print(line)
    print(f'wrote {args.output}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
