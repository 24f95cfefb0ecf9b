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
A FeedbackLoop driven over a timeline of inputs, what it published kept.

The inner loop of the offline replay (steer_feedback/tools/offline.py):
per tick, the inputs due before it are fed in time order, the loop ticks,
and the figures of its TickResult go into preallocated rows, one column
per tick; no TickResult is kept.  It lives beside the loop so that the
compiled build runs it in C (drive.pxd): the feeds and the tick are then
calls of C, and the rows are written as doubles.  No ROS, no clock: the
times are the loop's seconds.

The timeline (lists, one entry per input, in the order they are fed):
kinds[j], the kind code of input j: ANGLE_KIND, RATE_KIND and SPEED_KIND
feed the loop's on_angle, on_rate and on_speed, any other kind the
callable feed[kind]; values[j], its value (for a message kind whatever
its callable takes); times[j], its arrival time [s].
"""

from math import nan

import numpy as np
from steer_feedback.feedback.front_axle import TireReport
from steer_feedback.feedback.inputs import ANGLE, REPORTED_RATE_SOURCES
from steer_feedback.feedback.loop import TickResult

ANGLE_KIND, RATE_KIND, SPEED_KIND = 0, 1, 2

# The rows of drive()'s table: TickResult fields, then the latest accepted
# steer angle [rad] (nan before the first) and the index of the tick's
# rate source in REPORTED_RATE_SOURCES.
FIELDS = ('torque', 'moment', 'road_wheel_moment', 'lateral_force',
          'steer_rate', 'speed', 'fade', 'effort')
ROWS = FIELDS + ('angle', 'rate_source')
# Per tire (TickResult.left, then .right): whether the tick reported it
# (1.0 or 0.0), then these TireReport fields.
TIRE_FIELDS = ('side_force', 'vertical_load', 'steering_axis_moment')
_TIRE_STRIDE = 1 + len(TIRE_FIELDS)
TIRE_ROWS = 2 * _TIRE_STRIDE

_FIELD_INDEX = tuple(TickResult._fields.index(name) for name in FIELDS)
_TIRE_INDEX = tuple(TickResult._fields.index(name)
                    for name in ('left', 'right'))
_TIRE_FIELD_INDEX = tuple(TireReport._fields.index(name)
                          for name in TIRE_FIELDS)
_RATE_SOURCE_INDEX = TickResult._fields.index('rate_source')
_RATE_SOURCE_CODES = {name: float(code)
                      for code, name in enumerate(REPORTED_RATE_SOURCES)}


def drive(loop, feed, kinds, values, times, fed, tick_times, fed_at_end):
    """
    Run loop over the timeline; return (table, tire_table), one column a tick.

    fed[k]: how many inputs are fed before tick k (not decreasing);
    tick_times[k]: its time [s]; fed_at_end: how many are fed in all (the
    ones after the last tick reach the loop's counts, not a tick).
    table: ROWS by ticks; tire_table: TIRE_ROWS by ticks (zeros where a
    tick reported no tire).
    """
    count = len(tick_times)
    table = np.empty((len(ROWS), count))
    tire_table = np.zeros((TIRE_ROWS, count))
    # the arrays themselves; in the compiled build, typed views of them
    rows, tire_rows = table, tire_table
    angle = loop.inputs[ANGLE]
    j = 0
    for k in range(count):
        j = _feed(loop, feed, kinds, values, times, j, fed[k])
        # the TickResult's items as an exact tuple: the compiled build
        # reads those directly, a namedtuple's through its __getitem__
        _record(rows, tire_rows, k, tuple(loop.tick(tick_times[k])),
                angle.value if angle.time is not None else nan)
    _feed(loop, feed, kinds, values, times, j, fed_at_end)
    return table, tire_table


def _feed(loop, feed, kinds, values, times, first, until):
    """Feed inputs first..until-1 to the loop; return until."""
    for j in range(first, until):
        kind = kinds[j]
        if kind == ANGLE_KIND:
            loop.on_angle(values[j], times[j])
        elif kind == RATE_KIND:
            loop.on_rate(values[j], times[j])
        elif kind == SPEED_KIND:
            loop.on_speed(values[j], times[j])
        else:
            feed[kind](values[j], times[j])
    return until


def _record(table, tire_table, k, result, angle):
    """Write one TickResult (and the angle) into column k."""
    row = 0
    for index in _FIELD_INDEX:
        table[row, k] = result[index]
        row += 1
    table[row, k] = angle
    codes = _RATE_SOURCE_CODES
    table[row + 1, k] = codes.get(result[_RATE_SOURCE_INDEX], 0.0)
    row = 0
    for index in _TIRE_INDEX:
        report = result[index]
        if report is not None:
            tire_table[row, k] = 1.0
            report = tuple(report)  # its items read directly, as above
            offset = row
            for field in _TIRE_FIELD_INDEX:
                offset += 1
                tire_table[offset, k] = report[field]
        row += _TIRE_STRIDE
