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
mf_parameters    the Magic Formula's coefficients, checked, from a .tir file
mf_equations     MF 6.1/6.2 side force and aligning moment in pure side
                 slip, for scalars and arrays
magic_formula    the tire of those equations and its per-load scalar path
axle             the steered axle: Ackermann angles, wheel loads, moments
                 about each steering axis
steering_gear    ratio, efficiency, assist, friction, damping, end stops
steering_system  from the steering axes through the gear to the hand wheel
slip             the steered wheel's velocity, slip angle and transient slip
phi              phi1 of a matrix, for the vehicle's exponential step
vehicle          single-track vehicle: the front slip without odometry
vehicle_parameters  its parameters (the default small car, its wheel loads)
vehicle_axles    its axles: tire pairs at their loads, the step's secants
combined         combined friction: the side force's share shrinks M_f,lim

The library's API is importable from here, as ``steer_feedback.model.X``:
the tire and its contact patch (TireParameters, ContactPatch,
contact_patch, friction_moment_limit), the contact-patch moment
(SteeringMomentModel, TwistParameters, moment_rate, advance_moment,
decay_rate), the tire at speed (MagicFormulaTire, read_tir, TirError), the
axle and the steering system (AxleGeometry, SteeringSystem,
SteeringSystemParameters, HandWheelTorque, AxleTorque, TireForces), the
vehicle (VehicleModel, VehicleParameters) and ParameterError.  Everything
else is imported from its own module, e.g. ``from
steer_feedback.model.slip import wheel_velocity``.
"""

from steer_feedback.model.axle import AxleGeometry
from steer_feedback.model.contact_patch import (contact_patch, ContactPatch,
                                                friction_moment_limit,
                                                TireParameters)
from steer_feedback.model.jagt import (advance_moment, decay_rate,
                                       moment_rate, SteeringMomentModel,
                                       TwistParameters)
from steer_feedback.model.magic_formula import MagicFormulaTire
from steer_feedback.model.quantities import ParameterError
from steer_feedback.model.steering_system import (AxleTorque,
                                                  HandWheelTorque,
                                                  SteeringSystem,
                                                  SteeringSystemParameters,
                                                  TireForces)
from steer_feedback.model.tir_file import read_tir, TirError
from steer_feedback.model.vehicle import VehicleModel
from steer_feedback.model.vehicle_parameters import VehicleParameters

__all__ = [
    'advance_moment',
    'AxleGeometry',
    'AxleTorque',
    'contact_patch',
    'ContactPatch',
    'decay_rate',
    'friction_moment_limit',
    'HandWheelTorque',
    'MagicFormulaTire',
    'moment_rate',
    'ParameterError',
    'read_tir',
    'SteeringMomentModel',
    'SteeringSystem',
    'SteeringSystemParameters',
    'TireForces',
    'TireParameters',
    'TirError',
    'TwistParameters',
    'VehicleModel',
    'VehicleParameters',
]
