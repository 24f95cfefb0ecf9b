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
Read and write the node's topics in rosbag2 bags, without ROS.

Uses rosbags (pure Python).  Read: a bag directory with metadata.yaml as
``ros2 bag record`` writes it (MCAP or sqlite3 storage), or a bare
``.mcap`` / ``.db3`` file.  Write: a bag directory (MCAP by default, or
sqlite3), or a bare ``.mcap`` file when the path ends in ``.mcap``.

Topic names are matched after dropping the leading slash, and a recorded
topic matches an input when it equals the node's name or ends with
``/`` + that name (a namespace, e.g. ``/car1/steering/rate``).  A topic map
({input: recorded topic}) overrides the match.

Every failure to read or write is a BagError with a one-line message that
names the bag and what is wrong; nothing else escapes from here.
"""

from dataclasses import dataclass, field
import os
from pathlib import Path
import shutil
import struct
import sys
import tempfile

import numpy as np

FLOAT64 = 'std_msgs/msg/Float64'
# The node's topics (node.py), here without importing rclpy.
ANGLE_TOPIC = 'steering/angle'
RATE_TOPIC = 'steering/rate'
SPEED_TOPIC = 'wheel/speed'
TORQUE_TOPIC = 'steering/feedback_torque'
MOMENT_TOPIC = 'steering/contact_patch_moment'
INPUTS = (ANGLE_TOPIC, RATE_TOPIC, SPEED_TOPIC)  # kind 0, 1, 2
OUTPUTS = (TORQUE_TOPIC, MOMENT_TOPIC)
SHORT_NAMES = {'angle': ANGLE_TOPIC, 'rate': RATE_TOPIC,
               'speed': SPEED_TOPIC, 'torque': TORQUE_TOPIC,
               'moment': MOMENT_TOPIC}
STORAGES = ('mcap', 'sqlite3')

# CDR, little endian: 4-byte encapsulation header, then the double.
_CDR_LE = b'\x00\x01\x00\x00'
_FLOAT64_LE = struct.Struct('<4sd')
_CDR_RECORD = np.dtype([('header', 'V4'), ('data', '<f8')])


class BagError(Exception):
    """A bag that cannot be read or written; the message says why."""


def float64_cdr(value):
    """Serialize std_msgs/msg/Float64 ``value`` as little-endian CDR."""
    return _FLOAT64_LE.pack(_CDR_LE, value)


def canonical(name):
    """Return an input/output name from its topic or short name, or None."""
    name = name.strip().lstrip('/')
    if name in SHORT_NAMES:
        return SHORT_NAMES[name]
    return name if name in INPUTS + OUTPUTS else None


def parse_topic_map(items):
    """
    Return {node topic: recorded topic or None} from NAME=RECORDED items.

    NAME is a node topic (steering/rate, /wheel/speed) or its short name
    (angle, rate, speed, torque, moment); an empty RECORDED, or 'none',
    leaves that topic unused.  Raises ValueError with the reason.
    """
    mapping = {}
    for item in items or ():
        name, sep, recorded = item.partition('=')
        if not sep:
            raise ValueError(f'--topic-map {item!r}: expected NAME=RECORDED,'
                             ' e.g. steering/rate=/car1/steer_rate')
        topic = canonical(name)
        if topic is None:
            raise ValueError(
                f'--topic-map {item!r}: {name!r} is not one of '
                f'{", ".join(INPUTS + OUTPUTS)} (or angle, rate, speed, '
                'torque, moment)')
        if topic in mapping:
            raise ValueError(f'--topic-map: {topic} given twice')
        recorded = recorded.strip()
        mapping[topic] = (None if recorded.lower() in ('', 'none')
                          else '/' + recorded.lstrip('/'))
    return mapping


def match_topics(available, wanted, topic_map=None):
    """
    Return {wanted topic: recorded topic or None}.

    available: recorded topic names (with or without a leading slash).
    A name equal to the wanted one wins over namespaced ones; two or more
    namespaced candidates are an error that lists them.
    """
    topic_map = topic_map or {}
    by_bare = {name.lstrip('/'): name for name in available}
    found = {}
    for topic in wanted:
        if topic in topic_map:
            recorded = topic_map[topic]
            if recorded is not None and recorded.lstrip('/') not in by_bare:
                raise BagError(
                    f'--topic-map {topic}={recorded}: no topic {recorded} in '
                    f'the bag (it has {_names(available)})')
            found[topic] = (None if recorded is None
                            else by_bare[recorded.lstrip('/')])
            continue
        if topic in by_bare:
            found[topic] = by_bare[topic]
            continue
        candidates = sorted(name for bare, name in by_bare.items()
                            if bare.endswith('/' + topic))
        if len(candidates) > 1:
            raise BagError(
                f'{len(candidates)} recorded topics could feed {topic}: '
                f'{", ".join(candidates)}; choose one with '
                f'--topic-map {topic}=RECORDED')
        found[topic] = candidates[0] if candidates else None
    return found


def _names(available):
    return ', '.join(sorted(available)) if available else 'no topics'


@dataclass
class Series:
    """One topic: stamps [ns, int64] and values (float64), in time order."""

    topic: str
    recorded: str
    stamps: np.ndarray
    values: np.ndarray
    reordered: int = 0  # messages that were not in time order in the file


@dataclass
class BagContents:
    """The node's topics found in a bag, and what else the bag holds."""

    path: str
    series: dict = field(default_factory=dict)  # node topic -> Series
    other_topics: dict = field(default_factory=dict)  # name -> msgtype
    storage: str = ''

    @property
    def start(self):
        """Earliest stamp [ns] of the series read, or None."""
        stamps = [s.stamps[0] for s in self.series.values() if len(s.stamps)]
        return int(min(stamps)) if stamps else None


