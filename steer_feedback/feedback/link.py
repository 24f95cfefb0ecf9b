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
The teleoperation link, without ROS: its delay, and late inputs blended.

In the station mode (docs/teleoperation.md) the loop runs beside the
operator's hand wheel and only slow vehicle data cross the mobile link.

LinkDelay    the delay of stamped vehicle messages: their header stamp
             against the station's clock on arrival; mean and max over a
             reporting period, and the stamps that say nothing (zero) or
             say the clocks disagree (from the future), counted apart
DelayWindow  what LinkDelay.take reports for one period
SlowBlend    a slow input (the vehicle's speed) that arrives late is not
             stepped into the local model: each new value is reached by a
             linear ramp from the value in use over input.link_blend_time
FrictionBlend  the road's friction coefficient (road.friction_coefficient,
             set from the vehicle side) likewise, in steps of at most
             FRICTION_STEP: each step is a new tire for the two contact
             patches (eq 8) and the stages' Magic Formula (its LMUY)
LinkBlends   both, as FeedbackLoop holds them (FeedbackLoop.link): its
             hooks in set_tire and in the tick

Times are seconds.  The stamps are on the vehicle's clock and the arrival
times on the station's: the delay is only as good as their synchronisation
(chrony or PTP); a negative delay proves they are not synchronised.
"""

from dataclasses import replace
import math
from typing import NamedTuple

# s, the longest interval between two friction coefficients applied
# during a ramp: each costs two SteeringMomentModel.set_tire (0.3 ms) and
# the stages' new road (FeedbackLoop.set_tire).
FRICTION_STEP = 0.01


class DelayWindow(NamedTuple):
    """The link delay over one reporting period (LinkDelay.take)."""

    count: int  # messages with a usable stamp in the period
    mean: float  # s, their mean delay (nan without any)
    largest: float  # s, their largest delay (nan without any)
    zero_stamps: int  # messages stamped 0 in the period: delay unknown
    future_stamps: int  # stamped after their arrival: clocks disagree
    earliest: float  # s, the most negative delay of those (0.0 if none)
    total: int  # every stamped message observed since the start


class LinkDelay:
    """
    Delay statistics of stamped messages: header stamp against arrival.

    observe(stamp, now) per message; take() once per reporting period.
    A zero stamp (a publisher that never stamps) and a stamp later than
    the arrival (unsynchronised clocks) are counted and kept out of the
    mean and the max, so that neither makes a figure up.
    """

    __slots__ = ('_count', '_sum', '_max', '_zero', '_future', '_earliest',
                 'total')

    def __init__(self):
        self.total = 0
        self._reset()

    def _reset(self):
        self._count, self._sum, self._max = 0, 0.0, -math.inf
        self._zero = self._future = 0
        self._earliest = 0.0

    def observe(self, stamp, now):
        """
        Count one message: stamped at ``stamp``, arrived at ``now``.

        Parameters
        ----------
        stamp : float
            The message's header stamp [s] on the sender's clock (epoch or
            simulated time); 0.0 when the sender did not stamp it.
        now : float
            The station's clock when it arrived [s], on the same time base.

        Returns
        -------
        float or None
            The delay [s], or None for a zero stamp, a stamp from the
            future or a non-finite value (counted, not in the figures).

        """
        self.total += 1
        if stamp == 0.0:
            self._zero += 1
            return None
        delay = now - stamp
        if not math.isfinite(delay):
            self._zero += 1
            return None
        if delay < 0.0:
            self._future += 1
            if delay < self._earliest:
                self._earliest = delay
            return None
        self._count += 1
        self._sum += delay
        if delay > self._max:
            self._max = delay
        return delay

    def take(self):
        """
        Return the period's DelayWindow and start a new period.

        Returns
        -------
        DelayWindow
            mean and max delay [s] (nan when no usable stamp came), the
            counts of zero and future stamps and the most negative delay
            [s] among the latter.

        """
        count = self._count
        window = DelayWindow(
            count, self._sum / count if count else math.nan,
            self._max if count else math.nan, self._zero, self._future,
            self._earliest, self.total)
        self._reset()
        return window


class SlowBlend:
    """
    A late slow input reached by a ramp, never by a step.

    Each tick hands the value the inputs hold (``target``); when it
    differs from the last target, a linear ramp starts from the value in
    use and reaches it after ``blend_time``.  A value that changes again
    mid-ramp starts a new ramp from where the old one is: the output is
    continuous, and its slope is at most |change| / blend_time.  With
    blend_time 0 the input passes unchanged.
    """

    __slots__ = ('blend_time', '_target', '_start', '_from', '_value')

    def __init__(self, blend_time=0.0):
        self.blend_time = blend_time
        self._target = self._start = self._value = None
        self._from = 0.0

    def configure(self, blend_time):
        """Take input.link_blend_time [s]; a ramp under way keeps going."""
        self.blend_time = blend_time

    def reset(self):
        """Forget the value in use: the next target is taken at once."""
        self._target = self._start = self._value = None

    @property
    def value(self):
        """Return the value in use after the latest call, or None."""
        return self._value

    def blend(self, target, now):
        """
        Return the value to use at ``now`` for the input's ``target``.

        Parameters
        ----------
        target : float
            The value the inputs hold (the vehicle's speed [m/s]).
        now : float
            The loop's time [s].

        Returns
        -------
        float
            target itself with blend_time 0, at the first call, after a
            clock that went back or for a non-finite target; else the
            ramp's value, between the value in use and target.

        """
        tau = self.blend_time
        if tau <= 0.0 or self._value is None or not math.isfinite(target) \
                or now < self._start:
            self._target, self._start, self._value = target, now, target
            self._from = target
            return target
        if target != self._target:
            self._from, self._target, self._start = self._value, target, now
        share = (now - self._start) / tau
        if share >= 1.0:
            self._value = target
        else:
            self._value = self._from + (target - self._from) * share
        return self._value


class FrictionBlend:
    """
    A new road friction coefficient reached by a ramp, in small steps.

    ``begin`` is handed each new TireParameters: when only its
    friction_coefficient differs from the tire in use (and blend_time >
    0) the tire in use is kept and a ramp starts at the next tick;
    ``due`` then returns, every FRICTION_STEP at most, the tire with mu
    that far along the ramp (linear over blend_time from the mu in use),
    and the new tire itself at the end.  Any other change is taken at
    once, ending a ramp.
    """

    __slots__ = ('blend_time', '_target', '_from', '_start', '_applied')

    def __init__(self, blend_time=0.0):
        self.blend_time = blend_time
        self._target = self._start = self._applied = None
        self._from = 0.0

    def configure(self, blend_time):
        """Take input.link_blend_time [s]."""
        self.blend_time = blend_time

    @property
    def target(self):
        """Return the tire being ramped to, or None."""
        return self._target

    def begin(self, current, tire):
        """
        Return the tire to apply now for a change from current to tire.

        Parameters
        ----------
        current : TireParameters or None
            The tire in use (mu [-] as applied so far).
        tire : TireParameters
            The new tire and road.

        Returns
        -------
        TireParameters
            current while a ramp to tire's mu is to run, else tire.

        """
        if self._target is not None and tire == self._target:
            return current  # the ramp under way goes on
        if self.blend_time <= 0.0 or current is None or replace(
                current, friction_coefficient=tire.friction_coefficient) \
                != tire or tire == current:
            self._target = None
            return tire
        self._target, self._start = tire, None
        self._from = current.friction_coefficient
        return current

    def due(self, now):
        """
        Return the tire to apply at now [s], or None: nothing to change.

        Parameters
        ----------
        now : float
            The loop's time [s]; the ramp starts at the first call after
            begin (or again if the clock went back).

        Returns
        -------
        TireParameters or None
            The target with mu along the ramp, the target itself once
            blend_time has passed, or None between steps.

        """
        target = self._target
        if target is None:
            return None
        if self._start is None or now < self._start:
            self._start = self._applied = now
            return None
        tau = self.blend_time  # switched off mid-ramp: at once
        share = 1.0 if tau <= 0.0 else (now - self._start) / tau
        if share >= 1.0:
            self._target = None
            return target
        if now - self._applied < FRICTION_STEP - 1e-9:
            return None
        self._applied = now
        mu = self._from + (target.friction_coefficient - self._from) * share
        return replace(target, friction_coefficient=mu)


class LinkBlends:
    """
    What FeedbackLoop blends of the slow data that cross the link.

    speed: the SlowBlend of the rolling speed; friction: the
    FrictionBlend of the road's mu.  Both ramp over input.link_blend_time
    (0: off, everything taken at once).
    """

    __slots__ = ('speed', 'friction', '_active')

    def __init__(self):
        self.speed, self.friction = SlowBlend(), FrictionBlend()
        self._active = False

    def configure(self, blend_time):
        """Take input.link_blend_time [s]."""
        self.speed.configure(blend_time)
        self.friction.configure(blend_time)
        # a ramp under way finishes after the blend is switched off
        self._active = blend_time > 0.0 or self.friction.target is not None

    def begin_tire(self, current, tire):
        """Return the tire to apply now (FrictionBlend.begin)."""
        return self.friction.begin(current, tire)

    def tick(self, now, speed, apply_tire):
        """
        Apply the ramps at the start of a tick; return the speed to use.

        Parameters
        ----------
        now : float
            The loop's time [s].
        speed : float
            The speed the inputs hold [m/s].
        apply_tire : callable
            Takes the TireParameters along the mu ramp, when one is due:
            the contact patches and the stages' road follow it.

        Returns
        -------
        float
            The speed along its ramp [m/s].

        """
        if not self._active:  # no blend: the tick pays one test
            return speed
        tire = self.friction.due(now)
        if tire is not None:
            apply_tire(tire)
        return self.speed.blend(speed, now)
