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
The physics, with no ROS import: SI units at every public boundary.

quantities       parameter dataclass fields with unit and range, ParameterError
contact_patch    eqs 1-8 of [P]: the patch size, the friction moment limit
jagt             eqs 22-28 of [P]: the twist of the contact patch, its exact
                 step, and Pacejka's w_Vlow alternative (eq 26)
tir_file         the TYDEX/MF-Tyre .tir property file reader
magic_formula    MF 6.1/6.2 side force and aligning moment in pure side slip
axle             the steered axle: Ackermann angles, wheel loads, moments
                 about each steering axis
steering_system  from the steering axes to the hand wheel: ratio, efficiency,
                 assist, friction, damping, end stops
slip             the steered wheel's velocity, slip angle and transient slip
vehicle          single-track vehicle: the front slip without odometry
vehicle_parameters  its parameters (the default small car)
combined         combined friction: the side force's share shrinks M_f,lim

Everything public is importable from here, as ``steer_feedback.model.X``.
"""

from steer_feedback.model.axle import (ackermann_levers, axle_kinematics,
                                       AxleGeometry,
                                       gravity_centring_moment,
                                       road_wheel_angles, steering_axis_moment,
                                       SteeringAxisMoment, wheel_loads)
from steer_feedback.model.combined import (combined_limit_scale,
                                           DEFAULT_LIMIT_FLOOR)
from steer_feedback.model.contact_patch import (contact_patch, ContactPatch,
                                                friction_moment_limit, GRAVITY,
                                                TireParameters)
from steer_feedback.model.jagt import (advance_moment, decay_rate, euler_step,
                                       low_speed_weight, moment_rate,
                                       SteeringMomentModel, TwistParameters,
                                       WeightedJagtModel)
from steer_feedback.model.magic_formula import (low_speed_scale,
                                                MagicFormulaParameters,
                                                MagicFormulaTire,
                                                mf_cornering_stiffness,
                                                mf_relaxation_length,
                                                mf_side_slip,
                                                parameters_from_tir, SideSlip,
                                                SideSlipAtLoad)
from steer_feedback.model.quantities import (check_fields, choice,
                                             ParameterError, quantities,
                                             Quantity, quantity)
from steer_feedback.model.slip import (advance_transient_slip,
                                       DEFAULT_SLIP_ANGLE_LIMIT,
                                       kinematic_slip_angle,
                                       transient_slip_rate, TransientSlip,
                                       TransientSlipParameters, wheel_velocity)
from steer_feedback.model.steering_system import (angle_gain, AssistMap,
                                                  AxleTorque, end_stop_torque,
                                                  friction_torque,
                                                  hand_wheel_angle,
                                                  HandWheelTorque,
                                                  road_wheel_angle,
                                                  SteeringSystem,
                                                  SteeringSystemParameters,
                                                  TireForces)
from steer_feedback.model.tir_file import read_tir, TirError, TirFile
from steer_feedback.model.vehicle import (VehicleModel, VehicleOutputs,
                                          VehicleParameters)

__all__ = [
    'ackermann_levers',
    'advance_moment',
    'advance_transient_slip',
    'angle_gain',
    'AssistMap',
    'axle_kinematics',
    'AxleGeometry',
    'AxleTorque',
    'check_fields',
    'choice',
    'combined_limit_scale',
    'contact_patch',
    'ContactPatch',
    'decay_rate',
    'DEFAULT_LIMIT_FLOOR',
    'DEFAULT_SLIP_ANGLE_LIMIT',
    'end_stop_torque',
    'euler_step',
    'friction_moment_limit',
    'friction_torque',
    'GRAVITY',
    'gravity_centring_moment',
    'hand_wheel_angle',
    'HandWheelTorque',
    'kinematic_slip_angle',
    'low_speed_scale',
    'low_speed_weight',
    'MagicFormulaParameters',
    'MagicFormulaTire',
    'mf_cornering_stiffness',
    'mf_relaxation_length',
    'mf_side_slip',
    'moment_rate',
    'ParameterError',
    'parameters_from_tir',
    'quantities',
    'Quantity',
    'quantity',
    'read_tir',
    'road_wheel_angle',
    'road_wheel_angles',
    'SideSlip',
    'SideSlipAtLoad',
    'steering_axis_moment',
    'SteeringAxisMoment',
    'SteeringMomentModel',
    'SteeringSystem',
    'SteeringSystemParameters',
    'TireForces',
    'TireParameters',
    'TirError',
    'TirFile',
    'transient_slip_rate',
    'TransientSlip',
    'TransientSlipParameters',
    'TwistParameters',
    'VehicleModel',
    'VehicleOutputs',
    'VehicleParameters',
    'WeightedJagtModel',
    'wheel_loads',
    'wheel_velocity',
]
