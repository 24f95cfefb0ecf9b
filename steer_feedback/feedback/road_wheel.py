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
The at-speed stage: the steered wheel's slip, its tire forces, the moment.

Between the integration stage (the contact-patch moment) and the output
stage, once a tick (docs/model.md, "Road feel at every speed"):

1. The slip.  The transient slip s = tan(alpha') of the steered wheel
   (eq S4 of model/slip.py) comes from one of two sources:
   * odometry: the wheel centre's velocity from the vehicle's measured
     longitudinal and lateral speed and yaw rate at the centre of mass and
     the held steer angle (eqs S1-S2), then the exact step of eq S4;
   * model: the single-track vehicle (model/vehicle.py) driven by the
     held steer angle and the wheel speed, in the sub-steps of the
     contact-patch model; its front slip is the steered wheel's.
   vehicle.slip_source picks one, or auto: odometry while it is fresh,
   else the model.  The slip is one state across the sources: the model
   hands its front slip over to the odometry path, and taking over from
   odometry it starts from the measured motion and the current slip, so
   a change of source moves no force.
2. The forces.  The Magic Formula at tire.vertical_load and tire.pressure
   on the road of tire.friction_coefficient (tire_files.road_tires: LMUY
   x road mu / tire.file_friction_coefficient, the vehicle model's tires
   too; the contact patch's eq 8 takes the same mu), in the .tir file's
   ISO-W axes, which are the wheel's REP 103 axes (x along the wheel's
   heading, y left, z up), with the low-speed reduction of the
   offsets below VXLOW (model.low_speed_scale).  The steered axle carries
   the file's tire and its mirror image (MF-Tyre's TYRESIDE mirroring:
   F(alpha) -> -F(-alpha), M_z likewise), so the forces per tire are the
   pair's mean: the file's ply-steer and conicity offsets cancel across
   the axle and driving straight gives no pull (the shipped tire alone
   would give +0.8 to +1.6 N m at 20-120 km/h), and the vehicle model's
   axles are such pairs too (VehicleParameters.mirrored_pairs).  Rolling
   backwards (V_cx < 0) the tire is the same tire turned about z by 180
   deg, which rolls forwards: with the pair's odd forces F_y(alpha') is
   unchanged (it opposes the lateral sliding) and M_z = -M_z0(alpha'): the
   pneumatic trail lies behind the contact centre in the direction of
   travel, now ahead of it in the wheel's x.  (Reversing also mirrors the
   slip a steered wheel gets, so M_z still centres the wheel, and the
   mechanical trail's -trail F_y turns it further, as a reversed caster
   does.)  M_z is further scaled by the same low-speed factor: the trail
   builds up only while the tire rolls, so the moment passes through zero,
   not through a jump, when the wheel changes its rolling direction.
3. Combined friction.  combined_limit_scale of the side force (eq C1 of
   model/combined.py, mu = D_y / F_z of the tire at its load) is the share
   of M_f,lim left to the contact patch (SteeringMomentModel's
   set_limit_scale), applied by the loop after each tick.
4. The moment about the steering axis: contact-patch moment + M_z -
   mechanical trail x F_y (``moment``).  Steering left at speed gives
   F_y > 0 and M_z < 0: both centring terms are negative, as the contact
   patch's resistance is.
