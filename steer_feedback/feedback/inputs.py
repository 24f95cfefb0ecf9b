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
The input stage: messages' values in, what drives one tick out.

Per message (O(1), nothing stored but the latest value and a running
sum): ``InputState.accept`` checks the value, holds it and keeps freshness;
``AngleRate.update`` derives the steer rate from the angle.  Per tick:
``sample_inputs``, a pure function, picks the rate source and returns the
interval means and which inputs are stale.

Freshness: an input is fresh while its last trusted message is at most
its timeout old.  The timeout follows the source's observed sample period
(``scaled_timeout``): PERIODS periods, at least the configured timeout
(input.timeout for the steering) and at most CAP times it, so a 10 Hz
steering source is judged over 0.25 s while a 1 kHz one keeps 0.1 s.
After a silence longer than the timeout (and before the first messages)
a message is trusted only once messages have kept arriving over
``revive_span(timeout)`` of arrival time, so a backlog delivered in one
burst after the process was frozen (arrival span ~0 s) cannot make a
dead publisher look alive.  Its values are taken all the same.
"""

from dataclasses import dataclass, field
import math
from typing import NamedTuple, Optional

from steer_feedback.feedback.reconstruct import Reconstruction

ANGLE, RATE, SPEED = 'angle', 'rate', 'speed'
ODOMETRY = 'odometry'
# The rate source a tick reports (TickResult.rate_source): none before the
# first sample of the chosen source.
REPORTED_RATE_SOURCES = ('none', 'topic', 'angle')

_STALE = {  # (rate input, rate fresh, speed fresh) -> stale names
    (name, rate_ok, speed_ok): (() if rate_ok else (name,))
    + (() if speed_ok else (SPEED,))
    for name in (ANGLE, RATE) for rate_ok in (False, True)
    for speed_ok in (False, True)}


PERIODS = 2.5  # a source's timeout in its observed sample periods: one
#                lost message of a 10 Hz source (a 0.2 s gap) passes
CAP = 3.0  # the longest timeout, in configured timeouts (0.3 s shipped)


def scaled_timeout(timeout, period):
    """
    Return an input's timeout [s] for its observed sample period.

    Parameters
    ----------
    timeout : float
        The configured timeout [s] (input.timeout for the steering).
    period : float or None
        The observed sample period [s] (Reconstruction.period), None
        before two samples.

    Returns
    -------
    float
        PERIODS x period, within [timeout, CAP x timeout]: the
        configured timeout for a fast source; 0.25 s for a 10 Hz source
        with the shipped 0.1 s; never more than 0.3 s, however slow.

    """
    if period is None:
        return timeout
    scaled = PERIODS * period
    return timeout if scaled < timeout else min(scaled, CAP * timeout)


def revive_span(input_timeout):
    """
    Return the arrival span [s] that revives an input after a silence.

    min(input_timeout / 2, 0.05 s): a backlog delivered at one instant
    spans ~0 s and cannot make a silent publisher look alive.
    """
    return min(0.5 * input_timeout, 0.05)


@dataclass(slots=True)
class InputState:
    """
    One input topic: what it accepts, its latest value, times and counts.

    Attributes
    ----------
    limit : float
        Largest |value| accepted [SI unit of the input].
    timeout : float
        The timeout [s] in force: scaled_timeout(base_timeout, the
        observed period).
    base_timeout : float
        The configured timeout [s] (input.timeout for the steering).
    span : float
        revive_span(base_timeout) [s].
    value : float
        The latest accepted value [SI unit of the input].
    time : float or None
        Arrival time of the latest accepted message [s]; None: none yet.
    fresh_time : float or None
        Arrival time of the latest trusted message [s].
    run_start : float or None
        First arrival after a silence [s], until the run is trusted.
    interval_sum : float
        Sum of the values accepted since the last tick.
    interval_count : int
        Their number.
    accepted : int
        Messages accepted.
    rejected : dict
        {reason: count} of the messages refused.
    recon : Reconstruction
        The samples, reconstructed between them when the input is slow
        (feedback/reconstruct.py); its observed rate.

    """

    limit: float = math.inf
    timeout: float = 0.1
    base_timeout: float = 0.1
    span: float = 0.05
    value: float = 0.0
    time: Optional[float] = None
    fresh_time: Optional[float] = None
    run_start: Optional[float] = None
    interval_sum: float = 0.0
    interval_count: int = 0
    accepted: int = 0
    rejected: dict = field(default_factory=dict)
    recon: Reconstruction = field(default_factory=Reconstruction)

    def configure(self, limit, timeout):
        """Set the accepted |value| and the input's timeout [s] (span)."""
        self.limit, self.base_timeout = limit, timeout
        self.timeout = scaled_timeout(timeout, self.recon.period)
        self.span = revive_span(timeout)

    def accept(self, value, now, more=()):
        """
        Take value [SI] arrived at now [s]; None, or why it was rejected.

        A rejected value changes nothing but the count of its reason.
        ``more``: further values of the message, checked by the caller,
        reconstructed with it.
        """
        limit = self.limit
        if type(value) is not float and (
                isinstance(value, bool) or not isinstance(value, (int, float))):
            reason = 'not a number'
        elif not -limit <= value <= limit:  # also false for NaN
            reason = 'not finite' if not math.isfinite(value) else \
                'out of range'
        elif not math.isfinite(now):
            reason = 'bad time'
        else:
            self.value = value = float(value)
            last = self.time
            # Before a period is known (a first interval), a silence is
            # judged at the longest timeout, so that a 10 Hz source can
            # show its period; the revive span still applies.
            silence = self.timeout if self.recon.period is not None \
                else CAP * self.base_timeout
            if last is None or now - last > silence:
                self.run_start = start = now  # after a silence: not trusted
            else:
                start = self.run_start
            if start is None:
                self.fresh_time = now
            elif now - start >= self.span:
                self.fresh_time = now
                self.run_start = None
            self.time = now
            recon = self.recon
            recon.add((value,) + more, now, silence)
            self.timeout = scaled_timeout(self.base_timeout, recon.period)
            self.interval_sum += value
            self.interval_count += 1
            self.accepted += 1
            return None
        self.rejected[reason] = self.rejected.get(reason, 0) + 1
        return reason

    def current(self, now):
        """Return the value [SI] at now [s]: reconstructed if slow."""
        recon = self.recon
        return recon.at(now)[0] if recon.slow else self.value

    def interval_value(self):
        """Return the mean of what arrived since the last tick, else value."""
        if self.interval_count:
            return self.interval_sum / self.interval_count
        return self.value

    def is_fresh(self, now, timeout):
        """Return whether a trusted message came within timeout of now."""
        fresh = self.fresh_time
        return fresh is not None and now - fresh <= timeout

    def forget_after(self, now):
        """Drop times later than now (the clock went back) and the sums."""
        if self.time is not None and self.time > now:
            self.time = self.fresh_time = self.run_start = None
            self.recon.reset()
            self.timeout = self.base_timeout
        self.interval_sum, self.interval_count = 0.0, 0


