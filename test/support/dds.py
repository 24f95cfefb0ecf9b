# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""A test peer over real DDS: publishes the node's inputs, records outputs."""

import contextlib
import json
import math
import signal
import subprocess
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.srv import SetParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64

from support import PARAMS, REPO


def _between_spins(method):
    """Run a Node method while the node's Spinner, if any, is between spins."""
    def paused(self, *args, **kwargs):
        spinner = getattr(self, 'spinner', None)
        with spinner.paused() if spinner else contextlib.nullcontext():
            return method(self, *args, **kwargs)
    paused.__name__ = method.__name__
    return paused


class Peer(Node):
    """
    Publishes angle/rate/speed (and /clock); records the outputs.

    Its entities are created and destroyed between two of its Spinner's
    spins: rclpy does not guard a node's entity lists against a change
    from another thread while an executor waits on them (ros2/rclpy#255,
    #663), and a test thread that adds a publisher or a client to a
    spinning peer can crash the test process.
    """

    create_publisher = _between_spins(Node.create_publisher)
    create_subscription = _between_spins(Node.create_subscription)
    create_client = _between_spins(Node.create_client)
    destroy_publisher = _between_spins(Node.destroy_publisher)
    destroy_subscription = _between_spins(Node.destroy_subscription)
    destroy_client = _between_spins(Node.destroy_client)

    def __init__(self, context, name='test_peer', namespace=''):
        super().__init__(name, namespace=namespace, context=context)
        self.pubs = {
            'angle': self.create_publisher(Float64, 'steering/angle', 10),
            'rate': self.create_publisher(Float64, 'steering/rate', 10),
            'speed': self.create_publisher(Float64, 'wheel/speed', 10),
        }
        self.clock_pub = self.create_publisher(Clock, '/clock', 10)
        self.lock = threading.Lock()
        self.torque, self.moment = [], []
        self.create_subscription(Float64, 'steering/feedback_torque',
                                 self._record(self.torque), 100)
        self.create_subscription(Float64, 'steering/contact_patch_moment',
                                 self._record(self.moment), 100)
        self.diagnostics = []  # (time.monotonic(), DiagnosticArray)
        self.create_subscription(DiagnosticArray, '/diagnostics',
                                 self._record(self.diagnostics, whole=True),
                                 10)

    def _record(self, store, whole=False):
        def callback(msg):
            with self.lock:
                store.append((time.monotonic(), msg if whole else msg.data))
        return callback

    def statuses(self, since=0.0):
        """Return [{status name: DiagnosticStatus}] received since then."""
        with self.lock:
            return [{s.name: s for s in array.status}
                    for stamp, array in self.diagnostics if stamp >= since]

    def set_parameters(self, node='/steer_feedback', timeout=10.0,
                       **values):
        """Set parameters of a node (dots as '__' in the keywords)."""
        client = self.create_client(SetParameters,
                                    f'{node}/set_parameters')
        try:
            assert client.wait_for_service(timeout_sec=timeout)
            future = client.call_async(SetParameters.Request(parameters=[
                Parameter(name.replace('__', '.'), value=value)
                .to_parameter_msg() for name, value in values.items()]))
            self.wait_for(future.done, timeout, 'set_parameters')
            return future.result().results
        finally:
            self.destroy_client(client)

    def send(self, **values):
        for key, value in values.items():
            self.pubs[key].publish(Float64(data=float(value)))

    def send_clock(self, seconds):
        msg = Clock()
        msg.clock.sec = int(seconds // 1)
        msg.clock.nanosec = int(round((seconds % 1) * 1e9))
        if msg.clock.nanosec >= 1_000_000_000:
            msg.clock.sec += 1
            msg.clock.nanosec -= 1_000_000_000
        self.clock_pub.publish(msg)

    def count(self, store):
        with self.lock:
            return len(store)

    def latest(self, store):
        with self.lock:
            return store[-1][1] if store else None

    def values(self, store, since=0.0):
        with self.lock:
            return [value for stamp, value in store if stamp >= since]

    def wait_for(self, predicate, timeout=10.0, what='condition'):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return
            time.sleep(0.002)
        raise AssertionError(f'timed out after {timeout} s waiting for {what}')

    def wait_connected(self, timeout=60.0, ticking=True):
        """Wait until the node under test subscribes (and publishes)."""
        pubs = list(self.pubs.values()) + ([] if ticking
                                           else [self.clock_pub])
        self.wait_for(lambda: all(p.get_subscription_count() > 0
                                  for p in pubs)
                      and (self.count(self.torque) > 0 or not ticking),
                      timeout, 'the node to connect')


class Spinner:
    """
    Spin nodes in a background thread with their own executor.

    paused() holds the thread between two spins (each waits at most
    10 ms), for a change of a spun node's entities from another thread.
    """

    def __init__(self, context, *nodes):
        self.executor = SingleThreadedExecutor(context=context)
        for node in nodes:
            self.executor.add_node(node)
            if isinstance(node, Peer):
                node.spinner = self
        self._stop = threading.Event()
        self._turn = threading.Condition()
        self._pauses, self._spinning = 0, False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set():
            with self._turn:
                while self._pauses and not self._stop.is_set():
                    self._turn.wait(0.05)
                self._spinning = True
            try:
                self.executor.spin_once(timeout_sec=0.01)
            finally:
                with self._turn:
                    self._spinning = False
                    self._turn.notify_all()

    @contextlib.contextmanager
    def paused(self):
        """Hold the spinning thread between two spins while in the block."""
        if threading.current_thread() is self._thread:  # from a callback
            yield
            return
        with self._turn:
            self._pauses += 1
            while self._spinning:
                self._turn.wait()
        try:
            yield
        finally:
            with self._turn:
                self._pauses -= 1
                self._turn.notify_all()

    def stop(self):
        self._stop.set()
        with self._turn:
            self._turn.notify_all()
        self._thread.join(timeout=5)
        self.executor.shutdown()


class SimClock:
    """
    Drive an in-process node on simulated time, one tick per /clock step.

    The node must run with use_sim_time in this process (its FeedbackLoop
    is read to know when inputs were taken and how many ticks ran).  Every
    wait is for a condition, never for a time, so a slow or loaded machine
    only makes a step take longer: the node integrates exactly the stepped
    time, and each step's torque is the one tick's output over DDS.
    """

    def __init__(self, peer, node, timeout=10.0):
        self.peer, self.node, self.timeout = peer, node, timeout
        self.now = None
        # The node's steady-clock watchdog fades the torque when no /clock
        # step comes for input.timeout of wall time; test_clock_stall tests
        # it, with a node of its own.  Here the steps are the test's, and a
        # loaded machine can pause this process between two of them for
        # longer than that: the watchdog's fade is turned off (it still
        # takes parameters between ticks), so that every torque is the
        # stepped tick's.
        node.stall_timeout = math.inf

    def _handled(self, key):
        state = self.node.loop.inputs[key]
        return state.accepted + sum(state.rejected.values())

    def send(self, **inputs):
        """Publish inputs; return once the node has them for its next tick."""
        before = {key: self._handled(key) for key in inputs}
        self.peer.send(**inputs)
        if getattr(self.node, 'take_inputs', None) is not None:
            # A node that takes its inputs at the tick: a message published
            # in this process (one DDS participant) is in the node's reader
            # when publish returns, and the tick takes and times it.
            return
        # A node that takes each message as the executor dispatches it:
        # wait for that, so that it is timed at the present clock.
        self.peer.wait_for(
            lambda: all(self._handled(key) > before[key] for key in inputs),
            self.timeout, f'the node to take {sorted(inputs)}')

    def start(self, seconds=10.0):
        """Give /clock its first value: the node's first tick, dt = 0."""
        peer, node = self.peer, self.node
        peer.wait_for(lambda: all(
            p.get_subscription_count() > 0 for p in peer.pubs.values())
            and node.count_subscribers('steering/feedback_torque') > 0
            and node.count_subscribers('steering/contact_patch_moment') > 0,
            15.0, 'the node and the peer to connect')
        self.now = seconds
        return self._tick(seconds)

    def step(self, dt, **inputs):
        """Send inputs (taken at the present clock), advance dt: one tick."""
        if inputs:
            self.send(**inputs)
        self.now += dt
        return self._tick(self.now)

    def steps(self, count, dt, **inputs):
        """`count` steps of dt with the same inputs; the torques, in order."""
        return [self.step(dt, **inputs) for _ in range(count)]

    def _tick(self, seconds):
        loop, peer = self.node.loop, self.peer
        ticks = loop.ticks
        torques, moments = peer.count(peer.torque), peer.count(peer.moment)
        peer.send_clock(seconds)
        # The tick, then its torque and moment messages.
        peer.wait_for(lambda: loop.ticks > ticks
                      and peer.count(peer.torque) > torques
                      and peer.count(peer.moment) > moments,
                      self.timeout, f'the tick at /clock {seconds:.4f} s')
        assert loop.ticks == ticks + 1, (
            f'/clock {seconds:.4f} s gave {loop.ticks - ticks} ticks')
        nanoseconds = self.node.get_clock().now().nanoseconds
        assert abs(nanoseconds - seconds * 1e9) < 1e3, (
            f'the node is at {nanoseconds * 1e-9:.6f} s, not at the stepped '
            f'{seconds:.6f} s: another /clock publisher in ROS_DOMAIN_ID?')
        return peer.latest(peer.torque)


@contextlib.contextmanager
def stepped_node(context, *overrides):
    """
    Run the node in this process on use_sim_time, stepped by a SimClock.

    Yield (node, peer, clock); overrides are rclpy Parameters on top of
    use_sim_time and the shipped defaults.
    """
    from steer_feedback.ros.node import SteerFeedbackNode
    node = SteerFeedbackNode(context=context, parameter_overrides=[
        Parameter('use_sim_time', value=True), *overrides])
    peer = Peer(context)
    spinner = Spinner(context, node, peer)
    try:
        yield node, peer, SimClock(peer, node)
    finally:
        spinner.stop()
        node.destroy_node()
        peer.destroy_node()


def start_node(*ros_args, params=PARAMS):
    """Run `python -m steer_feedback.node` with the test environment."""
    command = [sys.executable, '-m', 'steer_feedback.node', '--ros-args']
    if params:
        command += ['--params-file', params]
    command += list(ros_args)
    return subprocess.Popen(command, cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)


@contextlib.contextmanager
def node_and_peer(context, *ros_args, params=PARAMS, ticking=True):
    """
    Run the node in its own process and a connected Peer in this one.

    ticking=False: wait for the node's /clock subscription instead of a
    torque message (on simulated time there is none before /clock).
    """
    process = start_node(*ros_args, params=params)
    peer = Peer(context)
    spinner = Spinner(context, peer)
    try:
        peer.wait_connected(ticking=ticking)
        yield process, peer
    finally:
        retire(process, peer)
        spinner.stop()
        peer.destroy_node()


def retire(process, peer=None, timeout=10.0):
    """
    Stop a node process at a test's end: SIGINT (SIGKILL if it hangs).

    A node stopped by a signal it handles tells DDS that it leaves; a
    killed one is dropped only when its lease runs out (Fast DDS: 20 s),
    by a DDS thread of this process, at whatever this process then does.
    Tearing nodes down while DDS drops others is the suspected cause of
    the test process's rare segmentation faults in destroy_node (two in
    five fresh-clone runs, never reproduced alone).  With ``peer`` (still
    spinning), wait up to 5 s for its graph to lose the node, so that
    its leaving is handled before the peer is destroyed.
    """
    if process.poll() is not None:
        return
    before = len(peer.get_node_names_and_namespaces()) if peer else 0
    stop_node(process, timeout=timeout)
    if peer is not None:
        deadline = time.monotonic() + 5.0
        while (time.monotonic() < deadline
               and len(peer.get_node_names_and_namespaces()) >= before):
            time.sleep(0.01)


def stop_node(process, sig=signal.SIGINT, timeout=10.0):
    """Stop a node process; return its exit code and its output."""
    if process.poll() is None:
        process.send_signal(sig)
    try:
        output, _ = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        output, _ = process.communicate()
    return process.returncode, output


_PUBLISHER = """
import json, sys, time
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64
TOPICS = {'angle': 'steering/angle', 'rate': 'steering/rate',
          'speed': 'wheel/speed'}
values, rate_hz, duration = json.loads(sys.argv[1]), float(sys.argv[2]), \\
    float(sys.argv[3])
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = Node('test_publisher')
qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
pubs = [(node.create_publisher(Float64, TOPICS[key], qos),
         Float64(data=float(value))) for key, value in values.items()]
deadline = time.monotonic() + 30.0
while any(p.get_subscription_count() == 0 for p, _ in pubs):
    if time.monotonic() > deadline:
        sys.exit('test_publisher: no subscriber')
    time.sleep(0.01)
start = time.monotonic()
print(json.dumps({'start': start}), flush=True)
sent, end, last, pauses = 0, start + duration, start, []
while time.monotonic() < end:
    if rate_hz > 0.0:
        due = int((time.monotonic() - start) * rate_hz) - sent
        if due <= 0:
            time.sleep(0.0002)
            continue
    for pub, msg in pubs:
        pub.publish(msg)
    sent += 1
    now = time.monotonic()
    if now - last > 0.01:
        pauses.append((last, now))
    last = now
print(json.dumps({'start': start, 'end': time.monotonic(), 'sent': sent,
                  'pauses': pauses}), flush=True)
node.destroy_node()
rclpy.try_shutdown()
"""


class Publisher:
    """
    Another process that publishes fixed input values, reliable, keep last 10.

    rate_hz 0 publishes as fast as the process can (a flood).  start and
    end are time.monotonic() of that process, which is CLOCK_MONOTONIC and
    so comparable with this one's.
    """

    def __init__(self, duration, rate_hz=0.0, **values):
        self.process = subprocess.Popen(
            [sys.executable, '-c', _PUBLISHER, json.dumps(values),
             str(rate_hz), str(duration)], cwd=REPO, stdout=subprocess.PIPE,
            text=True)
        line = self.process.stdout.readline()
        if not line:
            raise AssertionError('the publisher did not start')
        self.start = json.loads(line)['start']
        self.end = self.sent = self.pauses = None

    def wait(self, timeout=60.0):
        """Wait until it has published for its duration; return self."""
        output, _ = self.process.communicate(timeout=timeout)
        report = json.loads(output.strip().splitlines()[-1])
        self.end, self.sent = report['end'], report['sent']
        # (from, to) of each pause over 10 ms between two publishings
        self.pauses = [tuple(pause) for pause in report['pauses']]
        return self

    def kill(self):
        """Kill it at once (SIGKILL), as a crashed publisher."""
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()


def rss_bytes(pid):
    """Resident set size of a process, from /proc."""
    with open(f'/proc/{pid}/status', encoding='utf-8') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) * 1024
    raise AssertionError(f'no VmRSS for process {pid}')
