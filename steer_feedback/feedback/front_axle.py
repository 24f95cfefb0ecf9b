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
The steered-axle stage: two front tires, their steering axes, the hands.

With config.steering_system (the default) this stage takes the place of
road_wheel.RoadWheel; the loop integrates one contact-patch model per
front tire (model.jagt) at that wheel's own steer rate, and once a tick
this stage does, in order (docs/steering_system.md):

1. The road wheels.  The mean road-wheel angle (the steer input) gives
   the left and right angles and the Ackermann levers
   (model.axle.road_wheel_angles, ackermann_levers); the loop drives each
   contact patch at lever x the mean steer rate.
2. The motion.  The vehicle's velocity (u, v, r) at the centre of mass:
   measured (odometry or twist, vehicle.slip_source as in RoadWheel) or
   from the single-track model on the mean angle and the wheel speed.
3. The loads.  The vehicle's (VehicleParameters.wheel_loads): the
   static half of its front axle load each, plus the steady lateral load
   transfer of a_y = u r, the same loads the single-track model's tires
   carry (one set of loads for the motion and the steering).
4. Each tire's slip.  The velocity of its own wheel centre, at x = a and
   y = +-track/2 (eqs S1-S2 of model/slip.py, with r x the lever arm),
   along and across its own road-wheel angle, and the exact step of the
   transient slip (eq S4) over the relaxation length.
