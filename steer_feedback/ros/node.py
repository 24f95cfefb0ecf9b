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
The steer_feedback node: a thin rclpy shell around FeedbackLoop.

Subscribes  steering/angle, steering/rate, wheel/speed (std_msgs/Float64),
            steering/joint_states and handwheel/joint_states
            (sensor_msgs/JointState), joy (sensor_msgs/Joy), vehicle/odometry (nav_msgs/Odometry)
            and vehicle/twist (geometry_msgs/TwistStamped); each optional
            as the loop's sources allow (FeedbackLoop.sources).
Publishes   steering/feedback_torque, steering/feedback_effort and
            steering/effort_command (std_msgs/Float64MultiArray) once per
            tick, and while someone listens steering/contact_patch_moment,
            steering/road_wheel_moment and steering/lateral_force
            (std_msgs/Float64) and tire/front_left/wrench,
            tire/front_right/wrench (geometry_msgs/WrenchStamped);
            /diagnostics at 1 Hz.
Services    ~/reset (std_srvs/Trigger), ~/enable (std_srvs/SetBool).
Parameters  declared from steer_feedback.parameters, with descriptors.

The ticks take the inputs through ros/intake.py (the flood guard), the
statuses are built in ros/diagnostics.py, the ticks are counted by
ros/loop_statistics.py, and ros/main.py runs the node (executor, signals).
"""

import math
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import FloatingPointRange, IntegerRange
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState, Joy
from std_msgs.msg import Float64, Float64MultiArray
from std_srvs.srv import SetBool, Trigger

from steer_feedback.feedback import FeedbackLoop
from steer_feedback.feedback.front_axle import limit_by_load
from steer_feedback.feedback.link import LinkDelay
from steer_feedback.messages import joint_count, message_handlers
from steer_feedback.messages import TOO_MANY_JOINTS
from steer_feedback.parameters import NodeSettings, PARAMETERS, settings_from
from steer_feedback.ros import diagnostics
from steer_feedback.ros.adapters import adapter_inputs, LATCHED_QOS
from steer_feedback.ros.diagnostics import INPUT_TOPICS, InputCount
from steer_feedback.ros.intake import Intake, IntakeNode
from steer_feedback.ros.joy import warn_once
from steer_feedback.ros.link import link_statuses, stamped_inputs
from steer_feedback.ros.loop_statistics import LoopStatistics
from steer_feedback.ros.parameter_thread import ParameterThread
from steer_feedback.ros.parameter_thread import SettingsBuffer
from steer_feedback.topics import ANGLE_TOPIC, EFFORT_COMMAND_TOPIC
from steer_feedback.topics import EFFORT_TOPIC
from steer_feedback.topics import HAND_WHEEL_TOPIC, JOY_TOPIC
from steer_feedback.topics import LATERAL_FORCE_TOPIC
from steer_feedback.topics import LEFT_WRENCH_TOPIC, MOMENT_TOPIC
from steer_feedback.topics import ODOMETRY_TOPIC, RATE_TOPIC
from steer_feedback.topics import RIGHT_WRENCH_TOPIC
from steer_feedback.topics import ROAD_WHEEL_MOMENT_TOPIC, SPEED_TOPIC
from steer_feedback.topics import STEERING_JOINT_TOPIC, TORQUE_TOPIC
from steer_feedback.topics import TWIST_TOPIC

# The message inputs' classes (steer_feedback.messages.MESSAGE_TYPES).
MESSAGE_CLASSES = {STEERING_JOINT_TOPIC: JointState,
                   HAND_WHEEL_TOPIC: JointState, ODOMETRY_TOPIC: Odometry,
                   TWIST_TOPIC: TwistStamped, JOY_TOPIC: Joy}

# Messages held per input between two ticks (DDS keep last), and the most a
# tick takes of each: input.queue_depth's default.
INPUT_DEPTH = NodeSettings().queue_depth
# Period of the steady-clock watchdog [s]: while the loop is stalled, the
# faded torque goes out at this rate.
WATCHDOG_PERIOD = 0.01
# Shortest steady time [s] between two warnings of one input's rejections.
REJECTION_WARNING_PERIOD = 1.0

__all__ = ['EFFORT_TOPIC', 'INPUT_TOPICS', 'MOMENT_TOPIC',
           'SteerFeedbackNode', 'TORQUE_TOPIC']


def _descriptor(name, spec):
    text = spec.text + (f' [{spec.unit}]' if spec.unit else '')
    descriptor = ParameterDescriptor(name=name, description=text,
                                     read_only=spec.read_only)
    kind = spec.ros_type
    if kind == 'bool':
        descriptor.type = ParameterType.PARAMETER_BOOL
    elif kind == 'double_array':
        # each element in the range (rcl checks ranges of scalars only;
        # the table checks the elements and the table as a whole)
        descriptor.type = ParameterType.PARAMETER_DOUBLE_ARRAY
        descriptor.additional_constraints = spec.constraints
    elif kind == 'string_array':
        descriptor.type = ParameterType.PARAMETER_STRING_ARRAY
        descriptor.additional_constraints = spec.constraints
    elif kind == 'string':
        descriptor.type = ParameterType.PARAMETER_STRING
        descriptor.additional_constraints = spec.constraints
    elif kind == 'integer':
        descriptor.type = ParameterType.PARAMETER_INTEGER
        descriptor.integer_range = [IntegerRange(
            from_value=int(spec.low), to_value=int(spec.high), step=1)]
    else:
        descriptor.type = ParameterType.PARAMETER_DOUBLE
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=float(spec.low), to_value=float(spec.high),
            step=0.0)]
    return descriptor


def _declared_value(name, spec):
    """Return what declares the parameter: a Parameter of its ROS type."""
    if spec.ros_type == 'double_array':
        # rclpy types a value by its Python type (an empty list would be a
        # byte array): the type is given, and the elements are floats.
        return Parameter(name, Parameter.Type.DOUBLE_ARRAY,
                         [float(v) for v in spec.default]).value
    if spec.ros_type == 'string_array':
        return list(spec.default)
    return spec.default


def _plain(value):
    """Return a parameter's value as the table takes it (arrays: tuples)."""
    if value.__class__ in (list, tuple) or hasattr(value, 'typecode'):
        return tuple(value)
    return value


