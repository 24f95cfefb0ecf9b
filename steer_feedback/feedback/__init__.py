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
The feedback loop with no ROS import: messages' values in, torque out.

config       FeedbackConfig: the loop's settings, units and ranges
tire_files   tire property files found as the node finds them, read once
inputs       the input stage: acceptance, freshness, derived rate, sampling
integration  the model advanced over a tick in exact sub-steps
sources      which source feeds each quantity (one at a time)
road_wheel   the at-speed stage of one steered tire: slip, Magic Formula
             forces, combined friction, the moment about the steering axis
front_axle   the steered-axle stage: two tires, their steering axes and
             the steering system to the hand wheel
output       the output stage: gain, clamp, fade, slew, hard clamp
loop         FeedbackLoop: the node's timer logic, also run by the replay
drive        the offline replay's loop: a FeedbackLoop over a timeline of
             inputs, what each tick published kept as rows of numbers

Everything public is importable from here, as ``steer_feedback.feedback.X``.
"""

from steer_feedback.feedback.config import (FeedbackConfig, JOINT_ANGLES,
                                            MOTION_SOURCES, RATE_SOURCES,
                                            SLIP_SOURCES, SPEED_SOURCES,
                                            STEER_SOURCES)
from steer_feedback.feedback.drive import drive
from steer_feedback.feedback.front_axle import FrontAxle, TireReport
from steer_feedback.feedback.inputs import (ANGLE, AngleRate, InputState,
                                            ODOMETRY, OdometryState, RATE,
                                            REPORTED_RATE_SOURCES, revive_span,
                                            sample_inputs, SPEED)
from steer_feedback.feedback.integration import integrate, substep_count
from steer_feedback.feedback.loop import (FeedbackLoop, HAND_WHEEL_ANGLE,
                                          HAND_WHEEL_RATE, TickResult, TWIST)
from steer_feedback.feedback.output import (effort, fade_out_torque,
                                            shape_output)
from steer_feedback.feedback.road_wheel import (REPORTED_SLIP_SOURCES,
                                                RoadWheel,
                                                STEER_ANGLE_LIMIT)
from steer_feedback.feedback.sources import (QUANTITIES, SourceArbiter,
                                             SourceStatus)
from steer_feedback.feedback.tire_files import (load_tire, resolve_tire_path,
                                                share_directory, SHIPPED_TIRE)

__all__ = ['ANGLE', 'AngleRate', 'drive', 'effort', 'fade_out_torque',
           'FeedbackConfig', 'FeedbackLoop', 'FrontAxle', 'HAND_WHEEL_ANGLE',
           'HAND_WHEEL_RATE', 'InputState', 'integrate', 'JOINT_ANGLES',
           'load_tire', 'MOTION_SOURCES', 'ODOMETRY', 'OdometryState',
           'QUANTITIES', 'RATE', 'RATE_SOURCES', 'REPORTED_RATE_SOURCES',
           'REPORTED_SLIP_SOURCES', 'resolve_tire_path', 'revive_span',
           'RoadWheel', 'sample_inputs', 'shape_output', 'share_directory',
           'SHIPPED_TIRE', 'SLIP_SOURCES', 'SourceArbiter', 'SourceStatus',
           'SPEED', 'SPEED_SOURCES', 'STEER_ANGLE_LIMIT', 'STEER_SOURCES',
           'substep_count', 'TickResult', 'TireReport', 'TWIST']
