# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""Bags written with rosbags directly, for the bag and replay tests."""

import math
from pathlib import Path

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from steer_feedback.tools.bag_io import FLOAT64
from steer_feedback.topics import ANGLE_TOPIC, RATE_TOPIC, SPEED_TOPIC
import yaml

START = 1_700_000_000 * 10 ** 9
PLUGINS = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}


def typestore():
    """Return the Jazzy typestore with one custom message type added."""
    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg('float64 value\nstring label',
                                      'my_msgs/msg/Steer'))
    return store


def write_raw(path, topics, storage='mcap'):
    """
    Write a bag with rosbags directly: {topic: (msgtype, [(ns, msg)])}.

    msg is a float (a Float64 with that data), a message object, or bytes
    (written as they are).
    """
    store = typestore()
    with Writer(path, version=9, storage_plugin=PLUGINS[storage]) as writer:
        for topic, (msgtype, messages) in topics.items():
            connection = writer.add_connection(topic, msgtype,
                                               typestore=store)
            for stamp, msg in messages:
                if isinstance(msg, float):
                    msg = store.types[msgtype](data=msg)
                if not isinstance(msg, bytes):
                    msg = store.serialize_cdr(msg, msgtype)
                writer.write(connection, stamp, msg)
    return Path(path)


def float_messages(count, scale=1.0, step=10 ** 6):
    """Return [(stamp, scale * k)] for k < count, ``step`` ns apart."""
    return [(START + k * step, scale * k) for k in range(count)]


def node_topics(prefix='/', count=5):
    """Return the three inputs at 1 kHz, ramps within the node's limits."""
    return {prefix + ANGLE_TOPIC: (FLOAT64, float_messages(count, 1e-3)),
            prefix + RATE_TOPIC: (FLOAT64, float_messages(count, 1e-3)),
            prefix + SPEED_TOPIC: (FLOAT64, float_messages(count, 0.01))}


def inputs_lost(output):
    """
    Return how many inputs the node did not get, from a live replay's bag.

    'unknown' (the node's /diagnostics did not report its counts in time)
    is taken as lost: inf, so that a test runs once more or judges the
    replay as real time.
    """
    meta = yaml.safe_load((Path(output) / 'metadata.yaml').read_text())
    value = meta['rosbag2_bagfile_information']['custom_data'][
        'steer_feedback.inputs_lost']
    return math.inf if value == 'unknown' else int(value)
