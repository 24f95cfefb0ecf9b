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
The live replay's bag in windows: what to publish, and what to write.

Schedules reads a DriveSource a window of bag time ahead in a thread and
turns each window into the order to publish its inputs and /clock in;
the InputPiece helpers cut what was published at a stamp, to write it
(tools.live).
"""

import bisect
import queue
import threading

import numpy as np
from steer_feedback.tools.stream_io import InputPiece
from steer_feedback.tools.timeline import CLOCK_KIND
from steer_feedback.tools.topic_map import ALL_INPUTS, INPUTS


class Schedules:
    """
    The bag's windows read ahead in a thread, each a schedule to play.

    get() returns (InputPiece, stamps [ns], kinds, payloads) in the order
    to publish: the window's inputs (a Float64's value, a message's CDR
    bytes) and, with clock_hz, its /clock values (CLOCK_KIND), ordered by
    stamp, then kind (the inputs of an instant before its clock), then as
    recorded: as the whole drive's schedule would be, as no window's
    stamps reach those of the next.  The clock runs every 1/clock_hz s of
    bag time from the first input (timeline.clock_times: up to the latest
    input read, then at the last input); None after the last window.
    """

    def __init__(self, source, window_s, clock_hz):
        self.start = self.end = None  # ns, the first and latest input
        self.crowded = {}  # {topic: most messages in one clock interval}
        self._carry = {}  # topic -> messages after the latest clock
        self._clock_hz, self._next_clock = clock_hz, 0
        self._last_clock = None  # ns, the latest clock value given
        self._queue = queue.Queue(maxsize=1)
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._read,
                                        args=(source, window_s), daemon=True)
        self._thread.start()

    def get(self):
        """Return the next window's schedule, or None after the last."""
        item = self._queue.get()
        if isinstance(item, BaseException):
            raise item
        return item

    def stop(self):
        """Stop reading ahead."""
        self._stopped.set()
        self._thread.join(timeout=10.0)

    def _put(self, item):
        while not self._stopped.is_set():
            try:
                self._queue.put(item, timeout=0.1)
                return
            except queue.Full:
                continue

    def _read(self, source, window_s):
        try:
            for inputs, _ in source.pieces(window_s):
                item = self._schedule(inputs)
                if item is not None:
                    self._put(item)
            if self._clock_hz is not None and self.end is not None and (
                    self._last_clock is None or self._last_clock < self.end):
                self._put((None, [self.end], [CLOCK_KIND], [0.0]))
        except BaseException as error:  # noqa: B902 - raised by get()
            self._put(error)
        self._put(None)

    def _schedule(self, inputs):
        parts = [(stamps, kind, values.tolist(), topic)
                 for kind, topic in enumerate(INPUTS)
                 if topic in inputs.series
                 for stamps, values in (inputs.series[topic],)]
        parts += [(stamps, kind, list(raw), topic)
                  for kind, topic in enumerate(ALL_INPUTS)
                  if topic in inputs.messages
                  for stamps, _, raw in (inputs.messages[topic],)]
        parts = [part for part in parts if len(part[0])]
        if not parts:
            return None
        stamps = np.concatenate([part[0] for part in parts])
        if self.start is None:
            self.start = int(stamps.min())
        self.end = int(stamps.max())
        kinds = np.concatenate([np.full(len(part[0]), part[1], np.int8)
                                for part in parts])
        payloads = [value for part in parts for value in part[2]]
        if self._clock_hz is not None:
            clocks = self._clocks(self.end)
            self._count_crowded(parts, clocks)
            stamps = np.concatenate([stamps, clocks])
            kinds = np.concatenate([kinds, np.full(len(clocks), CLOCK_KIND,
                                                   np.int8)])
            payloads += [0.0] * len(clocks)
        order = np.lexsort((kinds, stamps))  # stable: as recorded
        messages = {topic: (stamps, None, raw)
                    for topic, (stamps, _, raw) in inputs.messages.items()}
        return (InputPiece(inputs.series, messages), stamps[order].tolist(),
                kinds[order].tolist(), [payloads[i] for i in order.tolist()])

    def _clocks(self, latest):
        """Return the clock values not yet given, up to ``latest`` [ns]."""
        period = 1e9 / self._clock_hz
        count = int(np.floor((latest - self.start) / period + 1e-9)) + 1
        ks = np.arange(self._next_clock, count)
        self._next_clock = max(self._next_clock, count)
        clocks = self.start + np.round(ks * period).astype(np.int64)
        if len(clocks):
            self._last_clock = int(clocks[-1])
        return clocks

    def _count_crowded(self, parts, clocks):
        """Follow the most messages of each input in one clock interval."""
        for stamps, _, _, topic in parts:
            # an input at a clock's instant is published before it
            counts = np.bincount(np.searchsorted(clocks, stamps, 'left'),
                                 minlength=len(clocks) + 1)
            counts[0] += self._carry.get(topic, 0)
            if len(clocks):
                self.crowded[topic] = max(self.crowded.get(topic, 0),
                                          int(counts[:-1].max()))
            self._carry[topic] = int(counts[-1])


def empty_piece(contents):
    """Return an InputPiece of no messages, of the topics of ``contents``."""
    empty = np.empty(0, np.int64)
    return InputPiece({t: (empty, np.empty(0)) for t in contents.series},
                      {t: (empty, None, []) for t in contents.messages})


def split(piece, cut, side):
    """Return the InputPieces stamped before ``cut`` [ns], and from it."""
    before, after = ({}, {}), ({}, {})
    for topic, (stamps, values) in piece.series.items():
        n = int(np.searchsorted(stamps, cut, side))
        before[0][topic] = (stamps[:n], values[:n])
        after[0][topic] = (stamps[n:], values[n:])
    for topic, (stamps, _, raw) in piece.messages.items():
        n = int(np.searchsorted(stamps, cut, side))
        before[1][topic] = (stamps[:n], None, raw[:n])
        after[1][topic] = (stamps[n:], None, raw[n:])
    return InputPiece(*before), InputPiece(*after)


def joined(first, then):
    """Return InputPiece ``first`` followed by ``then``."""
    series = {topic: (np.concatenate([stamps, then.series[topic][0]]),
                      np.concatenate([values, then.series[topic][1]]))
              for topic, (stamps, values) in first.series.items()}
    messages = {topic: (np.concatenate([stamps, then.messages[topic][0]]),
                        None, raw + then.messages[topic][2])
                for topic, (stamps, _, raw) in first.messages.items()}
    return InputPiece(series, messages)


def take(stamps, values, cut, side):
    """Remove and return (stamps [ns], values) before ``cut`` (or at it)."""
    n = (bisect.bisect_left if side == 'left' else bisect.bisect_right)(
        stamps, cut)
    taken = np.asarray(stamps[:n], dtype=np.int64), values[:n]
    del stamps[:n], values[:n]
    return taken
