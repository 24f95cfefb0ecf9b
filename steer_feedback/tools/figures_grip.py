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
The road's grip at the hand wheel (``plot --paper grip``).

grip    a slow steer ramp at 60 km/h, the hand wheel at a constant rate
        from the centre until the car is well past its lateral limit, on
        the shipped dry road (road.friction_coefficient as given) and on a
        wet one (WET_FRICTION): the hand-wheel torque against the lateral
        acceleration, where it peaks and how far it falls past the limit

The road's mu reaches the contact patches (eq 8) and, through
tire.file_friction_coefficient, the Magic Formula's LMUY of all four
tires (feedback.tire_files.road_tires); docs/magic_formula.md says why.
A third run, on the wet road with tire.file_friction_coefficient set to
the steered tire's own peak friction mu_y at its load, shows what that
parameter decides (docs/results.md).  Every run is FeedbackLoop driven
as figures_steering.drive drives it (the hand wheel follows the road
wheels through the ratio), with model.steering_system true;
``grip_summary`` returns the printed lines, which docs/results.md quotes
(test/tools/test_figures_grip.py compares).
"""

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from steer_feedback.feedback.tire_files import road_tires
from steer_feedback.model import SteeringSystem
from steer_feedback.model.axle import wheel_loads
from steer_feedback.tools.figure_style import COLOURS, pyplot
from steer_feedback.tools.figures_steering import (drive,
                                                   hand_wheel_triangle,
                                                   STANDARD_GRAVITY)
from steer_feedback.tools.units import MPS_PER_KMH, RAD_PER_DEG

FIGURES = ('grip',)
SPEED_KMH = 60.0
WET_FRICTION = 0.3  # road.friction_coefficient of the wet road
RAMP_RATE = 10.0 * RAD_PER_DEG  # rad/s at the hand wheel: slow (quasi-steady)
RAMP_END = 150.0 * RAD_PER_DEG  # rad of hand wheel: past the dry limit
# 'past the limit': from where a_y first reaches this share of its largest
PAST_LIMIT = 0.99


class Grip(NamedTuple):
    """The read-offs of one steer ramp (SI units)."""

    road_friction: float  # road.friction_coefficient
    file_friction: float  # tire.file_friction_coefficient
    tire_friction: float  # mu_y = D_y / F_z of the steered tire on it
    limit: float  # m/s^2, the largest lateral acceleration
    limit_angle: float  # rad of hand wheel where a_y first reaches
    #                     PAST_LIMIT of limit
    peak_torque: float  # N m, the largest |total| over the ramp
    peak_acceleration: float  # m/s^2 where it is
    past_limit_torque: float  # N m, the smallest |total| past the limit
    transfer_loss: float  # the front pair's peak F_y with the limit's
    #                       lateral load transfer over at static loads, - 1

    @property
    def fall(self):
        """Return the share the torque has lost past the limit [-]."""
        return 1.0 - self.past_limit_torque / self.peak_torque


class Ramp(NamedTuple):
    """One road's read-offs and its arrays."""

    grip: Grip
    acceleration: np.ndarray  # m/s^2
    torque: np.ndarray  # N m, the hand-wheel total
    hand_wheel_angle: np.ndarray  # rad


def on_road(settings, road_friction, file_friction=None):
    """Return settings with the road's mu (and the file's, if given)."""
    tire, config, rate_hz = settings
    tire = replace(tire, friction_coefficient=road_friction)
    if file_friction is not None:
        config = replace(config, file_friction_coefficient=file_friction)
    return tire, config, rate_hz


def steer_ramp(settings):
    """Return the Ramp of the slow steer ramp at SPEED_KMH on settings."""
    tire, config, _ = settings
    system = SteeringSystem(config.steering, config.axle_geometry)
    angle, rate, duration = hand_wheel_triangle(system, (0.0, RAMP_END),
                                                RAMP_RATE)
    run = drive(settings, duration, angle, rate, SPEED_KMH * MPS_PER_KMH)
    acceleration = run.lateral_acceleration
    torque = np.abs(run.part('total'))
    limit = float(np.max(acceleration))
    past = int(np.argmax(acceleration >= PAST_LIMIT * limit))
    peak = int(np.argmax(torque))
    front = road_tires(config, tire.friction_coefficient)[0]
    mu = front.at_load(tire.vertical_load, tire.pressure).friction_coefficient
    return Ramp(Grip(tire.friction_coefficient,
                     config.file_friction_coefficient, mu, limit,
                     float(run.hand_wheel_angle[past]), float(torque[peak]),
                     float(acceleration[peak]),
                     float(np.min(torque[past:])),
                     _transfer_loss(front, tire, config, limit)),
                acceleration, run.part('total'), run.hand_wheel_angle)


