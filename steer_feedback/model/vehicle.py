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
Single-track (bicycle) vehicle: the steered wheel's slip without odometry.

Pure model: no ROS import, SI units at every public boundary.

Sources
-------
[Pa] H. B. Pacejka, "Tire and Vehicle Dynamics", 3rd ed. (2012), ch. 1
     (the single-track model, its steady-state yaw-rate gain and
     understeer gradient) and ch. 7 (the transient contact-point model).
[HO] M. Hochbruck, A. Ostermann, J. Schweitzer, "Exponential
     Rosenbrock-type methods", SIAM J. Numer. Anal. 47 (1), 2009: the
     exponential Rosenbrock-Euler step x + h phi1(h J) f(x), second order
     with J the Jacobian at x (or within O(h) of it).
[Hi] N. J. Higham, "The scaling and squaring method for the matrix
     exponential revisited", SIAM J. Matrix Anal. Appl. 26 (4), 2005: the
     Pade degrees and norm bounds; phi1 from the exponential of the matrix
     augmented by the rate (as in Sidje's Expokit, ACM TOMS 24 (1), 1998).
[C]  Project Chrono, ChPacejkaTire.cpp (slip_from_uv): a low-speed damping
     of the tire's lateral deflection, faded out with speed.
Default vehicle: VehicleParameters (vehicle_parameters.py, with its
source) and docs/slip_and_vehicle.md.

What is modelled
----------------
States: lateral speed v_y and yaw rate r of the reference point (the centre
of mass), and the transient slips s_f, s_r = tan(alpha') of the front and
rear axle (eq S4 of docs/slip_and_vehicle.md).  Inputs, held over a step:
the road-wheel steer angle delta and the longitudinal speed V_x (the wheel
speed; longitudinal dynamics are not modelled).  Each axle carries two
tires, each at its own load (eq V7: the static half plus the axle's share
of the steady lateral load transfer of a_y = V_x r, the loads the loop's
steered axle uses too); the axle force is the two tires' side forces at
alpha' = atan(s) (eqs V1-V4), plus a low-speed damping of the deflection
that stops the tires ringing against the vehicle's mass at standstill (eq
V5).  The tires' aligning moments enter the yaw balance (eq V2), faded
in with the rolling speed and turned with its sign (eq V8).  The front
side force acts at delta, its longitudinal component only slows the car,
which V_x overrides.

Integration
-----------
Exponential Rosenbrock-Euler [HO] (eq V6): over a step the model is
replaced by its linearisation at the step's start, whose flow for the held
inputs is exact (``phi_step``, [Hi]).  For a tire linear in the slip angle
the step is therefore exact; with a Magic Formula tire the Jacobian uses
the secant of the tire force through the last two states, an O(h) error
that keeps the step second order.  With load transfer the loads move
with a_y = V_x r: the secant then goes in two legs, the slips at the new
loads (the axles at the last slips evaluated again at them), then the
loads at the last slips.  Every mode of the linearisation decays
as it does in the model, so no speed, step or relaxation length makes it
oscillate or diverge (the stiff ones, |V| / sigma at speed and the tires
against the mass at standstill, included).  Two axle evaluations per step
(front and rear at the step's end, kept for the next); four with load
transfer, six when V_x changes (the loads of V_x r again).  Explicit Euler, by
contrast, needs dt < 2 sigma / |V| (6.5 ms at 300 km/h for the shipped
tire's 0.27 m) and grows the undamped tire-on-mass oscillation at
standstill.  The errors against Radau are in docs/slip_and_vehicle.md.

Known differences from [Pa]
---------------------------
No roll dynamics (the load transfer is the steady one of V_x r, not of
the transient a_y) or longitudinal slip; the left and right tires of an
axle see the same slip and the rear track is the front one.
The low-speed damping (eq V5) and the fade of the aligning moments (eq
V8) are ours: critically damped at standstill for a vehicle with I_z = m
a b, faded to zero by low_speed with the w_Vlow shape of eq 26 of the
paper.

Validated (test/model/test_vehicle.py)
--------------------------------------
Steady state against the linear model's yaw-rate gain and understeer
gradient, with the aligning moments' understeer (Gillespie's K_at); the
dry limit with the load transfer against a two-track balance; the step
against Radau (rtol 1e-9) at 0-300 km/h and reversing, at 1 and 10 ms;
standstill, bounds and bad input.
"""

from bisect import bisect_left
import math
from typing import NamedTuple

import numpy as np

from steer_feedback.model.jagt import low_speed_weight
from steer_feedback.model.phi import INVERSES, phi_step, TAYLOR_LIMIT
from steer_feedback.model.phi import TERM_NORMS
from steer_feedback.model.slip import kinematic_slip_angle
from steer_feedback.model.vehicle_axles import rolling_share, VehicleAxles
# the model's parameters, in a module of their own
from steer_feedback.model.vehicle_parameters import (axle_constants,
                                                     VehicleParameters)


class VehicleOutputs(NamedTuple):
    """What one step reports, at its end; forces in the wheel's axes."""

    lateral_speed: float  # v_y [m/s], REP 103
    yaw_rate: float  # r [rad/s], positive to the left
    lateral_acceleration: float  # a_y = dv_y/dt + V_x r [m/s^2]
    front_slip_angle: float  # alpha'_f [rad], ISO-W, into the tire
    front_kinematic_slip_angle: float  # alpha_f [rad] from the velocities
    rear_slip_angle: float  # alpha'_r [rad]
    front_lateral_force: float  # one front tire [N], y left (eq V5 incl.)
    front_aligning_moment: float  # one front tire's Mz [N m], z up
    rear_lateral_force: float  # one rear tire [N]
    front_vertical_load: float  # one front tire [N]


def _pade_increment(rows, rate, norm):
    """
    Return h phi1(h J) f by phi_step's Pade approximant, for _advance.

    rows: _advance's h J with the slips scaled by 4, its sparse rows
    given as (hg, a, hff) for (hg, a hg, hff, 0) and (hrv, hrr, hss) for
    (hrv, hrr, 0, hss); rate: h f in the same scaling; norm: the 1-norm
    of h J (a norm that is not finite raises ValueError).  Returns the
    increment in the same scaling.
    """
    if not math.isfinite(norm):
        raise ValueError(f'step matrix out of range (norm {norm!r})')
    (j00, j01, j02, j03), (j10, j11, j12, j13), (hg, a, hff), (
        hrv, hrr, hss) = rows
    v0, v1, v2, v3 = rate
    jacobian = ((j00, j01, 4.0 * j02, 4.0 * j03),  # the slips unscaled
                (j10, j11, 4.0 * j12, 4.0 * j13),
                (0.25 * hg, 0.25 * a * hg, hff, 0.0),
                (0.25 * hrv, 0.25 * hrr, 0.0, hss))
    w0, w1, w2, w3 = [float(x) for x in phi_step(
        jacobian, (v0, v1, 0.25 * v2, 0.25 * v3), 1.0)]
    return w0, w1, 4.0 * w2, 4.0 * w3


class VehicleModel:
    """
    Single-track vehicle with transient tire slip, eqs V1-V5.

    ``step`` integrates and returns VehicleOutputs; ``outputs``, ``state``
    report.  Starts at rest, going straight.

    Parameters
    ----------
    front_tire : MagicFormulaTire or alike
        An object with ``side_slip(slip_angle [rad], vertical_load [N])
        -> (lateral_force [N], aligning_moment [N m])`` in ISO-W axes,
        ``cornering_stiffness(vertical_load)`` [N/rad] (signed,
        negative), ``relaxation_length(vertical_load)`` [m] or None, and
        ``unloaded_radius`` [m].
    rear_tire : optional
        The same for the rear axle; None takes front_tire.
    parameters : VehicleParameters, optional
        The vehicle (SI units); None takes the default small car.

    """

    def __init__(self, front_tire, rear_tire=None,
                 parameters: VehicleParameters = None):
        self._state = (0.0, 0.0, 0.0, 0.0)
        self._inputs = (0.0, 0.0)
        self.configure(front_tire, rear_tire, parameters)

    def configure(self, front_tire, rear_tire=None,
                  parameters: VehicleParameters = None):
        """
        Take new tires or parameters; motion and slip angles carry over.

        Parameters
        ----------
        front_tire, rear_tire, parameters
            As for VehicleModel.

        Returns
        -------
        None
            A ValueError (bad parameters, a tire without a usable
            cornering stiffness or relaxation length) leaves the old
            configuration.

        """
        if parameters is None:
            parameters = VehicleParameters()
        if not isinstance(parameters, VehicleParameters):
            raise TypeError('parameters must be a VehicleParameters')
        if rear_tire is None:
            rear_tire = front_tire
        p = parameters
        front_load = 0.5 * p.front_axle_load
        rear_load = 0.5 * p.rear_axle_load
        mass_front = p.mass * p.rear_axle_distance / p.wheelbase
        mass_rear = p.mass - mass_front
        front = axle_constants(front_tire, front_load,
                               p.front_relaxation_length,
                               axle_mass=mass_front,
                               damping_ratio=p.low_speed_damping_ratio,
                               which='front')
        rear = axle_constants(rear_tire, rear_load,
                              p.rear_relaxation_length, axle_mass=mass_rear,
                              damping_ratio=p.low_speed_damping_ratio,
                              which='rear')
        # everything checked: commit
        self._parameters = p
        self._speed_key = None  # _speed_terms computes afresh
        self._a, self._b = p.front_axle_distance, p.rear_axle_distance
        self._mass, self._yaw_inertia = p.mass, p.yaw_inertia
        self._axles = VehicleAxles(
            (front_tire.side_slip, rear_tire.side_slip),
            (front_load, rear_load),
            p.wheel_loads if p.cg_height > 0.0 else None, p.mirrored_pairs,
            (self._a, self._b, front[1], rear[1]))
        self._transfer = p.cg_height > 0.0
        self._front_load = front_load
        (self._sigma_front, self._stiffness_front,
         self._damping_front) = front
        (self._sigma_rear, self._stiffness_rear, self._damping_rear) = rear
        self._slip_limit = math.tan(p.slip_angle_limit)
        lateral_speed, yaw_rate, front_slip, rear_slip = self._state
        front_slip = max(-self._slip_limit, min(self._slip_limit, front_slip))
        rear_slip = max(-self._slip_limit, min(self._slip_limit, rear_slip))
        self._state = (lateral_speed, yaw_rate, front_slip, rear_slip)
        self._tires = self._axles.evaluate((front_slip, rear_slip), yaw_rate,
                                           self._inputs[1])[0]
        # (s_f, s_r, V_x r, tires) of the step before and the tires at
        # its slips with this step's loads: the secants of J
        self._previous = None
        self._outputs = self._report(*self._inputs)

    @property
    def parameters(self) -> VehicleParameters:
        """Return the vehicle's parameters in use."""
        return self._parameters

    @property
    def front_relaxation_length(self) -> float:
        """Relaxation length of the front tires in use [m]."""
        return self._sigma_front

    @property
    def rear_relaxation_length(self) -> float:
        """Relaxation length of the rear tires in use [m]."""
        return self._sigma_rear

    @property
    def state(self) -> tuple:
        """(v_y [m/s], r [rad/s], s_f, s_r) with s = tan(alpha')."""
        return self._state

    @property
    def outputs(self) -> VehicleOutputs:
        """Report of the last step (or of configure or reset)."""
        if self._outputs is None:  # a step without report: built now
            self._outputs = self._report(*self._inputs)
        return self._outputs

    def set_state(self, state):
        """
        Take a state as the motion from now on.

        For a caller that hands over from measured motion (odometry) to
        the model.

        Parameters
        ----------
        state : sequence of float
            (v_y [m/s], r [rad/s], s_f [-], s_r [-]), s = tan(alpha'); the
            slips are held within the bound of eq S5.

        Returns
        -------
        None
            A state that is not four finite numbers raises ValueError and
            changes nothing.

        """
        try:
            values = tuple(float(x) for x in state)
        except (TypeError, ValueError):
            values = ()
        if len(values) != 4 or not all(math.isfinite(x) for x in values):
            raise ValueError(f'state must be four finite numbers (v_y, r, '
                             f's_f, s_r), got {state!r}')
        limit = self._slip_limit
        lateral_speed, yaw_rate, front_slip, rear_slip = values
        self._state = (lateral_speed, yaw_rate,
                       max(-limit, min(limit, front_slip)),
                       max(-limit, min(limit, rear_slip)))
        self._tires = self._axles.evaluate(self._state[2:], self._state[1],
                                           self._inputs[1])[0]
        self._previous = None  # no secant across the jump
        self._outputs = self._report(*self._inputs)

    def reset(self):
        """
        Return to rest, straight ahead, relaxed tires.

        Returns
        -------
        None

        """
        self._state = (0.0, 0.0, 0.0, 0.0)
        self._inputs = (0.0, 0.0)
        self._tires = self._axles.evaluate((0.0, 0.0), 0.0, 0.0)[0]
        self._previous = None
        self._outputs = self._report(0.0, 0.0)

    def _derivative(self, state, tires, cos_steer, sin_steer, speed):
        """
        Eqs V1-V5 with the tire forces given, at speed V_x [m/s].

        Returns (dv_y/dt, dr/dt, ds_f/dt, ds_r/dt, front and rear axle
        force, V_cx and V_cy of the front wheel).
        """
        a, b = self._a, self._b
        damp_front, damp_rear = self._damping(speed)
        lateral_speed, yaw_rate, front_slip, rear_slip = state
        # eqs S1-S2 for the front axle; the rear is not steered
        front_lateral = lateral_speed + a * yaw_rate
        along = speed * cos_steer + front_lateral * sin_steer
        across = front_lateral * cos_steer - speed * sin_steer
        # eq S4
        front_rate = (across - abs(along) * front_slip) / self._sigma_front
        rear_rate = (lateral_speed - b * yaw_rate
                     - abs(speed) * rear_slip) / self._sigma_rear
        # eqs V3 and V5: two tires per axle, damping of the deflection rate
        front_force = tires[0] - damp_front * front_rate
        rear_force = tires[2] - damp_rear * rear_rate
        side = front_force * cos_steer
        # eqs V1-V2, V8
        return ((side + rear_force) / self._mass - speed * yaw_rate,
                (a * side - b * rear_force + rolling_share(
                    speed, self._parameters.low_speed)
                 * (tires[1] + tires[3])) / self._yaw_inertia,
                front_rate, rear_rate, front_force, rear_force, along, across)

    def _damping(self, speed):
        """Eq V5's k w(V) sigma for the front and the rear axle [N s]."""
        weight = low_speed_weight(speed, self._parameters.low_speed)
        return (self._damping_front * weight * self._sigma_front,
                self._damping_rear * weight * self._sigma_rear)

    def _speed_terms(self, speed):
        """
        Return what every step at this speed shares (kept for the next).

        The damping of eq V5 and the rear axle's entries of J, which
        depend on nothing but the speed and the settings.
        """
        if speed != self._speed_key:
            b, sigma_r = self._b, self._sigma_rear
            damp_f, damp_r = self._damping(speed)
            ss = -abs(speed) / sigma_r  # d(ds_r/dt)/ds_r
            self._speed_key = speed
            self._speed_values = (damp_f, damp_r, -damp_r * ss,
                                  -damp_r / sigma_r, damp_r * b / sigma_r,
                                  ss, rolling_share(
                                      speed, self._parameters.low_speed))
        return self._speed_values

    def _advance(self, cos_steer, sin_steer, speed, h):
        """
        One exponential Rosenbrock-Euler step [HO] of length h (eq V6).

        x + h phi1(h J) f(x): exact for a linear tire with the inputs held;
        J is exact but for the tires' slopes (VehicleAxles.slopes).  f(x) uses
        the tire forces kept from the last evaluation.  h J is built here
        entry by entry: its rows for the slips (eq S4) are half zeros, and
        the rear axle's entries are kept per speed (``_speed_terms``).
        """
        a, b = self._a, self._b
        sigma_f, sigma_r = self._sigma_front, self._sigma_rear
        damp_f, damp_r, damp_r_ss, drv, drr, ss, rolling = \
            self._speed_terms(speed)
        # The slips are scaled by 4 in h f and h J (s' = 4 s; h J' = D^-1 h
        # J D, D = diag(1, 1, 1/4, 1/4)): exact in binary, and it shrinks
        # the 1-norm that picks the series' terms (13 -> 11 at 20 m/s, 12
        # -> 9 at 5 m/s), the slips' columns being the largest.
        hrv, hrr, hss = h / sigma_r * 4.0, -b * h / sigma_r * 4.0, h * ss
        hv, hm, hi = h * speed, h / self._mass, h / self._yaw_inertia
        lateral_speed, yaw_rate, front_slip, rear_slip = self._state
        tires = self._tires
        # eqs S1-S2 for the front axle, S4 for both (as _derivative)
        front_lateral = lateral_speed + a * yaw_rate
        along = speed * cos_steer + front_lateral * sin_steer
        across = front_lateral * cos_steer - speed * sin_steer
        front_rate = (across - abs(along) * front_slip) / sigma_f
        rear_rate = (lateral_speed - b * yaw_rate
                     - abs(speed) * rear_slip) / sigma_r
        # eqs V3, V5, V1-V2, V8: the rate f(x), times h
        front_force = tires[0] - damp_f * front_rate
        rear_force = tires[2] - damp_r * rear_rate
        side = front_force * cos_steer
        v0 = (side + rear_force) * hm - hv * yaw_rate
        v1 = (a * side - b * rear_force
              + rolling * (tires[1] + tires[3])) * hi
        v2, v3 = h * front_rate * 4.0, h * rear_rate * 4.0
        # h J: rows for ds_f/dt and ds_r/dt (eq S4)
        g = (cos_steer - math.copysign(sin_steer, along) * front_slip
             ) / sigma_f  # d(ds_f/dt)/dv_y; d/dr is a g
        ff = -abs(along) / sigma_f  # d(ds_f/dt)/ds_f
        hg, hff = h * g * 4.0, h * ff
        # and for v_y and r, with the axle forces' slopes (eqs V3, V5)
        (slope_f, moment_f, slope_r, moment_r), by_yaw = self._axles.slopes(
            tires, self._previous, self._state, speed, (cos_steer, rolling))
        slope_f -= damp_f * ff  # dF_f/ds_f
        slope_r += damp_r_ss
        dfv = -damp_f * g * cos_steer  # cos(delta) dF_f/dv_y
        side_f = cos_steer * slope_f
        j00, j10 = (dfv + drv) * hm, (a * dfv - b * drv) * hi
        j01 = (a * dfv + drr + by_yaw[0]) * hm - hv  # by_yaw: eq V7's loads
        j02, j03 = side_f * hm * 0.25, slope_r * hm * 0.25
        j11 = (a * a * dfv - b * drr + by_yaw[1]) * hi
        j12 = (a * side_f + rolling * moment_f) * hi * 0.25
        j13 = (rolling * moment_r - b * slope_r) * hi * 0.25
        norm = max(abs(j00) + abs(j10) + abs(hg) + abs(hrv),
                   abs(j01) + abs(j11) + abs(a * hg) + abs(hrr),
                   abs(j02) + abs(j12) + abs(hff),
                   abs(j03) + abs(j13) + abs(hss))
        if norm <= TAYLOR_LIMIT:  # phi1's series, as many terms as it needs
            w0, w1, w2, w3 = v0, v1, v2, v3
            for inverse in INVERSES[:bisect_left(TERM_NORMS, norm)]:
                v0, v1, v2, v3 = (
                    inverse * (j00 * v0 + j01 * v1 + j02 * v2 + j03 * v3),
                    inverse * (j10 * v0 + j11 * v1 + j12 * v2 + j13 * v3),
                    inverse * (hg * (v0 + a * v1) + hff * v2),
                    inverse * (hrv * v0 + hrr * v1 + hss * v3))
                w0 += v0
                w1 += v1
                w2 += v2
                w3 += v3
        else:
            w0, w1, w2, w3 = _pade_increment(
                ((j00, j01, j02, j03), (j10, j11, j12, j13), (hg, a, hff),
                 (hrv, hrr, hss)), (v0, v1, v2, v3), norm)
        limit = self._slip_limit
        front_slip, rear_slip = front_slip + 0.25 * w2, rear_slip + 0.25 * w3  # s'
        return (lateral_speed + w0, yaw_rate + w1,
                max(-limit, min(limit, front_slip)),  # eq S5
                max(-limit, min(limit, rear_slip)))

    def _report(self, steer_angle, speed):
        cos_steer, sin_steer = math.cos(steer_angle), math.sin(steer_angle)
        (lateral_rate, _, _, _, front_force, rear_force, along,
         across) = self._derivative(self._state, self._tires, cos_steer,
                                    sin_steer, speed)
        lateral_speed, yaw_rate, front_slip, rear_slip = self._state
        return VehicleOutputs(
            lateral_speed=lateral_speed, yaw_rate=yaw_rate,
            lateral_acceleration=lateral_rate + speed * yaw_rate,
            front_slip_angle=math.atan(front_slip),
            front_kinematic_slip_angle=kinematic_slip_angle(along, across),
            rear_slip_angle=math.atan(rear_slip),
            front_lateral_force=0.5 * front_force,
            front_aligning_moment=0.5 * self._tires[1],
            rear_lateral_force=0.5 * rear_force,
            front_vertical_load=self._front_load)

    def _new_speed(self, speed):
        """Re-evaluate the tires at the loads of a_y = V_x r of a new V_x."""
        previous = self._previous
        lateral_speed, yaw_rate, front_slip, rear_slip = self._state
        self._tires, cross = self._axles.evaluate(
            (front_slip, rear_slip), yaw_rate, speed,
            cross=None if previous is None else previous[:2])
        if previous is not None:
            self._previous = previous[:4] + (cross,)

    def rate(self, state, steer_angle: float,
             longitudinal_speed: float) -> tuple:
        """
        Return d(state)/dt of eqs V1-V5 at any state: f(x, u, p).

        Parameters
        ----------
        state : sequence of float
            (v_y [m/s], r [rad/s], s_f [-], s_r [-]).
        steer_angle : float
            Road-wheel steer angle delta [rad].
        longitudinal_speed : float
            V_x [m/s].

        Returns
        -------
        tuple of float
            (dv_y/dt [m/s^2], dr/dt [rad/s^2], ds_f/dt [1/s], ds_r/dt
            [1/s]), for reference solvers.

        """
        state = tuple(float(x) for x in state)
        return self._derivative(
            state, self._axles.evaluate(state[2:], state[1],
                                        longitudinal_speed)[0],
            math.cos(steer_angle), math.sin(steer_angle),
            longitudinal_speed)[:4]

    def step(self, steer_angle: float, longitudinal_speed: float, dt: float,
             substeps: int = 1, report: bool = True) -> VehicleOutputs:
        """
        Advance by dt with the steer angle and the speed held.

        Parameters
        ----------
        steer_angle : float
            Road-wheel steer angle delta [rad], |delta| < pi/2.
        longitudinal_speed : float
            V_x [m/s], either sign.
        dt : float
            The interval [s], >= 0.
        substeps : int
            The interval is taken in this many equal steps.
        report : bool
            False returns None and leaves the outputs to be built when
            ``outputs`` is read (a caller that reads ``state`` every step
            saves a fifth of the step).

        Returns
        -------
        VehicleOutputs or None
            The outputs at the end (SI units).  Non-finite input,
            |steer_angle| >= pi/2, a negative dt or a bad substeps count
            raise ValueError, and so does a step whose result would not
            be finite: the state is kept.

        """
        if not (math.isfinite(steer_angle) and math.isfinite(dt)
                and math.isfinite(longitudinal_speed)) or dt < 0.0 \
                or abs(steer_angle) >= 0.5 * math.pi:
            raise ValueError(
                'step needs a finite steer_angle within +-pi/2, a finite '
                f'longitudinal_speed and a finite dt >= 0, got steer_angle='
                f'{steer_angle!r}, longitudinal_speed='
                f'{longitudinal_speed!r}, dt={dt!r}')
        if type(substeps) is not int or substeps < 1:  # bool refused
            raise ValueError(f'substeps must be an integer >= 1, got '
                             f'{substeps!r}')
        saved = (self._state, self._tires, self._outputs, self._inputs,
                 self._previous)
        try:
            if dt > 0.0:
                if longitudinal_speed != self._inputs[1] and self._transfer:
                    self._new_speed(longitudinal_speed)
                h = dt / substeps
                cos_steer = math.cos(steer_angle)
                sin_steer = math.sin(steer_angle)
                for _ in range(substeps):
                    state = self._advance(cos_steer, sin_steer,
                                          longitudinal_speed, h)
                    old = self._state
                    self._state = state
                    tires, cross = self._axles.evaluate(
                        state[2:], state[1], longitudinal_speed,
                        cross=old[2:])
                    self._previous = (old[2], old[3],
                                      longitudinal_speed * old[1],
                                      self._tires, cross)
                    self._tires = tires
            self._inputs = (steer_angle, longitudinal_speed)
            if report:
                self._outputs = self._report(steer_angle, longitudinal_speed)
                if not math.isfinite(sum(self._outputs)):  # NaN or inf
                    raise OverflowError
            else:
                self._outputs = None
                if not math.isfinite(sum(self._state) + sum(self._tires)):
                    raise OverflowError
        except (OverflowError, ValueError, ZeroDivisionError,
                np.linalg.LinAlgError) as error:
            (self._state, self._tires, self._outputs, self._inputs,
             self._previous) = saved
            raise ValueError(
                f'step overflowed with steer_angle={steer_angle!r}, '
                f'longitudinal_speed={longitudinal_speed!r}, dt={dt!r}; '
                f'state kept ({error})') from None
        return self._outputs
