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
input.timeout old.  After a silence longer than the timeout (and before the
first messages) a message is trusted only once messages have kept arriving
over ``revive_span(timeout)`` of arrival time, so a backlog delivered in
one burst after the process was frozen (arrival span ~0 s) cannot make a
dead publisher look alive.  Its values are taken all the same.
"""

import math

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


def revive_span(input_timeout):
    """
    Return the arrival span [s] that revives an input after a silence.

    min(input_timeout / 2, 0.05 s): a backlog delivered at one instant
    spans ~0 s and cannot make a silent publisher look alive.
    """
    return min(0.5 * input_timeout, 0.05)


# What an InputState holds (and an OdometryState besides): its slots, its
# equality and its repr.
_INPUT_FIELDS = ('limit', 'timeout', 'span', 'value', 'time', 'fresh_time',
                 'run_start', 'interval_sum', 'interval_count', 'accepted',
                 'rejected')
_ODOMETRY_FIELDS = _INPUT_FIELDS + ('lateral_speed', 'yaw_rate',
                                    'yaw_rate_limit')


class InputState:
    """
    One input topic: what it accepts, its latest value, times and counts.

    limit: largest |value| accepted; timeout: input.timeout [s]; span:
    revive_span(timeout) [s].  The loop sets these from its config.
    (A class with slots rather than a dataclass: inputs.pxd makes it an
    extension type in the compiled build, which a dataclass with slots
    cannot be.)
    """

    __slots__ = _INPUT_FIELDS

    def __init__(self):
        self.limit = math.inf
        self.timeout = 0.1
        self.span = 0.05
        self.value = 0.0
        self.time = None  # of the latest accepted message; None: none yet
        self.fresh_time = None  # of the latest trusted message
        self.run_start = None  # first arrival after a silence, until trusted
        self.interval_sum = 0.0  # accepted since the last tick
        self.interval_count = 0
        self.accepted = 0
        self.rejected = {}  # reason -> count

    def _fields(self):
        return _INPUT_FIELDS

    def __eq__(self, other):
        """Equal when of one class with equal fields (as a dataclass is)."""
        if other.__class__ is not self.__class__:
            return NotImplemented
        names = self._fields()
        return ([getattr(self, name) for name in names]
                == [getattr(other, name) for name in names])

    __hash__ = None  # mutable

    def __repr__(self):
        fields = ', '.join([f'{name}={getattr(self, name)!r}'
                            for name in self._fields()])
        return f'{self.__class__.__name__}({fields})'

    def configure(self, limit, timeout):
        """Set the accepted |value| and input.timeout [s] (and the span)."""
        self.limit, self.timeout = limit, timeout
        self.span = revive_span(timeout)

    def accept(self, value, now):
        """
        Take value [SI] arrived at now [s]; None, or why it was rejected.

        A rejected value changes nothing but the count of its reason.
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
            if last is None or now - last > self.timeout:
                self.run_start = start = now  # after a silence: not trusted
            else:
                start = self.run_start
            if start is None:
                self.fresh_time = now
            elif now - start >= self.span:
                self.fresh_time = now
                self.run_start = None
            self.time = now
            self.interval_sum += value
            self.interval_count += 1
            self.accepted += 1
            return None
        self.rejected[reason] = self.rejected.get(reason, 0) + 1
        return reason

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
        self.interval_sum, self.interval_count = 0.0, 0


def refusal(value, limit):
    """Return why a message value is refused ('not a number', ...), or None."""
    if type(value) is not float and (
            isinstance(value, bool) or not isinstance(value, (int, float))):
        return 'not a number'
    if not -limit <= value <= limit:  # also true for NaN
        return 'not finite' if not math.isfinite(value) else 'out of range'
    return None


class OdometryState(InputState):
    """
    The odometry input: the vehicle's velocity in its own frame.

    ``value`` (and the freshness, times and counts of InputState) is the
    longitudinal speed [m/s]; lateral_speed [m/s] and yaw_rate [rad/s]
    are held beside it.  A message is taken whole or not at all.
    """

    __slots__ = _ODOMETRY_FIELDS[len(_INPUT_FIELDS):]

    def __init__(self):
        InputState.__init__(self)
        self.lateral_speed = 0.0
        self.yaw_rate = 0.0
        self.yaw_rate_limit = math.inf

    def _fields(self):
        return _ODOMETRY_FIELDS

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
        reason = self.accept(longitudinal_speed, now)
        if reason is None:
            self.lateral_speed = float(lateral_speed)
            self.yaw_rate = float(yaw_rate)
        return reason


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


def sample_inputs(rate, angle, speed, derived_rate, config, now):
    """
    Return what drives the model over the tick ending at now.

    rate, angle, speed: the InputStates; derived_rate: AngleRate.rate.
    Returns (source, steer_rate, rate_until, speed, stale):
    source is 'topic', 'angle' or 'none' (REPORTED_RATE_SOURCES);
    steer_rate [rad/s] the rate topic's interval mean or the derived rate;
    rate_until [s] the time after which steering is taken as still (the
    source's last message + input.timeout), None while the source or the
    speed has had no message (the model does not run); speed [m/s] the
    interval mean; stale the names of the needed inputs that are not fresh.
    Reads, never changes, its arguments.
    """
    timeout = config.input_timeout
    source = config.rate_source
    if source == 'auto':
        # The topic while it is fresh, else a fresh angle, else whichever
        # was heard last (stale: the output fades).
        if rate.is_fresh(now, timeout):
            source = 'topic'
        elif angle.is_fresh(now, timeout) or (
                angle.time is not None and (
                    rate.time is None or angle.time > rate.time)):
            source = 'angle'
        else:
            source = 'topic'
    if source == 'topic':
        state, name = rate, RATE
        steer_rate = (rate.interval_sum / rate.interval_count
                      if rate.interval_count else rate.value)
    else:
        state, name = angle, ANGLE
        steer_rate = derived_rate
    if state.time is None:
        source, steer_rate = 'none', 0.0
    speed_value = (speed.interval_sum / speed.interval_count
                   if speed.interval_count else speed.value)
    rate_until = None
    if state.time is not None and speed.time is not None:
        rate_until = state.time + timeout
    fresh = state.fresh_time
    rate_ok = fresh is not None and now - fresh <= timeout
    fresh = speed.fresh_time
    speed_ok = fresh is not None and now - fresh <= timeout
    return (source, steer_rate, rate_until, speed_value,
            _STALE[name, rate_ok, speed_ok])