def refusal(value, limit):
    """Return why a message value is refused ('not a number', ...), or None."""
    if type(value) is not float and (
            isinstance(value, bool) or not isinstance(value, (int, float))):
        return 'not a number'
    if not -limit <= value <= limit:  # also true for NaN
        return 'not finite' if not math.isfinite(value) else 'out of range'
    return None


@dataclass(slots=True)
class OdometryState(InputState):
    """
    The odometry input: the vehicle's velocity in its own frame.

    ``value`` (and the freshness, times and counts of InputState) is the
    longitudinal speed [m/s].  A message is taken whole or not at all.

    Attributes
    ----------
    lateral_speed : float
        The latest lateral speed [m/s], y left.
    yaw_rate : float
        The latest yaw rate [rad/s], z up.
    yaw_rate_limit : float
        Largest |yaw_rate| accepted [rad/s] (input.max_yaw_rate).

    """

    lateral_speed: float = 0.0
    yaw_rate: float = 0.0
    yaw_rate_limit: float = math.inf

    def accept_odometry(self, longitudinal_speed, lateral_speed, yaw_rate,
                        now):
        """
        Take one odometry message; None, or why it was rejected.

        |longitudinal_speed| and |lateral_speed| up to ``limit``
        (input.max_speed), |yaw_rate| up to ``yaw_rate_limit``
        (input.max_yaw_rate); a rejection is counted once, by its reason.
        """
        reason = refusal(lateral_speed, self.limit) or refusal(
            yaw_rate, self.yaw_rate_limit)
        if reason is not None:
            self.rejected[reason] = self.rejected.get(reason, 0) + 1
            return reason
        reason = self.accept(longitudinal_speed, now,
                             (float(lateral_speed), float(yaw_rate)))
        if reason is None:
            self.lateral_speed = float(lateral_speed)
            self.yaw_rate = float(yaw_rate)
        return reason

    def motion_at(self, now):
        """Return (u, v [m/s], r [rad/s]) at now [s], reconstructed if slow."""
        recon = self.recon
        if recon.slow:
            return recon.at(now)
        return self.value, self.lateral_speed, self.yaw_rate


