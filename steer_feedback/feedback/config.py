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
The loop's settings: each field with its unit and accepted range.

The ranges are declared here once; steer_feedback.parameters takes them
from these fields.  Building a FeedbackConfig reads the at-speed tire
files (once per path: tire_files) and checks them with their vehicle, so
an unusable file is refused like a value out of range; it keeps the tires,
the vehicle (``front_tire``, ``rear_tire``, ``vehicle``), the axle
geometry and steering system (``axle_geometry``, ``steering``), checked as
a whole: a ratio or assist table not monotone is refused naming its field.
"""
from dataclasses import dataclass, field
import math
from typing import Optional

from steer_feedback.feedback.tire_files import load_tire, SHIPPED_TIRE
from steer_feedback.model import AxleGeometry, ParameterError
from steer_feedback.model import SteeringSystemParameters, VehicleModel
from steer_feedback.model import VehicleParameters
from steer_feedback.model.quantities import (check_fields, choice, escape,
                                             flag, literal, names, numbers,
                                             quantity, text)
from steer_feedback.model.steering_gear import AssistMap

# The configurable steer rate sources (input.rate_source).
RATE_SOURCES = ('auto', 'topic', 'angle')
# Where the steered wheel's slip comes from (vehicle.slip_source).
SLIP_SOURCES = ('auto', 'odometry', 'model')
# The pinnable sources of the steer angle and rate, of the speed and of
# the measured vehicle motion (sources.QUANTITIES has them all).
STEER_SOURCES = ('auto', 'topic', 'joint_state')
SPEED_SOURCES = ('auto', 'topic', 'odometry', 'twist')
MOTION_SOURCES = ('auto', 'odometry', 'twist')
JOINT_ANGLES = ('road_wheel', 'hand_wheel')  # what that joint's angle is
# The ros2_control demos' name of a steering joint, the default
STEERING_JOINT = 'steering_joint'
_DEG = math.pi / 180.0
_AXLE = AxleGeometry()
_GEAR = SteeringSystemParameters()
# The power-assist map shipped (on): no assist within 1 N m of driver
# torque (a dead band: the on-centre feel is the road's, EP 0 947 413),
# then factor 3 at standstill, as CarMaker's default steering model
# [docs/references.md], 2 at 10 m/s and 1 at 30 m/s (assumed: a
# speed-sensitive EPS); held beyond 6 N m (a saturated motor).
_ASSIST_TORQUES, _ASSIST_SPEEDS = (0.0, 1.0, 6.0), (0.0, 10.0, 30.0)
_ASSIST = tuple(factor * max(0.0, torque - 1.0) for factor in (3.0, 2.0, 1.0)
                for torque in _ASSIST_TORQUES)
_CAR = VehicleParameters()  # the default: its docstring's small car
_CHECKED = {}  # (tire paths, vehicle, relaxation length) -> None or error
# Fields whose value is a name (a joint, a frame): never empty.
NAME_FIELDS = ('steering_joint', 'hand_wheel_joint', 'left_wheel_frame',
               'right_wheel_frame')


@dataclass(frozen=True)
class FeedbackConfig:
    """
    Loop, input and output settings; defaults as shipped in the YAML.

    A value of the wrong type, outside its range, or a max_torque above
    hard_max_torque raises ParameterError (a ValueError) naming the field.
    Each field's accepted range is declared with it (``quantity``).

    Parameters
    ----------
    integration_step : float
        Longest sub-step [s].
    max_substeps : int
        Sub-steps per tick at most: caps a tick's work.
    input_timeout : float
        Silence after which an input is stale [s]: the steering's (and
        the hand wheel's).
    speed_timeout : float
        The same for the speed (wheel/speed, or odometry's) [s].
    motion_timeout : float
        The same for the measured vehicle motion (odometry, twist) [s].
    fade_time : float
        Time for the output to fade fully out or in [s].
    rate_source : str
        'auto', 'topic' or 'angle'.
    rate_filter_time_constant : float
        Low-pass of the angle-derived rate [s].
    max_angle : float
        |road-wheel angle| accepted [rad].
    max_rate : float
        |steer rate| accepted [rad/s].
    max_speed : float
        |speed| accepted (360 km/h) [m/s].
    gain : float
        The feel scale: published torque per N m of the hand-wheel
        torque (of the moment about the steering axis without
        steering_system) [N m per N m].
    max_torque : float
        Run-time clamp of both signs, at most hard_max_torque [N m].
    hard_max_torque : float
        The device rating; start-up only [N m].
    slew_rate : float
        Largest rate of change of the output [N m/s].
    max_step : float
        Largest change in one tick, however long the tick [N m].
    aligning : bool
        The Magic Formula side force and aligning moment join the
        paper's contact-patch moment; False: the paper's moment alone.
    combined_friction : bool
        The side force's share of the friction ellipse shrinks M_f,lim.
    tire_file : str
        .tir file of the steered tire; relative: to the package share.
    file_friction_coefficient : float
        Road mu the tire files stand on: LMUY x road mu / this [-].
    relaxation_length : float
        Lateral relaxation length; 0: the file's (else its R0) [m].
    slip_source : str
        'auto' (odometry while fresh, else model), 'odometry' or
        'model'.
    front_axle_distance : float
        Centre of mass to the front axle [m].
    rear_axle_distance : float
        Centre of mass to the rear axle [m].
    vehicle_mass : float
        Of the single-track vehicle model [kg].
    yaw_inertia : float
        About the vertical axis through the centre of mass [kg m^2].
    rear_tire_file : str
        .tir file of the rear tires; '': the steered tire's file.
    max_yaw_rate : float
        |yaw rate| accepted from odometry [rad/s].
    odometry_x : float
        x of the point whose velocity the odometry and the twist give,
        from the centre of mass forward (-rear_axle_distance for a
        rear-axle base_link, as Autoware's and ros2_control's) [m]; the
        velocity is moved rigidly to the centre of mass, v_y,cm = v_y -
        r x.
    mechanical_trail : float
        The contact patch centre behind the steering axis's ground
        point: 0.2381 m x tan(2 deg caster) (model.AxleGeometry) [m].
    steering_system : bool
        Two front tires, the kingpin geometry and the steering system:
        the torque is the hand-wheel torque; False: one tire's x gain.
    track_width : float
        Between the front contact-patch centres (model.AxleGeometry)
        [m].
    ackermann_percentage : float
        0 parallel steer, 100 true Ackermann [%].
    caster_angle : float
        Steering axis tilt in side view, top rearward positive [rad].
    kingpin_inclination : float
        Steering axis tilt in front view, top inboard positive [rad].
    scrub_radius : float
        Contact-patch centre outboard of the axis's ground point [m].
    wheel_radius : float
        Loaded radius of the front tires [m].
    cg_height : float
        Centre of gravity above the ground (lateral load transfer) [m].
    front_roll_stiffness_share : float
        The front axle's share of the roll stiffness (of the load
        transfer).
    ratio_hand_wheel_angles : tuple of float
        Hand-wheel angles of the steering ratio table (one: constant)
        [rad].
    steering_ratios : tuple of float
        Hand-wheel angle / mean road-wheel angle at those angles.
    steering_efficiency : float
        Backward efficiency of the steering gear.
    assist : bool
        The power-assist map below acts; False: no assist
        (steer-by-wire).
    assist_hand_wheel_torques : tuple of float
        The driver's torques of the assist map, from 0, increasing
        [N m].
    assist_vehicle_speeds : tuple of float
        The speeds of the assist map's rows, increasing [m/s].
    assist_torques : tuple of float
        The assist, one row per speed (row after row) [N m].
    friction_torque : float
        Coulomb friction at the hand wheel (smoothed) [N m].
    friction_smoothing_rate : float
        Hand-wheel rate where the friction reaches tanh(1) of it
        [rad/s].
    steering_damping : float
        Viscous damping at the hand wheel [N m s/rad].
    hand_wheel_angle_limit : float
        Hand-wheel angle of the end stops, either way [rad].
    end_stop_stiffness : float
        Beyond the end stop [N m/rad].
    end_stop_damping : float
        Beyond the end stop [N m s/rad].
    steer_source : str
        'auto' or the pinned source of the steer angle and rate.
    speed_source : str
        'auto' or the pinned source of the rolling speed.
    motion_source : str
        'auto' or the pinned source of the measured vehicle motion.
    steering_joint : str
        Joint of steering/joint_states that is the steering (the one-name
        form of steering_joints).
    steering_joints : tuple of str
        The steering joint, or the left and right steering hinges, whose
        mean angle is the road-wheel angle; after construction the names
        in use (steering_joint's if only that was set).
    steering_joint_angle : str
        What that joint's position is: 'road_wheel' or 'hand_wheel'
        angle.
    max_joints : int
        Most joints a JointState input may list; a longer message is
        refused unread ('too many joints'), so that its size cannot cost
        the loop its rate.
    hand_wheel_joint : str
        Joint of handwheel/joint_states that is the device's wheel.
    max_hand_wheel_angle : float
        |hand-wheel angle| accepted from the device (two turns) [rad].
    max_hand_wheel_rate : float
        |hand-wheel rate| accepted from the device [rad/s].
    joy_axis : int
        Axis of sensor_msgs/Joy (``joy``) that is the hand wheel; -1: off.
    joy_range : float
        Hand-wheel angle at axis value +1 [rad]; negative flips the sign.
    carla_max_steer_angle : float
        The CARLA ego vehicle's front-wheel max steer angle until its
        vehicle_info came (steer 1 = this road-wheel angle) [rad].
    device_rated_torque : float
        The torque that is an effort of 1 (steering/feedback_effort)
        [N m].
    invert : bool
        The effort is negated: for a device whose positive is
        clockwise.
    left_wheel_frame : str
        frame_id of tire/front_left/wrench.
    right_wheel_frame : str
        frame_id of tire/front_right/wrench.

    Attributes
    ----------
    front_tire, rear_tire : model.MagicFormulaTire
        The tires read from tire_file and rear_tire_file.
    vehicle : model.VehicleParameters
        The single-track vehicle of these settings (SI units).
    axle_geometry : model.AxleGeometry
        The steered axle of these settings (lengths [m], angles [rad]).
    steering : model.SteeringSystemParameters
        The steering system of these settings.

    """

    # s, longest sub-step
    integration_step: float = quantity(0.001, 's', 1.0e-6, 0.1)
    # per tick: caps a tick's work
    max_substeps: int = quantity(100, '', 1, 100000)
    # s of silence before an input is stale
    input_timeout: float = quantity(0.1, 's', 0.001, 60.0)
    # s, the speed's and the vehicle motion's own: 10 Hz with margin
    speed_timeout: float = quantity(0.5, 's', 0.001, 60.0)
    motion_timeout: float = quantity(0.5, 's', 0.001, 60.0)
    # s for the output to fade fully out or in
    fade_time: float = quantity(0.2, 's', 0.001, 60.0)
    # 'auto', 'topic' or 'angle'
    rate_source: str = choice('auto', RATE_SOURCES)
    # s, low-pass of the angle-derived rate
    rate_filter_time_constant: float = quantity(0.02, 's', 1.0e-4, 10.0)
    # rad, |road-wheel angle| accepted
    max_angle: float = quantity(1.0, 'rad', 1.0e-3, 2.0 * math.pi)
    # rad/s, |steer rate| accepted
    max_rate: float = quantity(10.0, 'rad/s', 1.0e-3, 1000.0)
    # m/s, |speed| accepted (360 km/h)
    max_speed: float = quantity(100.0, 'm/s', 0.1, 1000.0)
    # the feel scale: published torque per N m of the hand-wheel torque
    # (of the moment about the steering axis without steering_system)
    gain: float = quantity(1.0, 'N m per N m', 0.0, 100.0)
    # N m, run-time clamp of both signs, at most hard_max_torque
    max_torque: float = quantity(5.0, 'N m', 0.0, 1000.0)
    # N m, the device rating; start-up only
    hard_max_torque: float = quantity(10.0, 'N m', 0.001, 1000.0)
    # N m/s, largest rate of change of the output
    slew_rate: float = quantity(200.0, 'N m/s', 0.001, 1.0e6)
    # N m, largest change in one tick, however long the tick
    max_step: float = quantity(1.0, 'N m', 0.001, 1000.0)
    # -- the tire at speed (docs/model.md, "Road feel at every speed") --
    # the Magic Formula side force and aligning moment join the paper's
    # contact-patch moment; False: the paper's moment alone
    aligning: bool = flag(True)
    # the side force's share of the friction ellipse shrinks M_f,lim
    combined_friction: bool = flag(True)
    # .tir file of the steered tire; relative: to the package share
    tire_file: str = text(SHIPPED_TIRE)
    file_friction_coefficient: float = quantity(0.7, '', 0.01, 3.0)
    # m, lateral relaxation length; 0: the file's (else its R0)
    relaxation_length: float = quantity(0.0, 'm', 0.0, 5.0)
    # 'auto' (odometry while fresh, else model), 'odometry' or 'model'
    slip_source: str = choice('auto', SLIP_SOURCES)
    # m, centre of mass to the front axle
    front_axle_distance: float = quantity(_CAR.front_axle_distance, 'm',
                                          0.05, 10.0)
    # m, centre of mass to the rear axle
    rear_axle_distance: float = quantity(_CAR.rear_axle_distance, 'm', 0.05,
                                         10.0)
    # kg, of the single-track vehicle model
    vehicle_mass: float = quantity(_CAR.mass, 'kg', 1.0, 1.0e5)
    # kg m^2, about the vertical axis through the centre of mass
    yaw_inertia: float = quantity(_CAR.yaw_inertia, 'kg m^2', 0.1, 1.0e7)
    # .tir file of the rear tires; '': the steered tire's file
    rear_tire_file: str = text('')
    # rad/s, |yaw rate| accepted from odometry
    max_yaw_rate: float = quantity(10.0, 'rad/s', 0.001, 1000.0)
    # m, x of the point the odometry's and the twist's velocity is given
    # at, from the centre of mass forward (a rear-axle base_link:
    # -rear_axle_distance); the velocity is moved to the centre of mass
    odometry_x: float = quantity(0.0, 'm', -10.0, 10.0)
    # m, the contact patch centre behind the steering axis's ground point:
    # loaded radius 0.2381 m x tan(2 deg caster) (model.AxleGeometry)
    mechanical_trail: float = quantity(0.0083, 'm', -0.1, 0.1)
    # -- the steered axle and the steering system (docs/steering_system.md)
    # two front tires, the kingpin geometry and the steering system: the
    # torque is the hand-wheel torque; False: one tire's moment x gain
    steering_system: bool = flag(True)
    # m, between the front contact-patch centres (model.AxleGeometry)
    track_width: float = quantity(_AXLE.track_width, 'm', 0.1, 5.0)
    # %, 0 parallel steer, 100 true Ackermann
    ackermann_percentage: float = quantity(_AXLE.ackermann_percentage, '%',
                                           -100.0, 200.0)
    # rad, steering axis tilt in side view, top rearward positive
    caster_angle: float = quantity(_AXLE.caster_angle, 'rad', -0.5, 0.5)
    # rad, steering axis tilt in front view, top inboard positive
    kingpin_inclination: float = quantity(_AXLE.kingpin_inclination, 'rad',
                                          -0.75, 0.75)
    # m, contact-patch centre outboard of the axis's ground point
    scrub_radius: float = quantity(_AXLE.scrub_radius, 'm', -0.2, 0.2)
    # m, loaded radius of the front tires
    wheel_radius: float = quantity(_AXLE.wheel_radius, 'm', 0.05, 2.0)
    # m, centre of gravity above the ground (lateral load transfer)
    cg_height: float = quantity(_AXLE.cg_height, 'm', 0.01, 5.0)
    # front axle's share of the roll stiffness (of the load transfer)
    front_roll_stiffness_share: float = quantity(
        _AXLE.front_roll_stiffness_share, '', 0.0, 1.0)
    # rad, hand-wheel angles of the steering ratio table (one: constant)
    ratio_hand_wheel_angles: tuple = numbers((0.0,), 'rad', -50.0, 50.0)
    # hand-wheel angle / mean road-wheel angle at those angles
    steering_ratios: tuple = numbers((_GEAR.steering_ratio,), '', 1.0,
                                     100.0)
    # backward efficiency of the steering gear
    steering_efficiency: float = quantity(_GEAR.efficiency, '', 0.01, 1.0)
    # the power-assist map below acts; False: no assist (steer-by-wire)
    assist: bool = flag(True)
    # N m, the driver's torques of the assist map, from 0, increasing
    assist_hand_wheel_torques: tuple = numbers(_ASSIST_TORQUES, 'N m', 0.0,
                                               1000.0)
    # m/s, the speeds of the assist map's rows, increasing
    assist_vehicle_speeds: tuple = numbers(_ASSIST_SPEEDS, 'm/s', 0.0,
                                           1000.0)
    # N m, the assist, one row per speed (row after row)
    assist_torques: tuple = numbers(_ASSIST, 'N m', 0.0, 1.0e4)
    # N m, Coulomb friction at the hand wheel (smoothed)
    friction_torque: float = quantity(_GEAR.friction_torque, 'N m', 0.0,
                                      100.0)
    # rad/s, hand-wheel rate where the friction reaches tanh(1) of it
    friction_smoothing_rate: float = quantity(_GEAR.friction_smoothing_rate,
                                              'rad/s', 1.0e-4, 10.0)
    # N m s/rad, viscous damping at the hand wheel
    steering_damping: float = quantity(_GEAR.damping, 'N m s/rad', 0.0,
                                       100.0)
    # rad, hand-wheel angle of the end stops, either way
    hand_wheel_angle_limit: float = quantity(_GEAR.hand_wheel_angle_limit,
                                             'rad', 0.1, 100.0)
    # N m/rad, beyond the end stop
    end_stop_stiffness: float = quantity(_GEAR.end_stop_stiffness,
                                         'N m/rad', 0.0, 1.0e5)
    # N m s/rad, beyond the end stop
    end_stop_damping: float = quantity(_GEAR.end_stop_damping, 'N m s/rad',
                                       0.0, 1.0e4)
    # -- where the inputs come from (sources.py) --
    # 'auto' or the pinned source of the steer angle and rate
    steer_source: str = choice('auto', STEER_SOURCES)
    # 'auto' or the pinned source of the rolling speed
    speed_source: str = choice('auto', SPEED_SOURCES)
    # 'auto' or the pinned source of the measured vehicle motion
    motion_source: str = choice('auto', MOTION_SOURCES)
    # joint of steering/joint_states that is the steering
    steering_joint: str = text(STEERING_JOINT)
    # that joint, or the left and right hinges (their mean angle)
    steering_joints: tuple = names((STEERING_JOINT,))
    # what that joint's position is: 'road_wheel' or 'hand_wheel' angle
    steering_joint_angle: str = choice('road_wheel', JOINT_ANGLES)
    # most joints of a JointState input; more: refused unread
    max_joints: int = quantity(256, '', 1, 100000)
    # joint of handwheel/joint_states that is the device's wheel
    hand_wheel_joint: str = text('hand_wheel')
    # rad, |hand-wheel angle| accepted from the device (two turns)
    max_hand_wheel_angle: float = quantity(4.0 * math.pi, 'rad', 0.01, 1000.0)
    # rad/s, |hand-wheel rate| accepted from the device
    max_hand_wheel_rate: float = quantity(60.0, 'rad/s', 0.01, 1.0e4)
    joy_axis: int = quantity(-1, '', -1, 1000)
    joy_range: float = quantity(2.5 * math.pi, 'rad', -100.0, 100.0)
    # -- the teleoperation link (link.py, docs/teleoperation.md) --
    # s, a new speed is ramped in over this time; 0: taken at once
    link_blend_time: float = quantity(0.0, 's', 0.0, 10.0)
    # s, a mean or max link delay above this is a WARN in /diagnostics
    link_delay_warn: float = quantity(0.2, 's', 0.001, 60.0)
    # rad, CARLA's front-wheel max steer angle until vehicle_info (70 deg,
    # carla.WheelPhysicsControl's default)
    carla_max_steer_angle: float = quantity(math.radians(70.0), 'rad',
                                            0.01, 1.57)
    # -- the device --
    # N m, the torque that is an effort of 1 (steering/feedback_effort)
    device_rated_torque: float = quantity(10.0, 'N m', 0.001, 1000.0)
    # the effort is negated: for a device whose positive is clockwise
    invert: bool = flag(False)
    # frame_id of tire/front_left/wrench and tire/front_right/wrench
    left_wheel_frame: str = text('front_left_wheel')
    right_wheel_frame: str = text('front_right_wheel')
    # Read and checked in __post_init__: the tires and the vehicle.
    front_tire: object = field(init=False, repr=False, compare=False)
    rear_tire: object = field(init=False, repr=False, compare=False)
    vehicle: VehicleParameters = field(init=False, repr=False, compare=False)
    # Built in __post_init__ (static_front_axle_load: the stage sets it
    # from the tire's vertical load).
    axle_geometry: AxleGeometry = field(init=False, repr=False, compare=False)
    steering: SteeringSystemParameters = field(init=False, repr=False,
                                               compare=False)

    def __post_init__(self):
        check_fields(self)
        for name in NAME_FIELDS:
            if not getattr(self, name).strip():
                raise ParameterError(name, getattr(self, name), f'{{field}} '
                                     'must be a name, got '
                                     f'{literal(getattr(self, name))}')
        object.__setattr__(self, 'steering_joints', _steering_joints(self))
        if self.max_torque > self.hard_max_torque:
            raise ParameterError(
                'max_torque', self.max_torque,
                f'{{field}} = {literal(self.max_torque)} exceeds the hard '
                f'limit {{other}} = {literal(self.hard_max_torque)}',
                'hard_max_torque')
        front = _tire(self, 'tire_file', self.tire_file)
        rear = (_tire(self, 'rear_tire_file', self.rear_tire_file)
                if self.rear_tire_file else front)
        vehicle = VehicleParameters(
            mass=self.vehicle_mass, yaw_inertia=self.yaw_inertia,
            front_axle_distance=self.front_axle_distance,
            rear_axle_distance=self.rear_axle_distance,
            front_relaxation_length=self.relaxation_length or None,
            mirrored_pairs=True,  # a tire and its mirror; the axle's loads
            cg_height=self.cg_height, track_width=self.track_width,
            front_roll_stiffness_share=self.front_roll_stiffness_share)
        _check_vehicle(self, front, rear, vehicle)
        object.__setattr__(self, 'front_tire', front)
        object.__setattr__(self, 'rear_tire', rear)
        object.__setattr__(self, 'vehicle', vehicle)
        for name in ('ratio_hand_wheel_angles', 'steering_ratios',
                     'assist_hand_wheel_torques', 'assist_vehicle_speeds',
                     'assist_torques'):
            object.__setattr__(self, name,
                               tuple(float(x) for x in getattr(self, name)))
        object.__setattr__(self, 'axle_geometry', _axle_geometry(self))
        object.__setattr__(self, 'steering', _steering(self))


def _steering_joints(config):
    """Return the steering joints in use; steering_joint is the one-name form."""
    default = STEERING_JOINT
    joints = tuple(config.steering_joints)
    if joints == (default,) and config.steering_joint != default:
        joints = (config.steering_joint,)
    elif config.steering_joint not in (default, joints[0]) or (
            config.steering_joint != default and len(joints) > 1):
        raise ParameterError(
            'steering_joints', joints, f'{{field}} = {literal(joints)} '
            'disagrees with {other}: set one of them', 'steering_joint')
    if len(joints) > 2 or len(set(joints)) != len(joints):
        raise ParameterError('steering_joints', joints, '{field} must be one '
                             'joint or two distinct hinges, got '
                             f'{literal(joints)}')
    if len(joints) == 2 and config.steering_joint_angle != 'road_wheel':
        raise ParameterError(
            'steering_joints', joints, 'two steering hinges are road wheels: '
            '{other} must be road_wheel', 'steering_joint_angle')
    return joints


def _refused(name, value, error):
    """Return a ParameterError naming a field, with a model's reason."""
    return ParameterError(name, value, f'{{field}} = {literal(value)} is '
                          f'refused: {escape(str(error))}')


def _axle_geometry(config):
    """Return the steered axle of config, at the vehicle's weight split."""
    wheelbase = config.front_axle_distance + config.rear_axle_distance
    try:
        return AxleGeometry(
            wheelbase=wheelbase, track_width=config.track_width,
            ackermann_percentage=config.ackermann_percentage,
            caster_angle=config.caster_angle,
            kingpin_inclination=config.kingpin_inclination,
            scrub_radius=config.scrub_radius,
            wheel_radius=config.wheel_radius,
            mechanical_trail=config.mechanical_trail,
            cg_height=config.cg_height,
            front_weight_fraction=config.rear_axle_distance / wheelbase,
            front_roll_stiffness_share=config.front_roll_stiffness_share)
    except ValueError as error:  # scrub or trail longer than the radius
        name = str(error).split(' ', 1)[0]
        name = name if name in ('scrub_radius', 'mechanical_trail') else (
            'wheel_radius')
        raise _refused(name, getattr(config, name), error) from None


def _ratio(config):
    """Return the ratio: a number, or the table's (angle, ratio) pairs."""
    angles, ratios = config.ratio_hand_wheel_angles, config.steering_ratios
    if len(angles) != len(ratios):
        raise ParameterError(
            'steering_ratios', ratios, f'{{field}} holds {len(ratios)} '
            f'ratios for {len(angles)} angles in {{other}}: one each',
            'ratio_hand_wheel_angles')
    return ratios[0] if len(ratios) == 1 else tuple(zip(angles, ratios))


def _assist_map(config) -> Optional[AssistMap]:
    if not config.assist:
        return None
    torques = config.assist_hand_wheel_torques
    speeds = config.assist_vehicle_speeds
    values = config.assist_torques
    if len(values) != len(torques) * len(speeds):
        raise ParameterError(
            'assist_torques', values, f'{{field}} holds {len(values)} '
            f'torques: one per speed and driver torque, {len(speeds)} x '
            f'{len(torques)} = {len(speeds) * len(torques)}, row after row')
    rows = tuple(values[i:i + len(torques)]
                 for i in range(0, len(values), len(torques)))
    try:
        return AssistMap(torques, speeds, rows)
    except ValueError as error:
        name = {'hand_wheel_torques': 'assist_hand_wheel_torques',
                'vehicle_speeds': 'assist_vehicle_speeds'}.get(
            str(error).split(' ', 1)[0], 'assist_torques')
        raise _refused(name, getattr(config, name), error) from None


def _steering(config):
    """Return the SteeringSystemParameters of config, checked as a whole."""
    ratio = _ratio(config)
    assist_map = _assist_map(config)
    try:
        return SteeringSystemParameters(
            steering_ratio=ratio, efficiency=config.steering_efficiency,
            assist_map=assist_map, friction_torque=config.friction_torque,
            friction_smoothing_rate=config.friction_smoothing_rate,
            damping=config.steering_damping,
            hand_wheel_angle_limit=config.hand_wheel_angle_limit,
            end_stop_stiffness=config.end_stop_stiffness,
            end_stop_damping=config.end_stop_damping)
    except ValueError as error:  # the ratio table
        name = ('steering_ratios' if len(config.steering_ratios) == 1
                else 'ratio_hand_wheel_angles'
                if 'increasing' in str(error) else 'steering_ratios')
        raise _refused(name, getattr(config, name), error) from None


def _tire(config, name, path):
    """Return the tire of a file setting; ParameterError naming it."""
    try:
        return load_tire(path)
    except ValueError as error:
        raise ParameterError(
            name, path, f'{{field}} = {literal(path)} is not a usable tire: '
            f'{escape(str(error))}') from None


def _check_vehicle(config, front, rear, vehicle):
    """Refuse tires the single-track model cannot use (naming the file)."""
    key = (config.tire_file, config.rear_tire_file, vehicle)
    if key not in _CHECKED:
        try:
            VehicleModel(front, rear, vehicle)
            _CHECKED[key] = None
        except ValueError as error:
            which = ('rear_tire_file' if str(error).startswith('rear')
                     and config.rear_tire_file else 'tire_file')
            _CHECKED[key] = (which, str(error))
    problem = _CHECKED[key]
    if problem is not None:
        which, reason = problem
        path = getattr(config, which)
        raise ParameterError(which, path, f'{{field}} = {literal(path)} is '
                             f'not a usable tire for the vehicle model: '
                             f'{escape(reason)}')
