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
From the two steering axes to the driver's hands: the hand-wheel torque.

Pure model: no ROS import, SI units at every public boundary.  A
hand-wheel angle and a hand-wheel torque are positive to the left
(counter-clockwise as the driver sees the wheel), like the road-wheel
angle (REP 103).  The torque is the one the system puts on the driver's
hands: away from the centre it resists the steer.

Sources
-------
[S]  docs/references.md: steering ratio (median 15.2 of the
     commaai/opendbc steerRatio values), 2.7-3.0 turns lock to lock
     (Toyota service manuals), column damping 0.02 N m s/rad (Parmar &
     Hung) and 0.1 N m s/rad (CarMaker), hand-wheel inertia 0.04 kg m^2
     (Parmar & Hung), lane-keeping torque scale 0.6-1.0 N m.
[BF] D. C. Barton, J. D. Fieldhouse, "Automotive Chassis Engineering",
     Springer, 2018, ch. 2: a steering gear of ratio n and efficiency eta
     needs M / (n eta) at the hand wheel to turn the wheels, and passes
     M eta / n back to it from the road.
[G]  T. D. Gillespie, "Fundamentals of Vehicle Dynamics", SAE, 1992: the
     steering ratio as hand-wheel angle over mean road-wheel angle.

What is modelled
----------------
* Ratio: road-wheel angle = hand-wheel angle / ratio, the ratio constant
  or piecewise linear in the hand-wheel angle (a table, used mirrored for
  negative angles unless it reaches below 0); both directions are exact
  closed forms, inverse to each other.
* The road side: the two steering-axis moments reach the mean road-wheel
  angle through the Ackermann levers (axle.ackermann_levers) and the hand
  wheel through d(road-wheel angle)/d(hand-wheel angle), which is
  1 / ratio for a constant ratio (the local ratio of a table, so that
  power balances), times the backward efficiency [BF]: what the road
  sends to the hand is reduced by it.
* Power assist (optional, off by default for a steer-by-wire feel): an
  assist torque A(T, V), odd in the hand-wheel torque T, non-decreasing,
  interpolated in a table of T and vehicle speed V.  The driver holds T
  and the assist adds A(T), so T + A(T) equals the road torque: solved
  exactly on the piecewise-linear table; the part reported as ``assist``
  is T minus the road torque.
* At the hand wheel (the device's own motion when it has one, else the
  road-wheel motion through the ratio): Coulomb friction smoothed as
  -T_c tanh(rate / smoothing_rate), so it never switches sign in a step
  and is never more than T_c; viscous damping -c rate; soft end stops
  beyond the hand-wheel angle limit, -k overshoot - c_s rate, which only
  ever push back toward the centre.

Known differences
-----------------
* One efficiency for both directions, applied to what the road sends
  back; a driver driving the gear against the road (forward efficiency)
  is not told apart.  The gear's losses are otherwise in the friction.
* The hand wheel's inertia is not modelled: the force-feedback device has
  its own, and its motion comes as angle and rate.
* Friction, damping and end stops act after the assist (at the hand
  wheel); the assist acts on the road torque only.

