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
The steered front axle: Ackermann angles, wheel loads, kingpin moments.

Pure model: no ROS import, SI units at every public boundary, REP 103
axes (x forward, y left, z up; a steer angle and a moment about z are
positive to the left).

Sources
-------
[G]  T. D. Gillespie, "Fundamentals of Vehicle Dynamics", SAE, 1992:
     the steering-system moments (vertical load with kingpin inclination
     and caster, lateral force with trail) in their first-order form, and
     lateral load transfer shared by the roll-moment distribution.
[BF] D. C. Barton, J. D. Fieldhouse, "Automotive Chassis Engineering",
     Springer, 2018, ch. 3: kingpin offset at the ground (scrub radius),
     positive when the steering axis meets the ground inboard of the
     contact-patch centre.
[P]  J. Prakash, M. Vignati, E. Sabbioni (docs/references.md):
     Table I, the tire and its 200 kg load.
[S]  docs/references.md: geometry of small cars (caster
     1.7-2 deg, kingpin inclination 17 deg, scrub radius -3 to 19 mm,
     mechanical trail 7-9 mm).
The defaults and their sources are listed field by field on
``AxleGeometry`` and in docs/steering_system.md.

What is modelled
----------------
* Road-wheel angles of the two front wheels from their mean (the angle a
  vehicle publishes): true Ackermann turns both about one point on the
  rear-axle line; ``ackermann_percentage`` blends between parallel (0 %)
  and true Ackermann (100 %), keeping the mean of the two angles exact.
  ``ackermann_levers`` gives d(side angle)/d(mean angle), the lever by
  which each side's moment reaches the mean angle (virtual work).
* Wheel loads: half the axle load each, plus the front axle's share of
  the vehicle's lateral load transfer (roll centres at the ground, shared
  by roll stiffness); a wheel whose load would go negative lifts (0 N),
  the other carries the whole axle.
* The moment of each tire about its own steering axis, in four parts:
  the tire's aligning moment, the contact-patch moment, the side force on
  the mechanical trail, and the gravity (jacking) moment from lifting the
  car as the wheel turns about an inclined axis (kingpin inclination,
  caster, scrub radius, trail, wheel radius).

Gravity centring
----------------
The wheel is a rigid disc of the loaded radius R whose centre sits R
above its contact point; the contact point is ``trail`` behind and
``scrub_radius`` outboard of the point where the steering axis meets the
ground.  Turning the wheel by phi about the axis (unit vector e) moves the
wheel centre W and tilts the wheel plane (spin axis n); the car's height
above the road at that wheel changes by
    H(phi) = R sqrt(1 - n_z(phi)^2) - W_z(phi) + W_z(0) - R,
