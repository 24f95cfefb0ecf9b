# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The live replay streamed: published and written as the whole drive.

Without DDS.  LiveReplay plays a bag into stand-ins for rclpy's publishers: a /clock
publisher that answers each clock message that moves with the node's
outputs (every Float64 output, and from the fifth tick on the tires'
wrenches), as the node's tick does.  What it publishes, in order, is held
to the whole drive's schedule (timeline.merged_inputs and clock_times, as
replay live built it before it streamed), and the output bag, written a
window at a time, to the bag outputs.write_output writes of the whole:
message for message, byte for byte, with the same topics and metadata.
The windows are short (0.37 s of bag time) so that a 3 s bag is cut
at many places, and the bag of message inputs has a gap longer than a
window.
"""

from pathlib import Path
import threading
import time
from types import SimpleNamespace

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from steer_feedback.tools.bag_io import FLOAT64, read_inputs, WRENCH
from steer_feedback.tools.bag_io import wrench_cdr
from steer_feedback.tools.live import LiveReplay, NODE_INPUT_DEPTH
from steer_feedback.tools.live_pieces import Schedules
from steer_feedback.tools.outputs import write_output
from steer_feedback.tools.stream_io import DriveSource, OutputWriter
from steer_feedback.tools.streaming import writer_spec
from steer_feedback.tools.timeline import CLOCK_KIND, clock_times
from steer_feedback.tools.timeline import merged_inputs
from steer_feedback.tools.topic_map import ALL_INPUTS, INPUTS, MESSAGE_INPUTS
from steer_feedback.tools.topic_map import OUTPUTS, WRENCH_OUTPUTS
from support.bags import START, write_raw
from test_replay_messages import joint_state, odometry
import yaml

STEP = 10 ** 6  # ns
CUSTOM = {'steer_feedback.replay': 'live', 'steer_feedback.clock_hz': '40'}


def whole_schedule(contents, clock_hz):
    """Return the whole drive's (stamps, kinds, payloads), as before."""
    stamps, kinds, values = merged_inputs(contents)
    clocks = clock_times(int(stamps[0]), int(stamps[-1]), clock_hz)
    stamps = np.concatenate([stamps, clocks])
    kinds = np.concatenate([kinds, np.full(len(clocks), CLOCK_KIND,
                                           np.int8)])
    values = np.concatenate([values, np.zeros(len(clocks))])
    order = np.lexsort((kinds, stamps))
    payloads = []
    for kind, value in zip(kinds[order].tolist(), values[order].tolist()):
        if kind == CLOCK_KIND or kind < len(INPUTS):
            payloads.append(value)
        else:
            payloads.append(contents.messages[ALL_INPUTS[kind]]
                            .raw[int(value)])
    return stamps[order].tolist(), kinds[order].tolist(), payloads


def fake_output(topic, stamp):
    """Return a node's output value at a tick, other for each topic."""
    return (OUTPUTS.index(topic) + 1) * 1e-9 * (stamp - START) + 0.25


class Node:
    """Stand-ins for the publishers; the clock's answers are a tick's."""

    def __init__(self, live):
        self.live, self.published, self.clock, self.ticks = live, [], None, 0
        self.recorders = {t: live._recorder(t) for t in OUTPUTS}
        self.wrenches = {t: live._wrench_recorder(t) for t in WRENCH_OUTPUTS}
        self.outputs = {t: ([], []) for t in OUTPUTS}
        self.typed = {t: ([], []) for t in WRENCH_OUTPUTS}

    def publisher(self, kind):
        node = self

        class Publisher:

            def publish(self, msg):
                node.published.append(
                    (kind, msg.data if hasattr(msg, 'data') else msg))
        return Publisher()

    def clock_publisher(self):
        node = self

        class Clock:

            def publish(self, msg):
                stamp = msg.clock.sec * 10 ** 9 + msg.clock.nanosec
                node.published.append((CLOCK_KIND, stamp))
                if stamp != node.clock:
                    node.clock = stamp
                    node.tick(stamp)
        return Clock()

    def tick(self, stamp):
        self.ticks += 1
        for topic, record in self.recorders.items():
            value = fake_output(topic, stamp)
            record(SimpleNamespace(data=value))
            if stamp >= self.live._start:
                self.outputs[topic][0].append(stamp)
                self.outputs[topic][1].append(value)
        if self.ticks >= 5:
            for side, (topic, record) in enumerate(self.wrenches.items()):
                raw = wrench_cdr(np.array([stamp]), f'wheel{side}',
                                 [1.0 + side], [2.0], [stamp * 1e-12])[0]
                record(raw)
                if stamp >= self.live._start:
                    self.typed[topic][0].append(stamp)
                    self.typed[topic][1].append(raw)