def _check_path(path):
    path = Path(path)
    if not path.exists():
        raise BagError(f'{path}: no such file or directory')
    if path.is_dir():
        if not (path / 'metadata.yaml').exists():
            inside = sorted(p.name for p in path.iterdir()
                            if p.suffix in ('.mcap', '.db3'))
            hint = (f'; to read the storage file alone, pass {path / inside[0]}'
                    if inside else '')
            raise BagError(f'{path}: a bag directory needs metadata.yaml '
                           f'(none there: was the recording closed?){hint}')
        return path
    if path.suffix == '.bag':
        raise BagError(f'{path}: ROS 1 bags are not supported; convert it '
                       'with rosbags-convert')
    if path.suffix not in ('.mcap', '.db3'):
        raise BagError(f'{path}: not a bag: expected a bag directory with '
                       'metadata.yaml, a .mcap or a .db3 file')
    return path


def _reader_errors():
    """Exception types that mean 'this bag cannot be read'."""
    from rosbags.highlevel import AnyReaderError
    from rosbags.rosbag2 import ReaderError
    from rosbags.serde import SerdeError
    from rosbags.typesys import TypesysError
    errors = [AnyReaderError, ReaderError, SerdeError, TypesysError, OSError,
              EOFError, KeyError, ValueError, struct.error]
    try:
        import apsw  # sqlite3 storage of rosbags
        errors.append(apsw.Error)
    except ImportError:  # pragma: no cover - rosbags depends on it
        pass
    try:
        import zstandard
        errors.append(zstandard.ZstdError)
    except (ImportError, AttributeError):  # pragma: no cover
        pass
    return tuple(errors)


def _explain(path, error):
    text = ' '.join(str(error).split()) or type(error).__name__
    hint = ''
    lowered = text.lower()
    if 'magic' in lowered or 'truncated' in lowered or 'footer' in lowered:
        hint = (' (the file is truncated or not MCAP; a recording that was '
                'killed can often be recovered with "mcap recover")')
    elif 'malformed' in lowered or 'not a database' in lowered:
        hint = ' (the sqlite3 file is truncated or damaged)'
    return BagError(f'{path}: cannot read the bag: {text}{hint}')


