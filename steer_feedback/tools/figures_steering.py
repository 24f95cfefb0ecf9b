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
The figures of the steering system at the hand wheel (``plot --paper``).

parking     standstill, the hand wheel at a constant rate from the centre
            to the left stop, to the right stop and back to the left:
            hand-wheel torque against hand-wheel angle
weave       an on-centre weave at 100 km/h, 0.2 Hz (ISO 13674-1), its
            amplitude set for 0.2 g peak lateral acceleration: torque
            against angle over the settled cycles, the gradient and the
            hysteresis through the centre
lanechange  a single lane change at 80 km/h, one period of a sine of the
            road-wheel angle for 3.5 m of lateral offset: the hand-wheel
            torque over time and its parts

Everything is FeedbackLoop (the node's timer code) with the settings as
given and model.steering_system true, fed the road-wheel angle, its rate
and the wheel speed every 1 ms and ticked; the hand wheel follows the road
wheels through the ratio (no device).  The torque plotted is
TickResult.hand_wheel (model.HandWheelTorque, before gain and limits);
the command (TickResult.torque, through output.gain and max_torque) is
drawn too.  Each ``*_summary`` returns the printed lines, which
docs/results.md quotes (test/tools/test_figures_steering.py compares).

Signs: REP 103, a hand-wheel angle to the left is positive, and the torque
is the torque on the driver's hands, positive to the left: a centring
torque is negative for a left angle.  The gradient and the hysteresis are
given as the driver feels them (ISO 13674-1 measures the driver's torque,
which is minus this one): both positive for a centring, rubbing steering.
"""

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from steer_feedback.feedback import FeedbackLoop
from steer_feedback.model import SteeringSystem
from steer_feedback.tools.figure_style import COLOURS, pyplot
from steer_feedback.tools.figures_at_speed import steer_sine, TICK
from steer_feedback.tools.units import MPS_PER_KMH, RAD_PER_DEG

FIGURES = ('parking', 'weave', 'lanechange')
PARTS = ('tires', 'trail', 'gravity_centring', 'assist', 'friction',
         'damping', 'end_stop')
STANDARD_GRAVITY = 9.80665  # m/s^2, one g
# 'parking': the hand wheel at PARKING_RATE from 0 to +stop, -stop, +stop,
# where the stop is PARKING_OVERTRAVEL past hand_wheel_angle_limit
PARKING_RATE = 60.0 * RAD_PER_DEG  # rad/s at the hand wheel
PARKING_OVERTRAVEL = 0.1  # rad, 5.7 deg into the soft end stop
READ_ANGLE = 90.0 * RAD_PER_DEG  # rad, where the parking torque is read
# 'weave': ISO 13674-1's weave, its amplitude scaled from a first run of
# CALIBRATION_STEER to WEAVE_ACCELERATION peak, then once more from a run
# at that amplitude (the response is not linear: the load transfer)
WEAVE_SPEED_KMH = 100.0
WEAVE_FREQUENCY = 0.2  # Hz
WEAVE_ACCELERATION = 0.2 * STANDARD_GRAVITY  # m/s^2, peak
WEAVE_SETTLE = 2.0 / WEAVE_FREQUENCY  # s, two periods
WEAVE_MEASURE = 2.0 / WEAVE_FREQUENCY  # s, the two settled periods
CALIBRATION_STEER = 1.0 * RAD_PER_DEG  # rad, road wheel
CENTRE_SHARE = 0.25  # the centre fit: |x| within this share of its peak
# 'lanechange': delta = A sin(2 pi (t - LANE_START) / LANE_PERIOD) for one
# period, A scaled from a first run for LANE_OFFSET at the end of the run,
# then once more from a run at that amplitude
LANE_SPEED_KMH = 80.0
LANE_PERIOD = 3.0  # s
LANE_START = 0.5  # s straight before
LANE_AFTER = 2.5  # s straight after
LANE_OFFSET = 3.5  # m, to the left
PART_COLOURS = {'tires': '#1f4e9c', 'trail': '#8e24aa',
                'gravity_centring': '#2e7d32', 'assist': '#9e9e9e',
                'friction': '#d2691e', 'damping': '#c62828',
                'end_stop': '#00838f'}


# -- driving the loop ----------------------------------------------------
class Run(NamedTuple):
    """A run's ticks, arrays in SI."""

    t: np.ndarray  # s
    road_wheel_angle: np.ndarray  # rad, the mean angle fed
    hand_wheel_angle: np.ndarray  # rad, TickResult.hand_wheel_angle
    hand_wheel_rate: np.ndarray  # rad/s
    command: np.ndarray  # N m, TickResult.torque (gain, limits)
    torque: np.ndarray  # N m, rows: total, then PARTS (HandWheelTorque)
    lateral_acceleration: np.ndarray  # m/s^2, the loop's vehicle model
    lateral_speed: np.ndarray  # m/s
    yaw_rate: np.ndarray  # rad/s

    def part(self, name):
        """Return the total or one of PARTS over the run [N m]."""
        return self.torque[0 if name == 'total' else 1 + PARTS.index(name)]

    def window(self, begin):
        """Return the run from t >= begin on."""
        kept = self.t >= begin - 0.5 * TICK
        return Run(*(x[..., kept] for x in self))

    def lateral_offset(self, speed):
        """Return (heading [rad], lateral position [m]) from t[0], earth."""
        heading = _integral(self.yaw_rate, self.t)
        return heading, _integral(speed * np.sin(heading)
                                  + self.lateral_speed * np.cos(heading),
                                  self.t)


def _integral(values, t):
    """Return the running trapezoidal integral of values over t."""
    return np.concatenate(([0.0], np.cumsum(0.5 * (values[1:] + values[:-1])
                                            * np.diff(t))))


def drive(settings, duration, angle, rate, speed):
    """
    Feed FeedbackLoop every TICK and tick it; return the Run.

    angle(t) [rad] and rate(t) [rad/s], the road-wheel angle and rate, are
    vectorised functions of time; speed [m/s] is held.  The loop runs
    with steering_system True whatever the settings say.
    """
    tire, config, _ = settings
    loop = FeedbackLoop(tire, replace(config, steering_system=True))
    vehicle = loop.axle.vehicle
    times = np.arange(int(round(duration / TICK)) + 1) * TICK
    angles = np.asarray(angle(times), float)
    rates = np.asarray(rate(times), float)
    rows = []
    keep = rows.append
    for now, steer, steer_rate in zip(times.tolist(), angles.tolist(),
                                      rates.tolist()):
        loop.on_angle(steer, now)
        loop.on_rate(steer_rate, now)
        loop.on_speed(speed, now)
        r = loop.tick(now)
        out = vehicle.outputs
        keep((r.hand_wheel_angle, r.hand_wheel_rate, r.torque,
              *r.hand_wheel, out.lateral_acceleration, out.lateral_speed,
              out.yaw_rate))
    c = np.array(rows).T
    return Run(times, angles, c[0], c[1], c[2], c[3:3 + 1 + len(PARTS)],
               *c[-3:])


def crossings(x, y, level, direction):
    """Return y where x passes level going up (+1) or down (-1), linear."""
    below = direction * (x[:-1] - level) < 0.0
    after = direction * (x[1:] - level) >= 0.0
    k = np.nonzero(below & after)[0]
    share = (level - x[k]) / (x[k + 1] - x[k])
    return y[k] + share * (y[k + 1] - y[k])


def centre_fit(x, y, going, share=CENTRE_SHARE):
    """
    Fit y = slope x + offset on each direction through x = 0.

    going: +1 where x is rising, -1 where falling; the points with |x| <=
    share x max|x|.  Return ((slope, offset) rising, (slope, offset)
    falling).
    """
    near = np.abs(x) <= share * np.max(np.abs(x))
    return tuple(tuple(np.polyfit(x[near & (going == sign)],
                                  y[near & (going == sign)], 1))
                 for sign in (1, -1))


# -- parking ---------------------------------------------------------------
class Parking(NamedTuple):
    """The read-offs of the parking manoeuvre [N m]."""

    stop: float  # rad, the hand-wheel angle turned to, either way
    at_read_angle: tuple  # at +90 deg steering left, -90 steering right
    at_centre: tuple  # at 0 steering left, steering right
    width: float  # at_centre right - left: the hysteresis width
    at_stop: float  # total at +stop
    gravity_at_stop: float  # its gravity-centring part
    command_limit: float  # max |TickResult.torque|


def hand_wheel_triangle(system, corners, hand_wheel_rate):
    """
    Return (angle, rate, duration) of the road wheel for a hand wheel.

    The hand wheel goes through the corners [rad] at a constant
    hand_wheel_rate [rad/s]; the road wheel follows through the ratio.
    """
    corners = np.asarray(corners, float)
    knots = np.concatenate(([0.0], np.cumsum(np.abs(np.diff(corners)))
                            / hand_wheel_rate))
    signs = np.sign(np.diff(corners))
    road = np.vectorize(system.road_wheel_angle)
    gain = np.vectorize(system.angle_gain)

    def hand(t):
        return np.interp(t, knots, corners)

    def rate(t):
        segment = np.clip(np.searchsorted(knots, t, side='right') - 1, 0,
                          len(signs) - 1)
        return signs[segment] * hand_wheel_rate * gain(hand(t))
    return (lambda t: road(hand(t))), rate, float(knots[-1])


def parking(settings):
    """Return (Parking, Run) of the lock-to-lock manoeuvre at standstill."""
    config = settings[1]
    system = SteeringSystem(config.steering, config.axle_geometry)
    stop = config.hand_wheel_angle_limit + PARKING_OVERTRAVEL
    angle, rate, duration = hand_wheel_triangle(
        system, (0.0, stop, -stop, stop), PARKING_RATE)
    run = drive(settings, duration, angle, rate, 0.0)
    hand, total = run.hand_wheel_angle, run.part('total')
    left = float(np.mean(crossings(hand, total, READ_ANGLE, 1)))
    right = float(np.mean(crossings(hand, total, -READ_ANGLE, -1)))
    centre_left = float(np.mean(crossings(hand, total, 0.0, 1)))
    centre_right = float(np.mean(crossings(hand, total, 0.0, -1)))
    # the first arrival at +stop (the sample nearest before it)
    at_stop = int(np.argmax(np.where(run.t < 2.0 * stop / PARKING_RATE,
                                     hand, -np.inf)))
    return Parking(stop, (left, right), (centre_left, centre_right),
                   centre_right - centre_left, float(total[at_stop]),
                   float(run.part('gravity_centring')[at_stop]),
                   float(np.max(np.abs(run.command)))), run


def parking_summary(result, config):
    """Return the printed lines of the parking figure (a table)."""
    left, right = result.at_read_angle
    centre_left, centre_right = result.at_centre
    return [
        f'standstill, hand wheel at {PARKING_RATE / RAD_PER_DEG:g} deg/s '
        f'to +-{result.stop / RAD_PER_DEG:.1f} deg, ratio '
        f'{config.steering.steering_ratio:g}',
        'columns: quantity | value',
        f'torque at +90 deg, steering left [N m] | {left:.2f}',
        f'torque at -90 deg, steering right [N m] | {right:.2f}',
        f'torque at 0 deg, steering left [N m] | {centre_left:.2f}',
        f'torque at 0 deg, steering right [N m] | {centre_right:.2f}',
        f'hysteresis width at 0 deg [N m] | {result.width:.2f}',
        f'torque at the left stop [N m] | {result.at_stop:.2f}',
        f'its gravity centring [N m] | {result.gravity_at_stop:.2f}',
        f'largest command after output limits [N m] | '
        f'{result.command_limit:.2f}',
    ]


# -- the weave ---------------------------------------------------------------
class OnCentre(NamedTuple):
    """The read-offs of the weave, as the driver feels them."""

    steer: float  # rad, road-wheel amplitude
    hand_wheel: float  # rad, hand-wheel amplitude
    peak_acceleration: float  # m/s^2, over the settled cycles
    gradient: float  # N m/rad, -slope of torque against angle at 0
    at_centre: tuple  # N m at 0 deg: steering left, steering right
    hysteresis: float  # N m, at_centre right - left
    road: float  # N m, tires + trail + gravity_centring's share of it
    rubbing: float  # N m, friction + damping's share of it
    gradient_per_g: float  # N m per m/s^2, -slope against a_y at 0 g
    peak_torque: float  # N m, max |total|


ROAD, RUBBING = ('tires', 'trail', 'gravity_centring'), ('friction',
                                                         'damping')


def weave_run(settings, steer, duration):
    """Return the Run of the weave of road-wheel amplitude steer [rad]."""
    return drive(settings, duration, *steer_sine(steer, WEAVE_FREQUENCY),
                 WEAVE_SPEED_KMH * MPS_PER_KMH)


def centre_width(run, parts):
    """Return the torque of parts at 0 deg: (steering left, right) [N m]."""
    values = sum(run.part(name) for name in parts)
    return tuple(float(np.mean(crossings(run.hand_wheel_angle, values, 0.0,
                                         direction)))
                 for direction in (1, -1))


def weave(settings):
    """Return (OnCentre, settled Run) of the weave at 0.2 g."""
    steer = CALIBRATION_STEER
    for _ in range(2):  # scaled from 1 deg, then from the scaled run
        first = weave_run(settings, steer, WEAVE_SETTLE
                          + 1.0 / WEAVE_FREQUENCY).window(WEAVE_SETTLE)
        steer *= WEAVE_ACCELERATION / float(
            np.max(np.abs(first.lateral_acceleration)))
    run = weave_run(settings, steer, WEAVE_SETTLE + WEAVE_MEASURE).window(
        WEAVE_SETTLE)
    total = run.part('total')
    going = np.where(np.gradient(run.road_wheel_angle) >= 0.0, 1, -1)
    rising, falling = centre_fit(run.hand_wheel_angle, total, going)
    acceleration = run.lateral_acceleration
    going_g = np.where(np.gradient(acceleration) >= 0.0, 1, -1)
    rising_g, falling_g = centre_fit(acceleration, total, going_g)
    left, right = centre_width(run, ('total',))
    road, rubbing = (np.subtract(*centre_width(run, parts)[::-1])
                     for parts in (ROAD, RUBBING))
    return OnCentre(steer, float(np.max(np.abs(run.hand_wheel_angle))),
                    float(np.max(np.abs(acceleration))),
                    -0.5 * (rising[0] + falling[0]), (left, right),
                    right - left, float(road), float(rubbing),
                    -0.5 * (rising_g[0] + falling_g[0]),
                    float(np.max(np.abs(total)))), run


def weave_summary(result):
    """Return the printed lines of the weave figure (a table)."""
    left, right = result.at_centre
    return [
        f'{WEAVE_SPEED_KMH:g} km/h, {WEAVE_FREQUENCY:g} Hz',
        'columns: quantity | value',
        f'road-wheel amplitude [deg] | {result.steer / RAD_PER_DEG:.3f}',
        f'hand-wheel amplitude [deg] | {result.hand_wheel / RAD_PER_DEG:.2f}',
        f'peak lateral acceleration [g] | '
        f'{result.peak_acceleration / STANDARD_GRAVITY:.3f}',
        f'torque gradient at 0 deg [N m/deg] | '
        f'{result.gradient * RAD_PER_DEG:.3f}',
        f'torque gradient at 0 g [N m/g] | '
        f'{result.gradient_per_g * STANDARD_GRAVITY:.2f}',
        f'torque at 0 deg, steering left [N m] | {left:.3f}',
        f'torque at 0 deg, steering right [N m] | {right:.3f}',
        f'hysteresis width at 0 deg [N m] | {result.hysteresis:.3f}',
        f'of it friction and damping [N m] | {result.rubbing:.3f}',
        f'of it tires, trail and gravity [N m] | {result.road:.3f}',
        f'peak torque [N m] | {result.peak_torque:.2f}',
    ]


# -- the lane change -----------------------------------------------------
class LaneChange(NamedTuple):
    """The lane change's input and where the car went."""

    steer: float  # rad, road-wheel amplitude
    offset: float  # m, lateral offset at the end of the run
    heading: float  # rad, at the end of the run
    peak_acceleration: float  # m/s^2
    peak_torque: float  # N m, max |total|
    peaks: dict  # N m, max |part| per part


def lane_change_run(settings, steer):
    """Return the Run of the lane change of road-wheel amplitude steer."""
    angle, rate = steer_sine(steer, 1.0 / LANE_PERIOD)

    def inside(t):
        return (t >= LANE_START) & (t <= LANE_START + LANE_PERIOD)
    return drive(settings, LANE_START + LANE_PERIOD + LANE_AFTER,
                 lambda t: np.where(inside(t), angle(t - LANE_START), 0.0),
                 lambda t: np.where(inside(t), rate(t - LANE_START), 0.0),
                 LANE_SPEED_KMH * MPS_PER_KMH)


def lane_change(settings):
    """Return (LaneChange, Run) of the lane change to LANE_OFFSET."""
    speed = LANE_SPEED_KMH * MPS_PER_KMH
    steer = CALIBRATION_STEER
    for _ in range(2):  # scaled from 1 deg, then from the scaled run
        first = lane_change_run(settings, steer)
        steer *= LANE_OFFSET / first.lateral_offset(speed)[1][-1]
    run = lane_change_run(settings, steer)
    heading, offset = run.lateral_offset(speed)
    return LaneChange(steer, float(offset[-1]), float(heading[-1]),
                      float(np.max(np.abs(run.lateral_acceleration))),
                      float(np.max(np.abs(run.part('total')))),
                      {name: float(np.max(np.abs(run.part(name))))
                       for name in PARTS}), run


def lane_change_summary(result):
    """Return the printed lines of the lane-change figure (a table)."""
    lines = [f'{LANE_SPEED_KMH:g} km/h, one {LANE_PERIOD:g} s period of a '
             'sine of the road-wheel angle',
             'columns: quantity | value',
             f'road-wheel amplitude [deg] | {result.steer / RAD_PER_DEG:.3f}',
             f'lateral offset at the end [m] | {result.offset:.2f}',
             f'heading at the end [deg] | '
             f'{result.heading / RAD_PER_DEG:.2f}',
             f'peak lateral acceleration [g] | '
             f'{result.peak_acceleration / STANDARD_GRAVITY:.3f}',
             f'peak total [N m] | {result.peak_torque:.2f}']
    lines += [f'peak {name} [N m] | {value:.2f}'
              for name, value in result.peaks.items()]
    return lines


# -- the figures ---------------------------------------------------------------
def _read_offs(ax, lines):
    ax.text(0.02, 0.03, '\n'.join(lines), transform=ax.transAxes,
            fontsize=9.5, va='bottom', ha='left',
            bbox={'boxstyle': 'round', 'fc': 'white', 'ec': '0.6'})


def figure_parking(result, run, config):
    """Torque against hand-wheel angle, and its parts, when parking."""
    plt = pyplot()
    fig, (ax_loop, ax_parts) = plt.subplots(1, 2, figsize=(14, 6),
                                            gridspec_kw={'width_ratios':
                                                         (1.25, 1)})
    hand = run.hand_wheel_angle / RAD_PER_DEG
    ax_loop.plot(hand, run.part('total'), color=COLOURS['moment'], lw=2,
                 label='hand-wheel torque (HandWheelTorque.total)')
    ax_loop.plot(hand, run.command, color=COLOURS['torque'], lw=1.2,
                 ls='--', label='command after output.max_torque '
                 f'({config.max_torque:g} N m)')
    left, right = result.at_read_angle
    centre_left, centre_right = result.at_centre
    read = READ_ANGLE / RAD_PER_DEG
    ax_loop.plot([read, -read, 0.0, 0.0],
                 [left, right, centre_left, centre_right], 's', color='k',
                 ms=5, label='read-offs')
    limit = config.hand_wheel_angle_limit / RAD_PER_DEG
    for sign in (1.0, -1.0):
        ax_loop.axvline(sign * limit, color='0.5', lw=0.9, ls=':')
    ax_loop.axhline(0.0, color='0.5', lw=0.8)
    ax_loop.axvline(0.0, color='0.5', lw=0.8)
    _read_offs(ax_loop, [
        f'at +90 deg steering left: {left:+.2f} N m',
        f'at −90 deg steering right: {right:+.2f} N m',
        f'at 0 deg: {centre_left:+.2f} / {centre_right:+.2f} N m',
        f'hysteresis width at 0 deg: {result.width:.2f} N m'])
    ax_loop.set_xlabel('hand-wheel angle θ [deg] (> 0 left)')
    ax_loop.set_ylabel('torque on the hands [N m] (> 0 left)')
    ax_loop.set_title('Total: the contact patches slide, the gear divides '
                      'by the ratio')
    ax_loop.legend(loc='upper right', fontsize=9)
    for name in ('tires', 'gravity_centring', 'assist', 'friction',
                 'damping', 'end_stop'):
        ax_parts.plot(hand, run.part(name), color=PART_COLOURS[name],
                      lw=1.6, label=name)
    for sign in (1.0, -1.0):
        ax_parts.axvline(sign * limit, color='0.5', lw=0.9, ls=':')
    ax_parts.axhline(0.0, color='0.5', lw=0.8)
    ax_parts.set_xlabel('hand-wheel angle θ [deg]')
    ax_parts.set_ylabel('part of the torque [N m]')
    ax_parts.set_title('Parts (the trail is zero at standstill)')
    ax_parts.legend(loc='upper right', fontsize=9)
    fig.suptitle(f'Parking: standstill, the hand wheel at '
                 f'{PARKING_RATE / RAD_PER_DEG:g} deg/s from 0 to '
                 f'+{result.stop / RAD_PER_DEG:.0f}, '
                 f'−{result.stop / RAD_PER_DEG:.0f} and '
                 f'+{result.stop / RAD_PER_DEG:.0f} deg (stops at '
                 f'±{limit:.0f} deg; FeedbackLoop, shipped parameters)',
                 fontsize=12.5)
    fig.tight_layout()
    return fig


def figure_weave(result, run):
    """Torque against hand-wheel angle and lateral acceleration."""
    plt = pyplot()
    fig, (ax_angle, ax_g) = plt.subplots(1, 2, figsize=(14, 5.8))
    hand = run.hand_wheel_angle / RAD_PER_DEG
    total = run.part('total')
    ax_angle.plot(hand, total, color=COLOURS['moment'], lw=2,
                  label='hand-wheel torque, two settled periods')
    rubbing = run.part('friction') + run.part('damping')
    ax_angle.plot(hand, total - rubbing, color='#2e7d32', lw=1.2, ls='--',
                  label='without friction and damping')
    left, right = result.at_centre
    ax_angle.plot([0.0, 0.0], [left, right], 's', color='k', ms=5,
                  label='torque at 0 deg')
    span = result.hand_wheel / RAD_PER_DEG
    gradient = result.gradient * RAD_PER_DEG
    ax_angle.plot([-span, span], [gradient * span, -gradient * span],
                  color='0.45', lw=1, ls=':', label='gradient through 0')
    _read_offs(ax_angle, [f'gradient at 0 deg: {gradient:.3f} N m/deg',
                          f'hysteresis at 0 deg: {result.hysteresis:.3f} '
                          'N m',
                          f'  friction + damping: {result.rubbing:+.3f}',
                          f'  tires + trail + gravity: {result.road:+.3f}'])
    ax_angle.set_xlabel('hand-wheel angle θ [deg] (> 0 left)')
    ax_angle.set_ylabel('torque on the hands [N m] (> 0 left)')
    ax_angle.set_title('Against the hand-wheel angle')
    ax_angle.legend(loc='upper right', fontsize=9)
    ay = run.lateral_acceleration / STANDARD_GRAVITY
    ax_g.plot(ay, total, color=COLOURS['moment'], lw=2)
    per_g = result.gradient_per_g * STANDARD_GRAVITY
    peak = result.peak_acceleration / STANDARD_GRAVITY
    ax_g.plot([-peak, peak], [per_g * peak, -per_g * peak], color='0.45',
              lw=1, ls=':', label=f'gradient at 0 g: {per_g:.2f} N m/g')
    ax_g.set_xlabel('lateral acceleration a_y [g] (vehicle model)')
    ax_g.set_ylabel('torque on the hands [N m]')
    ax_g.set_title('Against the lateral acceleration (ISO 13674-1 style)')
    ax_g.legend(loc='upper right', fontsize=9)
    for ax in (ax_angle, ax_g):
        ax.axhline(0.0, color='0.5', lw=0.8)
        ax.axvline(0.0, color='0.5', lw=0.8)
    fig.suptitle(f'On-centre weave at {WEAVE_SPEED_KMH:g} km/h, '
                 f'{WEAVE_FREQUENCY:g} Hz: road wheel ±'
                 f'{result.steer / RAD_PER_DEG:.3f} deg (hand wheel ±'
                 f'{span:.2f} deg) for {peak:.3f} g peak', fontsize=12.5)
    fig.tight_layout()
    return fig


def figure_lane_change(result, run):
    """Plot the manoeuvre, then the hand-wheel torque and its parts."""
    plt = pyplot()
    fig, (ax_path, ax_parts) = plt.subplots(
        2, 1, sharex=True, figsize=(12, 9),
        gridspec_kw={'height_ratios': (1, 1.8)})
    heading, offset = run.lateral_offset(LANE_SPEED_KMH * MPS_PER_KMH)
    ax_path.plot(run.t, run.hand_wheel_angle / RAD_PER_DEG,
                 color=COLOURS['angle'], lw=1.6, label='hand-wheel angle θ')
    ax_path.set_ylabel('hand-wheel angle [deg]')
    twin = ax_path.twinx()
    twin.grid(False)
    twin.plot(run.t, offset, color=COLOURS['speed'], lw=1.6, ls='--',
              label='lateral offset (right axis)')
    twin.set_ylabel('lateral offset [m]', color=COLOURS['speed'])
    lines = ax_path.get_lines() + twin.get_lines()
    ax_path.legend(lines, [line.get_label() for line in lines],
                   loc='upper left')
    peak = result.peak_acceleration / STANDARD_GRAVITY
    ax_path.set_title(f'Road wheel ±{result.steer / RAD_PER_DEG:.3f} deg, '
                      f'one {LANE_PERIOD:g} s period: {result.offset:.2f} m '
                      f'to the left, {peak:.3f} g peak')
    for name in PARTS:
        ax_parts.plot(run.t, run.part(name), color=PART_COLOURS[name],
                      lw=1.4, label=name)
    ax_parts.plot(run.t, run.part('total'), color='k', lw=2.4,
                  label='total')
    ax_parts.plot(run.t, run.command, color=COLOURS['torque'], lw=1.2,
                  ls=':', label='command after output limits')
    ax_parts.axhline(0.0, color='0.5', lw=0.8)
    ax_parts.set_xlabel('time [s]')
    ax_parts.set_ylabel('torque on the hands [N m] (> 0 left)')
    ax_parts.set_xlim(run.t[0], run.t[-1])
    ax_parts.legend(loc='upper right', ncol=3, fontsize=9)
    fig.suptitle(f'Single lane change at {LANE_SPEED_KMH:g} km/h: the '
                 'hand-wheel torque and its parts (FeedbackLoop, shipped '
                 'parameters)', fontsize=12.5)
    fig.tight_layout()
    return fig


def steering_figure(name, settings):
    """Return (figure, printed lines) of one of FIGURES."""
    if name == 'parking':
        result, run = parking(settings)
        return (figure_parking(result, run, settings[1]),
                parking_summary(result, settings[1]))
    if name == 'weave':
        result, run = weave(settings)
        return figure_weave(result, run), weave_summary(result)
    if name == 'lanechange':
        result, run = lane_change(settings)
        return figure_lane_change(result, run), lane_change_summary(result)
    raise ValueError(f'unknown figure {name!r}; one of {FIGURES}')
