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

"""Bags: both storages and bare files, Float64 payloads, damaged bags."""

import math
from pathlib import Path
import random
import shutil
import struct

import numpy as np
import pytest
from rosbags.typesys import get_typestore, Stores
from steer_feedback.tools import bag_io
from steer_feedback.tools.bag_io import BagError, FLOAT64, read_topics
from steer_feedback.tools.bag_io import write_bag
from steer_feedback.tools.topic_map import INPUTS, parse_topic_map
from steer_feedback.topics import ANGLE_TOPIC, RATE_TOPIC, SPEED_TOPIC
from support.bags import float_messages, node_topics, START
from support.bags import typestore, write_raw
import yaml

JAZZY = get_typestore(Stores.ROS2_JAZZY)
VALUES = [0.0, -0.0, 1.5, -2e-300, 1e300, math.inf, -math.inf, math.nan]


@pytest.fixture(params=['fastpath', 'rosbags'])
def reading(request, monkeypatch):
    """Read through the fast path where it applies, then the public one."""
    if request.param == 'rosbags':
        monkeypatch.setenv('STEER_FEEDBACK_BAG_FASTPATH', '0')
    return request.param


def test_float64_cdr_is_what_the_typestore_writes():
    msgtype = JAZZY.types[FLOAT64]
    for value in VALUES[:-1]:
        assert bag_io.float64_cdr(value) == bytes(
            JAZZY.serialize_cdr(msgtype(data=value), FLOAT64))


def test_float64_array_is_what_the_typestore_writes():
    msgtype = JAZZY.types[FLOAT64]
    data = bag_io.float64_cdr_array(VALUES)
    assert data.dtype.itemsize == bag_io.FLOAT64_SIZE == 12
    assert [bytes(x) for x in data] == [
        bytes(JAZZY.serialize_cdr(msgtype(data=v), FLOAT64)) for v in VALUES]


def test_decode_float64_is_what_the_typestore_reads():
    data = bag_io.float64_cdr_array(VALUES)
    values, others = bag_io.decode_float64(data)
    expected = [JAZZY.deserialize_cdr(bytes(x), FLOAT64).data for x in data]
    np.testing.assert_array_equal(values, expected)
    assert others.tolist() == []


def test_decode_float64_leaves_other_representations_out():
    odd = np.frombuffer(b'\x00\x07\x00\x00' + struct.pack('<d', 1.0), 'V12')
    values, others = bag_io.decode_float64(odd)
    assert others.tolist() == [0] and math.isnan(values[0])


def test_float64_definition_and_hash_are_the_typestore_s():
    msgdef, _ = JAZZY.generate_msgdef(FLOAT64, ros_version=2)
    assert msgdef == bag_io.FLOAT64_MSGDEF
    assert JAZZY.hash_rihs01(FLOAT64) == bag_io.FLOAT64_RIHS01


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3', 'bare'])
def test_write_then_read_round_trip(tmp_path, storage, reading):
    path = tmp_path / ('out.mcap' if storage == 'bare' else 'out')
    stamps = START + np.arange(7, dtype=np.int64) * 1_000_000
    values = np.linspace(-1.0, 1.0, 7)
    write_bag(path, [(RATE_TOPIC, stamps, values),
                     (SPEED_TOPIC, stamps[::2], values[::2] * 3)],
              storage='mcap' if storage == 'bare' else storage)
    assert path.is_file() == (storage == 'bare')
    contents = read_topics(path, INPUTS)
    assert contents.read_by == ('rosbags' if storage == 'sqlite3'
                                else reading)
    rate = contents.series[RATE_TOPIC]
    assert rate.recorded == '/' + RATE_TOPIC
    np.testing.assert_array_equal(rate.stamps, stamps)
    np.testing.assert_array_equal(rate.values, values)
    np.testing.assert_array_equal(contents.series[SPEED_TOPIC].values,
                                  values[::2] * 3)
    assert ANGLE_TOPIC not in contents.series
    assert contents.start == START


def test_write_leaves_nothing_but_the_bag(tmp_path):
    write_bag(tmp_path / 'out', [(RATE_TOPIC, [START], [1.0])])
    assert [p.name for p in tmp_path.iterdir()] == ['out']


@pytest.mark.parametrize('storage,suffix', [('mcap', '.mcap'),
                                            ('sqlite3', '.db3')])
