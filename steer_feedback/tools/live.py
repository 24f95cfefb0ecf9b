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
The live replay: a bag's inputs published into a running node over DDS.

LiveReplay waits for the node (its subscriptions and publishers), then
publishes each input at its recorded time relative to the first, with
/clock every 1/clock_hz s of bag time when clock_hz is given (for a node
with use_sim_time), and records the node's outputs (the Float64 topics,
and the tires' WrenchStamped as their CDR bytes), stamped on the bag's
time base when they arrive.  The JointState, Odometry and TwistStamped
inputs are published as the bag holds them, byte for byte.  It counts, from the node's
/diagnostics, how many of the inputs the node took.  See docs/replay.md.

Streamed, as the offline replay: a thread reads the bag a window of bag
time ahead (stream_io.DriveSource), and at each window's start (and
every WINDOW_S of bag time, as in a long gap without inputs) what has
been published and received before it goes to the writer (a
stream_io.ReceivedPiece): the inputs stamped before the cut and the
outputs stamped before it.  The cut is the first stamp of the window
about to be published, or the latest /clock if earlier: no output
received later can be stamped before it (arrival stamps only grow), so
the pieces do not overlap and the output is the one the whole drive
would write.  Memory holds about two windows, whatever the drive's
length.
"""

import os
import signal
import sys
import threading
import time

import numpy as np
from steer_feedback.parameters import NodeSettings
from steer_feedback.tools.errors import ToolError
from steer_feedback.tools.live_pieces import empty_piece, joined, Schedules
from steer_feedback.tools.live_pieces import split, take
from steer_feedback.tools.stream_io import ReceivedPiece
from steer_feedback.tools.timeline import CLOCK_KIND
from steer_feedback.tools.topic_map import ALL_INPUTS, INPUTS
from steer_feedback.tools.topic_map import MESSAGE_INPUTS, OUTPUTS
from steer_feedback.tools.topic_map import WRENCH_OUTPUTS


# s: how long --lockstep waits for the node's outputs of a tick before it
# counts a miss and goes on (a loaded machine can stall a process for
# tenths of a second), and how long the replay waits for the node's
# /diagnostics (about 1 Hz) to say how many inputs it has taken.
LOCKSTEP_TIMEOUT = 5.0
LOCKSTEP_MISSING = 0.1  # s, the wait after a miss, until it answers again
COUNTS_WAIT = 3.0
PROGRESS_STEP = 250_000_000  # ns of bag time between progress calls
WINDOW_S = 10.0  # s of bag time read (and written) at a time
# With --clock the handshake starts the clock this many clock periods
# before the bag, and moves it one period on while the node is alive (its
# /diagnostics come) but no output of it has reached the replay: a tick
# whose outputs were sent before DDS matched them is then not the only one.
HANDSHAKE_STEPS = 20
# The messages the node keeps of each input between two of its drains
# (input.queue_depth, keep last: its default until the node reports its
# own in /diagnostics): a /clock interval with more of one input, in
# --lockstep, loses the older ones by design.
NODE_INPUT_DEPTH = NodeSettings().queue_depth


class LiveError(ToolError):
    """The live replay could not run (no node, no output): exit status 1."""

    exit_status = 1


class LiveReplay:
    """Publish a bag's inputs (and /clock) into a running node; record it."""

    def __init__(self, source, clock_hz=None, *, writer=None, wait=10.0,
                 tail=0.3, settle=0.5, ros_args=None, log=None,
                 lockstep=False, progress=None):
        self.source = source  # stream_io.DriveSource, opened and checked
        self.contents = source.contents
        self.writer = writer  # takes each ReceivedPiece (write), or None
        self.window_s = WINDOW_S
        # progress(bag time published [s]), every PROGRESS_STEP of it
        self.progress = progress
        self.clock_hz = clock_hz
        self.lockstep = lockstep and clock_hz is not None
        self.lockstep_misses = 0  # clock messages the node did not answer
        self._missed_last = False
        self.wait = wait
        self.tail = tail
        self.settle = settle
        self.ros_args = ros_args or []
        self.log = log or (lambda text: print(text, file=sys.stderr))
        self._lock = threading.Lock()  # the stamps of what arrives
        # received and not yet written: {topic: ([stamps], [values])}, and
        # the tires' wrenches as their CDR bytes
        self.outputs = {topic: ([], []) for topic in OUTPUTS}
        self.wrenches = {topic: ([], []) for topic in WRENCH_OUTPUTS}
        self.received = dict.fromkeys(OUTPUTS, 0)  # written, in the span
        self.late_max = 0.0  # s, worst lateness of a publication
        self.published = 0
        self.heard = 0  # output messages received, before playback too
        self._heard_by = dict.fromkeys(OUTPUTS, 0)  # the same, by topic
        self.last_published = None  # ns, stamp of the last input sent
        self.sent = dict.fromkeys(ALL_INPUTS, 0)
        self.delivered = None  # {topic: messages the node took}, if known
        # {topic: most messages of it between two /clock messages}
        self.crowded = {}
        self.queue_depth = NODE_INPUT_DEPTH  # the node's, once it says it
        self.interrupted = False
        self._counts = None  # (monotonic time, {topic: taken}) from the node
        self._diagnostics = 0  # /diagnostics messages heard
        self._clock = None  # ns, latest /clock published
        self._wall0 = None
        self._start = None
        self._last_stamp = None
        self._pending = empty_piece(self.contents)  # published, unwritten

    def _stamp(self):
        if self.clock_hz is not None:
            return self._clock
        if self._wall0 is None:
            return None
        return self._start + int((time.perf_counter() - self._wall0) * 1e9)

    def _recorder(self, topic):
        stamps, values = self.outputs[topic]
        lock = self._lock

        def callback(msg):
            with lock:  # stamped and kept at once: see take
                self.heard += 1
                self._heard_by[topic] += 1
                stamp = self._stamp()
                if stamp is not None:
                    stamps.append(stamp)
                    values.append(msg.data)
        return callback

    def _wrench_recorder(self, topic):
        # Raw: the CDR bytes go to the output bag as they came.
        stamps, raw = self.wrenches[topic]
        lock = self._lock

        def callback(data):
            with lock:
                stamp = self._stamp()
                if stamp is not None:
                    stamps.append(stamp)
                    raw.append(bytes(data))
        return callback

    def _on_diagnostics(self, msg):
        # The node's 'inputs' status counts the messages it took of each
        # input it subscribes, accepted or rejected (README, Diagnostics).
        # An input it does not subscribe (an adapter whose messages do not
        # import) has no keys: the counts are of the topics it reports.
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            try:
                self.queue_depth = int(values['kept of each input between ticks'])
            except (KeyError, ValueError):
                pass
            counts = {}
            for topic in ALL_INPUTS:
                try:
                    counts[topic] = (int(values[f'{topic} accepted'])
                                     + int(values[f'{topic} rejected']))
                except (KeyError, ValueError):
                    continue
            if counts:
                self._counts = (time.monotonic(), counts)
        self._diagnostics += 1

    def run(self):
        """Play the bag once, writing as it goes; finish() writes the end."""
        os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
        from rclpy.signals import SignalHandlerOptions
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import TwistStamped, WrenchStamped
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import JointState, Joy
        from std_msgs.msg import Float64
        classes = {'sensor_msgs/msg/JointState': JointState,
                   'sensor_msgs/msg/Joy': Joy,
                   'nav_msgs/msg/Odometry': Odometry,
                   'geometry_msgs/msg/TwistStamped': TwistStamped}

        rclpy.init(args=['replay', '--ros-args'] + self.ros_args,
                   signal_handler_options=SignalHandlerOptions.NO)
        previous = signal.signal(signal.SIGINT, self._on_sigint)
        node = None
        spinning = []
        thread = None
        try:
            node = rclpy.create_node('steer_feedback_replay')
            reliable = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST,
                                  reliability=ReliabilityPolicy.RELIABLE)
            present = [t for t in INPUTS if t in self.contents.series]
            publishers = {t: node.create_publisher(Float64, t, 100)
                          for t in present}
            publishers.update({
                t: node.create_publisher(classes[kind], t, 100)
                for t, kind in MESSAGE_INPUTS.items()
                if t in self.contents.messages})
            subscriptions = {t: node.create_subscription(
                Float64, t, self._recorder(t), reliable)
                for t in OUTPUTS}
            for topic in WRENCH_OUTPUTS:  # not awaited: steering_system
                node.create_subscription(
                    WrenchStamped, topic, self._wrench_recorder(topic),
                    reliable, raw=True)
            clock_pub = (node.create_publisher(Clock, '/clock', 10)
                         if self.clock_hz is not None else None)
            node.create_subscription(DiagnosticArray, '/diagnostics',
                                     self._on_diagnostics, 10)
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            spinning.append(True)

            def spin():
                while spinning:
                    executor.spin_once(timeout_sec=0.02)
            thread = threading.Thread(target=spin, daemon=True)
            thread.start()
            self._discover(node, publishers, subscriptions, clock_pub)
            schedules = Schedules(self.source, self.window_s, self.clock_hz)
            try:
                self._play(schedules, publishers, clock_pub, Float64, Clock)
            finally:
                schedules.stop()
        finally:
            spinning.clear()
            if thread is not None:
                thread.join(timeout=2.0)
            if node is not None:
                node.destroy_node()
            rclpy.try_shutdown()
            signal.signal(signal.SIGINT, previous)

    def finish(self, custom=None):
        """
        Write the last piece: what was published and received to the end.

        Parameters
        ----------
        custom : dict, optional
            Metadata (custom data) to set on the output with it.

        Returns
        -------
        dict
            {output topic: messages written}, received from the bag's
            start to its end (or to where it was interrupted).

        """
        until = self.published_until()
        inputs = self._pending
        if until is not None:
            inputs, _ = split(inputs, until, 'right')
        self._pending = empty_piece(self.contents)
        self._write(inputs, int(self._last_stamp), 'right', custom)
        return dict(self.received)

    def _flush(self, cut):
        """Write what is stamped before ``cut`` [ns] (and the latest clock)."""
        if self.clock_hz is not None and self._clock is not None:
            cut = min(cut, self._clock)  # what arrives now is stamped so
        inputs, self._pending = split(self._pending, cut, 'left')
        self._write(inputs, cut, 'left')

    def _write(self, inputs, cut, side, custom=None):
        outputs, wrenches = [], []
        with self._lock:
            taken = [(topic, take(stamps, values, cut, side))
                     for topic, (stamps, values) in self.outputs.items()]
            typed = [(topic, take(stamps, raw, cut, side))
                     for topic, (stamps, raw) in self.wrenches.items()]
        for topic, (stamps, values) in taken:
            keep = stamps >= self._start
            outputs.append((topic, stamps[keep],
                            np.asarray(values, dtype=float)[keep]))
            self.received[topic] += int(np.count_nonzero(keep))
        for topic, (stamps, raw) in typed:
            keep = np.flatnonzero(stamps >= self._start)
            wrenches.append((topic, stamps[keep],
                             [raw[i] for i in keep.tolist()]))
        if self.writer is not None:
            self.writer.write(ReceivedPiece(inputs, outputs, wrenches,
                                            custom))

    def _on_sigint(self, signum, frame):
        self.interrupted = True

    def _discover(self, node, publishers, subscriptions, clock_pub):
        deadline = time.monotonic() + self.wait
        while True:
            missing = [f'a subscriber on {node.resolve_topic_name(t)}'
                       for t, p in publishers.items()
                       if p.get_subscription_count() < 1]
            missing += [f'a publisher of {node.resolve_topic_name(t)}'
                        for t, s in subscriptions.items()
                        if s.get_publisher_count() < 1]
            if clock_pub is not None and clock_pub.get_subscription_count() < 1:
                missing.append('a subscriber on /clock (is the node '
                               'running with -p use_sim_time:=true?)')
            if not missing:
                break
            if self.interrupted:
                raise KeyboardInterrupt
            if time.monotonic() > deadline:
                raise LiveError(
                    f'no steer_feedback node found within {self.wait:g} s: '
                    f'missing {"; ".join(missing)}. Start it first: python '
                    '-m steer_feedback.node --ros-args --params-file '
                    'config/steer_feedback.yaml')
            time.sleep(0.05)
        crowded = [f'{s.get_publisher_count()} publishers of '
                   f'{node.resolve_topic_name(t)}'
                   for t, s in subscriptions.items()
                   if s.get_publisher_count() > 1]
        if crowded:
            raise LiveError(
                f'{"; ".join(crowded)}: the recording would mix two nodes. '
                'Give this replay its own ROS_DOMAIN_ID, or the node a '
                'namespace (and the replay --ros-args -r __ns:=/NS)')
        if clock_pub is None and node.count_subscribers('/clock') > 0:
            self.log('replay: warning: something subscribes to /clock; a '
                     'node with use_sim_time only ticks with --clock')

    def _handshake(self, clock_pub, clock_msg, start):
        """Wait for the node's outputs, then settle; clock held at start."""
        # Handshake, then settle.  A node that is matched but not spinning
        # yet (still starting up) would keep only the last 10 messages of
        # each input: wait until its outputs reach us, which it publishes
        # only from its timer (with --clock, in answer to our clock).  A
        # clock that stands still ticks the node once, and that tick's
        # outputs are lost if the node sent them before DDS matched them
        # with us: so the clock starts HANDSHAKE_STEPS periods before the
        # bag and moves a period on at each /diagnostics of a node that
        # lives but has not reached us, to start (a state: no wall-clock
        # budget while the node shows life), as ros2 bag play's sits at the
        # bag's start.  Then settle, as DDS matching is not symmetric at
        # once, and until the node's diagnostics have said how many inputs
        # it has taken so far (about 1 Hz), to count what it takes of ours.
        # A node without them is replayed all the same.
        clock = start
        if clock_pub is not None:
            period = int(round(1e9 / self.clock_hz))
            clock = start - min(HANDSHAKE_STEPS, start // period) * period
        alive, deadline = self._diagnostics, time.monotonic() + self.wait
        while not all(self._heard_by.values()):  # every output reaches us
            if self.interrupted:
                return
            if self._diagnostics > alive and clock < start:
                alive, clock = self._diagnostics, min(clock + period, start)
                deadline = time.monotonic() + self.wait
            if time.monotonic() > deadline:
                raise LiveError(
                    f'the node publishes no output within {self.wait:g} s'
                    + (' of /clock messages' if clock_pub is not None
                       else '') + ': is it running (and not paused)?')
            self._pace(clock_pub, clock_msg, clock)
        heard = dict(self._heard_by)
        deadline = time.monotonic() + self.wait
        while (clock_pub is not None and clock < start and not
               self.interrupted and time.monotonic() < deadline and any(
                   self._heard_by[t] == heard[t] for t in OUTPUTS)):
            self._pace(clock_pub, clock_msg, start)  # its tick at start
        settle_end = time.monotonic() + self.settle
        while not self.interrupted:
            now = time.monotonic()
            if now >= settle_end and (self._counts is not None
                                      or now >= settle_end + COUNTS_WAIT):
                break
            self._pace(clock_pub, clock_msg, start)

    def _pace(self, clock_pub, clock_msg, clock):
        """Publish the clock (if any) at ``clock`` [ns]; wait a little."""
        if clock_pub is not None:
            self._publish_clock(clock_pub, clock_msg, clock)
            time.sleep(1.0 / self.clock_hz)
        else:
            time.sleep(0.02)

    def _play(self, schedules, publishers, clock_pub, float64, clock_type):
        item = schedules.get()
        start = self._start = schedules.start
        clock_msg = clock_type() if clock_pub is not None else None
        self._handshake(clock_pub, clock_msg, start)
        before = self._counts
        topic_pubs = [publishers.get(t) for t in ALL_INPUTS]
        floats = len(INPUTS)
        sent = [0] * len(ALL_INPUTS)
        msg = float64()
        late_max = 0.0
        perf, sleep = time.perf_counter, time.sleep
        self._wall0 = wall0 = perf()
        progress, mark = self.progress, start + PROGRESS_STEP
        window = cut = int(self.window_s * 1e9)  # ns, between two cuts
        while item is not None and not self.interrupted:
            inputs, stamps, kinds, payloads = item
            for stamp, kind, value in zip(stamps, kinds, payloads):
                due = wall0 + (stamp - start) * 1e-9
                delay = due - perf()
                if delay > 0.0:
                    sleep(delay)
                elif -delay > late_max:
                    late_max = -delay
                if self.interrupted:
                    self._last_stamp = stamp
                    break
                if inputs is not None or stamp >= cut:  # a window on
                    self._flush(stamp)
                    cut = stamp + window
                if inputs is not None:  # the window's first
                    self._pending = joined(self._pending, inputs)
                    inputs = None
                if kind == CLOCK_KIND:
                    heard, moved = self.heard, stamp != self._clock
                    if self.lockstep and moved:
                        # Give the node a moment to take the interval's
                        # inputs: rclpy runs a due timer before queued
                        # messages.
                        sleep(0.001)
                        wall0 += 0.001
                    self._publish_clock(clock_pub, clock_msg, stamp)
                    if self.lockstep and moved:  # the clock moved: a tick
                        wall0 += self._await_tick(heard)
                else:
                    if kind < floats:
                        msg.data = value
                        topic_pubs[kind].publish(msg)
                    else:  # the recorded CDR bytes
                        topic_pubs[kind].publish(value)
                    sent[kind] += 1
                    self.last_published = stamp
                if progress is not None and stamp >= mark:
                    progress((stamp - start) * 1e-9)
                    mark = stamp + PROGRESS_STEP
            else:
                item = schedules.get()
        if not self.interrupted:
            self._last_stamp = schedules.end
        self.crowded = schedules.crowded
        self.late_max = late_max
        self.sent = dict(zip(ALL_INPUTS, sent))
        self.published = sum(sent)
        tail_end = time.monotonic() + self.tail
        while time.monotonic() < tail_end and not self.interrupted:
            time.sleep(0.01)
        self._count_delivered(before, tail_end)

    def _count_delivered(self, before, after, timeout=COUNTS_WAIT):
        """
        Set self.delivered from the node's diagnostics, if it has them.

        From its first diagnostics after ``after`` (monotonic [s]); while
        they count fewer than were sent, from the next ones, until two
        agree (the node may take the last inputs late: a late tick, or a
        drain of its watchdog) or none comes within ``timeout`` [s].
        Unknown (None) when the node does not report a topic published.
        """
        if before is None or self.interrupted:
            return
        sent = [t for t, n in self.sent.items() if n]
        deadline, seen = time.monotonic() + timeout, None
        while time.monotonic() < deadline and not self.interrupted:
            counts = self._counts
            if counts[0] > after and counts is not seen:
                if any(t not in counts[1] or t not in before[1]
                       for t in sent):
                    return
                delivered = {t: counts[1][t] - before[1][t] if t in sent
                             else 0 for t in ALL_INPUTS}
                if (delivered == self.delivered
                        or all(delivered[t] >= self.sent[t] for t in sent)):
                    self.delivered = delivered
                    return
                self.delivered, seen = delivered, counts
                deadline = time.monotonic() + timeout
            time.sleep(0.02)

    def _await_tick(self, heard):
        """
        Wait for every output of the node's tick; return the wait [s].

        Up to LOCKSTEP_TIMEOUT; after a miss, LOCKSTEP_MISSING until the
        node answers again, so that a node that has gone does not hold the
        replay for LOCKSTEP_TIMEOUT per clock message.
        """
        began = time.perf_counter()
        timeout = LOCKSTEP_MISSING if self._missed_last else LOCKSTEP_TIMEOUT
        expected = heard + len(OUTPUTS)  # the node writes each, we listen
        while (self.heard < expected and not self.interrupted
               and time.perf_counter() - began < timeout):
            time.sleep(0.0002)
        self._missed_last = self.heard < expected
        if self._missed_last:
            self.lockstep_misses += 1
        return time.perf_counter() - began

    def _publish_clock(self, clock_pub, clock_msg, stamp):
        self._clock = stamp
        clock_msg.clock.sec, clock_msg.clock.nanosec = divmod(stamp, 10 ** 9)
        clock_pub.publish(clock_msg)

    def shortfall(self):
        """Return {topic: inputs sent that the node did not take}, or None."""
        if self.delivered is None:
            return None
        return {t: max(0, self.sent[t] - self.delivered.get(t, 0))
                for t in ALL_INPUTS}

    def published_until(self):
        """Return the last input stamp to write: None for all, or the last."""
        if not self.interrupted:
            return None
        return self.last_published if self.last_published is not None else -1