Validated (test/model/test_steering_system.py)
----------------------------------------------
Ratio and efficiency by hand; exact inverses for constant and tabulated
ratios; local ratio against finite differences; assist solution against
the defining equation; friction, damping and end-stop signs, sizes and
smoothness at rest; each bad table refused with one ValueError; the total
resisting the steer at speed and at standstill.
"""

from bisect import bisect_right
from dataclasses import dataclass, field, fields
import math
from typing import NamedTuple, Optional, Tuple, Union

from steer_feedback.model.axle import (ackermann_levers, AxleGeometry,
                                       road_wheel_angles,
                                       steering_axis_moment,
                                       SteeringAxisMoment, wheel_loads)
from steer_feedback.model.quantities import is_finite_number

_TURN = 2.0 * math.pi


def _as_float_tuple(name, values):
    try:
        values = tuple(values)
    except TypeError:
        raise ValueError(f'{name} must be a sequence of numbers, got '
                         f'{values!r}') from None
    for value in values:
        if not is_finite_number(value):
            raise ValueError(f'{name} must hold finite numbers, got '
                             f'{value!r} in {values!r}')
    return tuple(float(value) for value in values)


def _strictly_increasing(name, values):
    for before, after in zip(values, values[1:]):
        if not after > before:
            raise ValueError(f'{name} must be strictly increasing, got '
                             f'{before!r} then {after!r}')


@dataclass(frozen=True)
class AssistMap:
    """
    Power-assist torque against hand-wheel torque and vehicle speed.

    hand_wheel_torques: the torque the driver holds [N m], from 0,
        strictly increasing; negative torques use the map mirrored, so the
        assist is odd by construction.
    vehicle_speeds: [m/s], >= 0 and strictly increasing; |V| between two
        rows interpolates linearly, beyond the ends holds the end row.
    assist_torques: one row per speed, one assist torque [N m] per
        hand-wheel torque: 0 at zero torque, non-decreasing in torque.
        Beyond the last torque the last assist is held (a saturated
        motor).

    Example: ``AssistMap((0, 1, 3), (0, 30), ((0, 2, 12), (0, 0.5, 3)))``.
    """

    hand_wheel_torques: tuple
    vehicle_speeds: tuple
    assist_torques: tuple

    def __post_init__(self):
        torques = _as_float_tuple('hand_wheel_torques',
                                  self.hand_wheel_torques)
        speeds = _as_float_tuple('vehicle_speeds', self.vehicle_speeds)
        if len(torques) < 2 or torques[0] != 0.0:
            raise ValueError('hand_wheel_torques must start at 0 and hold at'
                             f' least two torques, got {torques!r}')
        _strictly_increasing('hand_wheel_torques', torques)
        if not speeds or speeds[0] < 0.0:
            raise ValueError('vehicle_speeds must hold at least one speed, '
                             f'all >= 0, got {speeds!r}')
        _strictly_increasing('vehicle_speeds', speeds)
        try:
            rows = tuple(self.assist_torques)
        except TypeError:
            rows = None
        if rows is None or len(rows) != len(speeds):
            raise ValueError(
                f'assist_torques must hold one row per vehicle speed '
                f'({len(speeds)}), got {self.assist_torques!r}')
        checked = []
        for j, row in enumerate(rows):
            row = _as_float_tuple(f'assist_torques[{j}]', row)
            if len(row) != len(torques):
                raise ValueError(
                    f'assist_torques[{j}] must hold one assist per '
                    f'hand-wheel torque ({len(torques)}), got {row!r}')
            if row[0] != 0.0:
                raise ValueError(
                    f'assist_torques[{j}][0] must be 0: the map is odd, no '
                    f'torque gets no assist, got {row[0]!r}')
            for i, (before, after) in enumerate(zip(row, row[1:])):
                if after < before:
                    raise ValueError(
                        f'assist_torques[{j}] must not decrease with '
                        f'torque, got {before!r} then {after!r} at '
                        f'hand-wheel torques {torques[i]!r}, '
                        f'{torques[i + 1]!r}')
            checked.append(row)
        object.__setattr__(self, 'hand_wheel_torques', torques)
        object.__setattr__(self, 'vehicle_speeds', speeds)
        object.__setattr__(self, 'assist_torques', tuple(checked))

    def _row(self, vehicle_speed):
        """Interpolate the assist row at |V| (over hand_wheel_torques)."""
        speeds, rows = self.vehicle_speeds, self.assist_torques
        speed = abs(vehicle_speed)
        if speed <= speeds[0]:
            return rows[0]
        if speed >= speeds[-1]:
            return rows[-1]
        j = bisect_right(speeds, speed) - 1
        w = (speed - speeds[j]) / (speeds[j + 1] - speeds[j])
        return tuple(a + w * (b - a) for a, b in zip(rows[j], rows[j + 1]))

    def assist(self, hand_wheel_torque: float, vehicle_speed: float) -> float:
        """A(T, V) [N m]: odd in T, the same sign as T."""
        row, torques = self._row(vehicle_speed), self.hand_wheel_torques
        x = abs(hand_wheel_torque)
        if x >= torques[-1]:
            value = row[-1]
        else:
            i = bisect_right(torques, x) - 1
            value = row[i] + (row[i + 1] - row[i]) * (
                (x - torques[i]) / (torques[i + 1] - torques[i]))
        return math.copysign(value, hand_wheel_torque)

    def held_torque(self, road_torque: float, vehicle_speed: float) -> float:
        """
        Solve T + A(T) = road_torque for T, the torque the driver holds.

        T + A(T) is piecewise linear and strictly increasing (slope >= 1),
        so the root is unique and found exactly on its segment.
        """
        row, torques = self._row(vehicle_speed), self.hand_wheel_torques
        x = abs(road_torque)
        for i in range(len(torques) - 1):
            if x < torques[i + 1] + row[i + 1]:
                slope = (row[i + 1] - row[i]) / (torques[i + 1] - torques[i])
                held = (x - row[i] + slope * torques[i]) / (1.0 + slope)
                break
        else:
            held = x - row[-1]  # saturated: the last assist is held
        return math.copysign(held, road_torque)


@dataclass(frozen=True)
class SteeringSystemParameters:
    """
    Steering gear and hand-wheel feel, SI units; sources in [S].

    Attributes
    ----------
    steering_ratio: hand-wheel angle / mean road-wheel angle [-]: a number
        (15.2, the median of commaai/opendbc [S]) or a table of
        (hand_wheel_angle [rad], ratio) pairs, hand-wheel angles strictly
        increasing, linear in between and held beyond the ends; a table
        starting at >= 0 is used mirrored for negative angles, one that
        starts below 0 is used as given.  The road-wheel angle must grow
        with the hand-wheel angle: ratio - angle d(ratio)/d(angle) > 0.
    efficiency: backward efficiency of the gear (0, 1] [-]: the road's
        torque at the hand wheel is multiplied by it [BF].  1.0: assumed
        lossless, the gear's losses being in the friction.
    assist_map: an AssistMap, or None for no power assist (the default:
        a steer-by-wire feel).
    friction_torque: Coulomb friction at the hand wheel T_c [N m].
        0.5 N m: assumed, below the 0.6-1.0 N m that lane-keeping systems
        take as a driver's intervention [S].
    friction_smoothing_rate: hand-wheel rate [rad/s] at which the friction
        reaches tanh(1) = 76 % of T_c.  0.05 rad/s (2.9 deg/s): assumed,
        slower than deliberate steering.
    damping: viscous damping at the hand wheel [N m s/rad].  0.05: within
        [S]'s 0.02 (Parmar & Hung) to 0.1 (CarMaker).
    hand_wheel_angle_limit: the end-stop angle, either way [rad].
        1.4 turns (8.80 rad): 2.8 turns lock to lock, within [S]'s
        2.7-3.0; a road-wheel lock of 33.2 deg at the default ratio.
    end_stop_stiffness: beyond the limit [N m/rad].  50: assumed, 5 N m
        at 0.1 rad (5.7 deg) past the stop.
    end_stop_damping: beyond the limit only [N m s/rad].  2.8: critical
        damping 2 sqrt(k J) of the stiffness with [S]'s hand-wheel inertia
        J = 0.04 kg m^2.

    """

    steering_ratio: Union[float, Tuple[Tuple[float, float], ...]] = 15.2
    efficiency: float = 1.0
    assist_map: Optional[AssistMap] = None
    friction_torque: float = 0.5
    friction_smoothing_rate: float = 0.05
    damping: float = 0.05
    hand_wheel_angle_limit: float = 1.4 * _TURN
    end_stop_stiffness: float = 50.0
    end_stop_damping: float = 2.8
    # The ratio as segments, filled in __post_init__.
    _ratio_curve: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, '_ratio_curve',
                           _ratio_curve(self.steering_ratio))
        if not is_finite_number(self.steering_ratio):
            object.__setattr__(self, 'steering_ratio',
                               self._ratio_curve[-1])
        if not (is_finite_number(self.efficiency)
                and 0.0 < self.efficiency <= 1.0):
            raise ValueError(f'efficiency must be within (0, 1], got '
                             f'{self.efficiency!r}')
        if self.assist_map is not None and not isinstance(self.assist_map,
                                                          AssistMap):
            raise ValueError(f'assist_map must be an AssistMap or None, got'
                             f' {self.assist_map!r}')
        for name in ('friction_torque', 'damping', 'end_stop_stiffness',
                     'end_stop_damping'):
            value = getattr(self, name)
            if not (is_finite_number(value) and value >= 0.0):
                raise ValueError(f'{name} must be finite and >= 0, got '
                                 f'{value!r}')
        for name in ('friction_smoothing_rate', 'hand_wheel_angle_limit'):
            value = getattr(self, name)
            if not (is_finite_number(value) and value > 0.0):
                raise ValueError(f'{name} must be finite and positive, got '
                                 f'{value!r}')
        for item in fields(self):  # numpy's scalars, ints: floats
            if item.init and is_finite_number(getattr(self, item.name)):
                object.__setattr__(self, item.name,  # not a table or map
                                   float(getattr(self, item.name)))


def _ratio_curve(steering_ratio):
    """
    (mirrored, angles, ratios, slopes, offsets, road_angles, pairs).

    On the segment from angles[i], ratio r = ratios[i] + slopes[i] (theta
    - angles[i]) and road angle delta = theta / r; offsets[i] = ratios[i]
    - slopes[i] angles[i] = r - theta dr/dtheta is constant on it, so
    d(delta)/d(theta) = offset / r^2 and theta = delta offset / (1 - delta
    slope).  Beyond the ends the end ratio is held (slope 0).
    """
    if is_finite_number(steering_ratio):
        if steering_ratio <= 0.0:
            raise ValueError(f'steering_ratio must be positive, got '
                             f'{steering_ratio!r}')
        pairs = ((0.0, float(steering_ratio)),)
    else:
        try:
            pairs = tuple(tuple(pair) for pair in steering_ratio)
        except TypeError:
            pairs = ()
        if not pairs or any(len(pair) != 2 for pair in pairs):
            raise ValueError(
                'steering_ratio must be a number or a non-empty table of '
                f'(hand_wheel_angle, ratio) pairs, got {steering_ratio!r}')
        for angle, ratio in pairs:
            if not (is_finite_number(angle) and is_finite_number(ratio)):
                raise ValueError(
                    'steering_ratio table must hold finite numbers, got '
                    f'({angle!r}, {ratio!r})')
            if ratio <= 0.0:
                raise ValueError(
                    'steering_ratio table ratios must be positive, got '
                    f'{ratio!r} at {angle!r} rad')
        pairs = tuple((float(a), float(r)) for a, r in pairs)
        _strictly_increasing('steering_ratio table hand-wheel angles',
                             [a for a, _ in pairs])
    angles = tuple(a for a, _ in pairs)
    ratios = tuple(r for _, r in pairs)
    slopes = tuple((r1 - r0) / (a1 - a0) for (a0, r0), (a1, r1)
                   in zip(pairs, pairs[1:])) + (0.0,)
    offsets = tuple(r - s * a for a, r, s in zip(angles, ratios, slopes))
    for i, offset in enumerate(offsets[:-1]):
        if not offset > 0.0:
            raise ValueError(
                'steering_ratio table: the road-wheel angle would not grow '
                f'with the hand-wheel angle between {angles[i]!r} and '
                f'{angles[i + 1]!r} rad (ratio - angle d(ratio)/d(angle) = '
                f'{offset!r} must be > 0)')
    road_angles = tuple(a / r for a, r in pairs)
    return (angles[0] >= 0.0, angles, ratios, slopes, offsets, road_angles,
            pairs)


def _ratio_segment(curve, theta):
    """(ratio, offset) at theta; before the first angle, the first ratio."""
    _, angles, ratios, slopes, offsets, _, _ = curve
    i = bisect_right(angles, theta) - 1
    if i < 0:
        return ratios[0], ratios[0]
    return ratios[i] + slopes[i] * (theta - angles[i]), offsets[i]


def road_wheel_angle(hand_wheel_angle: float,
                     parameters: SteeringSystemParameters) -> float:
    """Mean road-wheel angle [rad] = hand-wheel angle / ratio."""
    curve = parameters._ratio_curve
    if curve[0]:
        ratio, _ = _ratio_segment(curve, abs(hand_wheel_angle))
    else:
        ratio, _ = _ratio_segment(curve, hand_wheel_angle)
    return hand_wheel_angle / ratio


def hand_wheel_angle(road_wheel_angle: float,
                     parameters: SteeringSystemParameters) -> float:
    """Hand-wheel angle [rad] for a mean road-wheel angle: the inverse."""
    mirrored, angles, ratios, slopes, offsets, road_angles, _ = (
        parameters._ratio_curve)
    delta = abs(road_wheel_angle) if mirrored else road_wheel_angle
    i = bisect_right(road_angles, delta) - 1
    if i < 0:
        theta = delta * ratios[0]
    else:
        theta = delta * offsets[i] / (1.0 - delta * slopes[i])
    return math.copysign(theta, road_wheel_angle) if mirrored else theta


def angle_gain(hand_wheel_angle: float,
               parameters: SteeringSystemParameters) -> float:
    """
    d(road-wheel angle)/d(hand-wheel angle) [-]: 1 / the local ratio.

    1 / steering_ratio for a constant ratio.  A road moment M [N m] gives
    M times this at the hand wheel (before the efficiency), and a
    hand-wheel rate is the road-wheel rate divided by it.
    """
    curve = parameters._ratio_curve
    theta = abs(hand_wheel_angle) if curve[0] else hand_wheel_angle
    ratio, offset = _ratio_segment(curve, theta)
    return offset / (ratio * ratio)


def friction_torque(hand_wheel_rate: float,
                    parameters: SteeringSystemParameters) -> float:
    """Smoothed Coulomb friction -T_c tanh(rate / smoothing_rate) [N m]."""
    return -parameters.friction_torque * math.tanh(
        hand_wheel_rate / parameters.friction_smoothing_rate)


def end_stop_torque(hand_wheel_angle: float, hand_wheel_rate: float,
                    parameters: SteeringSystemParameters) -> float:
    """
    Soft end stop [N m]: zero within the limit, -k x - c rate beyond it.

    x is the overshoot past +-hand_wheel_angle_limit; the stop only ever
    pushes back toward the centre (when leaving it fast the damping would
    otherwise pull the wheel into the stop, and then the torque is 0).
    """
    limit = parameters.hand_wheel_angle_limit
    if hand_wheel_angle > limit:
        push = (parameters.end_stop_stiffness * (hand_wheel_angle - limit)
                + parameters.end_stop_damping * hand_wheel_rate)
        return -push if push > 0.0 else 0.0
    if hand_wheel_angle < -limit:
        push = (parameters.end_stop_stiffness * (-limit - hand_wheel_angle)
                - parameters.end_stop_damping * hand_wheel_rate)
        return push if push > 0.0 else 0.0
    return 0.0


class HandWheelTorque(NamedTuple):
    """Torque on the driver's hands [N m], positive to the left, by part."""

    total: float
    tires: float  # aligning + contact-patch moments, through the gear
    trail: float  # side forces on the mechanical trail, through the gear
    gravity_centring: float  # lifting the car, through the gear
    assist: float  # what the power assist takes off (0 without a map)
    friction: float
    damping: float
    end_stop: float


