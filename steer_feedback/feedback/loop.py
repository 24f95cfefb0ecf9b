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
The feedback loop: inputs in, model step, torque out, with no ROS import.

The node's timer and the offline bag replay both drive this one class, so
what a replay shows is what the node does.  Times are seconds on whatever
clock the caller uses (the node's ROS clock, or a bag's time base).

A tick is four steps, in the spirit of Chrono's Synchronize / Advance:
  inputs.sample_inputs       rate source, interval means, staleness
  integration.integrate      exact contact-patch sub-steps over the interval
  front_axle.FrontAxle       (config.steering_system, the default) the two
                             front tires: slips, loads, Magic Formula forces
                             (config.aligning), combined friction, the
                             steering axes and the steering system: the
                             hand-wheel torque
  or road_wheel.RoadWheel    (steering_system False) one steered tire at
                             speed: its moment about the steering axis
  output.shape_output        gain, clamp, fade, slew, hard clamp; the effort
and the loop holds the state between them (the models, the inputs, the
torque sent and the fade).  With config.steering_system and
config.aligning both False the third step is skipped and the loop is the
paper's alone.  The input methods (on_angle, ...) are in loop_inputs.
"""

from dataclasses import replace
import math
from typing import NamedTuple, Optional

from steer_feedback.feedback.config import FeedbackConfig
from steer_feedback.feedback.front_axle import FrontAxle
from steer_feedback.feedback.inputs import (ANGLE, AngleRate, InputSample,
                                            InputState, ODOMETRY,
                                            OdometryState, RATE,
                                            sample_inputs, SPEED)
from steer_feedback.feedback.integration import capped_substeps, integrate
from steer_feedback.feedback.link import LinkBlends
from steer_feedback.feedback.loop_inputs import LoopInputs
from steer_feedback.feedback.output import (effort, fade_out_torque,
                                            shape_output)
from steer_feedback.feedback.road_wheel import RoadWheel
from steer_feedback.feedback.sources import (MOTION, SourceArbiter, SPEED as
                                             SPEED_QUANTITY, STEER)
from steer_feedback.feedback.tick_result import TickResult
from steer_feedback.model import (ParameterError, SteeringMomentModel,
                                  TireParameters)

# The names of the further inputs' states (FeedbackLoop.inputs).
TWIST, HAND_WHEEL_ANGLE, HAND_WHEEL_RATE = ('twist', 'hand_wheel_angle',
                                            'hand_wheel_rate')


class _Tick(NamedTuple):
    """One tick's interval and what drives it, for the stages."""

    now: float  # s, the tick's time
    last: Optional[float]  # s, the previous tick's; None on the first
    dt: float  # s, now - last (0 on the first)
    inputs: InputSample  # sample_inputs of the tick
    substeps: int  # contact-patch sub-steps taken


def _stage_settings(config):
    """Return what RoadWheel.configure takes from a config."""
    return (config.front_tire, config.rear_tire,
            config.file_friction_coefficient, config.vehicle,
            config.relaxation_length, config.front_axle_distance,
            config.rear_axle_distance, config.combined_friction)