def test_the_storage_file_of_a_directory_reads_alone(tmp_path, storage,
                                                     suffix):
    path = write_raw(tmp_path / 'b', node_topics(), storage)
    (inner,) = path.glob('*' + suffix)
    whole = read_topics(path, INPUTS)
    alone = read_topics(inner, INPUTS)
    for topic in INPUTS:
        np.testing.assert_array_equal(whole.series[topic].values,
                                      alone.series[topic].values)


@pytest.mark.parametrize('suffix', ['.mcap', '.db3'])
def test_a_directory_without_metadata_names_its_storage_file(tmp_path,
                                                             suffix):
    path = write_raw(tmp_path / 'b', node_topics(),
                     'mcap' if suffix == '.mcap' else 'sqlite3')
    (path / 'metadata.yaml').unlink()
    with pytest.raises(BagError, match='metadata.yaml.*pass .*'
                       + suffix.replace('.', r'\.')):
        read_topics(path, INPUTS)


def test_namespaced_topics_are_read_under_the_node_s_names(tmp_path,
                                                           reading):
    contents = read_topics(write_raw(tmp_path / 'ns', node_topics('/car1/')),
                           INPUTS)
    assert contents.series[RATE_TOPIC].recorded == '/car1/steering/rate'
    np.testing.assert_allclose(contents.series[SPEED_TOPIC].values,
                               0.01 * np.arange(5))


def test_big_endian_cdr_is_decoded(tmp_path, reading):
    topics = node_topics()
    topics['/steering/rate'] = (FLOAT64, [
        (START + k, struct.pack('>4sd', b'\x00\x00\x00\x00', k + 0.25))
        for k in range(3)])
    contents = read_topics(write_raw(tmp_path / 'be', topics), INPUTS)
    assert contents.read_by == reading
    np.testing.assert_array_equal(contents.series[RATE_TOPIC].values,
                                  [0.25, 1.25, 2.25])


def test_padded_messages_are_decoded_by_the_typestore(tmp_path):
    # rosbags accepts up to 3 bytes after the double; the fast path leaves
    # records of another size to the public path.
    padded = node_topics()
    padded['/steering/rate'] = (FLOAT64, [
        (START + k, bag_io.float64_cdr(k + 0.5) + b'\x00\x00')
        for k in range(4)])
    contents = read_topics(write_raw(tmp_path / 'pad', padded), INPUTS)
    assert contents.read_by == 'rosbags'
    np.testing.assert_array_equal(contents.series[RATE_TOPIC].values,
                                  [0.5, 1.5, 2.5, 3.5])


def test_an_undecodable_message_is_a_clear_error(tmp_path, reading):
    topics = node_topics()
    topics['/steering/rate'] = (FLOAT64, [
        (START, bag_io.float64_cdr(1.0)),
        (START + 1, b'\x00\x07\x00\x00' + struct.pack('<d', 2.0))])
    with pytest.raises(BagError, match='message 1 of /steering/rate '
                       r'\(std_msgs/msg/Float64\) cannot be decoded: '
                       'Invalid or unsupported CDR encapsulation'):
        read_topics(write_raw(tmp_path / 'xcdr2', topics), INPUTS)


def test_sqlite3_is_read_by_rosbags(tmp_path):
    contents = read_topics(write_raw(tmp_path / 's', node_topics(),
                                     'sqlite3'), INPUTS)
    assert contents.read_by == 'rosbags'
    np.testing.assert_array_equal(contents.series[SPEED_TOPIC].values,
                                  0.01 * np.arange(5))


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_an_input_of_another_type_is_refused(tmp_path, storage):
    topics = node_topics()
    topics['/steering/rate'] = ('std_msgs/msg/Float32', [(START, 1.0)])
    path = write_raw(tmp_path / 'f32', topics, storage)
    with pytest.raises(BagError, match='/steering/rate has message type '
                       'std_msgs/msg/Float32; steering/rate must be '
                       'std_msgs/msg/Float64'):
        read_topics(path, INPUTS)


@pytest.fixture
def custom_type_bag(tmp_path):
    steer = typestore().types['my_msgs/msg/Steer'](value=0.5, label='x')
    topics = node_topics()
    topics['/vehicle/steer'] = ('my_msgs/msg/Steer', [(START, steer)])
    return write_raw(tmp_path / 'custom', topics)


