# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
config/ros2_control_ackermann.yaml, started as its comment says, over DDS.

The node process takes the shipped defaults, the preset and the remaps
written in the preset's own comment; this process plays the model: a
joint_state_broadcaster /joint_states with the two hinges and the rear
wheels (NaN where a joint lacks an interface), the Ackermann
controller's odometry at the rear axle, and the effort controller's
/effort_controller/commands subscriber.
"""

import math
import os
import re
import threading

from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from support import REPO
from support.dds import node_and_peer, stop_node

PRESET = os.path.join(REPO, 'config', 'ros2_control_ackermann.yaml')
HINGES = ('left_steering_hinge_joint', 'right_steering_hinge_joint')
NAN = math.nan


def preset_remaps(path=PRESET):
    """Return the -r arguments of the preset's comment, in order."""
    text = open(path, encoding='utf-8').read()
    return [arg for remap in re.findall(r'^#\s+-r (\S+)', text, re.M)
            for arg in ('-r', remap)]


def hinge_state(steer):
    """Return /joint_states as joint_state_broadcaster fills it."""
    return JointState(
        name=['rear_left_wheel_joint', HINGES[0], HINGES[1],
              'rear_right_wheel_joint'],
        position=[0.0, 1.05 * steer, 0.95 * steer, 0.0],
        velocity=[50.0, NAN, NAN, 50.0], effort=[NAN] * 4)


def rear_axle_odometry(speed, steer, wheelbase):
    """Return the controller's odometry: base_link at the rear axle."""
    msg = Odometry()
    msg.header.frame_id, msg.child_frame_id = 'odom', 'base_link'
    msg.twist.twist.linear.x = speed
    msg.twist.twist.angular.z = speed * math.tan(steer) / wheelbase
    return msg  # no lateral speed at the rear axle of a kinematic turn


def test_the_ros2_control_ackermann_preset_serves_the_model(context):
    remaps = preset_remaps()
    assert remaps == ['-r', 'steering/joint_states:=/joint_states',
                      '-r', 'vehicle/odometry:=/ackermann_steering_'
                      'controller/odometry',
                      '-r', 'steering/effort_command:=/effort_controller/'
                      'commands']
    # after the shipped defaults (support.PARAMS), as the comment says
    with node_and_peer(context, '--params-file', PRESET, *remaps) as (
            process, peer):
        commands = _serve_the_model(peer)
        code, output = stop_node(process)
        peer.wait_for(lambda: commands[-1] == [0.0], 10.0, 'the zero')
    assert code == 0, output
    assert all(len(data) == 1 for data in commands)


def _serve_the_model(peer):
    """Steer 0.05 rad at 10 m/s until the node centres and says its sources."""
    joints = peer.create_publisher(JointState, '/joint_states', 10)
    odometry = peer.create_publisher(
        Odometry, '/ackermann_steering_controller/odometry', 10)
    lock, commands = threading.Lock(), []

    def store(msg):
        with lock:
            commands.append(list(msg.data))
    peer.create_subscription(Float64MultiArray, '/effort_controller/commands',
                             store, 100)
    steer, speed = 0.05, 10.0

    def centring():
        joints.publish(hinge_state(steer))
        odometry.publish(rear_axle_odometry(speed, steer, 2.46))
        with lock:
            return bool(commands) and commands[-1][0] < -0.1
    peer.wait_for(centring, 60.0, 'a centring torque command')

    def status(name):
        found = [s[name] for s in peer.statuses() if name in s]
        return {kv.key: kv.value for kv in found[-1].values} \
            if found else {}

    def sources_in_use():
        # A fixed source is named from the start, and the latest inputs
        # status may be one the node sent before its first message was
        # taken: wait for one that counts both inputs' messages.
        centring()
        values = status('steer_feedback: sources')
        counted = status('steer_feedback: inputs')
        return (values.get('steer source'), values.get(
            'motion source')) == ('joint_state', 'odometry') and all(
            int(counted.get(f'{topic} accepted', 0)) > 0
            for topic in ('steering/joint_states', 'vehicle/odometry'))
    peer.wait_for(sources_in_use, 30.0,
                  'the sources in use, with messages of both accepted')
    values = status('steer_feedback: inputs')
    assert values['steering/joint_states rejected'] == '0'
    assert values['vehicle/odometry rejected'] == '0'
    return commands