class FeedbackLoop(LoopInputs):
    """
    The steering feedback loop around SteeringMomentModel.

    Feed it the inputs (the on_* methods of loop_inputs.LoopInputs) and
    call ``tick`` at the output rate; it returns the TickResult to publish.

    Parameters
    ----------
    tire : model.TireParameters, optional
        The contact-patch tire and road (SI units); the paper's by default.
    config : FeedbackConfig, optional
        The loop's settings; FeedbackConfig() by default.

    Attributes
    ----------
    model, right_model : model.SteeringMomentModel
        The left (or only) and the right front contact patch.
    road_wheel : road_wheel.RoadWheel
        The at-speed stage (config.steering_system False).
    axle : front_axle.FrontAxle
        The steered-axle stage (config.steering_system True).
    inputs : dict
        {name: inputs.InputState}: 'angle', 'rate', 'speed', 'odometry',
        'twist', 'hand_wheel_angle', 'hand_wheel_rate'.
    config : FeedbackConfig
        The settings in use.
    last : TickResult
        The latest result (of tick or fade_out).
    ticks, clock_resets, capped_ticks : int
        Ticks run, clock jumps back, ticks whose sub-steps were lengthened.

    """

    def __init__(self, tire: TireParameters = None,
                 config: FeedbackConfig = None):
        self.model = SteeringMomentModel(tire)  # the left front tire's
        self.right_model = SteeringMomentModel(self.model.tire)
        self.inputs = {ANGLE: InputState(), RATE: InputState(),
                       SPEED: InputState(), ODOMETRY: OdometryState(),
                       TWIST: OdometryState(),
                       HAND_WHEEL_ANGLE: InputState(),
                       HAND_WHEEL_RATE: InputState()}
        self._angle, self._rate, self._speed, self._odometry = (
            self.inputs[ANGLE], self.inputs[RATE], self.inputs[SPEED],
            self.inputs[ODOMETRY])
        self._twist = self.inputs[TWIST]
        self._hand_angle = self.inputs[HAND_WHEEL_ANGLE]
        self._hand_rate = self.inputs[HAND_WHEEL_RATE]
        self._hand_angle_rate = AngleRate()
        self._arbiter = SourceArbiter()
        self.config = self.road_wheel = self.axle = None
        self._steer_angle = 0.0  # rad, the angle the slip was driven with
        self.link = LinkBlends()  # station: a late speed and mu ramp in
        self._configure(config if config is not None else FeedbackConfig())
        self._angle_rate = AngleRate()
        self._last_tick = None
        self._torque = 0.0
        self._fade = 0.0
        self._fade_out_from = None  # |torque| when fade_out began
        self._enabled = True
        self._reset_requested = False
        self.ticks = 0
        self.clock_resets = 0
        self.capped_ticks = 0  # ticks whose sub-steps were lengthened
        self.last = TickResult(
            torque=0.0, moment=0.0, steer_rate=0.0, speed=0.0,
            rate_source='none', fade=0.0, saturated=False,
            stale=(ANGLE, RATE, SPEED), substeps=0)

    # -- settings, applied between ticks --------------------------------
    def set_tire(self, tire: TireParameters):
        """
        Take new tire or road parameters at the next step boundary.

        Parameters
        ----------
        tire : model.TireParameters
            The contact-patch tire and road (SI units).

        Returns
        -------
        None

        """
        tire = self.link.begin_tire(self.model.tire, tire)  # a mu ramps
        self.model.set_tire(tire)
        self.right_model.set_tire(tire)
        self.road_wheel.configure(self.config, self.model.tire)
        self.axle.configure(self.config, self.model.tire)

    def _ramp_tire(self, tire):
        """Take a step of a mu ramp: the patches and the stage in use."""
        self.model.set_tire(tire)
        self.right_model.set_tire(tire)
        stage = self.axle if self.config.steering_system else self.road_wheel
        stage.configure(self.config, self.model.tire)  # the other: later

    def set_config(self, config: FeedbackConfig):
        """
        Take new settings between ticks.

        Parameters
        ----------
        config : FeedbackConfig
            The new settings; its hard_max_torque [N m] must be the one in
            use (fixed at construction).

        Returns
        -------
        None

        Raises
        ------
        ParameterError
            If hard_max_torque differs.

        """
        if config.hard_max_torque != self.config.hard_max_torque:
            raise ParameterError(
                'hard_max_torque', config.hard_max_torque,
                '{field} is read-only after start-up')
        self._configure(config)

    def _configure(self, config):
        old, self.config = self.config, config
        timeout = config.input_timeout
        self._angle.configure(config.max_angle, timeout)
        self._rate.configure(config.max_rate, timeout)
        self._speed.configure(config.max_speed, config.speed_timeout)
        for motion in (self._odometry, self._twist):
            motion.configure(config.max_speed, config.motion_timeout)
            motion.yaw_rate_limit = config.max_yaw_rate
        self._hand_angle.configure(config.max_hand_wheel_angle, timeout)
        self._hand_rate.configure(config.max_hand_wheel_rate, timeout)
        self.link.configure(config.link_blend_time)
        self._arbiter.configure({STEER: config.steer_source,
                                 SPEED_QUANTITY: config.speed_source,
                                 MOTION: config.motion_source}, timeout)
        if self.road_wheel is None:
            self.road_wheel = RoadWheel(config, self.model.tire)
            self.axle = FrontAxle(config, self.model.tire)
        else:
            if _stage_settings(config) != _stage_settings(old):
                self.road_wheel.configure(config, self.model.tire)
            if config != old:
                self.axle.configure(config, self.model.tire)
        if old is not None and config.aligning and not old.aligning:
            self.road_wheel.reset()  # switched on: from a relaxed tire
        if old is not None and (config.steering_system
                                != old.steering_system):
            # the road of a mu ramp's steps; from relaxed tires: the two
            # patches start alike
            self.road_wheel.configure(config, self.model.tire)
            self.model.reset()
            self.right_model.reset()
            self.axle.reset()
        if not (config.steering_system or (config.aligning
                                           and config.combined_friction)):
            self.model.set_limit_scale(1.0)

    def update_config(self, **changes):
        """
        Change some settings between ticks, validated as a whole.

        Parameters
        ----------
        **changes
            FeedbackConfig fields and their new values (SI units).

        Returns
        -------
        None

        """
        self.set_config(replace(self.config, **changes))

    # -- commands ----------------------------------------------------------
    def request_reset(self):
        """
        Zero the contact patches' twist at the next tick.

        The output slews to the new torque.

        Returns
        -------
        None

        """
        self._reset_requested = True

    def set_enabled(self, enabled: bool):
        """
        Fade the output out (False) or back in (True) over fade_time.

        Parameters
        ----------
        enabled : bool
            Whether the output is to be on.

        Returns
        -------
        None

        """
        self._enabled = bool(enabled)

    @property
    def enabled(self):
        """bool: False while the output is disabled (set_enabled)."""
        return self._enabled

    @property
    def torque(self):
        """float: the last torque command sent [N m] (tick or fade_out)."""
        return self._torque

    def _restart_time(self, now):
        """Forget what belongs to the old time base (clock went back)."""
        self.clock_resets += 1
        self.model.reset()
        self.right_model.reset()
        self.road_wheel.reset()
        self.axle.reset()
        self._steer_angle = 0.0
        for state in self.inputs.values():
            state.forget_after(now)
        self._angle_rate.reset()
        self._hand_angle_rate.reset()
        self._arbiter.forget_after(now)

    # -- the tick ------------------------------------------------------------
    def tick(self, now) -> TickResult:
        """
        Integrate up to now, then compute the torque to publish.

        A time before the previous tick's (a clock that went back) starts
        a new time base; a time that is not finite returns the last result
        unchanged.

        Parameters
        ----------
        now : float
            The tick's time [s] on the loop's clock.

        Returns
        -------
        TickResult
            What to publish: the torque [N m], the effort, the moments
            [N m] and the state of the inputs.

        """
        if not math.isfinite(now):  # a broken clock: publish what we had
            return self.last
        last = self._last_tick
        if last is not None and now < last:
            self._restart_time(now)
            last = None
        if self._reset_requested:
            self.model.reset()
            self.right_model.reset()
            self._reset_requested = False
        dt = 0.0 if last is None else now - last
        self._last_tick = now
        self.ticks += 1
        cfg = self.config
        rate, speed_state = self._rate, self._speed

        sample = sample_inputs(rate, self._angle, speed_state,
                               derived_rate=self._angle_rate.rate,
                               config=cfg, now=now)
        sample = sample._replace(speed=self.link.tick(  # a late speed ramps
            now, sample.speed, self._ramp_tire))
        steps = self._integrate(last, now, dt, sample)
        motion = self._motion_state()
        hand = self._hand_wheel_motion(now)
        for state in (rate, self._angle, speed_state, motion,
                      self._hand_rate):
            if state.interval_count:
                state.interval_sum, state.interval_count = 0.0, 0

        tick = _Tick(now=now, last=last, dt=dt, inputs=sample,
                     substeps=steps)
        if cfg.steering_system:
            result = self._axle(tick, motion, hand)
        elif cfg.aligning:
            result = self._at_speed(tick, motion)
        else:
            result = self._paper(tick)
        self._torque = result.torque
        self._fade_out_from = None
        self.last = result
        return result

    def _integrate(self, last, now, dt, sample):
        """Step the contact patch(es) over the tick; return the sub-steps."""
        rate_until = sample.rate_until
        if rate_until is None or not dt > 0.0:
            return 0
        cfg = self.config
        steer_rate, speed = sample.steer_rate, sample.speed
        if cfg.steering_system:
            lever_left, lever_right = self.axle.levers(self._steer_angle)
            steps, capped = integrate(
                self.model, last, now, cfg, steer_rate=steer_rate * lever_left,
                speed=speed, rate_until=rate_until)
            integrate(self.right_model, last, now, cfg,
                      steer_rate=steer_rate * lever_right, speed=speed,
                      rate_until=rate_until)
        else:
            steps, capped = integrate(self.model, last, now, cfg,
                                      steer_rate=steer_rate, speed=speed,
                                      rate_until=rate_until)
        if capped:
            self.capped_ticks += 1
        return steps

    def _motion_state(self):
        """Return the state of the measured motion's source in use."""
        if self._arbiter.in_use(MOTION) == 'twist':
            return self._twist
        return self._odometry

    def _hand_wheel_motion(self, now):
        """(angle, rate) of the device's hand wheel while fresh, else None."""
        hand = self._hand_angle
        if not hand.is_fresh(now, hand.timeout):
            return None
        rate = self._hand_rate
        if rate.is_fresh(now, rate.timeout):
            return hand.value, rate.interval_value()
        return hand.value, self._hand_angle_rate.rate

    def _held_steer(self, tick):
        """Return the mean road-wheel angle over the tick [rad]."""
        angle, now = self._angle, tick.now
        if angle.time is not None and now - angle.time <= angle.timeout:
            steer = angle.current(now)  # reconstructed if slow
        else:
            # no recent angle: the last one moved by the steer rate
            # the contact patch was driven with, within max_angle
            rate_until = tick.inputs.rate_until
            driven = (now if now < rate_until else rate_until) - tick.last
            steer = self._steer_angle
            if driven > 0.0:
                limit = self.config.max_angle
                steer += tick.inputs.steer_rate * driven
                steer = limit if steer > limit else (
                    -limit if steer < -limit else steer)
        self._steer_angle = steer
        return steer

    def _measured_motion(self, motion, fresh, now):
        """Return the measured (u, v, r) if the slip comes from it."""
        slip_source = self.config.slip_source
        if slip_source == 'odometry' or (slip_source == 'auto' and fresh):
            return motion.motion_at(now)
        return None

    def _advance_stage(self, stage, tick, motion):
        """
        Advance RoadWheel or FrontAxle over the tick; return if it moved.

        The steer angle held (or moved by the rate), the motion measured
        while the slip is to come from it, else None (the vehicle model).
        """
        if tick.inputs.rate_until is None or not tick.dt > 0.0:
            return False
        fresh = motion.is_fresh(tick.now, motion.timeout)
        steer = self._held_steer(tick)
        substeps, _ = capped_substeps(tick.dt, self.config)
        stage.advance(tick.dt, steer, tick.inputs.speed,
                      self._measured_motion(motion, fresh, tick.now),
                      substeps)
        return True

    def _stale(self, tick, motion):
        """Return the stale inputs, with odometry if the slip needs it."""
        stale = tick.inputs.stale
        if self.config.slip_source == 'odometry' and not motion.is_fresh(
                tick.now, motion.timeout):
            stale += (ODOMETRY,)
        return stale

    def _output(self, moment, stale, tick):
        """Run the output stage on moment [N m]: (torque, saturated)."""
        goal = 0.0 if stale or not self._enabled else 1.0
        torque, self._fade, saturated = shape_output(
            moment, torque=self._torque, fade=self._fade, goal=goal,
            config=self.config, dt=tick.dt)
        return torque, saturated

    def _paper(self, tick):
        """Run the output stage on the paper's moment alone."""
        moment = self.model.moment
        sample = tick.inputs
        torque, saturated = self._output(moment, sample.stale, tick)
        return TickResult(
            torque=torque, moment=moment, steer_rate=sample.steer_rate,
            speed=sample.speed, rate_source=sample.rate_source,
            fade=self._fade, saturated=saturated, stale=sample.stale,
            substeps=tick.substeps, road_wheel_moment=moment,
            effort=effort(torque, self.config))

    def _at_speed(self, tick, motion):
        """Run the at-speed stage and the output stage of a tick."""
        cfg = self.config
        wheel = self.road_wheel
        if self._advance_stage(wheel, tick, motion) and cfg.combined_friction:
            self.model.set_limit_scale(wheel.limit_scale)
        stale = self._stale(tick, motion)
        moment = self.model.moment
        road_wheel_moment = wheel.moment(moment, cfg.mechanical_trail)
        torque, saturated = self._output(road_wheel_moment, stale, tick)
        sample = tick.inputs
        return TickResult(
            torque=torque, moment=moment, steer_rate=sample.steer_rate,
            speed=sample.speed, rate_source=sample.rate_source,
            fade=self._fade, saturated=saturated, stale=stale,
            substeps=tick.substeps, road_wheel_moment=road_wheel_moment,
            lateral_force=wheel.lateral_force,
            aligning_moment=wheel.aligning_moment,
            slip_angle=wheel.slip_angle, slip_source=wheel.source,
            effort=effort(torque, cfg))

    def _axle(self, tick, motion, hand):
        """Run the steered-axle stage and the output stage of a tick."""
        axle = self.axle
        if self._advance_stage(axle, tick, motion):
            left_scale, right_scale = axle.limit_scales
            self.model.set_limit_scale(left_scale)
            self.right_model.set_limit_scale(right_scale)
        stale = self._stale(tick, motion)
        sample = tick.inputs
        system = axle.system
        if hand is not None:
            hand_angle, hand_rate = hand
            hand_source = 'device'
        else:
            hand_angle = system.hand_wheel_angle(self._steer_angle)
            rate_until = sample.rate_until
            moving = rate_until is not None and tick.now <= rate_until
            hand_rate = (sample.steer_rate / system.angle_gain(hand_angle)
                         if moving else 0.0)
            hand_source = 'road_wheel'
        left_moment, right_moment = self.model.moment, self.right_model.moment
        hand_wheel = axle.hand_wheel_torque((left_moment, right_moment),
                                            hand_angle, hand_rate,
                                            sample.speed, hand is None)
        torque, saturated = self._output(hand_wheel.total, stale, tick)
        left, right = axle.left, axle.right
        return TickResult(
            torque=torque, moment=0.5 * (left_moment + right_moment),
            steer_rate=sample.steer_rate, speed=sample.speed,
            rate_source=sample.rate_source, fade=self._fade,
            saturated=saturated, stale=stale, substeps=tick.substeps,
            road_wheel_moment=axle.road_wheel_moment,
            lateral_force=axle.lateral_force,
            aligning_moment=left.aligning_moment + right.aligning_moment,
            slip_angle=0.5 * (left.slip_angle + right.slip_angle),
            slip_source=axle.source, effort=effort(torque, self.config),
            hand_wheel=hand_wheel, hand_wheel_angle=hand_angle,
            hand_wheel_rate=hand_rate, hand_wheel_source=hand_source,
            left=left, right=right)

    def fade_out(self, dt):
        """
        Return the torque to send when the loop is not ticking normally.

        For a node that shuts down, or that has had neither a tick nor an
        input for input.timeout of steady time: each call moves the last
        torque sent toward zero by at most max(slew_rate, |torque when this
        fade began| / fade_time) x dt, and never by more than max_step, so
        repeated calls reach exactly 0.0 within fade_time (and one call).
        The fade factor becomes 0: a later normal tick fades back in over
        fade_time, without a jump.  The result is remembered as sent.

        Parameters
        ----------
        dt : float
            Time since the previous call or tick [s], >= 0.

        Returns
        -------
        float
            The torque command [N m].

        """
        if self._fade_out_from is None:
            self._fade_out_from = abs(self._torque)
        torque = fade_out_torque(self._torque, self._fade_out_from,
                                 self.config, dt)
        self._torque = torque
        self._fade = 0.0
        self.last = self.last._replace(torque=torque, fade=0.0,
                                       effort=effort(torque, self.config))
        return torque

    def shutdown_torque(self):
        """
        Return the command to send last: zero, remembered as sent.

        Returns
        -------
        float
            0.0 [N m].

        """
        self._torque = 0.0
        self._fade = 0.0
        return 0.0