def read_topics(path, wanted, topic_map=None, required=()):
    """
    Read std_msgs/Float64 topics ``wanted`` from the bag at ``path``.

    Returns BagContents whose series hold each wanted topic that was found
    (under its node name), in recorded time order: messages that the file
    holds out of time order are sorted (stable), and counted in
    Series.reordered.  A wanted topic of another message type is an error;
    topics not wanted are never decoded (any type is fine).  ``required``
    lists topics that must be present; a missing one is an error naming
    the topics the bag has.
    """
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore, Stores

    path = _check_path(path)
    errors = _reader_errors()
    contents = BagContents(path=str(path))
    try:
        with AnyReader([path], default_typestore=get_typestore(
                Stores.ROS2_JAZZY)) as reader:
            types = {}
            for connection in reader.connections:
                types.setdefault(connection.topic, set()).add(
                    connection.msgtype)
            counts = {}
            for connection in reader.connections:
                counts[connection.topic] = (counts.get(connection.topic, 0)
                                            + connection.msgcount)
            found = match_topics(types, wanted, topic_map)
            for topic, recorded in found.items():
                if recorded is None:
                    continue
                kinds = types[recorded]
                if kinds != {FLOAT64}:
                    raise BagError(
                        f'{path}: {recorded} has message type '
                        f'{", ".join(sorted(kinds))}; {topic} must be '
                        f'{FLOAT64}')
            for topic in required:
                if found.get(topic) is None or not counts.get(found[topic]):
                    what = ('has no messages' if found.get(topic)
                            else 'is not in the bag')
                    listing = ', '.join(
                        f'{name} ({"/".join(sorted(kinds))}, '
                        f'{counts.get(name, 0)} messages)'
                        for name, kinds in sorted(types.items()))
                    raise BagError(
                        f'{path}: {topic} {what}; the bag has '
                        f'{listing or "no topics"}. Map a recorded topic '
                        f'with --topic-map {topic}=RECORDED')
            used = {recorded: topic for topic, recorded in found.items()
                    if recorded is not None}
            contents.other_topics = {
                name: '/'.join(sorted(kinds))
                for name, kinds in types.items() if name not in used}
            connections = [c for c in reader.connections if c.topic in used]
            raw = {topic: ([], []) for topic in used.values()}
            for connection, stamp, data in reader.messages(connections):
                stamps, blobs = raw[used[connection.topic]]
                stamps.append(stamp)
                blobs.append(data)
            for topic, (stamps, blobs) in raw.items():
                contents.series[topic] = _series(
                    topic, found[topic], stamps, blobs, reader, path)
    except BagError:
        raise
    except errors as error:
        raise _explain(path, error) from None
    return contents


def _series(topic, recorded, stamps, blobs, reader, path):
    stamps = np.asarray(stamps, dtype=np.int64)
    if blobs and all(len(b) == 12 and b[:4] == _CDR_LE for b in blobs):
        # Fast path: every message is 12 bytes of little-endian CDR.
        values = np.frombuffer(b''.join(blobs), dtype=_CDR_RECORD)['data']
        values = values.astype(np.float64)
    else:
        values = np.empty(len(blobs), dtype=np.float64)
        for i, blob in enumerate(blobs):
            try:
                values[i] = reader.deserialize(blob, FLOAT64).data
            except Exception as error:  # noqa: B902 - any decoding failure
                raise BagError(
                    f'{path}: message {i} of {recorded} ({FLOAT64}) cannot '
                    f'be decoded: {error}') from None
    reordered = 0
    if len(stamps) > 1 and np.any(np.diff(stamps) < 0):
        order = np.argsort(stamps, kind='stable')
        reordered = int(np.count_nonzero(order != np.arange(len(order))))
        stamps, values = stamps[order], values[order]
    return Series(topic, recorded, stamps, values, reordered)


