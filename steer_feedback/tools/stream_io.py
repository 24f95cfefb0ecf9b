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
A drive's bag read and its output written in pieces of bag time.

DriveSource opens a bag, checks its input topics as bag_io.read_inputs
does (from the bag's own message counts, before any message is read) and
yields the inputs one window of bag time at a time, through rosbags'
public Reader.messages(start, stop): the first window from the
beginning, the last to the end, so that every message is in exactly one
window whatever the bag's metadata says its start and end are.  rosbags
yields them in log-time order (equal stamps by chunk, then by place in
the chunk), the order bag_io's whole-bag read gives.

OutputWriter writes an output bag (and a CSV) from pieces, each holding
stamps later than every stamp of the piece before: each piece is sorted
as outputs.write_output sorts the whole (stable, by stamp, topics in the
same order), so that the pieces together are written in the order the
whole would be.  BackgroundWriter runs an OutputWriter in a child
process, so that the output is written while the loop runs.
"""

import multiprocessing
import os
from pathlib import Path
import shutil
import signal
import tempfile
import time
from typing import NamedTuple

import numpy as np
from steer_feedback.adapters import SPEED_TOPICS, STEER_TOPICS
from steer_feedback.tools import bag_fastpath
from steer_feedback.tools.bag_io import (_check_path, _message_series,
                                         _rosbags_reading, _select,
                                         _typestore, _values,
                                         _write_messages, _write_mixed,
                                         BagContents, BagError,
                                         check_new_output, FLOAT64,
                                         FLOAT64_MSGDEF, FLOAT64_RIHS01,
                                         MessageSeries, remove_output,
                                         Series, WRENCH, wrench_cdr)
from steer_feedback.tools.outputs import csv_header, csv_lines
from steer_feedback.tools.topic_map import ALL_INPUTS, MESSAGE_INPUTS
from steer_feedback.tools.topic_map import OUTPUTS, WRENCH_OUTPUTS
from steer_feedback.topics import ANGLE_TOPIC, RATE_TOPIC, SPEED_TOPIC
from steer_feedback.topics import EFFORT_TOPIC, LATERAL_FORCE_TOPIC
from steer_feedback.topics import MOMENT_TOPIC, ROAD_WHEEL_MOMENT_TOPIC
from steer_feedback.topics import ODOMETRY_TOPIC, STEERING_JOINT_TOPIC
from steer_feedback.topics import TORQUE_TOPIC, TWIST_TOPIC

# The column of ReplayResult (drive.ROWS) each Float64 output is.
OUTPUT_COLUMNS = {TORQUE_TOPIC: 'torque', MOMENT_TOPIC: 'moment',
                  ROAD_WHEEL_MOMENT_TOPIC: 'road_wheel_moment',
                  LATERAL_FORCE_TOPIC: 'lateral_force',
                  EFFORT_TOPIC: 'effort'}
PIECES_IN_FLIGHT = 2  # pieces queued for a BackgroundWriter at most


class InputPiece(NamedTuple):
    """
    The inputs of one window.

    series: {topic: (stamps [ns], values)}; messages: {topic: (stamps
    [ns], decoded messages, CDR bytes)}.
    """

    series: dict
    messages: dict


class OutputPiece(NamedTuple):
    """What one piece writes: its inputs, its ticks and their figures."""

    inputs: InputPiece
    ticks: np.ndarray  # ns
    columns: dict  # drive.ROWS -> values per tick
    tires: dict  # wrench topic -> (stamps, side, load, moment)


class ReceivedPiece(NamedTuple):
    """
    What a live replay writes of one stretch of bag time.

    inputs: an InputPiece (its messages' decoded items may be None);
    outputs: [(topic, stamps [ns], values)] of OUTPUTS, as received;
    wrenches: [(topic, stamps [ns], CDR bytes)] of WRENCH_OUTPUTS;
    custom: metadata to set (or None), for the last piece.
    """

    inputs: InputPiece
    outputs: list
    wrenches: list
    custom: dict = None


class DriveSource:
    """A bag's inputs, checked, read one window of bag time at a time."""

    def __init__(self, path, topic_map=None, rate_source='auto'):
        from rosbags.rosbag2 import Reader
        self.path = path = _check_path(path)
        self.contents = BagContents(path=str(path), read_by='rosbags')
        with _rosbags_reading(path):
            self._reader = Reader(path)
            self._reader.open()
        try:
            self._used = self._check(topic_map, rate_source)
        except BaseException:
            self.close()
            raise

    def _check(self, topic_map, rate_source):
        reader, path = self._reader, self.path
        required = [(SPEED_TOPIC, ODOMETRY_TOPIC, TWIST_TOPIC)
                    + SPEED_TOPICS]
        if rate_source == 'topic':
            required.append(RATE_TOPIC)
        elif rate_source == 'angle':
            required.append(ANGLE_TOPIC)
        used = _select(self.contents, reader, path, wanted=ALL_INPUTS,
                       topic_map=topic_map, required=required)
        self.counts = {}
        for connection in reader.connections:
            if connection.topic in used:
                topic = used[connection.topic]
                self.counts[topic] = (self.counts.get(topic, 0)
                                      + connection.msgcount)
        steer = (RATE_TOPIC, ANGLE_TOPIC, STEERING_JOINT_TOPIC) + STEER_TOPICS
        if not any(self.counts.get(t) for t in steer):
            raise BagError(
                f'{path}: neither {RATE_TOPIC} nor {ANGLE_TOPIC} nor '
                f'{STEERING_JOINT_TOPIC} has messages: the node would have '
                'no steer rate (map one with --topic-map)')
        empty = np.empty(0, np.int64)
        for recorded, topic in used.items():
            if topic in MESSAGE_INPUTS:
                self.contents.messages[topic] = MessageSeries(
                    topic, recorded, MESSAGE_INPUTS[topic], empty, [], [])
            else:
                self.contents.series[topic] = Series(topic, recorded, empty,
                                                     np.empty(0))
        return used

    def pieces(self, window_s):
        """
        Yield (InputPiece, bag time done [s]) a window at a time.

        window_s: the window's length of bag time [s].  Each topic's
        messages in a piece are in log-time order, and every stamp of a
        piece is later than those of the piece before.
        """
        reader, path = self._reader, self.path
        connections = [c for c in reader.connections if c.topic in self._used]
        begin, end = reader.start_time, reader.end_time
        step = max(int(window_s * 1e9), 1)
        low = None
        while True:
            high = begin + step if low is None else low + step
            last = high >= end
            with _rosbags_reading(path):
                found = list(reader.messages(
                    connections, start=low, stop=None if last else high))
            yield self._piece(found), (high - begin) * 1e-9
            if last:
                return
            low = high

    def _piece(self, found):
        """Decode the messages of one window into an InputPiece."""
        by_topic = {topic: ([], []) for topic in self._used.values()}
        for connection, stamp, data in found:
            stamps, blobs = by_topic[self._used[connection.topic]]
            stamps.append(stamp)
            blobs.append(data)
        series, messages = {}, {}
        recorded = {topic: name for name, topic in self._used.items()}
        for topic, (stamps, blobs) in by_topic.items():
            stamps = np.asarray(stamps, dtype=np.int64)
            if topic in MESSAGE_INPUTS:
                typed = _message_series(topic, recorded[topic],
                                        [(stamps, blobs)], self.path)
                messages[topic] = (typed.stamps, typed.messages, typed.raw)
            else:
                values = (_values(blobs, self.path, recorded[topic])
                          if blobs else np.empty(0))
                series[topic] = (stamps, values)
        return InputPiece(series, messages)

    def close(self):
        """Close the bag."""
        reader, self._reader = self._reader, None
        if reader is not None:
            with _rosbags_reading(self.path):
                reader.close()


class OutputWriter:
    """
    An output bag (and CSV) written from OutputPieces.

    spec: {'storage', 'custom' (metadata), 'series' (the Float64 input
    topics, in bag_io.INPUTS order), 'typed' ([(topic, message type)] of
    the message inputs), 'frames' (the wheels' frames), 'start' (ns, the
    first input's stamp, for the CSV's times)}, and optionally 'replace'
    (an output that exists is replaced when the new one is complete) and
    'late_typed' (typed topics may appear after the first piece: a live
    replay's wrenches).  The bag is opened at the first piece and appears
    at ``path`` only when closed complete.
    """

    def __init__(self, path, csv_path, spec):
        self.path = None if path is None else Path(path)
        self.csv_path = None if csv_path is None else Path(csv_path)
        self.spec = spec
        self.seconds = 0.0  # wall time spent writing
        self._writer = self._work = self._csv = None
        self._connections, self._typed = [], []
        if self.path is not None and not (
                spec.get('replace') and os.path.lexists(self.path)):
            check_new_output(self.path, spec['storage'])

    def write(self, piece):
        """Write one piece (its stamps after every one written before)."""
        began = time.perf_counter()
        try:
            if isinstance(piece, ReceivedPiece):
                self._write_received(piece)
            elif self.path is not None:
                self._write_bag(piece)
            if self.csv_path is not None:
                self._write_csv(piece)
        finally:
            self.seconds += time.perf_counter() - began

    def _open(self, piece):
        from rosbags.rosbag2 import StoragePlugin, Writer
        path, spec = self.path, self.spec
        bare = path.suffix == '.mcap'
        storage = 'mcap' if bare else spec['storage']
        self._typed = list(spec['typed']) + [
            (topic, WRENCH) for topic in WRENCH_OUTPUTS
            if len(piece.tires.get(topic, ((),))[0])]
        writer_class = (bag_fastpath.writer_class(storage)
                        if not self._typed and not spec.get('late_typed')
                        else None) or Writer
        parent = path.parent if str(path.parent) else Path('.')
        self._work = Path(tempfile.mkdtemp(prefix='.' + path.name + '.',
                                           dir=parent))
        plugin = {'mcap': StoragePlugin.MCAP,
                  'sqlite3': StoragePlugin.SQLITE3}[storage]
        with _writing(path):
            writer = writer_class(self._work / 'bag', version=9,
                                  storage_plugin=plugin)
            writer.open()
            self._writer = writer
            for key, value in (spec['custom'] or {}).items():
                writer.set_custom_data(key, value)
            topics = list(spec['series']) + list(OUTPUTS)
            self._connections = [writer.add_connection(
                '/' + t.lstrip('/'), FLOAT64, msgdef=FLOAT64_MSGDEF,
                rihs01=FLOAT64_RIHS01) for t in topics]
            if self._typed:
                store = _typestore()
                self._connections += [writer.add_connection(
                    '/' + t.lstrip('/'), kind, typestore=store)
                    for t, kind in self._typed]

    def _write_bag(self, piece):
        _check_stamps(self.path, piece)
        if self._writer is None:
            self._open(piece)
        series = [(t, *piece.inputs.series[t]) for t in self.spec['series']]
        series += [(t, piece.ticks, piece.columns[OUTPUT_COLUMNS[t]])
                   for t in OUTPUTS]
        frames = dict(zip(WRENCH_OUTPUTS, self.spec['frames']))
        messages = []
        for topic, kind in self._typed:
            if kind == WRENCH:
                stamps, side, load, moment = piece.tires.get(
                    topic, (np.empty(0, np.int64),) * 4)
                raw = wrench_cdr(stamps, frames[topic], side, load, moment)
            else:
                stamps, _, raw = piece.inputs.messages[topic]
            messages.append((topic, kind, stamps, raw))
        if any(len(piece.tires.get(t, ((),))[0]) and (t, WRENCH)
               not in self._typed for t in WRENCH_OUTPUTS):
            raise BagError(f'{self.path}: internal: tire wrenches appeared '
                           'after the first piece')
        with _writing(self.path):
            if self._typed:
                _write_mixed(self._writer, self._connections, series,
                             messages)
            else:
                _write_messages(self._writer, self._connections, series)

    def _write_received(self, piece):
        """Write a live replay's piece: inputs, and outputs as received."""
        if piece.custom:
            self.spec['custom'] = dict(self.spec['custom'] or {},
                                       **piece.custom)
        _check_stamps(self.path, OutputPiece(
            piece.inputs, np.empty(0, np.int64), {}, {}))
        if any(len(s) and s.min() < 0 for _, s, _ in piece.outputs):
            raise BagError(f'{self.path}: cannot write stamps before 1970')
        if self._writer is None:
            self._open(OutputPiece(piece.inputs, None, {}, {}))
        with _writing(self.path):
            for key, value in (piece.custom or {}).items():
                self._writer.set_custom_data(key, value)
            wrenches = {topic: (stamps, raw)
                        for topic, stamps, raw in piece.wrenches
                        if len(stamps)}
            for topic in WRENCH_OUTPUTS:  # a connection once they come
                if topic in wrenches and (topic, WRENCH) not in self._typed:
                    self._typed.append((topic, WRENCH))
                    self._connections.append(self._writer.add_connection(
                        '/' + topic.lstrip('/'), WRENCH,
                        typestore=_typestore()))
            series = [(t, *piece.inputs.series[t])
                      for t in self.spec['series']] + list(piece.outputs)
            messages = []
            for topic, kind in self._typed:
                if kind == WRENCH:
                    stamps, raw = wrenches.get(
                        topic, (np.empty(0, np.int64), []))
                else:
                    stamps, _, raw = piece.inputs.messages[topic]
                messages.append((topic, kind, stamps, list(raw)))
            if self._typed:
                _write_mixed(self._writer, self._connections, series,
                             messages)
            else:
                _write_messages(self._writer, self._connections, series)

    def _write_csv(self, piece):
        if self._csv is None:
            tmp = Path(str(self.csv_path) + '.part')
            try:
                self._csv = open(tmp, 'w', encoding='utf-8')
                self._csv.write(csv_header())
            except OSError as error:
                raise BagError(f'{self.csv_path}: cannot write the CSV: '
                               f'{error.strerror}') from None
        try:
            self._csv.writelines(csv_lines(piece.ticks, self.spec['start'],
                                           piece.columns))
        except OSError as error:
            raise BagError(f'{self.csv_path}: cannot write the CSV: '
                           f'{error.strerror}') from None

    def close(self):
        """Finish the bag and the CSV and put them in place."""
        began = time.perf_counter()
        try:
            if self.path is not None:
                self._close_bag()
            if self._csv is not None:
                self._csv.close()
                os.replace(self._csv.name, self.csv_path)
                self._csv = None
        finally:
            self.seconds += time.perf_counter() - began
            self.abort()

    def _close_bag(self):
        if self._writer is None:
            raise BagError(f'{self.path}: nothing to write')
        writer, self._writer = self._writer, None
        with _writing(self.path):
            writer.close()
            bag_dir = self._work / 'bag'
            if self.spec.get('replace') and os.path.lexists(self.path):
                remove_output(self.path)
            if self.path.suffix == '.mcap':
                (inner,) = bag_dir.glob('*.mcap')
                os.replace(inner, self.path)
            else:
                os.replace(bag_dir, self.path)

    def abort(self):
        """Leave nothing behind of what is not complete."""
        if self._csv is not None:
            self._csv.close()
            Path(self._csv.name).unlink(missing_ok=True)
            self._csv = None
        self._writer = None
        if self._work is not None:
            shutil.rmtree(self._work, ignore_errors=True)
            self._work = None


def _check_stamps(path, piece):
    stamps = [piece.ticks] + [s for s, _ in piece.inputs.series.values()]
    stamps += [s for s, _, _ in piece.inputs.messages.values()]
    if any(len(s) and s.min() < 0 for s in stamps):
        raise BagError(f'{path}: cannot write stamps before 1970 (negative '
                       'nanoseconds)')


class _writing:
    """Turn what rosbags' writer raises into 'cannot write the bag'."""

    def __init__(self, path):
        self.path = path

    def __enter__(self):
        return self

    def __exit__(self, kind, error, trace):
        from rosbags.rosbag2 import WriterError
        if isinstance(error, (WriterError, OSError)):
            raise BagError(f'{self.path}: cannot write the bag: '
                           f'{error}') from None
        return False


class BackgroundWriter:
    """
    An OutputWriter in a child process: the output written meanwhile.

    The pieces are sent to it through a queue of PIECES_IN_FLIGHT at
    most, so that a writer slower than the loop holds the loop back
    rather than letting the pieces pile up in memory.  What the writer
    refuses comes back as the same BagError, at the next write or close.
    """

    def __init__(self, path, csv_path, spec):
        OutputWriter(path, csv_path, spec)  # its checks, here and now
        context = multiprocessing.get_context('fork')
        self._pieces = context.Queue(maxsize=PIECES_IN_FLIGHT)
        self._answer = context.Queue()
        self._process = context.Process(
            target=_serve, args=(path, csv_path, spec, self._pieces,
                                 self._answer), daemon=True)
        self._process.start()
        self.seconds = 0.0
        self._error = None

    def write(self, piece):
        """Queue a piece; raise what the writer refused so far."""
        self._raise_error(block=False)
        self._pieces.put(piece)

    def _raise_error(self, block):
        if self._error is None:
            try:
                answer = self._answer.get(block=block,
                                          timeout=None if block else 0)
            except Exception:  # noqa: B902 - queue.Empty: no answer yet
                return
            internal, self._error, self.seconds = answer
            if self._error is None:
                return
            self._error = (RuntimeError if internal else BagError)(
                self._error)
        raise self._error

    def close(self):
        """Wait for the writer to finish; return when the output is in place."""
        self._pieces.put('close')
        try:
            self._raise_error(block=True)
        finally:
            self._process.join()

    def abort(self):
        """Stop the writer; nothing incomplete is left behind."""
        if self._process.is_alive():
            self._pieces.put('abort')
            self._process.join(timeout=30)
            if self._process.is_alive():
                self._process.kill()
                self._process.join()


def _serve(path, csv_path, spec, pieces, answer):
    """Write pieces until 'close' or 'abort' (the child process)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides
    writer, error, internal = None, None, False
    try:
        writer = OutputWriter(path, csv_path, spec)
    except BagError as refused:
        error = str(refused)
    while True:
        piece = pieces.get()
        if isinstance(piece, str):
            break
        if error is None:
            try:
                writer.write(piece)
            except BagError as refused:
                error = str(refused)
                writer.abort()
            except Exception as failure:  # noqa: B902 - said to the parent
                error = f'{type(failure).__name__}: {failure}'
                internal = True
                writer.abort()
    if writer is not None:
        if piece == 'close' and error is None:
            try:
                writer.close()
            except BagError as refused:
                error = str(refused)
        writer.abort()
    answer.put((internal, error,
                writer.seconds if writer is not None else 0.0))


def bag_duration(path):
    """Return a bag's time span from its metadata [s], or 0.0 if unreadable."""
    from rosbags.rosbag2 import Reader
    try:
        with _rosbags_reading(path):
            reader = Reader(_check_path(path))
            reader.open()
            try:
                return max(reader.end_time - reader.start_time, 0) * 1e-9
            finally:
                reader.close()
    except BagError:
        return 0.0