"""

import math
from typing import NamedTuple

from steer_feedback.feedback.tire_files import road_tires
from steer_feedback.model.combined import combined_limit_scale
from steer_feedback.model.mf_equations import low_speed_scale
from steer_feedback.model.slip import advance_transient_slip
from steer_feedback.model.vehicle import VehicleModel

# What a tick reports as its slip source (TickResult.slip_source).
REPORTED_SLIP_SOURCES = ('none', 'odometry', 'model')
# |steer angle| [rad] the slip is computed with: the vehicle model needs
# it below pi/2 (a road wheel past 86 deg is not steering).
STEER_ANGLE_LIMIT = 1.5


_GRID_SHARE = 0.01  # a load grid's spacing, a share of the static load


class VehicleTire:
    """
    A Magic Formula tire as VehicleModel calls it, at the stage's speed.

    At the static load (static_load [N]) its evaluator; at any other (the
    load transfer's), linear between evaluators on a grid of 1 % of the
    static load (the Magic Formula is smooth in F_z; the grid's error is
    below 1e-4 of the force, test/feedback/test_front_axle.py), because
    building an evaluator costs as much as several of its calls.
    """

    __slots__ = ('unloaded_radius', 'offset_scale', '_tire', '_vxlow',
                 '_load', '_evaluator', '_step', '_grid')

    def __init__(self, tire, static_load=None):
        self._tire = tire
        self._vxlow = tire.vxlow
        self.unloaded_radius = tire.unloaded_radius
        self.offset_scale = 1.0  # low_speed_scale at the wheel speed
        self._load = self._evaluator = self._step = None
        self._grid = {}
        if static_load:
            self._load = static_load
            self._evaluator = tire.at_load(float(static_load))
            self._step = _GRID_SHARE * static_load

    def roll_at(self, speed):
        """Take the wheel speed [m/s]; return whether the forces change."""
        scale = low_speed_scale(speed, self._vxlow)
        changed = scale != self.offset_scale
        self.offset_scale = scale
        return changed

    def side_slip(self, slip_angle, vertical_load):
        if vertical_load != self._load:
            if self._step is not None:
                return self._on_grid(slip_angle, vertical_load)
            self._evaluator = self._tire.at_load(float(vertical_load))
            self._load = vertical_load
        return self._evaluator.forces(slip_angle, self.offset_scale)

    def _on_grid(self, slip_angle, vertical_load):
        """(F_y, M_z) between the grid's evaluators at a load [N] >= 0."""
        position = vertical_load / self._step
        index = int(position)
        weight = position - index
        grid, scale = self._grid, self.offset_scale
        low = grid.get(index)
        if low is None:
            low = grid[index] = self._tire.at_load(index * self._step)
        force, moment = low.forces(slip_angle, scale)
        if weight:
            high = grid.get(index + 1)
            if high is None:
                high = grid[index + 1] = self._tire.at_load(
                    (index + 1) * self._step)
            force_up, moment_up = high.forces(slip_angle, scale)
            force += weight * (force_up - force)
            moment += weight * (moment_up - moment)
        return force, moment

    def cornering_stiffness(self, vertical_load):
        return self._tire.cornering_stiffness(vertical_load)

    def relaxation_length(self, vertical_load):
        return self._tire.relaxation_length(vertical_load)


class VehicleSettings(NamedTuple):
    """What a stage takes from new settings for its slip and vehicle."""

    vehicle: VehicleModel  # the one given, reconfigured, or a new one
    tires: tuple  # its (front, rear) VehicleTire
    relaxation_length: float  # m, of the steered tires' slip
    slip_limit: float  # tan of config.vehicle.slip_angle_limit


def configure_vehicle(vehicle, config, tire):
    """
    Return the VehicleSettings of a stage for config (FeedbackConfig).

    vehicle: the stage's VehicleModel, reconfigured in place so that its
    state carries over, or None for a new one.  tire: the contact-patch
    TireParameters, whose road (friction_coefficient) the vehicle's tires
    roll on (road_tires).  The relaxation length is
    config.relaxation_length, else the front tire's at the tire's load
    and pressure, else its unloaded radius.
    """
    load, pressure = tire.vertical_load, tire.pressure
    front, rear = road_tires(config, tire.friction_coefficient)
    tires = (VehicleTire(front, 0.5 * config.vehicle.front_axle_load),
             VehicleTire(rear, 0.5 * config.vehicle.rear_axle_load))
    if vehicle is None:
        vehicle = VehicleModel(*tires, config.vehicle)
    else:
        vehicle.configure(*tires, config.vehicle)
    sigma = (config.relaxation_length
             or front.relaxation_length(load, pressure)
             or front.unloaded_radius)
    return VehicleSettings(
        vehicle=vehicle, tires=tires, relaxation_length=float(sigma),
        slip_limit=math.tan(config.vehicle.slip_angle_limit))


def step_vehicle(vehicle, tires, *, steer_angle, speed, dt, substeps):
    """
    Step the single-track model of a stage.

    A step past the float range keeps the state.

    Parameters
    ----------
    vehicle : model.VehicleModel
        The model, stepped in place.
    tires : tuple of VehicleTire
        Its (front, rear) tires, told the wheel speed first (their
        low-speed scale: the model's forces are re-evaluated when it
        changes).
    steer_angle : float
        The front wheels' steer angle held [rad].
    speed : float
        The wheel speed held [m/s].
    dt : float
        The interval [s].
    substeps : int
        Equal steps to take.

    Returns
    -------
    bool
        False if the model refused the step (the state is kept).

    """
    front, rear = tires
    if front.roll_at(speed) | rear.roll_at(speed):
        vehicle.set_state(vehicle.state)  # its forces at the speed
    try:
        vehicle.step(steer_angle, speed, dt, substeps, report=False)
    except ValueError:
        return False
    return True


def taken_over_state(motion, front_slip, rear_axle_distance):
    """
    Return the vehicle model state that continues a measured motion.

    motion: (u, v, r) at the centre of mass; the front slip as it is, the
    rear at eq S4's equilibrium for that motion.
    """
    longitudinal, lateral, yaw_rate = motion
    rear = lateral - rear_axle_distance * yaw_rate
    rear = rear / abs(longitudinal) if longitudinal else 0.0
    return lateral, yaw_rate, front_slip, rear


class RoadWheel:
    """
    The at-speed stage's state: the slip, the vehicle model, the forces.

    ``advance`` integrates one tick; ``moment(contact_patch_moment)`` is
    the moment about the steering axis; ``lateral_force`` [N],
    ``aligning_moment`` [N m], ``slip_angle`` [rad, ISO-W: positive when
    the wheel moves to its left], ``source`` and ``limit_scale`` report
    the last tick.  ``failed_steps`` counts vehicle steps refused (the
    state was kept).
    """

    def __init__(self, config, tire):
        self._slip = self._along = 0.0
        self._motion = (0.0, 0.0, 0.0)  # odometry (u, v, r) last used
        self._vehicle = None
        self.source = 'none'
        self.failed_steps = 0
        self.configure(config, tire)

    def configure(self, config, tire):
        """
        Take new settings or contact-patch tire (load, pressure).

        The slip and the vehicle's motion carry over.
        """
        front = road_tires(config, tire.friction_coefficient)[0]
        load, pressure = tire.vertical_load, tire.pressure
        evaluator = front.at_load(load, pressure)
        settings = configure_vehicle(self._vehicle, config, tire)
        self._vehicle, self._vehicle_tires = settings.vehicle, settings.tires
        self._evaluator, self._load = evaluator, load
        self._friction = evaluator.friction_coefficient
        self._vxlow = evaluator.vxlow
        self.relaxation_length = settings.relaxation_length
        self._slip_limit = settings.slip_limit
        self._slip = max(-self._slip_limit, min(self._slip_limit, self._slip))
        self._a = config.front_axle_distance
        self._b = config.rear_axle_distance
        self._combined = config.combined_friction
        self._evaluate(self._along)

    @property
    def vehicle(self) -> VehicleModel:
        """Return the single-track model (its state, outputs)."""
        return self._vehicle

    @property
    def slip(self) -> float:
        """Transient slip s = tan(alpha') of the steered wheel [-]."""
        return self._slip

    def reset(self):
        """Return to rest: no slip, the vehicle still, straight ahead."""
        self._slip = 0.0
        self._motion = (0.0, 0.0, 0.0)
        self._vehicle.reset()
        self.source = 'none'
        self._evaluate(0.0)

    def advance(self, dt, steer_angle, speed, odometry, substeps):
        """
        Integrate the slip over dt [s] and evaluate the forces at the end.

        steer_angle [rad] and speed (the wheel speed) [m/s] are held;
        odometry: (longitudinal speed, lateral speed, yaw rate) [m/s, m/s,
        rad/s] to take the slip from, or None for the vehicle model, which
        takes `substeps` equal steps.
        """
        if steer_angle > STEER_ANGLE_LIMIT:
            steer_angle = STEER_ANGLE_LIMIT
        elif steer_angle < -STEER_ANGLE_LIMIT:
            steer_angle = -STEER_ANGLE_LIMIT
        cos_steer, sin_steer = math.cos(steer_angle), math.sin(steer_angle)
        a = self._a
        if odometry is not None:
            # eqs S1-S2 at the front axle, then the exact step of eq S4
            longitudinal, lateral, yaw_rate = self._motion = odometry
            leftward = lateral + yaw_rate * a
            along = longitudinal * cos_steer + leftward * sin_steer
            across = leftward * cos_steer - longitudinal * sin_steer
            self._slip = advance_transient_slip(
                self._slip, along, across, dt,
                relaxation_length=self.relaxation_length,
                slip_limit=self._slip_limit)
            self.source = 'odometry'
        else:
            vehicle = self._vehicle
            if self.source == 'odometry':  # from the last odometry
                vehicle.set_state(taken_over_state(self._motion, self._slip,
                                                   self._b))
            if not step_vehicle(vehicle, self._vehicle_tires,
                                steer_angle=steer_angle, speed=speed, dt=dt,
                                substeps=substeps):
                self.failed_steps += 1
            lateral, yaw_rate, self._slip, _ = vehicle.state
            along = speed * cos_steer + (lateral + a * yaw_rate) * sin_steer
            self.source = 'model'
        self._evaluate(along)

    def _evaluate(self, along):
        """F_y, M_z and the limit scale at the slip, rolling at along."""
        self._along = along
        slip_angle = math.atan(self._slip)
        scale = low_speed_scale(along, self._vxlow)
        evaluator = self._evaluator
        force, moment = evaluator.forces(slip_angle, scale)
        mirror_force, mirror_moment = evaluator.forces(-slip_angle, scale)
        force = 0.5 * (force - mirror_force)  # the pair's mean: odd
        moment = 0.5 * (moment - mirror_moment) * scale
        if along < 0.0:  # turned about z, the tire rolls forwards
            moment = -moment  # (and F_y(-alpha) = -F_y(alpha))
        self.slip_angle = slip_angle
        self.lateral_force = force
        self.aligning_moment = moment
        self.limit_scale = (combined_limit_scale(force, self._load,
                                                 self._friction)
                            if self._combined else 1.0)

    def moment(self, contact_patch_moment, mechanical_trail):
        """M about the steering axis [N m]: M_cp + M_z - trail F_y."""
        return (contact_patch_moment + self.aligning_moment
                - mechanical_trail * self.lateral_force)