class AngleRate:
    """
    Steer rate [rad/s] derived from the road-wheel angle's messages.

    The angle difference over the arrival-time difference of successive
    messages, low-pass filtered (first order) so that the angle's
    quantisation becomes a bounded ripple rather than torque spikes.
    """

    __slots__ = ('rate', '_anchor')

    def __init__(self):
        self.rate = 0.0
        self._anchor = None  # (angle, time) of the last distinct time

    def reset(self):
        """Forget the history (a new time base)."""
        self.rate = 0.0
        self._anchor = None

    def update(self, angle, now, time_constant, limit):
        """Take an accepted angle [rad] at now [s]; clamp to +-limit."""
        # The anchor is the first angle at each distinct time, so that
        # messages sharing a coarse stamp still add up to the right change.
        anchor = self._anchor
        if anchor is None or now < anchor[1]:
            self._anchor = (angle, now)
            self.rate = 0.0
            return
        elapsed = now - anchor[1]
        if elapsed <= 0.0:
            return
        raw = (angle - anchor[0]) / elapsed
        alpha = -math.expm1(-elapsed / time_constant)
        rate = self.rate + alpha * (raw - self.rate)
        # Flush the filter's geometric tail: a still wheel has zero rate,
        # not 1e-300 rad/s.
        self.rate = 0.0 if abs(rate) < 1e-12 else max(-limit,
                                                      min(limit, rate))
        self._anchor = (angle, now)


class InputSample(NamedTuple):
    """
    What drives the model over one tick (sample_inputs).

    Attributes
    ----------
    rate_source : str
        'topic', 'angle' or 'none' (REPORTED_RATE_SOURCES).
    steer_rate : float
        The rate topic's interval mean or the derived rate [rad/s].
    rate_until : float or None
        The time [s] after which the steering is taken as still (the
        source's last message + its timeout); None while the source or
        the speed has had no message (the model does not run).
    speed : float
        The speed's interval mean [m/s].
    stale : tuple of str
        The names of the needed inputs that are not fresh.

    """

    rate_source: str
    steer_rate: float
    rate_until: Optional[float]
    speed: float
    stale: tuple


def sample_inputs(rate, angle, speed, *, derived_rate, config, now):
    """
    Return what drives the model over the tick ending at now.

    Reads, never changes, its arguments.

    Parameters
    ----------
    rate, angle, speed : InputState
        The steer rate [rad/s], road-wheel angle [rad] and speed [m/s]
        inputs.
    derived_rate : float
        AngleRate.rate [rad/s], the rate derived from the angle.
    config : FeedbackConfig
        Its rate_source is read; each input's timeout [s] is its own
        (InputState.timeout: input.timeout or input.speed_timeout,
        scaled to the source's observed period).
    now : float
        The tick's time [s].

    Returns
    -------
    InputSample
        The rate source, steer rate [rad/s], rate_until [s], speed [m/s]
        and the stale inputs.

    """
    source = config.rate_source
    if source == 'auto':
        # The topic while it is fresh, else a fresh angle, else whichever
        # was heard last (stale: the output fades).
        if rate.is_fresh(now, rate.timeout):
            source = 'topic'
        elif angle.is_fresh(now, angle.timeout) or (
                angle.time is not None and (
                    rate.time is None or angle.time > rate.time)):
            source = 'angle'
        else:
            source = 'topic'
    if source == 'topic':
        state, name = rate, RATE
        steer_rate = (rate.recon.at(now)[0] if rate.recon.slow
                      else rate.interval_sum / rate.interval_count
                      if rate.interval_count else rate.value)
    else:
        state, name = angle, ANGLE
        steer_rate = (angle.recon.slope(now) if angle.recon.slow
                      else derived_rate)
    if state.time is None:
        source, steer_rate = 'none', 0.0
    speed_value = (speed.recon.at(now)[0] if speed.recon.slow
                   else speed.interval_sum / speed.interval_count
                   if speed.interval_count else speed.value)
    rate_until = None
    timeout = state.timeout  # input.timeout, scaled to a slow source
    if state.time is not None and speed.time is not None:
        rate_until = state.time + timeout
    fresh = state.fresh_time
    rate_ok = fresh is not None and now - fresh <= timeout
    fresh = speed.fresh_time
    speed_ok = fresh is not None and now - fresh <= speed.timeout
    return InputSample(rate_source=source, steer_rate=steer_rate,
                       rate_until=rate_until, speed=speed_value,
                       stale=_STALE[name, rate_ok, speed_ok])