def messages_of(path):
    """Return a bag's messages (topic, stamp, bytes) in order; metadata."""
    reader = Reader(path)
    reader.open()
    try:
        found = [(c.topic, stamp, bytes(data))
                 for c, stamp, data in reader.messages()]
        topics = sorted((c.topic, c.msgtype) for c in reader.connections)
    finally:
        reader.close()
    meta = yaml.safe_load((Path(path) / 'metadata.yaml').read_text())
    return found, topics, meta['rosbag2_bagfile_information']['custom_data']


def play(bag, out, clock_hz, window_s, node_class=None, wait=10.0):
    """Play ``bag`` into the stand-ins, the output streamed to ``out``."""
    source = DriveSource(bag)
    try:
        spec = writer_spec(source.contents, None, storage='mcap',
                           custom=dict(CUSTOM))
        spec['late_typed'] = True
        writer = SizedWriter(out, None, spec)
        live = LiveReplay(source, clock_hz, writer=writer, settle=0.0,
                          tail=0.0, log=lambda text: None, wait=wait)
        live.window_s = window_s
        live._counts = (time.monotonic(), {})  # no /diagnostics to wait on
        node = (node_class or Node)(live)
        schedules = Schedules(source, window_s, clock_hz)
        publishers = {t: node.publisher(k) for k, t in enumerate(ALL_INPUTS)}
        try:
            live._play(schedules, publishers, node.clock_publisher(),
                       SimpleNamespace, _ClockMessage)
        finally:
            schedules.stop()
        received = live.finish({'steer_feedback.inputs_lost': '0'})
        writer.close()
    finally:
        source.close()
    live.sizes = writer.sizes
    return live, node, received


class SizedWriter(OutputWriter):
    """An OutputWriter that notes what each piece holds: inputs, outputs."""

    def __init__(self, *args):
        super().__init__(*args)
        self.sizes = []

    def write(self, piece):
        self.sizes.append((
            sum(len(s) for s, _ in piece.inputs.series.values())
            + sum(len(s) for s, _, _ in piece.inputs.messages.values()),
            sum(len(s) for _, s, _ in piece.outputs)))
        super().write(piece)


class _ClockMessage:

    def __init__(self):
        self.clock = SimpleNamespace(sec=0, nanosec=0)


def message_bag(path):
    """Write JointState at 1 kHz with a 1.5 s gap, Odometry, an angle."""
    stamps = [START + k * STEP for k in range(600)]
    stamps += [START + 2_100 * STEP + k * STEP for k in range(400)]
    joints = [(ns, joint_state(ns, k)) for k, ns in enumerate(stamps)]
    return write_raw(path, {
        '/steering/joint_states': ('sensor_msgs/msg/JointState', joints),
        '/vehicle/odometry': ('nav_msgs/msg/Odometry',
                              [(ns, odometry(ns)) for ns in stamps[::10]]),
        '/steering/angle': (FLOAT64, [(ns, 0.01 * k) for k, ns
                                      in enumerate(stamps[::7])])})


@pytest.mark.parametrize('which', ['short', 'messages'])
def test_streamed_live_replay_publishes_and_writes_as_the_whole(
        which, scenario_bags, tmp_path):
    bag = (scenario_bags['short'] if which == 'short'
           else message_bag(tmp_path / 'in'))
    clock_hz = 40.0
    live, node, received = play(bag, tmp_path / 'streamed', clock_hz,
                                window_s=0.37)
    contents = read_inputs(bag)
    stamps, kinds, payloads = whole_schedule(contents, clock_hz)
    # Published in the whole drive's order: every input and clock once.
    # (The handshake's clock messages come first: the bag's start, after
    # HANDSHAKE_STEPS periods before it.)
    played = node.published[-len(kinds):]
    assert [k for k, _ in played] == kinds
    expected = [stamp if kind == CLOCK_KIND else payload
                for stamp, kind, payload in zip(stamps, kinds, payloads)]
    assert [value for _, value in played] == expected
    assert all(k == CLOCK_KIND and v <= stamps[0]
               for k, v in node.published[:-len(kinds)])
    assert live.sent == {t: sum(k == i for k in kinds)
                         for i, t in enumerate(ALL_INPUTS)}
    # Written as the whole drive at once would be.
    outputs = {t: (np.asarray(s, np.int64), np.asarray(v))
               for t, (s, v) in node.outputs.items()}
    wrenches = [(t, WRENCH, np.asarray(s, np.int64), raw)
                for t, (s, raw) in node.typed.items()]
    whole = write_output(tmp_path / 'whole', contents, outputs,
                         custom=dict(CUSTOM,
                                     **{'steer_feedback.inputs_lost': '0'}),
                         messages=wrenches)
    streamed, topics, custom = messages_of(tmp_path / 'streamed')
    assert (streamed, topics, custom) == messages_of(whole)
    assert received == {t: len(s) for t, (s, _) in node.outputs.items()}
    assert received[OUTPUTS[0]] == len({
        s for s, k in zip(stamps, kinds) if k == CLOCK_KIND})
    assert len(streamed) > 2 * len(kinds) // 3
    # Written a window at a time (cut at a window's start, or at the
    # latest clock up to a period before it): bounded whatever the length.
    span = 0.37 + 1.0 / clock_hz  # s of bag time in a piece at most
    assert len(live.sizes) >= 3.0 / 0.37
    assert max(n for n, _ in live.sizes) <= 3 * (span * 1000 + 1)
    assert max(n for _, n in live.sizes) <= len(OUTPUTS) * (span * 40 + 2)