class SteerFeedbackNode(IntakeNode):
    """Contact-patch friction steering feedback, served at loop.rate_hz."""

    def __init__(self, **kwargs):
        super().__init__('steer_feedback', **kwargs)
        for name, spec in PARAMETERS.items():
            self.declare_parameter(name, _declared_value(name, spec),
                                   _descriptor(name, spec))
        tire, config, self._rate_hz = settings_from(self._values())
        self.loop = FeedbackLoop(tire, config)
        # The parameter services on a thread of their own: a call never
        # holds a tick (ros/parameter_thread.py); an accepted set reaches
        # the ticks through the buffer, taken without waiting.
        self._settings = SettingsBuffer()
        self._validated = None  # (values, settings) of the last validation
        self.parameter_thread = ParameterThread(self)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._prepare_parameters)

        self._subscribe_inputs()
        self._torque_pub = self.create_publisher(Float64, TORQUE_TOPIC, 10)
        self._effort_pub = self.create_publisher(Float64, EFFORT_TOPIC, 10)
        self._wrench_pubs = (
            self.create_publisher(WrenchStamped, LEFT_WRENCH_TOPIC, 10),
            self.create_publisher(WrenchStamped, RIGHT_WRENCH_TOPIC, 10))
        self._wrench_msgs = (WrenchStamped(), WrenchStamped())
        self._effort_msg = Float64()
        # [torque] for a ros2_control JointGroupEffortController (its
        # ~/commands): one joint, the steering motor
        self._command_pub = self.create_publisher(
            Float64MultiArray, EFFORT_COMMAND_TOPIC, 10)
        self._command_msg = Float64MultiArray(data=[0.0])
        self._moment_pub = self.create_publisher(Float64, MOMENT_TOPIC, 10)
        self._road_wheel_pub = self.create_publisher(
            Float64, ROAD_WHEEL_MOMENT_TOPIC, 10)
        self._lateral_force_pub = self.create_publisher(
            Float64, LATERAL_FORCE_TOPIC, 10)
        self._diag_pub = self.create_publisher(
            DiagnosticArray, '/diagnostics', 10)
        self._torque_msg, self._moment_msg = Float64(), Float64()
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/enable', self._on_enable)

        self.stats = LoopStatistics()
        self._source = None
        # Wall time runs the loop on the steady clock: a system clock step
        # (NTP) must not reset the tire.  Simulated time is the node's clock.
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._sim_time = self.get_parameter('use_sim_time').value
        self._time_base = 0
        self._clock_ns = self._tick_ns = 0  # the latest clock reading [ns]
        self._tick_time = None  # the loop time of the latest tick
        # Steady times (time.perf_counter) of the latest tick and input.
        self._last_tick = self._last_input = time.perf_counter()
        self._stalled_since = None  # when the watchdog began to fade
        self._stall_faded = None  # its latest fade
        self._stall_fading = False  # it had a torque to fade
        # The steady seconds of no tick and no input after which the
        # watchdog fades: None for input.timeout, the node's own rule; a
        # test that steps /clock itself sets math.inf.
        self.stall_timeout = None
        self._timer = self.create_timer(1.0 / self._rate_hz, self._on_tick)
        # Diagnostics on the steady clock: they report even when a
        # simulated /clock stops.
        self._diag_timer = self.create_timer(
            1.0, self._publish_diagnostics, clock=self._steady)
        # On simulated time the ticks stop with /clock; a person's hands
        # are on wall time.  The watchdog, on the steady clock, fades the
        # torque out when neither a tick nor an input has come for
        # input.timeout (see _on_watchdog).
        self._watchdog = self.create_timer(
            WATCHDOG_PERIOD, self._on_watchdog, clock=self._steady)
        patch = self.loop.model.patch
        self.get_logger().info(
            f'contact patch a = {patch.half_length:.4f} m, '
            f'b = {patch.half_width:.4f} m, '
            f'M_f,lim = {self.loop.model.moment_limit:.2f} N m; '
            f'loop {self._rate_hz:g} Hz, step {config.integration_step:g} s')
        self.parameter_thread.start()

    def destroy_node(self):
        """Stop the parameter thread, then destroy the node."""
        self.parameter_thread.stop()
        return super().destroy_node()

    def _subscribe_inputs(self):
        """Subscribe to the inputs, which the ticks take (ros/intake.py)."""
        # Best effort subscriptions match reliable and best-effort
        # publishers alike.  No executor dispatches the inputs: each tick
        # takes at most input.queue_depth messages of each (keep last as
        # many), so a flood costs a tick a bounded amount of work.
        self.queue_depth = self.get_parameter('input.queue_depth').value
        qos_in = QoSProfile(depth=self.queue_depth,
                            history=HistoryPolicy.KEEP_LAST,
                            reliability=ReliabilityPolicy.BEST_EFFORT)
        loop = self.loop
        inputs = (  # topic, message type, its numbers to the loop
            (ANGLE_TOPIC, Float64, lambda msg, now: loop.on_angle(
                msg.data, now)),
            (RATE_TOPIC, Float64, lambda msg, now: loop.on_rate(
                msg.data, now)),
            (SPEED_TOPIC, Float64, lambda msg, now: loop.on_speed(
                msg.data, now)),
        ) + tuple((topic, MESSAGE_CLASSES[topic], handler)
                  for topic, handler in message_handlers(loop).items())
        inputs = tuple(  # the joy driver's defaults: warned of (ros/joy.py)
            (t, k, warn_once(h, loop, self.get_logger()) if t == JOY_TOPIC
             else h) for t, k, h in inputs)
        self.link_delay = LinkDelay()  # station: stamps vs clock (ros/link.py)
        inputs = stamped_inputs(inputs, self.link_delay, self.get_clock())
        adapters = adapter_inputs(loop, self.get_logger())  # ros/adapters.py
        inputs += tuple(adapter[:3] for adapter in adapters)
        latched = {adapter[0] for adapter in adapters if adapter[3]}
        # What the node took of each input: accepted (taken, or ignored
        # for another source), and rejected by reason, with its own
        # reasons (a JointState without the joint) and the loop's.
        self.input_counts = {topic: InputCount() for topic, _, _ in inputs}
        # A message an executor dispatches after all is timed on arrival.
        self.intake = Intake(self, qos_in, self._now)
        for topic, kind, handler in inputs:
            raw = kind is JointState  # judged by its size before it is read
            if raw:
                handler = self._joint_guard(handler)
            take = self._input_handler(topic, handler, kind is Float64)
            if topic in latched:  # published once: the executor's
                self.create_subscription(
                    kind, topic, lambda msg, take=take: take(
                        msg, self._now()), LATCHED_QOS)
            else:
                self.intake.add(kind, topic, take, raw=raw)

    def _joint_guard(self, handler):
        """Refuse a serialised JointState over input.max_joints unread."""
        loop = self.loop

        def take(data, now):
            # Deserialising costs ~0.2 us a joint: 2 ms for 10000 joints.
            # The count is read from the bytes in O(1) first, and after a
            # refusal the tick takes no more of the input (Intake.drain).
            count = joint_count(data)
            if count is not None and count > loop.config.max_joints:
                return TOO_MANY_JOINTS
            return handler(deserialize_message(data, JointState), now)
        return take

    @property
    def services(self):
        """Return the services this node's executor serves: not parameters."""
        services = super().services
        thread = getattr(self, 'parameter_thread', None)
        if thread is None:
            return services
        return (s for s in services if not thread.hides(s))

    @property
    def rate_hz(self):
        """Return the timer rate [Hz] (loop.rate_hz)."""
        return self._rate_hz

    # -- parameters ----------------------------------------------------------
    def _values(self, changes=()):
        values = {name: _plain(self.get_parameter(name).value)
                  for name in PARAMETERS}
        values.update({p.name: _plain(p.value) for p in changes})
        return values

    def _validate_parameters(self, parameters):
        # On the parameter thread: the whole set, tire files read here.
        values = self._values(parameters)
        try:
            settings = settings_from(values)
        except ValueError as error:
            return SetParametersResult(successful=False, reason=str(error))
        self._validated = (values, settings)
        return SetParametersResult(successful=True)

    def _prepare_parameters(self, parameters):
        # On the parameter thread, after the set was accepted: build what
        # the ticks will take, with the costly parts ready (the contact
        # patch's limit by load), and hand it over without waiting.
        values, validated = self._values(), self._validated
        self._validated = None
        settings = (validated[1] if validated is not None
                    and validated[0] == values else settings_from(values))
        limit_by_load(settings[0])
        self._settings.write(
            (settings, self.get_parameter('use_sim_time').value))

    def _take_parameters(self):
        """Apply an accepted set if one is pending (ticks, watchdog)."""
        pending = self._settings.try_take()
        if pending is None:
            return
        (tire, config, rate_hz), sim_time = pending
        if sim_time != self._sim_time:  # another clock: a new time base
            self._sim_time, self._time_base = sim_time, 0
        if tire != self.loop.model.tire:
            self.loop.set_tire(tire)
            patch = self.loop.model.patch
            self.get_logger().info(
                f'tire/road changed: a = {patch.half_length:.4f} m, '
                f'b = {patch.half_width:.4f} m, '
                f'M_f,lim = {self.loop.model.moment_limit:.2f} N m')
        self.loop.set_config(config)
        if rate_hz != self._rate_hz:
            self._rate_hz = rate_hz
            self.destroy_timer(self._timer)
            self._timer = self.create_timer(1.0 / rate_hz, self._on_tick)

    # -- inputs and services ---------------------------------------------
    def _now(self):
        clock = self.get_clock() if self._sim_time else self._steady
        self._clock_ns = nanoseconds = clock.now().nanoseconds
        if not self._time_base and nanoseconds:
            # Seconds from the first time seen: a double keeps nanoseconds
            # there, where epoch seconds (1.7e9) would round to 0.2 us.
            self._time_base = nanoseconds
        return (nanoseconds - self._time_base) * 1e-9

    def _input_handler(self, topic, handler, scalar):
        logger = self.get_logger()
        count = self.input_counts[topic]
        warned = [-math.inf]  # steady time of this input's last warning

        def take(msg, now):
            reason = handler(msg, now)
            if reason is None:
                count.observe(now)
                return
            rejected = count.rejected
            rejected[reason] = rejected.get(reason, 0) + 1
            count.rejected_time, count.reason = now, reason
            # At most one warning a second per input, throttled here:
            # rclpy's throttle_duration_sec still inspects the caller's
            # frame on each call, about 0.5 ms, which a stream of bad
            # messages would pay on every one (bench/joint_flood.py).
            steady = time.monotonic()
            if steady - warned[0] >= REJECTION_WARNING_PERIOD:
                warned[0] = steady
                shown = repr(msg.data) if scalar else 'a message'
                logger.warning(f'rejected {topic} = {shown}: {reason} '
                               '(counted; the last good value is held)')
            # refused unread: the tick takes no more of it (Intake.drain)
            return reason == TOO_MANY_JOINTS
        return take

    def take_inputs(self, now):
        """
        Take the messages DDS holds for the inputs (ros/intake.py).

        Parameters
        ----------
        now : float
            The loop time [s] they are taken at.

        Returns
        -------
        int
            How many were taken, at most input.queue_depth of each input.

        """
        return self.intake.drain(now)

    def _on_reset(self, request, response):
        self.loop.request_reset()
        response.success = True
        response.message = ('twist zeroed at the next step; the torque '
                            'follows at output.slew_rate')
        return response

    def _on_enable(self, request, response):
        self.loop.set_enabled(request.data)
        response.success = True
        response.message = ('fading in' if request.data else 'fading out') \
            + f' over {self.loop.config.fade_time:g} s'
        return response

    # -- the loop ------------------------------------------------------------
    def _on_tick(self):
        self._take_parameters()  # between two ticks, never waiting
        start = self._last_tick = time.perf_counter()
        if self._stalled_since is not None:
            self._stalled_since = None
            if self._stall_fading:
                self.get_logger().info(
                    'ticks again: the torque fades back in',
                    throttle_duration_sec=1.0)
        now = self._tick_time = self._now()
        self._tick_ns = self._clock_ns
        if self.take_inputs(now):
            self._last_input = start
        loop = self.loop
        result = loop.tick(now)
        self._publish_command(result.torque, result.effort)
        # The moment is for people and recorders: a DDS write only when
        # someone listens (the check costs a twentieth of the write).
        if self._moment_pub.get_subscription_count():
            self._moment_msg.data = result.moment
            self._moment_pub.publish(self._moment_msg)
        if self._road_wheel_pub.get_subscription_count():
            self._moment_msg.data = result.road_wheel_moment
            self._road_wheel_pub.publish(self._moment_msg)
        if self._lateral_force_pub.get_subscription_count():
            self._moment_msg.data = result.lateral_force
            self._lateral_force_pub.publish(self._moment_msg)
        if result.left is not None:
            self._publish_wrenches(result)
        stale = result.stale
        self.stats.add(start, time.perf_counter(), 1.0 / self._rate_hz,
                       stale, stale and any(
                           loop.inputs[name].fresh_time is None
                           for name in stale))
        if result.rate_source != self._source:
            self._source = result.rate_source
            self.get_logger().info(f'steer rate source: {self._source}')

    def _publish_wrenches(self, result):
        """Publish each tire's wrench in its wheel's frame, if listened to."""
        config, stamp = self.loop.config, None
        for publisher, msg, tire, frame in zip(
                self._wrench_pubs, self._wrench_msgs,
                (result.left, result.right),
                (config.left_wheel_frame, config.right_wheel_frame)):
            if tire is None or not publisher.get_subscription_count():
                continue
            if stamp is None:  # the tick's time on the node's ROS clock
                stamp = self._tick_stamp()
            msg.header.stamp = stamp
            msg.header.frame_id = frame
            msg.wrench.force.y = tire.side_force
            msg.wrench.force.z = tire.vertical_load
            msg.wrench.torque.z = tire.steering_axis_moment
            publisher.publish(msg)

    def _tick_stamp(self):
        """Return the stamp of the latest tick (builtin_interfaces/Time)."""
        if self._sim_time:  # the /clock time the tick ran at
            seconds, nanoseconds = divmod(self._tick_ns, 10 ** 9)
            return Time(sec=seconds, nanosec=nanoseconds)
        # on wall time the loop runs on the steady clock: the ROS time now
        return self.get_clock().now().to_msg()

    def _on_watchdog(self):
        """Fade out on the steady clock while simulated time is stuck."""
        self._take_parameters()  # also while no tick comes
        if not self._sim_time:
            return  # the timer is on the steady clock itself
        now = time.perf_counter()
        timeout = (self.loop.config.input_timeout if self.stall_timeout is None
                   else self.stall_timeout)
        if now - self._last_tick < WATCHDOG_PERIOD:
            return
        # No tick lately: take what came, to know whether inputs still do.
        if self.take_inputs(self._now()):
            self._last_input = now
        quiet = now - max(self._last_tick, self._last_input)
        if quiet < timeout:
            return
        if self._stalled_since is None:
            self._stalled_since = self._stall_faded = now - quiet + timeout
            self._stall_fading = False
        # Only a torque to fade is published: a node that has commanded
        # nothing (waiting for its first /clock) stays silent, as before.
        if self.loop.torque != 0.0:
            if not self._stall_fading:
                self._stall_fading = True
                self.get_logger().warning(
                    f'no tick and no input for {quiet:.3f} s of steady time '
                    '(is /clock running?): fading the torque out on the '
                    'steady clock', throttle_duration_sec=1.0)
            self.fade_out(now - self._stall_faded)
        self._stall_faded = now

    @property
    def stalled_for(self):
        """Return the steady seconds the watchdog has faded for, or None."""
        if self._stalled_since is None or not self._stall_fading:
            return None
        return time.perf_counter() - self._stalled_since

    # -- stopping ------------------------------------------------------------
    def stop_ticking(self):
        """Cancel the timers of the loop: from here the torque is by hand."""
        self._timer.cancel()
        self._watchdog.cancel()

    def _publish_command(self, torque, effort):
        self._torque_msg.data = torque
        self._torque_pub.publish(self._torque_msg)
        self._effort_msg.data = effort
        self._effort_pub.publish(self._effort_msg)
        self._command_msg.data[0] = torque
        self._command_pub.publish(self._command_msg)

    def fade_out(self, dt):
        """Publish the loop's torque faded out over dt [s]; return it."""
        torque = self.loop.fade_out(dt)
        self._publish_command(torque, self.loop.last.effort)
        return torque

    def publish_zero(self):
        """Stop the loop and command zero torque, the wheel's last message."""
        self.stop_ticking()
        self._publish_command(self.loop.shutdown_torque(), 0.0)

    def zero_acknowledged(self, timeout):
        """Wait up to timeout [s] for reliable subscribers to ack the zero."""
        wait = Duration(nanoseconds=int(timeout * 1e9))
        return all(publisher.wait_for_all_acked(wait) for publisher in (
            self._torque_pub, self._effort_pub, self._command_pub))

    # -- diagnostics ---------------------------------------------------------
    def _publish_diagnostics(self):
        rejected = diagnostics.rejected_total(self.input_counts)
        new_rejections = rejected - self.stats.reported_rejections
        self.stats.reported_rejections = rejected
        window = self.stats.take()
        timeout = self.loop.config.input_timeout
        stalled_for = self.stalled_for
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [
            diagnostics.inputs_status(
                self.loop, self.input_counts, window, self._tick_time,
                new_rejections=new_rejections,
                input_quiet=time.perf_counter() - self._last_input,
                timeout=timeout, queue_depth=self.queue_depth),
            diagnostics.sources_status(self.loop, self._tick_time),
            diagnostics.loop_status(
                self.loop, window, self._rate_hz, timeout=timeout,
                sim_time=self._sim_time, stalled_for=stalled_for),
            diagnostics.output_status(self.loop, stalled_for is not None),
            diagnostics.model_status(self.loop),
        ]
        array.status += link_statuses(self.link_delay, self.loop.config)
        self._diag_pub.publish(array)
