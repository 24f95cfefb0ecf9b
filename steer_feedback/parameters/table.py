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
The node's parameters, without ROS: names, defaults, units and ranges.

Each parameter is a field of TireParameters, FeedbackConfig or
NodeSettings, which declare its unit and range once and check it on
construction; this table adds the ROS name, the description and whether it
is read-only, and settings_from checks a whole set of values as the node
does: the ROS type of each (a double takes a float, 1962.0, not 1962), then
the dataclasses, whose ParameterError is renamed to the parameter's name.
"""

from dataclasses import dataclass, fields
import difflib

from steer_feedback.feedback import FeedbackConfig
from steer_feedback.feedback.tire_files import check_at_load
from steer_feedback.model import ParameterError, TireParameters
from steer_feedback.model.quantities import (check_fields, choice, escape,
                                             literal, quantities, quantity)

NODE_NAME = 'steer_feedback'


@dataclass(frozen=True)
class NodeSettings:
    """What only the node uses: its timer, executor, scheduling, queues."""

    rate_hz: float = quantity(1000.0, 'Hz', 1.0, 10000.0)
    executor: str = choice('events', ('events', 'single'))
    realtime_priority: int = quantity(0, '', 0, 99)
    queue_depth: int = quantity(10, '', 1, 1000)

    def __post_init__(self):
        check_fields(self)


@dataclass(frozen=True)
class Spec:
    """
    One parameter: where it goes, its default, unit, range and text.

    The ROS type follows the default's Python type (``ros_type``).  A bool
    carries low = 0 and high = 1, so that a builder that takes it for an
    integer still gets a range; ROS types it from the default (a bool).
    A string has choices, or none (free text: a file path).  A tuple is a
    double array (a table's column), never empty; low and high bound each
    of its values.
    """

    target: str  # 'tire', 'config' or 'node'
    field: str
    default: object
    unit: str
    low: float = None
    high: float = None
    text: str = ''
    read_only: bool = False
    choices: tuple = ()

    @property
    def ros_type(self) -> str:
        """'bool', 'integer', 'double', 'string', 'double_array', ..."""
        if isinstance(self.default, bool):
            return 'bool'
        if isinstance(self.default, str):
            return 'string'
        if isinstance(self.default, tuple):
            return ('string_array' if self.default
                    and isinstance(self.default[0], str) else 'double_array')
        return 'integer' if isinstance(self.default, int) else 'double'

    @property
    def constraints(self) -> str:
        """Return the text of a descriptor's additional constraints."""
        if self.choices:
            return 'one of: ' + ', '.join(self.choices)
        if self.ros_type == 'string_array':
            return 'names; not empty'
        if self.ros_type == 'double_array':
            return (f'each value within [{self.low:g}, {self.high:g}]'
                    f'{" " + self.unit if self.unit else ""}; not empty')
        return ''

    @property
    def has_range(self) -> bool:
        """Return whether low and high are a range (integer, double)."""
        return self.ros_type in ('integer', 'double')


_TARGETS = {'tire': TireParameters, 'config': FeedbackConfig,
            'node': NodeSettings}


def _spec(target, field, text, read_only=False):
    cls = _TARGETS[target]
    declared = quantities(cls)[field]
    default = {f.name: f.default for f in fields(cls)}[field]
    low, high = (0, 1) if declared.kind is bool else (declared.low,
                                                      declared.high)
    return Spec(target, field, default, declared.unit, low, high, text,
                read_only, declared.choices)


PARAMETERS = {
    'tire.vertical_load': _spec(
        'tire', 'vertical_load', 'vertical load F_z on the tire'),
    'tire.width': _spec('tire', 'width', 'tire width B'),
    'tire.diameter': _spec('tire', 'diameter', 'tire diameter D'),
    'tire.pressure': _spec('tire', 'pressure', 'inflation pressure P'),
    'tire.construction': _spec(
        'tire', 'construction', 'tire construction, sets c in eq 1'),
    'tire.torsional_stiffness': _spec(
        'tire', 'torsional_stiffness',
        'torsional stiffness K_torsion of the tire'),
    'road.friction_coefficient': _spec(
        'tire', 'friction_coefficient', 'tire-road friction coefficient mu: '
        'the contact patch friction of eq 8 and, over '
        'tire.file_friction_coefficient, the scale of the Magic Formula '
        'friction LMUY'),
    'loop.rate_hz': _spec(
        'node', 'rate_hz', 'timer rate; one torque message per tick'),
    'loop.executor': _spec(
        'node', 'executor', 'rclpy executor that spins the node: events '
        '(rclpy.experimental.EventsExecutor, less CPU and latency) or single '
        '(SingleThreadedExecutor); start-up only', read_only=True),
    'loop.realtime_priority': _spec(
        'node', 'realtime_priority', 'SCHED_FIFO priority for the node '
        'process (0: normal scheduling); needs root or CAP_SYS_NICE, else a '
        'warning; start-up only', read_only=True),
    'loop.integration_step': _spec(
        'config', 'integration_step', 'longest model sub-step within a tick'),
    'loop.max_substeps': _spec(
        'config', 'max_substeps', 'most sub-steps one tick may take; a '
        'longer interval lengthens them (the step is exact for held inputs)'),
    'input.timeout': _spec(
        'config', 'input_timeout', 'silence after which an input is stale '
        'and the output fades (the steering inputs and the hand wheel); a '
        "slow source's is 2.5 of its periods, up to 3 x this"),
    'input.speed_timeout': _spec(
        'config', 'speed_timeout', 'silence after which the speed is stale '
        'and the output fades; 0.5 s takes a 10 Hz source with margin'),
    'input.motion_timeout': _spec(
        'config', 'motion_timeout', 'silence after which the measured '
        'vehicle motion (odometry, twist) is stale'),
    'input.rate_source': _spec(
        'config', 'rate_source', 'steer rate from the steering/rate topic, '
        'derived from steering/angle, or auto: the topic while it is fresh, '
        'else the angle'),
    'input.rate_filter_time_constant': _spec(
        'config', 'rate_filter_time_constant',
        'low-pass time constant of the angle-derived steer rate'),
    'input.max_angle': _spec(
        'config', 'max_angle', 'largest |road-wheel angle| accepted; beyond '
        'it a message is rejected'),
    'input.max_rate': _spec(
        'config', 'max_rate', 'largest |steer rate| accepted'),
    'input.max_speed': _spec(
        'config', 'max_speed', 'largest |rolling speed| accepted, and '
        'largest |longitudinal| and |lateral speed| of vehicle/odometry'),
    'input.max_yaw_rate': _spec(
        'config', 'max_yaw_rate', 'largest |yaw rate| of vehicle/odometry '
        'accepted'),
    'model.aligning': _spec(
        'config', 'aligning', 'the tire at speed: the Magic Formula side '
        'force and aligning moment of tire.property_file and the mechanical '
        'trail join the contact-patch moment; false: the contact-patch '
        'moment of the paper alone'),
    'model.combined_friction': _spec(
        'config', 'combined_friction', 'the share of the friction ellipse '
        'the side force uses shrinks the contact-patch friction moment limit '
        'M_f,lim (with model.aligning)'),
    'tire.property_file': _spec(
        'config', 'tire_file', 'Magic Formula .tir property file of the '
        'steered tire; a relative path is taken against the package share '
        'directory'),
    'tire.file_friction_coefficient': _spec(
        'config', 'file_friction_coefficient', 'road friction coefficient mu '
        'of the surface the coefficients of tire.property_file (and '
        'vehicle.rear_tire_file) were measured on: the Magic Formula '
        'friction LMUY is scaled by road.friction_coefficient / this, so a '
        'slippery road lowers the side force as it lowers M_f,lim; 0.7, '
        'the shipped road, leaves the shipped tire as its file gives it'),
    'tire.relaxation_length': _spec(
        'config', 'relaxation_length', 'lateral relaxation length of the '
        'steered tire; 0: from tire.property_file at tire.vertical_load '
        '(else its unloaded radius)'),
    'vehicle.slip_source': _spec(
        'config', 'slip_source', 'where the slip of the steered wheel '
        'comes from: odometry (vehicle/odometry), model (the single-track vehicle '
        'model on the steer angle and wheel speed), or auto: odometry while '
        'it is fresh, else the model'),
    'vehicle.front_axle_distance': _spec(
        'config', 'front_axle_distance', 'centre of mass to the front '
        'axle'),
    'vehicle.rear_axle_distance': _spec(
        'config', 'rear_axle_distance', 'centre of mass to the rear axle'),
    'vehicle.odometry_x': _spec(
        'config', 'odometry_x', 'x of the point whose velocity '
        'vehicle/odometry and vehicle/twist give, from the centre of mass '
        'forward: 0 for the centre of mass, -vehicle.rear_axle_distance '
        'for a rear-axle base_link (Autoware, ros2_control); the velocity '
        'is moved to the centre of mass, v_y,cm = v_y - r x'),
    'vehicle.mass': _spec('config', 'vehicle_mass',
                          'mass of the single-track vehicle model'),
    'vehicle.yaw_inertia': _spec(
        'config', 'yaw_inertia', 'yaw moment of inertia of the vehicle '
        'model about its centre of mass'),
    'vehicle.rear_tire_file': _spec(
        'config', 'rear_tire_file', '.tir property file of the rear tires '
        'of the vehicle model; empty: tire.property_file'),
    'steering.mechanical_trail': _spec(
        'config', 'mechanical_trail', 'distance the contact patch centre '
        'lies behind the point where the steering axis meets the ground; '
        'the side force acts on it'),
    'output.gain': _spec(
        'config', 'gain', 'feel scale: published torque per N m of the '
        'hand-wheel torque (with model.steering_system false: per N m of '
        'the moment about the steering axis, or of the contact-patch moment '
        'with model.aligning false too)'),
    'output.max_torque': _spec(
        'config', 'max_torque', 'clamp of the published torque, both signs; '
        'at most output.hard_max_torque'),
    'output.hard_max_torque': _spec(
        'config', 'hard_max_torque', 'rating of the device: bounds '
        'output.max_torque; set at start-up only', read_only=True),
    'output.slew_rate': _spec(
        'config', 'slew_rate',
        'largest rate of change of the published torque'),
    'output.max_step': _spec(
        'config', 'max_step', 'largest change of the published torque in one '
        'tick, however long the tick (after a stall, on a coarse /clock)'),
    'output.fade_time': _spec(
        'config', 'fade_time', 'time to fade the output fully out or in '
        '(stale input, ~/enable)'),
    'output.device_rated_torque': _spec(
        'config', 'device_rated_torque', 'torque of the force-feedback '
        'device that steering/feedback_effort gives as 1'),
    'output.invert': _spec(
        'config', 'invert', 'negate steering/feedback_effort, for a device '
        'whose positive direction is clockwise'),
    'output.left_wheel_frame': _spec(
        'config', 'left_wheel_frame', 'frame_id of tire/front_left/wrench '
        '(not empty)'),
    'output.right_wheel_frame': _spec(
        'config', 'right_wheel_frame',
        'frame_id of tire/front_right/wrench (not empty)'),
    'model.steering_system': _spec(
        'config', 'steering_system', 'the two front tires, their kingpin '
        'geometry and the steering system: the torque is the hand-wheel '
        "torque; false: one tire's moment about its steering axis"),
    'input.steer_source': _spec(
        'config', 'steer_source', 'source of the steer angle and rate: '
        'topic (steering/angle, steering/rate), joint_state '
        '(steering/joint_states), or auto: the first with an accepted '
        'message, while it has them'),
    'input.speed_source': _spec(
        'config', 'speed_source', 'source of the rolling speed: topic '
        '(wheel/speed), odometry (vehicle/odometry), twist (vehicle/twist), '
        'or auto'),
    'input.motion_source': _spec(
        'config', 'motion_source', 'source of the measured vehicle motion '
        'for the slip: odometry, twist, or auto'),
    'input.steering_joint': _spec(
        'config', 'steering_joint', 'name of the steering joint in '
        'steering/joint_states (the one-name form of input.steering_joints; not empty)'),
    'input.steering_joints': _spec(
        'config', 'steering_joints', 'the steering joint in '
        'steering/joint_states, or the left and right steering hinges (a '
        'Gazebo or ros2_control Ackermann model), whose mean angle is the '
        'road-wheel angle; each message must carry them all'),
    'input.steering_joint_angle': _spec(
        'config', 'steering_joint_angle', "what the steering joint's "
        'position is: road_wheel (mean road-wheel angle) or hand_wheel '
        '(through steering.ratio)'),
    'input.max_joints': _spec(
        'config', 'max_joints', 'most joints a JointState input '
        '(steering/joint_states, handwheel/joint_states) may list; a longer '
        "message is refused before it is read, counted as 'too many "
        "joints', so its size cannot slow the loop"),
    'input.queue_depth': _spec(
        'node', 'queue_depth', 'messages kept of each input between two '
        'ticks (DDS keep last), the most a tick takes of one: it bounds what '
        'a flood costs a tick; on simulated time with a coarse /clock '
        '(ros2 bag play --clock: 40 Hz) the inputs of one clock step beyond '
        'it are lost, so raise it to them (25 for a 1 kHz bag); start-up '
        'only', read_only=True),
    'input.hand_wheel_joint': _spec(
        'config', 'hand_wheel_joint', "name of the device's joint in "
        'handwheel/joint_states (not empty)'),
    'input.max_hand_wheel_angle': _spec(
        'config', 'max_hand_wheel_angle', 'largest |hand-wheel angle| '
        'accepted (handwheel/joint_states, a hand_wheel steering joint)'),
    'input.max_hand_wheel_rate': _spec(
        'config', 'max_hand_wheel_rate', 'largest |hand-wheel rate| '
        'accepted'),
    'input.joy_axis': _spec(
        'config', 'joy_axis', 'index of the sensor_msgs/Joy axis (joy) that '
        'is the hand wheel, as handwheel/joint_states is; -1: off'),
    'input.joy_range': _spec(
        'config', 'joy_range', 'hand-wheel angle at joy axis value +1 (half '
        'the lock-to-lock angle); negative flips the sign'),
    'input.link_blend_time': _spec(
        'config', 'link_blend_time', 'a new speed is ramped in over this '
        'time, never stepped (teleoperation station); 0: taken at once'),
    'input.link_delay_warn': _spec(
        'config', 'link_delay_warn', 'link delay (header stamp of '
        'vehicle/odometry, vehicle/twist against the clock) whose mean or '
        'max over a period is a WARN in /diagnostics'),
    'input.carla_max_steer_angle': _spec(
        'config', 'carla_max_steer_angle', "CARLA ego vehicle's front-wheel "
        'max steer angle (steer 1) until its vehicle_info comes'),
    'axle.track_width': _spec(
        'config', 'track_width', 'front track, between the contact-patch '
        'centres'),
    'axle.ackermann_percentage': _spec(
        'config', 'ackermann_percentage', 'share of true Ackermann steering '
        '(0: parallel)'),
    'axle.caster_angle': _spec(
        'config', 'caster_angle', 'steering axis tilt in the side view, top '
        'rearward positive (gravity centring)'),
    'axle.kingpin_inclination': _spec(
        'config', 'kingpin_inclination', 'steering axis tilt in the front '
        'view, top inboard positive (gravity centring)'),
    'axle.scrub_radius': _spec(
        'config', 'scrub_radius', 'contact-patch centre outboard of the '
        'point where the steering axis meets the ground'),
    'axle.wheel_radius': _spec(
        'config', 'wheel_radius', 'loaded radius of the front tires'),
    'axle.cg_height': _spec(
        'config', 'cg_height', 'height of the centre of gravity (lateral '
        'load transfer)'),
    'axle.front_roll_stiffness_share': _spec(
        'config', 'front_roll_stiffness_share', "front axle's share of the "
        'roll stiffness, hence of the lateral load transfer'),
    'steering.ratio.hand_wheel_angles': _spec(
        'config', 'ratio_hand_wheel_angles', 'hand-wheel angles of the '
        'steering ratio table, increasing (one value: a constant ratio); '
        'from 0 the table is mirrored for negative angles'),
    'steering.ratio.ratios': _spec(
        'config', 'steering_ratios', 'hand-wheel angle / mean road-wheel '
        'angle at those angles, linear in between'),
    'steering.efficiency': _spec(
        'config', 'steering_efficiency', 'backward efficiency of the '
        "steering gear: the share of the road's torque that reaches the "
        'hand wheel'),
    'steering.assist.enabled': _spec(
        'config', 'assist', 'power assist by the map below; false: none (a '
        'steer-by-wire feel)'),
    'steering.assist.hand_wheel_torques': _spec(
        'config', 'assist_hand_wheel_torques', 'driver torques of the assist '
        'map, from 0, increasing'),
    'steering.assist.vehicle_speeds': _spec(
        'config', 'assist_vehicle_speeds', 'vehicle speeds of the assist '
        "map's rows, increasing"),
    'steering.assist.torques': _spec(
        'config', 'assist_torques', 'assist torque, one row per vehicle '
        'speed and one value per driver torque, row after row; each row '
        'from 0 and not decreasing'),
    'steering.friction_torque': _spec(
        'config', 'friction_torque', 'Coulomb friction at the hand wheel '
        '(smoothed: never chatters at rest)'),
    'steering.friction_smoothing_rate': _spec(
        'config', 'friction_smoothing_rate', 'hand-wheel rate at which the '
        'friction reaches tanh(1) = 76 % of steering.friction_torque'),
    'steering.damping': _spec(
        'config', 'steering_damping', 'viscous damping at the hand wheel'),
    'steering.hand_wheel_angle_limit': _spec(
        'config', 'hand_wheel_angle_limit', 'hand-wheel angle of the soft '
        'end stops, either way'),
    'steering.end_stop_stiffness': _spec(
        'config', 'end_stop_stiffness', 'stiffness beyond the end stop'),
    'steering.end_stop_damping': _spec(
        'config', 'end_stop_damping', 'damping beyond the end stop'),
}

# The first component of every parameter name, with its dot: a name under
# one of these that is not a parameter is a mistake, not another node's.
PREFIXES = tuple(sorted({name.split('.')[0] + '.' for name in PARAMETERS}))

_NAMES = {target: {spec.field: name for name, spec in PARAMETERS.items()
                   if spec.target == target} for target in _TARGETS}


def unknown_names(names):
    """
    Return [(name, nearest parameter or None)] for names that are mistakes.

    A mistake is a name under one of PREFIXES that is not a parameter; any
    other name (use_sim_time, another node's) is not ours to judge.
    """
    return [(name, next(iter(difflib.get_close_matches(
        name, PARAMETERS, n=1, cutoff=0.6)), None))
        for name in names
        if name.startswith(PREFIXES) and name not in PARAMETERS]


def unknown_name_message(name, nearest):
    """Return the one-line refusal of an unknown parameter name."""
    hint = f" (did you mean '{nearest}'?)" if nearest else ''
    return f"unknown parameter '{name}'{hint}"


def _check_ros_type(name, spec, value):
    """Refuse what ROS refuses: a double takes a float, an integer an int."""
    kind = spec.ros_type
    if kind == 'bool':
        if value.__class__ is not bool:
            raise ParameterError(name, value, f'{{field}} must be a bool '
                                 f'(true or false), got {literal(value)}')
    elif kind == 'string':
        if not isinstance(value, str):
            listed = (f' (one of {", ".join(spec.choices)})'
                      if spec.choices else '')
            raise ParameterError(name, value, f'{{field}} must be a string'
                                 f'{listed}, got {literal(value)}')
    elif kind == 'string_array':
        if isinstance(value, (str, bytes)) or not hasattr(value, '__len__') \
                or any(not isinstance(item, str) for item in value):
            raise ParameterError(name, value, f'{{field}} must be a list of '
                                 f'strings, got {literal(value)}')
    elif kind == 'double_array':
        if isinstance(value, (str, bytes)) or not hasattr(value, '__len__') \
                or any(item.__class__ is not float for item in value):
            raise ParameterError(name, value, f'{{field}} must be a list of '
                                 'doubles (write 0.0, not 0), got '
                                 f'{literal(value)}')
    elif kind == 'double':
        if isinstance(value, bool) or not isinstance(value, float):
            hint = (f' (write {float(value)!r}, not {value!r})'
                    if isinstance(value, int) and not isinstance(value, bool)
                    and abs(value) < 2 ** 53 else '')
            raise ParameterError(name, value, f'{{field}} must be a double'
                                 f'{hint}, got {literal(value)}')
    elif isinstance(value, bool) or not isinstance(value, int):
        raise ParameterError(name, value,
                             f'{{field}} must be an integer, got '
                             f'{literal(value)}')


def settings_from(values, previous=None):
    """
    Return TireParameters, FeedbackConfig and rate_hz from {name: value}.

    The FeedbackConfig carries the tires of tire.property_file and
    vehicle.rear_tire_file, read and checked once per distinct path
    (``front_tire``, ``rear_tire``): a file that cannot be read or has no
    usable coefficients is refused naming the parameter, with the
    reader's one-line reason.

    Names missing from values take their defaults; names under PREFIXES
    that are not parameters are refused with the nearest valid name.
    Values must have the parameter's ROS type, lie in its range, and
    agree with each other (output.max_torque <= output.hard_max_torque,
    a tire within eqs 1-3).  Shared by the node and the tools.

    Parameters
    ----------
    values : dict
        {parameter name: value} in the parameters' SI units.
    previous : dict, optional
        The values in force, if any: a read-only parameter must keep its
        value.

    Returns
    -------
    NodeSettings
        The contact-patch tire (TireParameters), the loop's
        FeedbackConfig and the timer rate ``rate_hz`` [Hz].

    Raises
    ------
    ParameterError
        A ValueError naming the parameter.

    """
    for name, nearest in unknown_names(values):
        raise ParameterError(name, values[name],
                             escape(unknown_name_message(name, nearest)))
    groups = {target: {} for target in _TARGETS}
    for name, spec in PARAMETERS.items():
        value = values.get(name, spec.default)
        _check_ros_type(name, spec, value)
        if spec.read_only and previous is not None:
            before = previous.get(name, spec.default)
            if value != before:
                raise ParameterError(
                    name, value, f'{{field}} is read-only after start-up: '
                    f'it stays {literal(before)}, refused {literal(value)}')
        groups[spec.target][spec.field] = value
    built = {}
    for target, cls in _TARGETS.items():
        try:
            built[target] = cls(**groups[target])
        except ParameterError as error:
            raise error.renamed(_NAMES[target]) from None
    try:  # the steered tire evaluated at the contact-patch load
        check_at_load(built['tire'], built['config'])
    except ParameterError as error:
        raise error.renamed({**_NAMES['tire'], **_NAMES['config']}) from None
    return built['tire'], built['config'], built['node'].rate_hz