with W_z(phi) = R cos phi + A sin phi + B (1 - cos phi) (Rodrigues'
rotation formula; A = (e x W)_z, B = e_z (e . W)) and n_z(phi) = a sin phi
+ b (1 - cos phi) (a = (e x n)_z, b = e_z (e . n)).  The load F_z does
work F_z dH against the steering, so the moment on the wheel about its
axis is
    M_g = -F_z dH/dphi
        = F_z [A cos phi + (B - R) sin phi
               + R n_z n_z' / sqrt(1 - n_z^2)].
To first order in the angles this is Gillespie's [G] vertical-load moment
(-F_z d sin(KPI) sin(phi) per wheel plus the caster term that cancels
between equal loads), with one difference that matters: here the lever of
the kingpin inclination is the wheel centre's offset from the axis,
scrub_radius + R tan(KPI), not the ground offset alone (a wheel on a
kingpin through its contact point still lifts the car, because its centre
swings on a circle about the axis).  Zero at the centre for equal loads,
growing with the angle, centring both ways.

phi is not the road-wheel angle delta (the heading in the road plane,
what road_wheel_angles gives): eqs K1-K3 (``steering_axis_rotation``)
give phi for a delta exactly, about delta / e_z, and the gravity part is
reported conjugate to delta, like the other parts: -F_z dH/ddelta =
M_g dphi/ddelta.  (Until issue 19 phi was taken equal to delta, which
left the gravity part about 9 % low at 24 deg of road wheel.)

Known differences
-----------------
* The moments about z (aligning, contact patch, side force on the
  trail) are counted as moments conjugate to the road-wheel angle, which
  is exact at the centre (a moment M_z about z does M_z e_z dphi of work,
  and ddelta = e_z dphi there).
* No static camber, no toe, no compliance; the tire is a thin disc (a
  toroidal tread changes only the second-order camber term).
* No longitudinal forces: the scrub radius times the tractive or braking
  force, and rolling resistance, are left out (free rolling).
* Load transfer is steady state, with the roll centres at the ground and
  no longitudinal transfer.

Validated (test/model/test_axle.py)
-----------------------------------
Ackermann: one turning centre on the rear-axle line at 100 %, equal
angles at 0 %, the mean kept exact, levers against finite differences;
loads: sign of the transfer, sum conserved, lifting clamp; trail times
force by hand; the gravity moment zero at the centre and against a hand
calculation at lock, and against a brute-force rotation of the wheel
disc whose heading is solved for the road-wheel angle; eqs K1-K3 against
a root-finder; the first-order limit against Gillespie's form.
"""

from dataclasses import dataclass, field, fields
import math
from typing import NamedTuple, Optional

from steer_feedback.model.contact_patch import GRAVITY
from steer_feedback.model.quantities import is_finite_number

LEFT, RIGHT = 'left', 'right'
SIDES = (LEFT, RIGHT)
_DEG = math.pi / 180.0


@dataclass(frozen=True)
class AxleGeometry:
    """
    Geometry and loads of the steered front axle, SI units.

    The defaults are a small car on the tires of Table I of [P]; each
    number's source is given with it (docs/steering_system.md).

    Attributes
    ----------
    wheelbase : float
        Front to rear axle [m].  2.34 m: Toyota Aygo 2005-2009
        (car-param.com), a city car on 14 in tires.
    track_width : float
        Front track, between the contact-patch centres [m].
        1.42 m: the same car.
    ackermann_percentage : float
        0 = parallel steer, 100 = true Ackermann for
        this wheelbase and track [%], accepted in [-100, 200].  60 %:
        assumed, a road car between the two (no source).
    caster_angle : float
        Steering axis tilt in the side view, top rearward
        positive [rad].  2 deg: [S] (1.7-2 deg).
    kingpin_inclination : float
        Steering axis tilt in the front view, top inboard
        positive [rad].  17 deg: [S].
    scrub_radius : float
        Lateral offset of the contact-patch centre from the point
        where the steering axis meets the ground, positive when that point
        lies inboard [BF] [m].  10 mm: within [S] (-3 to 19 mm).
    wheel_radius : float
        Loaded radius R of the tire [m].  0.2381 m: Table I's
        D/2 = 0.2521 m less the deflection of eq 1 of [P] at 1962 N
        (0.0140 m).
    mechanical_trail : float or None
        Distance the contact-patch centre lies behind the
        point where the steering axis meets the ground [m]; None takes it
        from the caster with the axis through the wheel centre,
        wheel_radius tan(caster_angle) = 8.3 mm for the defaults (within
        [S]: 7-9 mm).  See ``trail``.
    cg_height : float
        Height of the centre of gravity [m].  0.50 m: assumed;
        track/(2 h) = 1.42 is of the order of the static stability
        factors of passenger cars.
    static_front_axle_load : float
        Both front wheels together at rest [N].
        3924 N = 2 x Table I's 200 kg x 9.81 m/s^2.
    front_weight_fraction : float
        The front axle's share of the vehicle's weight
        [-], which gives the vehicle's mass from the axle load.  0.6:
        assumed, front engine and front drive.
    front_roll_stiffness_share : float
        The front axle's share of the roll
        stiffness, hence of the lateral load transfer [G] [-].  0.6:
        assumed; equal to front_weight_fraction, so the front transfer is
        that of the axle's own load, F_axle (a_y / g) h / track.

    """

    wheelbase: float = 2.34
    track_width: float = 1.42
    ackermann_percentage: float = 60.0
    caster_angle: float = 2.0 * _DEG
    kingpin_inclination: float = 17.0 * _DEG
    scrub_radius: float = 0.010
    wheel_radius: float = 0.2381
    mechanical_trail: Optional[float] = None
    cg_height: float = 0.50
    static_front_axle_load: float = 2.0 * 200.0 * GRAVITY
    front_weight_fraction: float = 0.6
    front_roll_stiffness_share: float = 0.6
    # Per-side constants of the gravity moment, filled in __post_init__.
    _gravity_constants: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        for name in ('wheelbase', 'track_width', 'wheel_radius', 'cg_height',
                     'static_front_axle_load', 'front_weight_fraction'):
            value = getattr(self, name)
            _require(self, name, is_finite_number(value) and value > 0.0,
                     'finite and positive')
        _require(self, 'ackermann_percentage',
                 is_finite_number(self.ackermann_percentage)
                 and -100.0 <= self.ackermann_percentage <= 200.0,
                 'finite and within [-100, 200] %')
        _require(self, 'caster_angle', is_finite_number(self.caster_angle)
                 and abs(self.caster_angle) < 30.0 * _DEG,
                 'finite and within +-30 deg (+-0.5236 rad)')
        _require(self, 'kingpin_inclination',
                 is_finite_number(self.kingpin_inclination)
                 and abs(self.kingpin_inclination) < 45.0 * _DEG,
                 'finite and within +-45 deg (+-0.7854 rad)')
        _require(self, 'scrub_radius', is_finite_number(self.scrub_radius)
                 and abs(self.scrub_radius) < self.wheel_radius,
                 'finite and shorter than wheel_radius')
        if self.mechanical_trail is not None:
            _require(self, 'mechanical_trail',
                     is_finite_number(self.mechanical_trail)
                     and abs(self.mechanical_trail) < self.wheel_radius,
                     'None or finite and shorter than wheel_radius')
        _require(self, 'front_weight_fraction',
                 self.front_weight_fraction <= 1.0, 'within (0, 1]')
        _require(self, 'front_roll_stiffness_share',
                 is_finite_number(self.front_roll_stiffness_share)
                 and 0.0 <= self.front_roll_stiffness_share <= 1.0,
                 'finite and within [0, 1]')
        for item in fields(self):  # numpy's scalars, ints: floats
            if item.init and getattr(self, item.name) is not None:
                object.__setattr__(self, item.name,
                                   float(getattr(self, item.name)))
        object.__setattr__(self, '_gravity_constants',
                           (_side_constants(self, +1.0),
                            _side_constants(self, -1.0)))

    @property
    def trail(self) -> float:
        """Mechanical trail in use [m]: given, or R tan(caster_angle)."""
        if self.mechanical_trail is not None:
            return self.mechanical_trail
        return self.wheel_radius * math.tan(self.caster_angle)


def _require(geometry, name, ok, what):
    if not ok:
        raise ValueError(f'{name} must be {what}, got '
                         f'{getattr(geometry, name)!r}')


def _side_constants(geometry, outboard):
    """Return A, B - R, a, b and R of the gravity moment for one side."""
    # outboard = +1 for the left wheel (outboard is +y), -1 for the right.
    tan_caster = math.tan(geometry.caster_angle)
    tan_kpi = math.tan(geometry.kingpin_inclination)
    norm = math.sqrt(1.0 + tan_caster * tan_caster + tan_kpi * tan_kpi)
    # Steering axis, pointing up: top rearward (caster) and inboard (KPI).
    ex, ey, ez = -tan_caster / norm, -outboard * tan_kpi / norm, 1.0 / norm
    radius = geometry.wheel_radius
    # Wheel centre relative to the axis's ground point: behind by the
    # trail, outboard by the scrub radius, up by R.
    wx, wy, wz = -geometry.trail, outboard * geometry.scrub_radius, radius
    a_const = ex * wy - ey * wx  # (e x W)_z
    b_const = ez * (ex * wx + ey * wy + ez * wz)  # e_z (e . W)
    # Spin axis n = (0, 1, 0) at the centre (no static camber).
    n_sin = ex  # (e x n)_z
    n_cos = ez * ey  # e_z (e . n)
    # and for the heading of the wheel (eqs K1-K3): e_x e_y, e_y^2, e_z
    return (a_const, b_const - radius, n_sin, n_cos, radius, ex * ey,
            ey * ey, ez)


def _check_side(side):
    if side not in SIDES:
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    return 0 if side == LEFT else 1


def _turning_curvature(mean_road_wheel_angle, geometry):
    """Signed curvature 1/R of true Ackermann about the rear-axle line."""
    if not (is_finite_number(mean_road_wheel_angle)
            and abs(mean_road_wheel_angle) < 0.5 * math.pi):
        raise ValueError('mean_road_wheel_angle must be finite and within '
                         f'+-pi/2 rad, got {mean_road_wheel_angle!r}')
    # tan(d_l) = L k / (1 - h k), tan(d_r) = L k / (1 + h k); asking
    # d_l + d_r = 2 d gives a quadratic in k, whose root regular at k = 0 is
    # k = sin 2d / (L cos 2d + sqrt(L^2 + h^2 sin^2 2d)).
    length, half_track = geometry.wheelbase, 0.5 * geometry.track_width
    sum_angle = 2.0 * mean_road_wheel_angle
    sin_sum = math.sin(sum_angle)
    return sin_sum / (length * math.cos(sum_angle) + math.sqrt(
        length * length + half_track * half_track * sin_sum * sin_sum))


def road_wheel_angles(mean_road_wheel_angle: float,
                      geometry: AxleGeometry) -> tuple:
    """
    Left and right road-wheel angles [rad] for a mean road-wheel angle.

    At 100 % both wheels turn about one point on the rear-axle line; at
    0 % both equal the mean; in between (and beyond, for anti- or
    over-Ackermann) each angle moves from the mean by the percentage of
    its true-Ackermann offset, so the mean of the two is always the
    mean_road_wheel_angle given.  Positive (left) turns make the left
    wheel the inner, larger one.
    """
    curvature = _turning_curvature(mean_road_wheel_angle, geometry)
    length, half_track = geometry.wheelbase, 0.5 * geometry.track_width
    share = geometry.ackermann_percentage / 100.0
    lk = length * curvature
    left = math.atan2(lk, 1.0 - half_track * curvature)
    right = math.atan2(lk, 1.0 + half_track * curvature)
    return (mean_road_wheel_angle + share * (left - mean_road_wheel_angle),
            mean_road_wheel_angle + share * (right - mean_road_wheel_angle))


def ackermann_levers(mean_road_wheel_angle: float,
                     geometry: AxleGeometry) -> tuple:
    """
    d(left angle)/d(mean) and d(right angle)/d(mean) [-]; they sum to 2.

    By virtual work the moments M_l, M_r about the two steering axes act
    on the mean road-wheel angle as M_l lever_l + M_r lever_r; both
    levers are 1 at the centre.  Also the ratio of each wheel's steer
    rate to the mean steer rate.
    """
    curvature = _turning_curvature(mean_road_wheel_angle, geometry)
    length, half_track = geometry.wheelbase, 0.5 * geometry.track_width
    lk2 = (length * curvature) ** 2
    inner = 1.0 - half_track * curvature
    outer = 1.0 + half_track * curvature
    # d(atan(L k / (1 -+ h k)))/dk = L / ((1 -+ h k)^2 + L^2 k^2); the
    # common factor L cancels in the shares.
    rate_left = 1.0 / (inner * inner + lk2)
    rate_right = 1.0 / (outer * outer + lk2)
    share = geometry.ackermann_percentage / 100.0
    total = rate_left + rate_right
    return (1.0 + share * (2.0 * rate_left / total - 1.0),
            1.0 + share * (2.0 * rate_right / total - 1.0))


def axle_kinematics(mean_road_wheel_angle: float,
                    geometry: AxleGeometry) -> tuple:
    """
    Return (road_wheel_angles, ackermann_levers) of one mean angle.

    The two functions' results, from one evaluation of the turning
    curvature: for a loop that needs both every step.
    """
    curvature = _turning_curvature(mean_road_wheel_angle, geometry)
    length, half_track = geometry.wheelbase, 0.5 * geometry.track_width
    share = geometry.ackermann_percentage / 100.0
    lk = length * curvature
    inner = 1.0 - half_track * curvature
    outer = 1.0 + half_track * curvature
    left = math.atan2(lk, inner)
    right = math.atan2(lk, outer)
    lk2 = lk * lk
    rate_left = 1.0 / (inner * inner + lk2)
    rate_right = 1.0 / (outer * outer + lk2)
    total = rate_left + rate_right
    return ((mean_road_wheel_angle + share * (left - mean_road_wheel_angle),
             mean_road_wheel_angle + share * (right - mean_road_wheel_angle)),
            (1.0 + share * (2.0 * rate_left / total - 1.0),
             1.0 + share * (2.0 * rate_right / total - 1.0)))


def wheel_loads(axle_load: float, lateral_acceleration: float,
                geometry: AxleGeometry) -> tuple:
    """
    Left and right vertical loads [N] of the front wheels.

    Static half each, plus the front axle's share of the steady lateral
    load transfer [G] with the roll centres at the ground:
        dF = chi_f m a_y h / t,  m = axle_load / (g front_weight_fraction),
    chi_f = front_roll_stiffness_share.  A left turn (a_y > 0) loads the
    right wheel: (axle_load/2 - dF, axle_load/2 + dF).  Once dF exceeds
    half the axle load the inner wheel lifts: it carries 0 N and the outer
    the whole axle (the sum is always axle_load).
    """
    if not (is_finite_number(axle_load) and axle_load >= 0.0):
        raise ValueError(f'axle_load must be finite and >= 0, got '
                         f'{axle_load!r}')
    if not is_finite_number(lateral_acceleration):
        raise ValueError(f'lateral_acceleration must be finite, got '
                         f'{lateral_acceleration!r}')
    mass = axle_load / (GRAVITY * geometry.front_weight_fraction)
    return split_axle_load(axle_load, geometry.front_roll_stiffness_share
                           * mass * lateral_acceleration
                           * geometry.cg_height / geometry.track_width)


def split_axle_load(axle_load: float, transfer: float) -> tuple:
    """
    Return (left, right) loads [N]: half the axle load -+ the transfer.

    The one rule of the lifting wheel, for the steered axle
    (``wheel_loads``) and the vehicle model's two axles
    (VehicleParameters.wheel_loads): past half the axle load the inner
    wheel carries 0 N and the outer the whole axle.

    Parameters
    ----------
    axle_load : float
        Both wheels [N], >= 0.
    transfer : float
        The load moved to the right wheel [N] (a left turn's).

    Returns
    -------
    tuple of float
        (left, right) [N], summing to axle_load.

    """
    half = 0.5 * axle_load
    transfer = max(-half, min(half, transfer))  # a lifted wheel carries 0
    return half - transfer, half + transfer


class SteeringAxisMoment(NamedTuple):
    """One tire's moment about its steering axis [N m] and its parts."""

    total: float
    aligning: float  # the tire's aligning moment M_z
    contact_patch: float  # the contact-patch (twist) moment
    trail: float  # -trail F_y
    gravity_centring: float  # -F_z dH/ddelta, lifting the car


def gravity_centring_moment(side: str, road_wheel_angle: float,
                            vertical_load: float,
                            geometry: AxleGeometry) -> float:
    """
    Moment from lifting the car [N m], conjugate to the road-wheel angle.

    -F_z dH/ddelta: the moment about the steering axis, -F_z dH/dphi, at
    the axis rotation phi of the side's road-wheel angle delta (eqs
    K1-K3), times dphi/ddelta (module docstring).  Negative for a left
    steer of an evenly loaded axle (centring); at the centre each side
    carries +-F_z A, which cancels between equal loads.
    """
    constants = geometry._gravity_constants[_check_side(side)]
    if not (is_finite_number(road_wheel_angle) and is_finite_number(vertical_load)
            and vertical_load >= 0.0):
        raise ValueError(
            'gravity_centring_moment needs a finite road_wheel_angle and a '
            f'finite vertical_load >= 0, got {road_wheel_angle!r}, '
            f'{vertical_load!r}')
    return _gravity(constants, road_wheel_angle, vertical_load)


def _axis_rotation(constants, road_wheel_angle):
    """
    Return phi and dphi/ddelta for a road-wheel angle delta (eqs K1-K3).

    Turning by phi about e takes the spin axis n = (0, 1, 0) to n(phi)
    (Rodrigues); the wheel's heading, the line where its plane meets the
    road (ISO 8855's x_W, along n x z), is at
        K1   tan delta = (e_z sin phi - e_x e_y (1 - cos phi))
                         / (cos phi + e_y^2 (1 - cos phi)).
    With u = tan(phi/2) this is a quadratic in u whose root regular at
    delta = 0 is
        K2   u = tan delta / (e_z + sqrt(e_z^2 - tan delta (tan delta
                  (2 e_y^2 - 1) + 2 e_x e_y))),   phi = 2 atan u,
    and the derivative of K1 gives
        K3   ddelta/dphi = (N' D - N D') / (N^2 + D^2),
    N, D the numerator and denominator of K1.  To first order phi =
    delta / e_z: 4.6 % more than delta for the defaults.
    """
    exy, eyy, ez = constants[5:]
    tan_delta = math.tan(road_wheel_angle)
    root = ez * ez - tan_delta * (tan_delta * (2.0 * eyy - 1.0)
                                  + 2.0 * exy)
    phi = 2.0 * math.atan(tan_delta / (ez + math.sqrt(max(root, 0.0))))
    sin_phi, cos_phi = math.sin(phi), math.cos(phi)
    numerator = ez * sin_phi - exy * (1.0 - cos_phi)
    denominator = cos_phi + eyy * (1.0 - cos_phi)
    rate = ((ez * cos_phi - exy * sin_phi) * denominator
            + numerator * (1.0 - eyy) * sin_phi) / (
                numerator * numerator + denominator * denominator)
    return phi, 1.0 / rate


def steering_axis_rotation(side: str, road_wheel_angle: float,
                           geometry: AxleGeometry) -> tuple:
    """
    Return the rotation about the steering axis for a road-wheel angle.

    Parameters
    ----------
    side : str
        'left' or 'right'.
    road_wheel_angle : float
        delta [rad], the wheel's heading in the road plane, within
        +-pi/2.
    geometry : AxleGeometry
        The axis (caster, kingpin inclination).

    Returns
    -------
    tuple of float
        (phi [rad], dphi/ddelta [-]) of eqs K1-K3 (``_axis_rotation``):
        phi is larger than delta by about 1 / e_z.  Non-finite input
        raises ValueError.

    """
    constants = geometry._gravity_constants[_check_side(side)]
    if not (is_finite_number(road_wheel_angle)
            and abs(road_wheel_angle) < 0.5 * math.pi):
        raise ValueError('road_wheel_angle must be finite and within '
                         f'+-pi/2 rad, got {road_wheel_angle!r}')
    return _axis_rotation(constants, road_wheel_angle)


def _gravity(constants, road_wheel_angle, load):
    """-F_z dH/ddelta = -F_z dH/dphi dphi/ddelta, at phi of K2."""
    a_const, b_minus_r, n_sin, n_cos, radius = constants[:5]
    angle, lever = _axis_rotation(constants, road_wheel_angle)
    sin_angle, cos_angle = math.sin(angle), math.cos(angle)
    tilt = n_sin * sin_angle + n_cos * (1.0 - cos_angle)  # n_z(phi)
    tilt_rate = n_sin * cos_angle + n_cos * sin_angle  # dn_z/dphi
    return load * lever * (a_const * cos_angle + b_minus_r * sin_angle
                           + radius * tilt * tilt_rate
                           / math.sqrt(1.0 - tilt * tilt))


def steering_axis_moment(side: str, road_wheel_angle: float, *,
                         side_force: float, aligning_moment: float,
                         contact_patch_moment: float, vertical_load: float,
                         geometry: AxleGeometry) -> SteeringAxisMoment:
    """
    One tire's moment about its steering axis [N m], in its four parts.

    side: 'left' or 'right'; road_wheel_angle: that wheel's angle [rad];
    side_force F_y [N] and aligning_moment M_z [N m] of the tire at the
    contact-patch centre, in axes x forward, y left, z up (ISO-W);
    contact_patch_moment: the twist moment about the tire's vertical axis
    [N m] (negative when steering left from rest); vertical_load F_z [N].

    The side force acts ``trail`` behind the axis: F_y > 0 (to the left)
    gives -trail F_y, a moment to the right.  Non-finite inputs or a
    negative load raise ValueError.
    """
    constants = geometry._gravity_constants[_check_side(side)]
    if not (math.isfinite(road_wheel_angle + side_force + aligning_moment
                          + contact_patch_moment + vertical_load)
            and vertical_load >= 0.0):
        raise ValueError(
            'steering_axis_moment needs finite inputs and a vertical_load '
            f'>= 0, got road_wheel_angle={road_wheel_angle!r}, side_force='
            f'{side_force!r}, aligning_moment={aligning_moment!r}, '
            f'contact_patch_moment={contact_patch_moment!r}, '
            f'vertical_load={vertical_load!r}')
    trail = -geometry.trail * side_force
    gravity = _gravity(constants, road_wheel_angle, vertical_load)
    return SteeringAxisMoment(
        total=aligning_moment + contact_patch_moment + trail + gravity,
        aligning=aligning_moment, contact_patch=contact_patch_moment,
        trail=trail, gravity_centring=gravity)
