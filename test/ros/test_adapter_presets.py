# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The stack presets (config/autoware.yaml, config/carla.yaml), started.

Each preset is read with the node's rules (the values it sets are what
the loop gets), and started once over DDS on top of the shipped
defaults, with the stack's message package built here
(support/msgbuild.py): the node must come up, log the adapter's
subscriptions, subscribe to the stack's topics with their types, and
stop cleanly.
"""

import os
import subprocess
import sys
import threading
import time

import pytest
import rclpy
from steer_feedback.adapters import ADAPTER_TYPES
from steer_feedback.parameters import load_params_file, settings_from
from steer_feedback.ros.adapters import STACK_TOPICS
from support import msgbuild, PARAMS, REPO
from support.dds import stop_node

PRESETS = {'autoware': os.path.join(REPO, 'config', 'autoware.yaml'),
           'carla': os.path.join(REPO, 'config', 'carla.yaml')}


@pytest.mark.parametrize('stack, timeout, sources', [
    ('autoware', 0.1, ('topic', 'twist', 'twist')),
    ('carla', 0.1, ('topic', 'topic', 'auto'))])
def test_preset_values_reach_the_loop(stack, timeout, sources):
    values = load_params_file(PARAMS)
    values.update(load_params_file(PRESETS[stack]))
    _, config, _ = settings_from(values)
    assert config.input_timeout == timeout
    assert (config.steer_source, config.speed_source,
            config.motion_source) == sources
    if stack == 'autoware':  # VelocityReport at base_link, the rear axle
        assert values['vehicle.odometry_x'] == -values[
            'vehicle.rear_axle_distance']


@pytest.fixture(scope='module')
def packages():
    """Return the built packages' install prefix (skip if unbuildable)."""
    try:
        return msgbuild.build()
    except msgbuild.Unavailable as error:
        pytest.skip(f'message packages cannot be built here: {error}')


def _wait(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        time.sleep(0.05)


@pytest.mark.parametrize('stack', sorted(PRESETS))
def test_preset_starts_the_node_on_the_stack_s_topics(packages, stack):
    env = msgbuild.environment(packages)
    env['PYTHONPATH'] = REPO + os.pathsep + env['PYTHONPATH']
    process = subprocess.Popen(
        [sys.executable, '-m', 'steer_feedback.node', '--ros-args',
         '--params-file', PARAMS, '--params-file', PRESETS[stack]],
        cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True)
    lines = []
    reader = threading.Thread(
        target=lambda: lines.extend(iter(process.stdout.readline, '')),
        daemon=True)
    reader.start()
    context = rclpy.Context()
    rclpy.init(context=context)
    peer = rclpy.create_node('preset_peer', context=context)
    expected = {'/' + t: [ADAPTER_TYPES[t]] for t in STACK_TOPICS[stack]}
    subscribed = {}

    def stack_topics_subscribed():
        assert process.poll() is None, ''.join(lines)
        try:
            found = peer.get_subscriber_names_and_types_by_node(
                'steer_feedback', '/')
        except rclpy.node.NodeNameNonExistentError:
            return False
        subscribed.update((name, kinds) for name, kinds in found)
        return all(subscribed.get(t) == k for t, k in expected.items())
    try:
        _wait(lambda: any(f'adapter {stack}: subscribed to' in line
                          for line in lines), 60.0, 'the adapter log')
        _wait(stack_topics_subscribed, 60.0, f'{sorted(expected)}')
    finally:
        peer.destroy_node()
        rclpy.try_shutdown(context=context)
        code, _ = stop_node(process)
        reader.join(5.0)
    assert code == 0, ''.join(lines)
    assert not any('rror' in line for line in lines), ''.join(lines)
