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
The message side of FeedbackLoop: each input's value checked and held.

FeedbackLoop takes these methods from LoopInputs; the states they feed
(the InputStates, the derived rates, the source arbiter) and the config
are the loop's, made in FeedbackLoop.__init__.  Each message is checked
first, then passes sources.SourceArbiter: a quantity is fed by one of its
sources at a time, and only a message that would be accepted counts as
its source being heard, so a source whose messages are all refused never
takes a quantity, and loses it after input.timeout (issue 20 item 8).
Every method returns None when the value was taken (or ignored, another
source being in use), else the reason it was refused, counted in the
input's ``rejected``.
"""

from steer_feedback.feedback.inputs import refusal
from steer_feedback.feedback.sources import (HAND_WHEEL, MOTION, SPEED,
                                             STEER)


def _refused(state, reason):
    """Count a refusal in state.rejected and return its reason."""
    state.rejected[reason] = state.rejected.get(reason, 0) + 1
    return reason


class LoopInputs:
    """FeedbackLoop's input methods (see FeedbackLoop for its state)."""

    def on_angle(self, value, now):
        """
        Take the road-wheel steer angle.

        Parameters
        ----------
        value : float
            Mean road-wheel angle [rad], positive left (REP 103).
        now : float
            Arrival time [s] on the loop's clock.

        Returns
        -------
        str or None
            None if taken or ignored, else why it was refused.

        """
        return self._from_topic(self._angle, STEER, value, now,
                                self._take_angle)

    def _from_topic(self, state, quantity, value, now, take=None):
        """
        Check a topic's value, then feed it if the topic feeds quantity.

        Refused: counted in state.rejected, the reason returned.  Else
        None when another source is in use (counted as ignored), or
        what ``take`` (default state.accept) returns of (value, now).
        """
        reason = refusal(value, state.limit)
        if reason is not None:
            return _refused(state, reason)
        if not self._arbiter.admit(quantity, 'topic', now):
            return None  # another source is in use: counted as ignored
        return (take or state.accept)(value, now)

    def _take_angle(self, value, now):
        reason = self._angle.accept(value, now)
        config = self.config
        if reason is None and config.rate_source != 'topic':
            self._angle_rate.update(self._angle.value, now,
                                    config.rate_filter_time_constant,
                                    config.max_rate)
        return reason

    def on_rate(self, value, now):
        """
        Take the road-wheel steer rate.

        Parameters
        ----------
        value : float
            Steer rate [rad/s], positive to the left.
        now : float
            Arrival time [s].

        Returns
        -------
        str or None
            As on_angle.

        """
        return self._from_topic(self._rate, STEER, value, now)

    def on_steering_joint(self, position, velocity, now):
        """
        Take the steering joint of a JointState.

        With config.steering_joint_angle 'hand_wheel' the joint is the
        hand wheel, taken to the road wheels through the steering ratio.

        Parameters
        ----------
        position : float
            The joint's angle [rad]: the road-wheel angle, or the
            hand-wheel angle.
        velocity : float or None
            Its rate [rad/s], or None when the message has none (the rate
            is then derived from the angle).
        now : float
            Arrival time [s].

        Returns
        -------
        str or None
            None if taken or ignored, else why it was refused.

        """
        cfg = self.config
        if cfg.steering_joint_angle == 'hand_wheel':
            reason = refusal(position, cfg.max_hand_wheel_angle) or (
                None if velocity is None
                else refusal(velocity, cfg.max_hand_wheel_rate))
            if reason is not None:
                return _refused(self._angle, reason)
            system = self.axle.system
            if velocity is not None:
                velocity = velocity * system.angle_gain(position)
            position = system.road_wheel_angle(position)
        if velocity is not None:
            reason = refusal(velocity, cfg.max_rate)
            if reason is not None:
                return _refused(self._rate, reason)
        reason = refusal(position, self._angle.limit)
        if reason is not None:
            return _refused(self._angle, reason)
        if not self._arbiter.admit(STEER, 'joint_state', now):
            return None
        reason = self._take_angle(position, now)
        if reason is None and velocity is not None:
            reason = self._rate.accept(velocity, now)
        return reason

    def on_speed(self, value, now):
        """
        Take the rolling speed.

        Parameters
        ----------
        value : float
            Wheel speed [m/s], negative reversing.
        now : float
            Arrival time [s].

        Returns
        -------
        str or None
            As on_angle.

        """
        return self._from_topic(self._speed, SPEED, value, now)

    def on_hand_wheel(self, position, velocity, now):
        """
        Take the force-feedback device's hand-wheel motion.

        While it is fresh the steering system's friction, damping and end
        stops act on this motion; without it, on the road wheels' through
        the ratio.

        Parameters
        ----------
        position : float
            Hand-wheel angle [rad], positive to the left
            (counter-clockwise as the driver sees it).
        velocity : float or None
            Hand-wheel rate [rad/s], or None (then derived from the
            angle).
        now : float
            Arrival time [s].

        Returns
        -------
        str or None
            None if taken, else why it was refused.

        """
        if velocity is not None:
            reason = refusal(velocity, self.config.max_hand_wheel_rate)
            if reason is not None:
                return _refused(self._hand_rate, reason)
        reason = self._hand_angle.accept(position, now)
        if reason is not None:
            return reason
        self._arbiter.admit(HAND_WHEEL, 'joint_state', now)
        if velocity is None:
            self._hand_angle_rate.update(
                self._hand_angle.value, now,
                self.config.rate_filter_time_constant,
                self.config.max_hand_wheel_rate)
            return None
        return self._hand_rate.accept(velocity, now)

    def on_odometry(self, longitudinal_speed, lateral_speed, yaw_rate, now):
        """
        Take the vehicle's velocity (odometry).

        The twist of nav_msgs/Odometry in the child frame (REP 103),
        checked against input.max_speed and input.max_yaw_rate; a refused
        message changes nothing but its count.  It is the velocity of
        the point config.odometry_x [m] forward of the centre of mass,
        moved there: lateral - yaw_rate * odometry_x.

        Parameters
        ----------
        longitudinal_speed : float
            Velocity along the vehicle's x [m/s].
        lateral_speed : float
            Velocity along its y, left [m/s], at the odometry's point.
        yaw_rate : float
            Angular velocity about z, up [rad/s].
        now : float
            Arrival time [s].

        Returns
        -------
        str or None
            None if taken or ignored, else why it was refused.

        """
        return self._on_motion('odometry', self._odometry,
                               (longitudinal_speed, lateral_speed, yaw_rate),
                               now)

    def on_twist(self, longitudinal_speed, lateral_speed, yaw_rate, now):
        """
        Take the vehicle's twist (geometry_msgs/TwistStamped).

        The same quantities and checks as on_odometry.

        Parameters
        ----------
        longitudinal_speed, lateral_speed, yaw_rate : float
            The velocity of the odometry's point in the vehicle's frame,
            x and y [m/s] and about z [rad/s], as for on_odometry.
        now : float
            Arrival time [s].

        Returns
        -------
        str or None
            As on_odometry.

        """
        return self._on_motion('twist', self._twist,
                               (longitudinal_speed, lateral_speed, yaw_rate),
                               now)

    def _on_motion(self, source, state, motion, now):
        """Feed (u, v, r) and the speed from a source, each if in use."""
        longitudinal_speed, lateral_speed, yaw_rate = motion
        arbiter, cfg = self._arbiter, self.config
        reason = refusal(longitudinal_speed, cfg.max_speed) or refusal(
            lateral_speed, cfg.max_speed) or refusal(yaw_rate,
                                                     cfg.max_yaw_rate)
        if reason is not None:
            return _refused(state, reason)  # whichever source is in use
        # The velocity of the odometry's point (x forward of the centre of
        # mass) moved rigidly to the centre of mass: v_cm = v - r x.
        lateral_speed = lateral_speed - yaw_rate * cfg.odometry_x
        if arbiter.admit(MOTION, source, now):
            reason = state.accept_odometry(longitudinal_speed, lateral_speed,
                                           yaw_rate, now)
        if reason is None and arbiter.admit(SPEED, source, now):
            reason = self._speed.accept(longitudinal_speed, now)
        return reason

    def sources(self, now):
        """
        Return which source feeds each quantity.

        Parameters
        ----------
        now : float
            The time [s] to judge "publishing" at.

        Returns
        -------
        dict
            {quantity: sources.SourceStatus} for 'steer', 'speed',
            'motion' and 'hand_wheel'.

        """
        return self._arbiter.status(now)
