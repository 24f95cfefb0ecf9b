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
The offline replay in bounded pieces of bag time.

The same replay as tools.offline.replay, value for value, with memory
that does not grow with the drive: the bag is read a window of bag time
at a time (stream_io.DriveSource), each window's inputs are fed and the
ticks they complete are run (feedback.drive), and the piece's inputs and
outputs go to the writer (stream_io.OutputWriter, or BackgroundWriter in
a process of its own while the loop goes on).

How the pieces join.  One FeedbackLoop runs through the whole drive: its
state (the tire's twist, filters, fade, sources, counts) carries from one
piece to the next untouched.  The ticks are the whole drive's grid,
``first + round(k * 1e9 / rate_hz)``, k counted across pieces.  A piece
runs the ticks at or before the latest input stamp read so far (each
such tick's inputs, those stamped at or before it, have all been read);
the inputs after its last tick are kept and fed before the next tick, in
the next piece, and the ticks after the latest input wait for the next
piece's inputs.  So every tick runs once, after exactly the inputs the
whole-drive replay feeds before it, and the inputs after the last tick
of the drive are counted, not fed, as there.  The pieces' stamps do not
overlap (a piece writes its own inputs and the ticks it ran, all later
than those of the piece before), so writing each piece sorted writes the
whole sorted.

Not streamed: ``--clock-hz`` (the node on a /clock), which runs the
whole-drive replay (whole_drive).
"""

from dataclasses import dataclass, field
import math
import time

import numpy as np
from steer_feedback.adapters import adapter_handlers
from steer_feedback.feedback import FeedbackLoop
from steer_feedback.feedback.drive import drive, ROWS, Timeline
from steer_feedback.messages import message_handlers
from steer_feedback.tools import offline
from steer_feedback.tools.bag_io import BagError, read_inputs
from steer_feedback.tools.outputs import wrench_messages, write_csv
from steer_feedback.tools.outputs import write_output
from steer_feedback.tools.stream_io import (BackgroundWriter, DriveSource,
                                            OutputPiece, OutputWriter)
from steer_feedback.tools.timeline import INPUT_KINDS
from steer_feedback.tools.topic_map import ALL_INPUTS, INPUTS
from steer_feedback.tools.topic_map import MESSAGE_INPUTS

WINDOW_S = 10.0  # s of bag time read, ticked and written at a time


@dataclass
class DriveSummary:
    """What a replay of one drive did, and how long each part took."""

    contents: object  # BagContents: the topics found (no messages)
    start: int = 0  # ns, the first input's stamp
    last_tick: int = 0  # ns
    ticks: int = 0
    messages: int = 0
    rejected: dict = field(default_factory=dict)  # topic -> {reason: n}
    torque_peak: float = 0.0  # N m, largest |torque|
    torque_rms: float = 0.0  # N m
    saturated_fraction: float = 0.0  # share of ticks clamped
    read_s: float = 0.0  # wall time reading and decoding
    loop_s: float = 0.0  # wall time of the loop and its columns
    write_s: float = 0.0  # wall time writing (in the writer's process)
    seconds: float = 0.0  # wall time of the whole

    @property
    def duration(self):
        """Bag time from the first input to the last tick [s]."""
        return (self.last_tick - self.start) * 1e-9


class _Torque:
    """The torque's peak, RMS and saturation, gathered piece by piece."""

    def __init__(self):
        self.count = self.saturated = 0
        self.peak = self.squares = 0.0

    def add(self, columns):
        torque = columns['torque']
        if len(torque):
            self.count += len(torque)
            self.peak = max(self.peak, float(np.max(np.abs(torque))))
            self.squares += float(np.dot(torque, torque))
            self.saturated += int(np.count_nonzero(columns['saturated']))

    def into(self, summary):
        summary.torque_peak = self.peak
        if self.count:
            summary.torque_rms = math.sqrt(self.squares / self.count)
            summary.saturated_fraction = self.saturated / self.count


def writer_spec(contents, config, *, storage, custom, start=0):
    """
    Return the spec of stream_io.OutputWriter for a drive's output.

    config None: a live replay's output, whose wrenches come as received.
    """
    return {'storage': storage, 'custom': custom,
            'series': [t for t in INPUTS if t in contents.series],
            'typed': [(t, MESSAGE_INPUTS[t]) for t in MESSAGE_INPUTS
                      if t in contents.messages],
            'frames': ((config.left_wheel_frame, config.right_wheel_frame)
                       if config is not None else (None, None)),
            'start': start}


def stream_replay(source, loop, rate_hz, writer, *, window_s=WINDOW_S,
                  progress=None):
    """
    Replay a DriveSource into ``writer``, a piece of bag time at a time.

    Parameters
    ----------
    source : stream_io.DriveSource
        The bag, opened and checked.
    loop : FeedbackLoop
        The loop, fed and ticked in place across the pieces.
    rate_hz : float
        The tick rate [Hz] (the node's loop.rate_hz).
    writer : stream_io.OutputWriter or BackgroundWriter, or None
        Takes each OutputPiece (``write``); None: nothing is written.
    window_s : float
        The bag time read and ticked at a time [s].
    progress : callable, optional
        progress(bag time done [s]) after each piece.

    Returns
    -------
    DriveSummary
        The counts, the torque's figures and the times; the writer is
        left open (its ``close`` puts the output in place).

    """
    began = time.perf_counter()
    summary = DriveSummary(contents=source.contents)
    state = _State(loop, rate_hz)
    torque = _Torque()
    pieces = source.pieces(window_s)
    while True:
        read_began = time.perf_counter()
        found = next(pieces, None)
        summary.read_s += time.perf_counter() - read_began
        if found is None:
            break
        inputs, done = found
        loop_began = time.perf_counter()
        piece = state.run(inputs)
        summary.loop_s += time.perf_counter() - loop_began
        if piece is not None:
            torque.add(piece.columns)
            if writer is not None:
                writer.write(piece)
        if progress is not None:
            progress(done)
    if state.start is None:
        raise BagError(f'{source.path}: its input topics have no messages')
    torque.into(summary)
    summary.start, summary.last_tick = state.start, state.last_tick
    summary.ticks, summary.messages = state.next_tick, state.messages
    summary.rejected = state.refused()
    summary.seconds = time.perf_counter() - began
    return summary


class _State:
    """The loop across pieces: the next tick, the inputs not yet fed."""

    def __init__(self, loop, rate_hz):
        self.loop, self.rate_hz = loop, rate_hz
        self.start = None  # ns, the first input's stamp
        self.next_tick = 0  # k of the next tick
        self.last_tick = 0  # ns
        self.messages = 0
        self.rejected = {}  # message topic -> {reason: n}
        self.feed = self._feeders()
        # The inputs read but not fed yet: stamps, kinds, values.
        self.held = (np.empty(0, np.int64), [], [])

    def _feeders(self):
        feed = [None] * len(INPUT_KINDS)
        handlers = dict(message_handlers(self.loop),
                        **adapter_handlers(self.loop))
        for topic in MESSAGE_INPUTS:
            feed.append(_message_feed(handlers[topic],
                                      self.rejected.setdefault(topic, {})))
        return tuple(feed)

    def run(self, inputs):
        """Feed a piece's inputs, run the ticks they complete: a piece."""
        stamps, kinds, values = _merged(inputs)
        if not len(stamps):
            return None
        self.messages += len(stamps)
        if self.start is None:
            self.start = int(stamps[0])
        held_stamps, held_kinds, held_values = self.held
        stamps_all = np.concatenate((held_stamps, stamps))
        kinds_all, values_all = held_kinds + kinds, held_values + values
        latest = int(stamps_all[-1])
        period = 1e9 / self.rate_hz
        count = int(math.floor((latest - self.start) / period + 1e-9)) + 1
        ticks = self.start + np.round(
            np.arange(self.next_tick, count) * period).astype(np.int64)
        fed = np.searchsorted(stamps_all, ticks, side='right').tolist()
        used = fed[-1] if fed else 0
        columns = {name: np.empty(0) for name in ROWS}
        tires = {}
        if len(ticks):
            table, tire_table = drive(self.loop, Timeline(
                kinds=kinds_all[:used], values=values_all[:used],
                times=_seconds(stamps_all[:used], self.start), fed=fed,
                tick_times=_seconds(ticks, self.start), fed_at_end=used),
                self.feed)
            columns = dict(zip(ROWS, table))
            tires = offline._tires(ticks, tire_table)
            self.next_tick, self.last_tick = count, int(ticks[-1])
        columns['rate_source'] = columns['rate_source'].astype(np.int8)
        self.held = (stamps_all[used:], kinds_all[used:], values_all[used:])
        return OutputPiece(inputs, ticks, columns, tires)

    def refused(self):
        """Return {topic: {reason: n}} of what the loop refused."""
        refused = {}
        for kind, topic in zip(INPUT_KINDS, INPUTS):
            if self.loop.inputs[kind].rejected:
                refused[topic] = dict(self.loop.inputs[kind].rejected)
        refused.update({topic: dict(reasons)
                        for topic, reasons in self.rejected.items()
                        if reasons})
        return refused


def _message_feed(handler, counts):
    def feed(message, now):
        reason = handler(message, now)
        if reason is not None:
            counts[reason] = counts.get(reason, 0) + 1
    return feed


def _seconds(stamps, start):
    """Return [s] since start of stamps [ns], as a list of floats."""
    return ((stamps - start) * 1e-9).tolist()


def _merged(inputs):
    """
    Return stamps [ns], kinds and values of a piece's inputs, time order.

    As timeline.merged_inputs orders a whole drive (stable: equal stamps
    in ALL_INPUTS order), with a message input's value the message.
    """
    parts = [(stamps, kind, values.tolist())
             for kind, topic in enumerate(INPUTS)
             if topic in inputs.series
             for stamps, values in (inputs.series[topic],)]
    parts += [(stamps, kind, list(messages))
              for kind, topic in enumerate(ALL_INPUTS)
              if topic in inputs.messages
              for stamps, messages, _ in (inputs.messages[topic],)]
    parts = [part for part in parts if len(part[0])]
    if not parts:
        return np.empty(0, np.int64), [], []
    stamps = np.concatenate([s for s, _, _ in parts])
    order = np.argsort(stamps, kind='stable').tolist()
    kinds = [k for s, k, _ in parts for _ in range(len(s))]
    values = [v for _, _, part in parts for v in part]
    return (stamps[order], [kinds[i] for i in order],
            [values[i] for i in order])


def replay_drive(path, output, csv_path, settings, *, topic_map=None,
                 storage='mcap', custom=None, background=True,
                 progress=None, window_s=WINDOW_S):
    """
    Replay one bag to ``output`` (and ``csv_path``), streamed.

    Parameters
    ----------
    path : str or path
        The input bag.
    output, csv_path : str or path, or None
        The output bag and the CSV (either may be None).
    settings : tuple
        (tire, config, rate_hz) as errors.node_settings gives them.
    topic_map : dict, optional
        As topic_map.parse_topic_map gives it.
    storage : str
        The output bag's storage, 'mcap' or 'sqlite3'.
    custom : dict, optional
        The output's metadata (custom data).
    background : bool
        Write in a process of its own while the loop runs (else here,
        between pieces).
    progress : callable, optional
        progress(bag time done [s]) after each piece.
    window_s : float
        The bag time read, ticked and written at a time [s].

    Returns
    -------
    DriveSummary
        With the time spent writing in ``write_s``, once the output is in
        place.

    """
    tire, config, rate_hz = settings
    began = time.perf_counter()
    source = DriveSource(path, topic_map, config.rate_source)
    writer = None
    try:
        spec = writer_spec(source.contents, config, storage=storage,
                           custom=custom)
        if output is not None or csv_path is not None:
            spec['start'] = _first_stamp(source)
            writer = (BackgroundWriter if background else OutputWriter)(
                output, csv_path, spec)
        summary = stream_replay(source, FeedbackLoop(tire, config), rate_hz,
                                writer, window_s=window_s,
                                progress=progress)
        if writer is not None:
            writer.close()
            summary.write_s = writer.seconds
            writer = None
    finally:
        if writer is not None:
            writer.abort()
        source.close()
    summary.seconds = time.perf_counter() - began
    return summary


def _first_stamp(source):
    """Return the first input's stamp [ns], for the CSV's time column."""
    for piece, _ in source.pieces(WINDOW_S):
        stamps = [s[0] for s, _ in piece.series.values() if len(s)]
        stamps += [s[0] for s, _, _ in piece.messages.values() if len(s)]
        if stamps:
            return int(min(stamps))
    return 0


def whole_drive(path, output, csv_path, settings, *, topic_map=None,
                storage='mcap', custom=None, clock_hz=None):
    """
    Replay one bag the whole drive at once, as replay offline did before.

    The inputs read whole (bag_io.read_inputs), offline.replay, then the
    output written (outputs.write_output, write_csv): memory grows with
    the drive.  For ``--clock-hz`` (the node on a /clock, clock_hz [Hz]),
    and as the reference the streamed replay is tested against.  The
    parameters are replay_drive's.

    Returns
    -------
    tuple
        (BagContents, offline.ReplayResult, read [s], write [s]).

    """
    tire, config, rate_hz = settings
    began = time.perf_counter()
    contents = read_inputs(path, topic_map, config.rate_source)
    read_s = time.perf_counter() - began
    result = offline.replay(contents, tire, config, rate_hz, clock_hz)
    began = time.perf_counter()
    if output is not None:
        write_output(output, contents, result.outputs(), storage=storage,
                     messages=wrench_messages(result.wrenches()),
                     custom=custom)
    if csv_path is not None:
        write_csv(csv_path, result)
    return contents, result, read_s, time.perf_counter() - began