class LateNode(Node):
    """
    A node whose first tick's outputs are lost: sent before DDS matched.

    Its /diagnostics come every 20 ms meanwhile.
    """

    def __init__(self, live):
        super().__init__(live)
        self.stop = threading.Event()
        self.lost = []

        def report():
            while not self.stop.wait(0.02):
                live._on_diagnostics(diagnostics({}))
        threading.Thread(target=report, daemon=True).start()

    def tick(self, stamp):
        if not self.lost:
            self.lost.append(stamp)
            self.ticks += 1
            return
        super().tick(stamp)


def test_a_tick_lost_at_the_start_is_not_the_only_one(
        scenario_bags, tmp_path):
    """
    Wait for the node's outputs by its state, not a time budget.

    A clock held at the bag's start ticks the node once: were that tick's
    outputs lost, the replay would wait its --wait (here 0.5 s) and fail.
    It starts the clock before the bag and moves it on as the node shows
    life, then ticks it at the start, before any input.
    """
    live, node, received = play(scenario_bags['short'], tmp_path / 'out',
                                40.0, window_s=10.0, node_class=LateNode,
                                wait=0.5)
    node.stop.set()
    start = live._start
    assert node.lost and node.lost[0] < start
    handshake = [v for k, v in node.published if k == CLOCK_KIND][:3]
    assert handshake[0] == node.lost[0] < handshake[1] <= start
    assert node.outputs[OUTPUTS[0]][0][0] == start  # its tick at start
    assert received[OUTPUTS[0]] == 121


def test_clock_intervals_count_the_most_messages_of_an_input(
        scenario_bags):
    """Count 25 inputs an interval at 40 Hz (1 kHz), across windows."""
    source = DriveSource(scenario_bags['short'])
    try:
        for window_s in (0.0137, 10.0):
            schedules = Schedules(source, window_s, 40.0)
            while schedules.get() is not None:
                pass
            schedules.stop()
            assert schedules.crowded == dict.fromkeys(INPUTS, 25)
            assert 25 > NODE_INPUT_DEPTH
    finally:
        source.close()


def test_the_node_keeps_what_the_replay_says_it_keeps():
    from steer_feedback.ros.node import INPUT_DEPTH
    assert NODE_INPUT_DEPTH == INPUT_DEPTH


def diagnostics(counts):
    """Return a DiagnosticArray stand-in with the node's input counts."""
    values = []
    for topic, (accepted, rejected) in counts.items():
        values += [SimpleNamespace(key=f'{topic} accepted',
                                   value=str(accepted)),
                   SimpleNamespace(key=f'{topic} rejected',
                                   value=str(rejected))]
    status = SimpleNamespace(name='steer_feedback: inputs', values=values)
    other = SimpleNamespace(name='steer_feedback: loop', values=[])
    return SimpleNamespace(status=[other, status])


def test_inputs_are_counted_from_the_topics_the_node_reports(
        scenario_bags):
    """
    Count the inputs published, of the topics the node reports.

    The node reports only the inputs it subscribes (not the adapters'
    topics whose messages do not import); the last inputs taken late are
    waited for.
    """
    source = DriveSource(scenario_bags['short'])
    try:
        live = LiveReplay(source, 40.0)
    finally:
        source.close()
    reported = ('steering/angle', 'steering/rate', 'wheel/speed',
                'steering/joint_states', 'joy')
    live._on_diagnostics(diagnostics(dict.fromkeys(reported, (5, 0))))
    before = live._counts
    live.sent = dict.fromkeys(ALL_INPUTS, 0)
    live.sent.update(dict.fromkeys(INPUTS, 100))
    after = time.monotonic()
    # Two reports after the end: the first short of the last inputs.
    time.sleep(0.01)
    live._on_diagnostics(diagnostics(
        {t: (95 if t == 'wheel/speed' else 105, 0) for t in reported}))
    timer = threading.Timer(0.2, live._on_diagnostics, [diagnostics(
        dict.fromkeys(reported, (104, 1)))])
    timer.start()
    live._count_delivered(before, after, timeout=2.0)
    timer.join()
    assert live.shortfall() == dict.fromkeys(ALL_INPUTS, 0)
    assert all(t not in MESSAGE_INPUTS or live.delivered[t] == 0
               for t in ALL_INPUTS)
    # A published topic the node does not report cannot be counted.
    live.delivered = None
    live.sent['vehicle/status/steering_status'] = 10
    live._count_delivered(before, after, timeout=0.5)
    assert live.shortfall() is None
