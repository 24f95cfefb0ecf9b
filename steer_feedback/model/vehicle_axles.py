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
The single-track vehicle's two axles: tire pairs at their loads (eq V7).

For steer_feedback.model.vehicle: each axle's side force and aligning
moment from its two tires at their loads (eqs V3, V4, V7), the secant
slopes of both in the slip and in the yaw rate (the step's Jacobian, eq
V6), and eq V8's factor on the aligning moments in the yaw balance.
Pure model: no ROS import, SI units.  Equations: docs/slip_and_vehicle.md.
"""

import math

from steer_feedback.model.jagt import low_speed_weight


def rolling_share(speed, low_speed):
    """
    Return eq V8's factor on the aligning moments in the yaw balance [-].

    sign(V_x) (1 - w(V_x)), w of eq V5: 0 at standstill (the pneumatic
    trail builds up only as the tire rolls), 1 beyond low_speed, -1
    reversing (the trail lies behind the contact centre in the direction
    of travel, ahead of it in the wheel's x: M_z = -M_z0).

    Parameters
    ----------
    speed : float
        V_x [m/s].
    low_speed : float
        V_low of eq V5 [m/s].

    Returns
    -------
    float
        The factor, within [-1, 1].

    """
    return math.copysign(1.0 - low_speed_weight(speed, low_speed), speed)


class VehicleAxles:
    """
    The front and rear axle's tires for VehicleModel.

    Parameters
    ----------
    side_slips : tuple
        The front and rear tire's ``side_slip(slip_angle, vertical_load)``.
    static_loads : tuple of float
        One front and one rear tire's static load [N].
    wheel_loads : callable or None
        VehicleParameters.wheel_loads, or None for the static loads.
    mirrored : bool
        VehicleParameters.mirrored_pairs.
    geometry : tuple of float
        (a, b [m], the front and rear axle's cornering stiffness [N/rad]).

    """

    def __init__(self, side_slips, static_loads, wheel_loads, mirrored,
                 geometry):
        self._front, self._rear = side_slips
        self._front_load, self._rear_load = static_loads
        self._wheel_loads, self._mirrored = wheel_loads, mirrored
        self._a, self._b, self._stiffness_front, self._stiffness_rear = \
            geometry

    def _pair(self, side_slip, angle, left_load, right_load):
        """
        Return one axle's (Fy, Mz) [N, N m]: its two tires at their loads.

        The left tire is the file's; the right the same (twice the file's
        tire when the loads are equal) or, with mirrored pairs, its mirror
        image (eq V4): F(alpha, F_zl) - F(-alpha, F_zr), and the same for
        Mz.  A lifted tire (0 N) carries nothing.
        """
        if right_load == left_load and not self._mirrored:
            force, moment = side_slip(angle, left_load)
            return 2.0 * float(force), 2.0 * float(moment)
        force, moment = (side_slip(angle, left_load) if left_load > 0.0
                         else (0.0, 0.0))
        other_force, other_moment = (
            side_slip(-angle if self._mirrored else angle, right_load)
            if right_load > 0.0 else (0.0, 0.0))
        if self._mirrored:
            return float(force - other_force), float(moment - other_moment)
        return float(force + other_force), float(moment + other_moment)

    def evaluate(self, slips, yaw_rate, speed, cross=None):
        """
        Return both axles at alpha' = atan(s): (Fy_f, Mz_f, Fy_r, Mz_r).

        Parameters
        ----------
        slips : tuple of float
            (s_f, s_r) [-].
        yaw_rate, speed : float
            r [rad/s] and V_x [m/s]: the loads of eq V7 at a_y = V_x r.
        cross : tuple of float, optional
            Other slips (s_f, s_r) to evaluate at the same loads.

        Returns
        -------
        tuple
            (the axles [N, N m], the same at cross's slips, or None
            without cross or load transfer).

        """
        front, rear = self._front, self._rear
        if self._wheel_loads is None:
            front_loads = (self._front_load,) * 2
            rear_loads = (self._rear_load,) * 2
        else:
            front_loads, rear_loads = self._wheel_loads(speed * yaw_rate)
        tires = (self._pair(front, math.atan(slips[0]), *front_loads)
                 + self._pair(rear, math.atan(slips[1]), *rear_loads))
        if cross is None or self._wheel_loads is None:
            return tires, None
        return tires, (self._pair(front, math.atan(cross[0]), *front_loads)
                       + self._pair(rear, math.atan(cross[1]), *rear_loads))

    def slopes(self, tires, previous, state, speed, steer):
        """
        Return the slopes of (F_f, M_f, F_r, M_r) in s, and J's terms in r.

        The secants through the last two evaluated states, in two legs:
        the slips changed at this step's loads, then the loads (eq V7)
        changed with a_y = V_x r at the last step's slips (times V_x for
        d/dr); else the linear tire's C / (1 + s^2), no M_z slope and
        none in r.  A secant between the states of two steps is the slope
        half a step back: an O(h) error in J, which keeps the step second
        order.

        Parameters
        ----------
        tires : tuple of float
            The axles at the state (``evaluate``).
        previous : tuple or None
            (s_f, s_r, V_x r, the axles) of the step before and the axles
            at its slips with this step's loads; None: no secant.
        state : tuple of float
            (v_y, r, s_f, s_r).
        speed : float
            V_x [m/s].
        steer : tuple of float
            (cos delta, eq V8's factor).

        Returns
        -------
        tuple
            ((dF_f/ds_f, dM_f/ds_f, dF_r/ds_r, dM_r/ds_r), (d/dr of the
            lateral force F_f cos delta + F_r [N s/rad], d/dr of the yaw
            moment [N m s/rad])).

        """
        _, yaw_rate, front_slip, rear_slip = state
        slope_f = self._stiffness_front / (1.0 + front_slip * front_slip)
        slope_r = self._stiffness_rear / (1.0 + rear_slip * rear_slip)
        moment_f = moment_r = force_by_yaw = moment_by_yaw = 0.0
        if previous is not None:
            old_front, old_rear, old_acceleration, old, cross = previous
            acceleration = speed * yaw_rate
            if cross is None:  # no load transfer: the loads did not move
                cross = old
            elif abs(acceleration - old_acceleration) > 1e-12:
                change = speed / (acceleration - old_acceleration)
                front = (cross[0] - old[0]) * change * steer[0]
                rear = (cross[2] - old[2]) * change
                force_by_yaw = front + rear
                moment_by_yaw = (self._a * front - self._b * rear + steer[1]
                                 * (cross[1] - old[1] + cross[3] - old[3])
                                 * change)
            # rounding in the difference of two forces of ~1e3 N is ~1e-13
            # N: past ds = 1e-12 a secant is good to better than 1 N/rad
            change = front_slip - old_front
            if abs(change) > 1e-12:
                slope_f = (tires[0] - cross[0]) / change
                moment_f = (tires[1] - cross[1]) / change
            change = rear_slip - old_rear
            if abs(change) > 1e-12:
                slope_r = (tires[2] - cross[2]) / change
                moment_r = (tires[3] - cross[3]) / change
        return ((slope_f, moment_f, slope_r, moment_r),
                (force_by_yaw, moment_by_yaw))