def write_bag(path, series, storage='mcap', custom_data=None):
    """
    Write Float64 series to a new bag at ``path``.

    series: iterable of (topic, stamps [ns], values).  Topics are written
    fully qualified (leading slash).  A path ending in '.mcap' gives a bare
    MCAP file; otherwise a bag directory with metadata.yaml in ``storage``
    ('mcap' or 'sqlite3').  Messages go in time order.  The bag appears at
    ``path`` only when complete: nothing is left behind on failure.
    """
    from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
    from rosbags.typesys import get_typestore, Stores

    path = Path(path)
    bare = path.suffix == '.mcap'
    if bare:
        storage = 'mcap'
    if storage not in STORAGES:
        raise BagError(f'storage must be one of {STORAGES}, got {storage!r}')
    if path.exists() or path.is_symlink():
        raise BagError(f'{path} exists already; remove it or pass --force')
    parent = path.parent if str(path.parent) else Path('.')
    if not parent.is_dir():
        raise BagError(f'{path}: directory {parent} does not exist')
    series = [(t, np.asarray(s, dtype=np.int64),
               np.asarray(v, dtype=np.float64)) for t, s, v in series]
    typestore = get_typestore(Stores.ROS2_JAZZY)
    plugin = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
    work = Path(tempfile.mkdtemp(prefix='.' + path.name + '.', dir=parent))
    try:
        bag_dir = work / 'bag'
        with Writer(bag_dir, version=9,
                    storage_plugin=plugin[storage]) as writer:
            for key, value in (custom_data or {}).items():
                writer.set_custom_data(key, value)
            connections = [writer.add_connection('/' + t.lstrip('/'),
                                                 FLOAT64, typestore=typestore)
                           for t, _, _ in series]
            if series:
                stamps = np.concatenate([s for _, s, _ in series])
                values = np.concatenate([v for _, _, v in series])
                which = np.concatenate([np.full(len(s), i, dtype=np.int64)
                                        for i, (_, s, _) in
                                        enumerate(series)])
                order = np.argsort(stamps, kind='stable')
                write = writer.write
                pack = _FLOAT64_LE.pack
                for i, stamp, value in zip(which[order].tolist(),
                                           stamps[order].tolist(),
                                           values[order].tolist()):
                    write(connections[i], stamp, pack(_CDR_LE, value))
        if bare:
            (inner,) = bag_dir.glob('*.mcap')
            os.replace(inner, path)
        else:
            os.replace(bag_dir, path)
    except (WriterError, OSError) as error:
        raise BagError(f'{path}: cannot write the bag: {error}') from None
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return path


def remove_output(path):
    """Remove an earlier output (bag directory or file) for --force."""
    path = Path(path)
    if path.is_dir() and not path.is_symlink():
        if not ((path / 'metadata.yaml').exists()
                or not any(path.iterdir())):
            raise BagError(f'{path} is a directory but not a bag; '
                           'not removing it')
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()


def run_command(prog, command, failures=()):
    """
    Return command()'s exit code; turn every failure into one stderr line.

    BagError and ValueError (bad input) exit 2, ``failures`` (the run
    itself failed) 1, Ctrl-C 130, anything else 1 as an internal error;
    STEER_FEEDBACK_DEBUG=1 lets the last show its traceback.
    """
    try:
        return command()
    except (BagError, ValueError) as error:
        print(f'{prog}: error: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f'{prog}: interrupted', file=sys.stderr)
        return 130
    except Exception as error:  # noqa: B902 - one line, never a traceback
        if isinstance(error, tuple(failures)):
            print(f'{prog}: error: {error}', file=sys.stderr)
            return 1
        if os.environ.get('STEER_FEEDBACK_DEBUG'):
            raise
        print(f'{prog}: internal error: {type(error).__name__}: {error} '
              '(STEER_FEEDBACK_DEBUG=1 shows the traceback)', file=sys.stderr)
        return 1