def _pair_peak(front, load):
    """Return the largest side force of a tire and its mirror [N]."""
    alpha = np.radians(np.linspace(0.0, 25.0, 5001))
    force = front.side_slip(alpha, load)[0] - front.side_slip(-alpha,
                                                              load)[0]
    return 0.5 * float(np.max(np.abs(force)))


def _transfer_loss(front, tire, config, acceleration):
    """
    Return what the load transfer of a turn takes off the front's peak.

    The front pair's peak side force with the lateral load transfer of a
    steady turn at acceleration [m/s^2] (model.axle.wheel_loads) over the
    pair's at the static load, less 1: what the single-track motion's
    static loads overstate (issue 19, part 3).
    """
    static = tire.vertical_load
    geometry = replace(config.axle_geometry,
                       static_front_axle_load=2.0 * static)
    loads = wheel_loads(2.0 * static, acceleration, geometry)
    transferred = sum(_pair_peak(front, load) for load in loads)
    return transferred / (2.0 * _pair_peak(front, static)) - 1.0


def grip(settings):
    """
    Return the Ramps of the three roads.

    The dry road, the wet road, and the wet road with
    tire.file_friction_coefficient at the steered tire's own mu_y.
    """
    dry = steer_ramp(settings)
    wet = steer_ramp(on_road(settings, WET_FRICTION))
    own = on_road(settings, WET_FRICTION, dry.grip.tire_friction)
    return dry, wet, steer_ramp(own)


def grip_summary(ramps):
    """Return the printed lines of the grip figure (a table)."""
    rows = [r.grip for r in ramps]

    def row(name, values, digits):
        return f'{name} | ' + ' | '.join(f'{v:.{digits}f}' for v in values)
    g = STANDARD_GRAVITY
    return [
        f'{SPEED_KMH:g} km/h, hand wheel at {RAMP_RATE / RAD_PER_DEG:g} '
        f'deg/s to {RAMP_END / RAD_PER_DEG:g} deg',
        'columns: quantity | dry | wet | wet, file mu = mu_y',
        row('road.friction_coefficient', [r.road_friction for r in rows], 2),
        row('tire.file_friction_coefficient',
            [r.file_friction for r in rows], 3),
        row('mu_y of the steered tire', [r.tire_friction for r in rows], 3),
        row('lateral limit [g]', [r.limit / g for r in rows], 3),
        row('limit over road mu [g]',
            [r.limit / g / r.road_friction for r in rows], 2),
        row('hand-wheel angle at the limit [deg]',
            [r.limit_angle / RAD_PER_DEG for r in rows], 1),
        row('peak torque [N m]', [r.peak_torque for r in rows], 2),
        row('at lateral acceleration [g]',
            [r.peak_acceleration / g for r in rows], 3),
        row('smallest torque past the limit [N m]',
            [r.past_limit_torque for r in rows], 2),
        row('fall from the peak [%]', [100.0 * r.fall for r in rows], 1),
        row('front peak force, load transfer at the limit [%]',
            [100.0 * r.transfer_loss for r in rows], 1),
    ]


def figure_grip(ramps):
    """Hand-wheel torque against lateral acceleration, dry and wet."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(12, 6.5))
    styles = ((COLOURS['moment'], '-', 'dry'), (COLOURS['torque'], '-',
                                                'wet'),
              ('0.45', '--', 'wet, tire.file_friction_coefficient = mu_y'))
    g = STANDARD_GRAVITY
    for ramp, (colour, line, name) in zip(ramps, styles):
        r = ramp.grip
        ax.plot(ramp.acceleration / g, -ramp.torque, color=colour, ls=line,
                lw=2, label=f'{name}: road mu {r.road_friction:g}, file mu '
                f'{r.file_friction:.3f}; limit {r.limit / g:.3f} g, '
                f'torque falls {100.0 * r.fall:.0f} %')
        ax.plot([r.peak_acceleration / g], [r.peak_torque], 'o',
                color=colour, ms=6)
        ax.axvline(r.limit / g, color=colour, lw=0.9, ls=':')
    ax.set_xlabel('lateral acceleration a_y [g] (vehicle model)')
    ax.set_ylabel('centring torque on the hands [N m]')
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.legend(loc='lower right', fontsize=9.5)
    fig.suptitle(f'Slow steer ramp at {SPEED_KMH:g} km/h (hand wheel '
                 f'{RAMP_RATE / RAD_PER_DEG:g} deg/s): the steering goes '
                 "light past the front tires' limit; dots: the torque's "
                 'peak, dotted: the limit', fontsize=12)
    fig.tight_layout()
    return fig


def grip_figure(name, settings):
    """Return (figure, printed lines) of one of FIGURES."""
    if name != 'grip':
        raise ValueError(f'unknown figure {name!r}; one of {FIGURES}')
    ramps = grip(settings)
    return figure_grip(ramps), grip_summary(ramps)
