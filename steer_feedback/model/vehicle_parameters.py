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
The single-track vehicle's parameters (steer_feedback.model.vehicle).

``axle_constants`` turns them and a tire into each axle's relaxation
length, cornering stiffness and low-speed damping (eq V5).

Pure model: no ROS import, SI units.  Checked when made: a bad value
raises ValueError naming the field.

Sources
-------
[OP] commaai/openpilot, selfdrive/car/interfaces.py: yaw inertia scaled
     from a Civic's (2500 kg m^2 at 1462 kg, 2.70 m) by m L^2.
[G]  T. D. Gillespie, "Fundamentals of Vehicle Dynamics", SAE, 1992:
     the steady lateral load transfer, m a_y h / t with the roll centres
     at the ground, shared between the axles by roll stiffness.
The default car: the docstring of VehicleParameters and
docs/slip_and_vehicle.md.
"""

from dataclasses import dataclass
import math
from math import pi

from steer_feedback.model.axle import AxleGeometry, split_axle_load
from steer_feedback.model.contact_patch import GRAVITY
from steer_feedback.model.quantities import is_finite_number
from steer_feedback.model.slip import check_positive, DEFAULT_SLIP_ANGLE_LIMIT


@dataclass(frozen=True)
class VehicleParameters:
    """
    Single-track vehicle, SI units; the defaults are a small car.

    Defaults: a kei car like the Suzuki Alto HA36 (2014-): 2.46 m
    wheelbase, 610 kg kerb mass, plus a 75 kg driver (685 kg).  The centre
    of mass is put where each front tire carries Table I's 200 kg (1962 N,
    a front axle load of 3924 N, 58.4 % of the weight).  Yaw inertia by
    [OP]'s scaling of a Civic, 2500 * 685 * 2.46^2 / (1462 * 2.70^2) =
    972 kg m^2 (m a b = 1007 kg m^2).

    Attributes
    ----------
    mass : float
        m [kg].
    yaw_inertia : float
        I_z about the centre of mass [kg m^2].
    front_axle_distance : float
        a, centre of mass to front axle [m].
    rear_axle_distance : float
        b, centre of mass to rear axle [m].
    front_relaxation_length, rear_relaxation_length : float or None
        sigma [m]; None takes
        the tire's relaxation_length at its load or, if it has none, its
        unloaded radius.
    slip_angle_limit : float
        Bound on |alpha'| [rad] (eq S5).
    low_speed_damping_ratio : float
        Damping of the tire-on-mass mode at standstill
        [-] (eq V5; 1 is critical).
    low_speed : float
        Speed [m/s] by which that damping has faded out.
    mirrored_pairs : bool
        False: each axle is twice the tire as its file gives
        it (a left tire, say, offsets and all); True: a tire and its mirror
        image (MF-Tyre's TYRESIDE mirroring), which cancels the file's
        ply-steer and conicity offsets, at twice the tire evaluations.
    cg_height : float
        h [m] of the lateral load transfer (``wheel_loads``); 0: none,
        every tire at its static load.  0.50 m: AxleGeometry's.
    track_width : float
        t [m], of both axles.  1.42 m: AxleGeometry's.
    front_roll_stiffness_share : float
        chi_f [-], the front axle's share of the load transfer (the rear
        takes the rest).  0.6: AxleGeometry's.

    """

    mass: float = 685.0
    yaw_inertia: float = 972.0
    front_axle_distance: float = 1.0235
    rear_axle_distance: float = 1.4365
    front_relaxation_length: float = None
    rear_relaxation_length: float = None
    slip_angle_limit: float = DEFAULT_SLIP_ANGLE_LIMIT
    low_speed_damping_ratio: float = 1.0
    low_speed: float = 2.5
    mirrored_pairs: bool = False
    cg_height: float = AxleGeometry.cg_height
    track_width: float = AxleGeometry.track_width
    front_roll_stiffness_share: float = (
        AxleGeometry.front_roll_stiffness_share)

    def __post_init__(self):
        if not isinstance(self.mirrored_pairs, bool):
            raise ValueError(f'mirrored_pairs must be a bool, got '
                             f'{self.mirrored_pairs!r}')
        for name in ('mass', 'yaw_inertia', 'front_axle_distance',
                     'rear_axle_distance', 'slip_angle_limit', 'low_speed',
                     'track_width'):
            check_positive(name, getattr(self, name))
        for name, top in (('cg_height', math.inf),
                          ('front_roll_stiffness_share', 1.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not is_finite_number(value) \
                    or not 0.0 <= value <= top:
                raise ValueError(f'{name} must be finite and within [0, '
                                 f'{top}], got {value!r}')
        for name in ('front_relaxation_length', 'rear_relaxation_length'):
            if getattr(self, name) is not None:
                check_positive(name, getattr(self, name))
        value = self.low_speed_damping_ratio
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value < 0.0:
            raise ValueError(f'low_speed_damping_ratio must be finite and '
                             f'>= 0, got {value!r}')
        if self.slip_angle_limit >= 0.5 * pi:
            raise ValueError(f'slip_angle_limit must be below pi/2 rad, got '
                             f'{self.slip_angle_limit!r}')

    @property
    def wheelbase(self) -> float:
        """L = a + b [m]."""
        return self.front_axle_distance + self.rear_axle_distance

    @property
    def front_axle_load(self) -> float:
        """Front axle load at rest, m g b / L [N] (two tires)."""
        return (self.mass * GRAVITY * self.rear_axle_distance
                / self.wheelbase)

    @property
    def rear_axle_load(self) -> float:
        """Rear axle load at rest, m g a / L [N] (two tires)."""
        return (self.mass * GRAVITY * self.front_axle_distance
                / self.wheelbase)

    def wheel_loads(self, lateral_acceleration: float) -> tuple:
        """
        Return the four wheel loads in a steady turn (eq V7).

        The static axle loads, each split between its wheels by that
        axle's share of the lateral load transfer [G], roll centres at
        the ground:
            dF_f = chi_f m a_y h / t,   dF_r = (1 - chi_f) m a_y h / t;
        a left turn (a_y > 0) loads the right wheels, and a wheel past
        lifting carries 0 N (axle.split_axle_load).  For the steered axle
        these are axle.wheel_loads of an AxleGeometry with the same h, t,
        chi_f and weight split.

        Parameters
        ----------
        lateral_acceleration : float
            a_y [m/s^2], positive to the left; the vehicle model and the
            loop's axle take V_x r.

        Returns
        -------
        tuple
            ((front left, front right), (rear left, rear right)) [N].

        """
        transfer = (self.mass * lateral_acceleration * self.cg_height
                    / self.track_width)
        share = self.front_roll_stiffness_share
        return (split_axle_load(self.front_axle_load, share * transfer),
                split_axle_load(self.rear_axle_load,
                                (1.0 - share) * transfer))


def axle_constants(tire, load, relaxation_length, *, axle_mass,
                   damping_ratio, which):
    """
    Return sigma, the axle's cornering stiffness and eq V5's damping.

    For VehicleModel.configure, one axle at a time.

    Parameters
    ----------
    tire : MagicFormulaTire or alike
        The axle's tire (``relaxation_length``, ``cornering_stiffness``,
        ``unloaded_radius``).
    load : float
        One tire's vertical load [N].
    relaxation_length : float or None
        sigma [m]; None takes the tire's at that load, else its unloaded
        radius.
    axle_mass : float
        The mass over the axle [kg].
    damping_ratio : float
        zeta of eq V5 [-].
    which : str
        'front' or 'rear', for the messages.

    Returns
    -------
    tuple of float
        (sigma [m], the axle's cornering stiffness [N/rad] (two tires,
        negative), the damping [N s/m]).  A sigma that is not finite and
        positive, or a stiffness that is not finite and negative, raises
        ValueError.

    """
    if relaxation_length is None:
        relaxation_length = tire.relaxation_length(load)
        if relaxation_length is None:
            relaxation_length = tire.unloaded_radius
    if not (is_finite_number(relaxation_length) and relaxation_length > 0.0):
        raise ValueError(f'{which} relaxation length must be finite and '
                         f'positive, got {relaxation_length!r}')
    relaxation_length = float(relaxation_length)
    stiffness = tire.cornering_stiffness(load)
    stiffness = (2.0 * float(stiffness) if is_finite_number(stiffness)
                 else math.nan)
    if not stiffness < 0.0:
        raise ValueError(
            f'{which} tire cornering stiffness must be finite and negative '
            f'(ISO-W, PKY1 < 0), got {stiffness / 2.0!r} N/rad at '
            f'{load!r} N')
    # eq V5: critical damping 2 zeta sqrt(c m) of the axle's lateral
    # stiffness c = |C| / sigma against the mass over the axle
    damping = 2.0 * damping_ratio * math.sqrt(
        -stiffness / relaxation_length * axle_mass)
    return relaxation_length, stiffness, damping