class TireForces(NamedTuple):
    """One front tire's forces for ``SteeringSystem.axle_torque``."""

    side_force: float = 0.0  # F_y [N], y left (ISO-W)
    aligning_moment: float = 0.0  # M_z [N m], z up
    contact_patch_moment: float = 0.0  # twist moment [N m], z up
    vertical_load: Optional[float] = None  # F_z [N]; None: from the axle


class AxleTorque(NamedTuple):
    """The hand-wheel torque and what it came from, for plots and logs."""

    hand_wheel: HandWheelTorque
    left: SteeringAxisMoment
    right: SteeringAxisMoment
    left_road_wheel_angle: float  # [rad]
    right_road_wheel_angle: float  # [rad]
    left_vertical_load: float  # [N]
    right_vertical_load: float  # [N]
    hand_wheel_angle: float  # [rad]
    hand_wheel_rate: float  # [rad/s]


def _road_parts(moment):
    if moment.__class__ is SteeringAxisMoment:
        return (moment.aligning + moment.contact_patch, moment.trail,
                moment.gravity_centring)
    if not is_finite_number(moment):
        raise ValueError('a steering-axis moment must be a finite number or'
                         f' a SteeringAxisMoment, got {moment!r}')
    return float(moment), 0.0, 0.0


class SteeringSystem:
    """
    The steering system: two steering-axis moments in, hand-wheel torque out.

    Holds the gear's parameters and the axle's geometry; stateless (the
    contact-patch twist lives in the tire models), so one object may serve
    any number of calls.  ``hand_wheel_torque`` takes the two moments;
    ``axle_torque`` takes the two tires' forces and does the axle too.
    """

    def __init__(self, parameters: SteeringSystemParameters = None,
                 geometry: AxleGeometry = None):
        self.set_parameters(parameters if parameters is not None
                            else SteeringSystemParameters())
        self.set_geometry(geometry if geometry is not None
                          else AxleGeometry())

    def set_parameters(self, parameters: SteeringSystemParameters):
        if not isinstance(parameters, SteeringSystemParameters):
            raise TypeError('parameters must be a SteeringSystemParameters')
        self._parameters = parameters

    def set_geometry(self, geometry: AxleGeometry):
        if not isinstance(geometry, AxleGeometry):
            raise TypeError('geometry must be an AxleGeometry')
        self._geometry = geometry

    @property
    def parameters(self) -> SteeringSystemParameters:
        return self._parameters

    @property
    def geometry(self) -> AxleGeometry:
        return self._geometry

    def road_wheel_angle(self, hand_wheel_angle: float) -> float:
        """Mean road-wheel angle [rad] for a hand-wheel angle [rad]."""
        return road_wheel_angle(hand_wheel_angle, self._parameters)

    def hand_wheel_angle(self, road_wheel_angle: float) -> float:
        """Hand-wheel angle [rad] for a mean road-wheel angle [rad]."""
        return hand_wheel_angle(road_wheel_angle, self._parameters)

    def angle_gain(self, hand_wheel_angle: float) -> float:
        """d(road-wheel angle)/d(hand-wheel angle) [-] there."""
        return angle_gain(hand_wheel_angle, self._parameters)

    def hand_wheel_torque(self, left_axis_moment, right_axis_moment,
                          hand_wheel_angle: float, hand_wheel_rate: float,
                          vehicle_speed: float,
                          levers: tuple = None) -> HandWheelTorque:
        """
        Hand-wheel torque [N m] with its parts.

        left_axis_moment, right_axis_moment: each tire's moment about its
        steering axis, a SteeringAxisMoment (its parts are kept apart) or
        a number [N m] (counted as ``tires``); hand_wheel_angle [rad] and
        hand_wheel_rate [rad/s] of the hand wheel; vehicle_speed [m/s]
        (the assist map's speed).  levers: the Ackermann levers at the
        mean road-wheel angle of hand_wheel_angle, for a caller that has
        them (a loop); None computes them.  Non-finite inputs raise
        ValueError.
        """
        if not math.isfinite(hand_wheel_angle + hand_wheel_rate
                             + vehicle_speed):
            raise ValueError(
                'hand_wheel_torque needs finite hand_wheel_angle, '
                f'hand_wheel_rate and vehicle_speed, got {hand_wheel_angle!r}'
                f', {hand_wheel_rate!r}, {vehicle_speed!r}')
        mean = road_wheel_angle(hand_wheel_angle, self._parameters)
        return self._torque(_road_parts(left_axis_moment),
                            _road_parts(right_axis_moment), mean,
                            hand_wheel_angle, hand_wheel_rate,
                            vehicle_speed, levers)

    def _torque(self, left, right, mean, theta, rate, speed, levers=None):
        p = self._parameters
        lever_left, lever_right = (ackermann_levers(mean, self._geometry)
                                   if levers is None else levers)
        gain = p.efficiency * angle_gain(theta, p)
        left_gain, right_gain = gain * lever_left, gain * lever_right
        tires = left_gain * left[0] + right_gain * right[0]
        trail = left_gain * left[1] + right_gain * right[1]
        gravity = left_gain * left[2] + right_gain * right[2]
        road = tires + trail + gravity
        assist = (0.0 if p.assist_map is None
                  else p.assist_map.held_torque(road, speed) - road)
        friction = friction_torque(rate, p)
        damping = -p.damping * rate
        end_stop = end_stop_torque(theta, rate, p)
        return HandWheelTorque(
            total=road + assist + friction + damping + end_stop,
            tires=tires, trail=trail, gravity_centring=gravity,
            assist=assist, friction=friction, damping=damping,
            end_stop=end_stop)

    def axle_torque(self, left: TireForces, right: TireForces,
                    mean_road_wheel_angle: float,
                    mean_road_wheel_rate: float, vehicle_speed: float,
                    lateral_acceleration: float = 0.0,
                    hand_wheel_angle: float = None,
                    hand_wheel_rate: float = None,
                    axle_load: float = None) -> AxleTorque:
        """
        Compute the whole axle: two tires' forces in, hand-wheel torque out.

        left, right: TireForces of the two front tires; a vertical_load
        of None takes the load from ``wheel_loads`` (axle_load, by default
        the geometry's static front axle load, and lateral_acceleration
        [m/s^2], positive to the left).  mean_road_wheel_angle [rad] and
        mean_road_wheel_rate [rad/s]: the mean of the two road wheels;
        vehicle_speed [m/s].  hand_wheel_angle and hand_wheel_rate: the
        hand wheel's own motion where a device reports it; None takes them
        from the road wheels through the ratio.
        """
        geometry, p = self._geometry, self._parameters
        for name, value in (('mean_road_wheel_rate', mean_road_wheel_rate),
                            ('vehicle_speed', vehicle_speed)):
            if not is_finite_number(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
        angle_left, angle_right = road_wheel_angles(mean_road_wheel_angle,
                                                    geometry)
        if left.vertical_load is None or right.vertical_load is None:
            loads = wheel_loads(geometry.static_front_axle_load
                                if axle_load is None else axle_load,
                                lateral_acceleration, geometry)
        load_left = (loads[0] if left.vertical_load is None
                     else left.vertical_load)
        load_right = (loads[1] if right.vertical_load is None
                      else right.vertical_load)
        moment_left = steering_axis_moment(
            'left', angle_left, left.side_force, left.aligning_moment,
            left.contact_patch_moment, load_left, geometry)
        moment_right = steering_axis_moment(
            'right', angle_right, right.side_force, right.aligning_moment,
            right.contact_patch_moment, load_right, geometry)
        if hand_wheel_angle is None:
            theta = self.hand_wheel_angle(mean_road_wheel_angle)
        elif is_finite_number(hand_wheel_angle):
            theta = hand_wheel_angle
        else:
            raise ValueError(f'hand_wheel_angle must be finite or None, got '
                             f'{hand_wheel_angle!r}')
        if hand_wheel_rate is None:
            rate = mean_road_wheel_rate / angle_gain(theta, p)
        elif is_finite_number(hand_wheel_rate):
            rate = hand_wheel_rate
        else:
            raise ValueError(f'hand_wheel_rate must be finite or None, got '
                             f'{hand_wheel_rate!r}')
        torque = self._torque(_road_parts(moment_left),
                              _road_parts(moment_right),
                              mean_road_wheel_angle, theta, rate,
                              vehicle_speed)
        return AxleTorque(
            hand_wheel=torque, left=moment_left, right=moment_right,
            left_road_wheel_angle=angle_left,
            right_road_wheel_angle=angle_right,
            left_vertical_load=load_left, right_vertical_load=load_right,
            hand_wheel_angle=theta, hand_wheel_rate=rate)