def test_a_topic_of_an_unknown_type_is_left_alone(custom_type_bag):
    contents = read_topics(custom_type_bag, INPUTS)
    assert contents.other_topics == {'/vehicle/steer': 'my_msgs/msg/Steer'}
    assert len(contents.series[RATE_TOPIC].values) == 5


def test_a_topic_of_an_unknown_type_mapped_to_an_input_is_refused(
        custom_type_bag):
    with pytest.raises(BagError, match='my_msgs/msg/Steer; '
                       'steering/rate must be std_msgs/msg/Float64'):
        read_topics(custom_type_bag, INPUTS,
                    parse_topic_map(['rate=/vehicle/steer']))


@pytest.fixture
def bag_without_speed(tmp_path):
    topics = node_topics()
    del topics['/wheel/speed']
    topics['/odom/speed'] = (FLOAT64, float_messages(2))
    return write_raw(tmp_path / 'nospeed', topics)


def test_a_missing_required_topic_lists_what_the_bag_has(bag_without_speed):
    with pytest.raises(BagError) as error:
        read_topics(bag_without_speed, INPUTS, required=[SPEED_TOPIC])
    text = str(error.value)
    assert 'wheel/speed is not in the bag' in text
    assert '/odom/speed (std_msgs/msg/Float64, 2 messages)' in text
    assert '--topic-map wheel/speed=RECORDED' in text


def test_mapping_the_recorded_topic_supplies_it(bag_without_speed):
    contents = read_topics(bag_without_speed, INPUTS,
                           parse_topic_map(['speed=/odom/speed']),
                           required=[SPEED_TOPIC])
    assert contents.series[SPEED_TOPIC].recorded == '/odom/speed'


def test_an_empty_topic_counts_as_missing(tmp_path):
    topics = node_topics()
    topics['/wheel/speed'] = (FLOAT64, [])
    with pytest.raises(BagError, match='wheel/speed has no messages'):
        read_topics(write_raw(tmp_path / 'empty', topics), INPUTS,
                    required=[SPEED_TOPIC])


@pytest.mark.parametrize('storage,bare', [('mcap', False), ('mcap', True),
                                          ('sqlite3', False)])