5. Each tire's forces.  The left tire is the .tir file's on the road of
   tire.friction_coefficient (tire_files.road_tires), the right its
   mirror image (MF-Tyre's TYRESIDE: F(alpha) -> -F(-alpha), M_z
   likewise), each at its own load: between evaluators on a 1 % grid of
   the static load, linearly (the Magic Formula is smooth in F_z; the
   grid's error is below 1e-4 of the force, see the tests), with the
   low-speed reduction below VXLOW.  Rolling backwards only the odd part
   of the forces is kept and M_z changes sign (RoadWheel's reasoning per
   tire; the file's offsets are not fitted for reversing).
6. Combined friction and the load.  Each contact patch's M_f,lim is
   scaled by the side force's share of the friction ellipse
   (combined_limit_scale) and by M_f,lim(F_z) / M_f,lim(static F_z) of
   eq 8, capped at 1: a wheel that unloads slides sooner; one that is
   loaded beyond its static load keeps its static limit (known
   difference: the contact patch is sized once, at the static load).
7. The steering axes and the hands.  model.axle.steering_axis_moment per
   tire (aligning, contact patch, trail, gravity centring), then
   SteeringSystem.hand_wheel_torque with the hand wheel's motion: the
   device's, where it reports it, else the road wheels' through the
   ratio.
"""

from dataclasses import replace
import math
from typing import NamedTuple

from steer_feedback.feedback.road_wheel import (configure_vehicle,
                                                STEER_ANGLE_LIMIT,
                                                step_vehicle,
                                                taken_over_state)
from steer_feedback.feedback.tire_files import road_tires
from steer_feedback.model import SteeringSystem, VehicleModel
from steer_feedback.model.axle import axle_kinematics, steering_axis_moment
from steer_feedback.model.combined import combined_limit_scale
from steer_feedback.model.contact_patch import friction_moment_limit
from steer_feedback.model.mf_equations import low_speed_scale
from steer_feedback.model.slip import advance_transient_slip

LEFT, RIGHT = 0, 1
_GRID_SHARE = 0.01  # the load grid's spacing, a share of the static load
_LIMIT_POINTS = 40  # M_f,lim(F_z) table from 0 to the static load


class TireReport(NamedTuple):
    """
    One front tire after a tick, as its wrench and the logs show it.

    Attributes
    ----------
    side_force : float
        F_y [N], y left of the wheel (ISO-W).
    aligning_moment : float
        The Magic Formula M_z [N m], z up.
    contact_patch_moment : float
        The contact patch's twist moment [N m], z up.
    steering_axis_moment : float
        The moment about the tire's steering axis [N m].
    vertical_load : float
        F_z [N].
    road_wheel_angle : float
        The wheel's steer angle [rad], positive left.
    slip_angle : float
        The transient slip angle [rad], ISO-W.

    """

    side_force: float
    aligning_moment: float
    contact_patch_moment: float
    steering_axis_moment: float
    vertical_load: float
    road_wheel_angle: float
    slip_angle: float


class _LoadGrid:
    """A Magic Formula tire at any load, between evaluators on a grid."""

    __slots__ = ('_tire', '_pressure', '_step', '_evaluators')

    def __init__(self, tire, pressure, static_load):
        self._tire, self._pressure = tire, pressure
        self._step = _GRID_SHARE * static_load
        self._evaluators = {}

    def _at(self, index):
        evaluator = self._evaluators.get(index)
        if evaluator is None:
            evaluator = self._tire.at_load(index * self._step,
                                           self._pressure)
            self._evaluators[index] = evaluator
        return evaluator

    def __call__(self, slip_angle, load, offset_scale):
        """(F_y, M_z) at slip_angle [rad] and load [N] >= 0."""
        position = load / self._step
        index = int(position)
        weight = position - index
        force, moment = self._at(index).forces(slip_angle, offset_scale)
        if weight:
            force_up, moment_up = self._at(index + 1).forces(slip_angle,
                                                             offset_scale)
            force += weight * (force_up - force)
            moment += weight * (moment_up - moment)
        return force, moment


class _LimitByLoad:
    """M_f,lim(F_z) / M_f,lim(static load) of eq 8, at most 1."""

    __slots__ = ('_step', '_shares')

    def __init__(self, tire):
        static = tire.vertical_load
        reference = friction_moment_limit(tire)
        self._step = static / _LIMIT_POINTS
        self._shares = [0.0] + [
            friction_moment_limit(replace(
                tire, vertical_load=k * self._step)) / reference
            for k in range(1, _LIMIT_POINTS)] + [1.0, 1.0]

    def __call__(self, load):
        position = load / self._step
        index = int(position)
        if index >= _LIMIT_POINTS:
            return 1.0
        shares = self._shares
        low = shares[index]
        return low + (position - index) * (shares[index + 1] - low)


_LIMITS = {}  # TireParameters at mu 1 -> _LimitByLoad, the latest few


def limit_by_load(tire):
    """
    Return M_f,lim(F_z) / M_f,lim(static load) of a tire, kept per tire.

    Eq 8 is linear in mu, so the share does not depend on the road: one
    table serves every friction_coefficient of a tire (a mu ramp costs no
    new table).

    Parameters
    ----------
    tire : model.TireParameters
        The contact-patch tire (static load [N]).

    Returns
    -------
    callable
        The share at a load [N]; computed once per tire (about 4 ms), so
        that the node computes it off the ticks before a change.

    """
    key = replace(tire, friction_coefficient=1.0)
    found = _LIMITS.get(key)
    if found is None:
        if len(_LIMITS) >= 8:
            _LIMITS.clear()
        found = _LIMITS[key] = _LimitByLoad(tire)
    return found


class FrontAxle:
    """
    The steered axle's state: the two slips, the vehicle model, the forces.

    ``levers(mean angle)`` gives each wheel's share of the mean steer
    rate; ``advance`` integrates one tick; ``hand_wheel_torque`` combines
    the contact-patch moments with the forces.  ``left`` and ``right``
    (TireReport), ``road_wheel_moment``, ``lateral_force``,
    ``limit_scales``, ``source`` and ``failed_steps`` report.
    """

    def __init__(self, config, tire):
        self._slips = [0.0, 0.0]
        self._along = [0.0, 0.0]
        self._motion = (0.0, 0.0, 0.0)
        self._mean_angle = 0.0
        self._vehicle = None
        self.source = 'none'
        self.failed_steps = 0
        self.limit_scales = (1.0, 1.0)
        self.system = SteeringSystem()
        self.configure(config, tire)

    def configure(self, config, tire):
        """Take new settings or contact-patch tire; the state carries over."""
        front = road_tires(config, tire.friction_coefficient)[0]
        load, pressure = tire.vertical_load, tire.pressure
        self._geometry = replace(
            config.axle_geometry,
            static_front_axle_load=config.vehicle.front_axle_load)
        self._wheel_loads = config.vehicle.wheel_loads
        self.system.set_parameters(config.steering)
        self.system.set_geometry(self._geometry)
        self._forces = _LoadGrid(front, pressure, load)
        self._limit_by_load = limit_by_load(tire)
        evaluator = front.at_load(load, pressure)
        self._friction = evaluator.friction_coefficient
        self._vxlow = evaluator.vxlow
        settings = configure_vehicle(self._vehicle, config, tire)
        self._vehicle, self._vehicle_tires = settings.vehicle, settings.tires
        self.relaxation_length = settings.relaxation_length
        self._slip_limit = settings.slip_limit
        self._slips = [max(-self._slip_limit, min(self._slip_limit, s))
                       for s in self._slips]
        self._a = config.front_axle_distance
        self._b = config.rear_axle_distance
        self._half_track = 0.5 * config.track_width
        self._aligning = config.aligning
        self._combined = config.combined_friction
        self._evaluate(self._mean_angle)

    @property
    def vehicle(self) -> VehicleModel:
        """Return the single-track model (its state, outputs)."""
        return self._vehicle

    @property
    def geometry(self):
        """Return the AxleGeometry in use (its static load the vehicle's)."""
        return self._geometry

    def reset(self):
        """Return to rest: no slip, the vehicle still, straight ahead."""
        self._slips = [0.0, 0.0]
        self._motion = (0.0, 0.0, 0.0)
        self._vehicle.reset()
        self.source = 'none'
        self._along = [0.0, 0.0]
        self._evaluate(self._mean_angle)

    def levers(self, mean_angle):
        """Each wheel's steer rate per mean steer rate, (left, right)."""
        if mean_angle == self._mean_angle:
            return self._levers
        return axle_kinematics(_limited(mean_angle), self._geometry)[1]

    def advance(self, dt, mean_angle, speed, motion, substeps):
        """
        Integrate the slips over dt [s] and evaluate the forces at the end.

        mean_angle [rad] and speed (the wheel speed) [m/s] are held;
        motion: measured (longitudinal, lateral speed, yaw rate) [m/s,
        m/s, rad/s] at the centre of mass, or None for the vehicle model,
        which takes `substeps` equal steps.
        """
        mean_angle = _limited(mean_angle)
        if motion is not None:
            self._motion = motion
            self.source = 'odometry'
        else:
            vehicle = self._vehicle
            if self.source == 'odometry':  # from the last measured motion
                vehicle.set_state(taken_over_state(
                    self._motion, 0.5 * (self._slips[LEFT]
                                         + self._slips[RIGHT]), self._b))
            if not step_vehicle(vehicle, self._vehicle_tires,
                                steer_angle=mean_angle, speed=speed, dt=dt,
                                substeps=substeps):
                self.failed_steps += 1
            lateral, yaw_rate = vehicle.state[0], vehicle.state[1]
            self._motion = (speed, lateral, yaw_rate)
            self.source = 'model'
        longitudinal, lateral, yaw_rate = self._motion
        angles, levers = axle_kinematics(mean_angle, self._geometry)
        leftward = lateral + yaw_rate * self._a  # eq S1 at the front axle
        for side, offset in ((LEFT, self._half_track),
                             (RIGHT, -self._half_track)):
            forward = longitudinal - yaw_rate * offset  # r x (a, y)
            cos_steer = math.cos(angles[side])
            sin_steer = math.sin(angles[side])
            along = forward * cos_steer + leftward * sin_steer  # eq S2
            across = leftward * cos_steer - forward * sin_steer
            self._along[side] = along
            self._slips[side] = advance_transient_slip(
                self._slips[side], along, across, dt,
                relaxation_length=self.relaxation_length,
                slip_limit=self._slip_limit)
        self._evaluate(mean_angle, angles, levers)

    def _evaluate(self, mean_angle, angles=None, levers=None):
        """Compute the loads, forces and limit scales at the slips."""
        self._mean_angle = mean_angle
        if angles is None:
            angles, levers = axle_kinematics(_limited(mean_angle),
                                             self._geometry)
        self._angles, self._levers = angles, levers
        longitudinal, _, yaw_rate = self._motion
        loads = self._wheel_loads(longitudinal * yaw_rate)[0]
        self._loads = loads
        forces = [(0.0, 0.0), (0.0, 0.0)]
        slip_angles = [math.atan(s) for s in self._slips]
        if self._aligning:
            grid, vxlow = self._forces, self._vxlow
            for side in (LEFT, RIGHT):
                along = self._along[side]
                scale = low_speed_scale(along, vxlow)
                slip_angle = slip_angles[side]
                # the right tire: the file's mirrored (TYRESIDE)
                mirror = 1.0 if side == LEFT else -1.0
                if along >= 0.0:
                    force, moment = grid(mirror * slip_angle, loads[side],
                                         scale)
                    force, moment = mirror * force, mirror * moment
                else:  # the odd part; M_z turns with the rolling direction
                    force, moment = grid(slip_angle, loads[side], scale)
                    back_force, back_moment = grid(-slip_angle, loads[side],
                                                   scale)
                    force = 0.5 * (force - back_force)
                    moment = -0.5 * (moment - back_moment)
                forces[side] = (force, moment * scale)
        self._side_forces = forces
        self._slip_angles = slip_angles
        limits = []
        for side in (LEFT, RIGHT):
            share = self._limit_by_load(loads[side])
            if share > 0.0 and self._combined and self._aligning:
                share *= combined_limit_scale(forces[side][0], loads[side],
                                              self._friction)
            limits.append(share)
        self.limit_scales = tuple(limits)

    def hand_wheel_torque(self, contact_patch_moments, hand_wheel_angle,
                          hand_wheel_rate, speed, through_ratio=False):
        """
        Return the HandWheelTorque of the tick and fill the reports.

        contact_patch_moments: (left, right) twist moments [N m];
        hand_wheel_angle [rad] and hand_wheel_rate [rad/s] of the hand
        wheel; speed [m/s] for the assist map.  through_ratio: the hand
        wheel's angle is the road wheels' through the ratio, so the levers
        at the mean road-wheel angle are the ones already computed.
        """
        geometry, angles, loads = self._geometry, self._angles, self._loads
        moments, reports = [], []
        for side, name in ((LEFT, 'left'), (RIGHT, 'right')):
            force, aligning = self._side_forces[side]
            patch = contact_patch_moments[side]
            moment = steering_axis_moment(
                name, angles[side], side_force=force, aligning_moment=aligning,
                contact_patch_moment=patch, vertical_load=loads[side],
                geometry=geometry)
            moments.append(moment)
            reports.append(TireReport(
                side_force=force, aligning_moment=aligning,
                contact_patch_moment=patch,
                steering_axis_moment=moment.total, vertical_load=loads[side],
                road_wheel_angle=angles[side],
                slip_angle=self._slip_angles[side]))
        self.left, self.right = reports
        lever_left, lever_right = self._levers
        self.road_wheel_moment = (lever_left * moments[LEFT].total
                                  + lever_right * moments[RIGHT].total)
        self.lateral_force = (self._side_forces[LEFT][0]
                              + self._side_forces[RIGHT][0])
        return self.system.hand_wheel_torque(
            moments[LEFT], moments[RIGHT], hand_wheel_angle,
            hand_wheel_rate, speed,
            levers=self._levers if through_ratio else None)


def _limited(angle):
    """Return the mean angle within the range of the axle's kinematics."""
    if angle > STEER_ANGLE_LIMIT:
        return STEER_ANGLE_LIMIT
    if angle < -STEER_ANGLE_LIMIT:
        return -STEER_ANGLE_LIMIT
    return angle