def test_a_truncated_bag_is_a_clear_error(tmp_path, storage, bare):
    path = write_raw(tmp_path / 'trunc', node_topics(count=2000), storage)
    (inner,) = [p for p in path.iterdir() if p.name != 'metadata.yaml']
    with open(inner, 'r+b') as stream:
        stream.truncate(inner.stat().st_size // 2)
    with pytest.raises(BagError, match='cannot read the bag.*'
                       '(truncated|damaged)'):
        read_topics(inner if bare else path, INPUTS)


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_damaged_bags_read_or_are_bag_errors(tmp_path, storage):
    # Truncated or with bytes changed anywhere: every copy either reads or
    # is a BagError, never another exception (the runner would call that
    # an internal error).
    source = write_raw(tmp_path / 'source', node_topics(count=3000), storage)
    (inner,) = [p for p in source.iterdir() if p.name != 'metadata.yaml']
    data = inner.read_bytes()
    rng = random.Random(11)
    for k in range(40):
        copy = tmp_path / f'copy{k}'
        shutil.copytree(source, copy)
        damaged = bytearray(data)
        if k % 2:
            damaged = damaged[:rng.randrange(len(data))]
        else:
            for _ in range(rng.randrange(1, 20)):
                damaged[rng.randrange(len(data))] = rng.randrange(256)
        (copy / inner.name).write_bytes(bytes(damaged))
        try:
            read_topics(copy, INPUTS)
        except BagError:
            pass
        shutil.rmtree(copy)


@pytest.mark.parametrize('name,content,message', [
    ('nothing', None, 'no such file or directory'),
    ('notes.txt', b'hello', 'not a bag'),
    ('old.bag', b'', 'ROS 1 bags are not supported'),
    ('junk.mcap', b'not an mcap file at all', 'junk.mcap: cannot read'),
    ('dir', 'dir', 'needs metadata.yaml'),
])
def test_what_is_not_a_bag_is_said_so(tmp_path, name, content, message):
    path = tmp_path / name
    if content == 'dir':
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    with pytest.raises(BagError, match=message):
        read_topics(path, INPUTS)


def test_messages_written_out_of_order_come_back_in_time_order(tmp_path,
                                                               reading):
    topics = node_topics()
    topics['/steering/rate'] = (FLOAT64, [
        (START + k * 1000, float(k)) for k in (3, 0, 4, 1, 2)])
    rate = read_topics(write_raw(tmp_path / 'ooo', topics),
                       INPUTS).series[RATE_TOPIC]
    np.testing.assert_array_equal(rate.values, [0, 1, 2, 3, 4])
    assert np.all(np.diff(rate.stamps) > 0)


def split_bag(root):
    """Two storage files of one bag whose times overlap."""
    late = write_raw(root / 'late', {'/wheel/speed': (
        FLOAT64, [(START + 10, 1.0), (START + 30, 3.0)])})
    early = write_raw(root / 'early', {'/wheel/speed': (
        FLOAT64, [(START + 20, 2.0), (START + 40, 4.0)])})
    split = root / 'split'
    split.mkdir()
    (late / 'late.mcap').rename(split / 'split_0.mcap')
    (early / 'early.mcap').rename(split / 'split_1.mcap')
    meta = yaml.safe_load((late / 'metadata.yaml').read_text())
    info = meta['rosbag2_bagfile_information']
    info['relative_file_paths'] = ['split_0.mcap', 'split_1.mcap']
    info['files'] = []
    info['message_count'] = 4
    info['duration']['nanoseconds'] = 30
    info['topics_with_message_count'][0]['message_count'] = 4
    (split / 'metadata.yaml').write_text(yaml.safe_dump(meta))
    return split


def test_a_split_bag_with_overlapping_files_is_sorted(tmp_path, reading):
    # rosbags yields file after file; read_topics sorts them and counts
    # what moved.
    speed = read_topics(split_bag(tmp_path),
                        INPUTS).series[SPEED_TOPIC]
    np.testing.assert_array_equal(speed.values, [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(speed.stamps - START, [10, 20, 30, 40])
    assert speed.reordered == 2


def test_write_refuses_stamps_before_1970(tmp_path):
    with pytest.raises(BagError, match='before 1970'):
        write_bag(tmp_path / 'neg', [(RATE_TOPIC, [-1], [1.0])])
    assert not list(tmp_path.iterdir())


def test_write_refuses_an_existing_path(tmp_path):
    write_bag(tmp_path / 'b', [(RATE_TOPIC, [START], [1.0])])
    with pytest.raises(BagError, match='exists already'):
        write_bag(tmp_path / 'b', [(RATE_TOPIC, [START], [1.0])])


def test_write_refuses_a_missing_directory(tmp_path):
    with pytest.raises(BagError, match='does not exist'):
        write_bag(tmp_path / 'no' / 'b', [(RATE_TOPIC, [START], [1.0])])


def test_remove_output_removes_a_bag_and_nothing_else(tmp_path):
    write_bag(tmp_path / 'b', [(RATE_TOPIC, [START], [1.0])])
    (tmp_path / 'plain').mkdir()
    (tmp_path / 'plain' / 'x.txt').write_text('keep me')
    with pytest.raises(BagError, match='not a bag; not removing it'):
        bag_io.remove_output(tmp_path / 'plain')
    bag_io.remove_output(tmp_path / 'b')
    assert sorted(p.name for p in tmp_path.iterdir()) == ['plain']
    assert Path(tmp_path / 'plain' / 'x.txt').exists()


def test_no_wrench_stamps_serialise_to_no_messages_without_the_typestore():
    # a replay without the steered axle has no tire wrenches: writing its
    # bag must not pay for importing Jazzy's typestore
    bag_io._typestore.cache_clear()
    empty = np.array([], dtype=np.int64)
    assert bag_io.wrench_cdr(empty, 'front_left_wheel', empty, empty,
                             empty) == []
    assert bag_io._typestore.cache_info().misses == 0
    # one stamp: one message, through the typestore
    one = bag_io.wrench_cdr(np.array([5], dtype=np.int64), 'w',
                            np.array([1.0]), np.array([2.0]),
                            np.array([3.0]))
    assert len(one) == 1 and bag_io._typestore.cache_info().misses == 1
    message = typestore().deserialize_cdr(one[0],
                                          'geometry_msgs/msg/WrenchStamped')
    assert (message.header.stamp.nanosec, message.header.frame_id,
            message.wrench.force.y, message.wrench.force.z,
            message.wrench.torque.z) == (5, 'w', 1.0, 2.0, 3.0)
