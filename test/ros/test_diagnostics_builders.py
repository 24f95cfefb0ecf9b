# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The status builders of ros/diagnostics.py on a FeedbackLoop, no DDS."""

from diagnostic_msgs.msg import DiagnosticStatus
from steer_feedback.feedback import FeedbackLoop
from steer_feedback.ros.diagnostics import InputCount, inputs_status
from steer_feedback.ros.diagnostics import loop_status, stale_topics
from steer_feedback.ros.loop_statistics import LoopWindow

STEP = 1e-3


def _stale_rate(feed_steer):
    """Return a loop fed for 0.2 s, then with the steer silent for 0.2 s."""
    loop = FeedbackLoop()
    for k in range(400):
        now = k * STEP
        if k < 200:
            feed_steer(loop, now)
        loop.on_speed(5.0, now)
        result = loop.tick(now)
    assert 'rate' in result.stale
    return loop, 399 * STEP


def _window(stale):
    return LoopWindow(ticks=1000, elapsed=1.0, rate=1000.0, worst_gap=0.002,
                      work_max=0.0002, overruns=0, stale_ticks=100,
                      starting_ticks=0, stale=stale)


def test_a_stale_steering_joint_is_named_by_its_topic():
    loop, now = _stale_rate(
        lambda loop, t: loop.on_steering_joint(0.01 * t, 0.01, t))
    assert stale_topics(loop, ('angle', 'rate'), now) == [
        'steering/joint_states']
    status = inputs_status(loop, {}, _window({'rate': 100}), now,
                           new_rejections=0, input_quiet=0.0, timeout=0.1)
    assert status.level == DiagnosticStatus.ERROR
    assert status.message == ('stale in 100 of 1000 ticks '
                              '(steering/joint_states); output faded')


def test_stale_float64_inputs_keep_their_own_topics():
    def feed(loop, t):
        loop.on_angle(0.01 * t, t)
        loop.on_rate(0.01, t)
    loop, now = _stale_rate(feed)
    assert stale_topics(loop, ('rate', 'angle'), now) == [
        'steering/angle', 'steering/rate']
    status = inputs_status(loop, {}, _window({'rate': 100}), now,
                           new_rejections=0, input_quiet=0.0, timeout=0.1)
    assert '(steering/rate)' in status.message
    # before any tick, no source is known: the inputs' own topics
    assert stale_topics(loop, ('speed',), None) == ['wheel/speed']


def test_each_input_s_observed_rate_is_reported():
    """A 10 Hz source reads 10 Hz; a burst taken at one tick counts."""
    slow, fast, silent = InputCount(), InputCount(), InputCount()
    for k in range(50):
        slow.observe(0.1 * k)
    for tick in range(100):  # 1 kHz taken 10 at a time every 10 ms
        for _ in range(10):
            fast.observe(0.01 * tick)
    loop, now = _stale_rate(
        lambda loop, t: loop.on_steering_joint(0.01 * t, 0.01, t))
    status = inputs_status(
        loop, {'steering/joint_states': slow, 'wheel/speed': fast,
               'steering/angle': silent}, _window({}), now,
        new_rejections=0, input_quiet=0.0, timeout=0.1)
    values = {kv.key: kv.value for kv in status.values}
    assert 'kept of each input between ticks' not in values
    assert values['steering/joint_states observed rate [Hz]'] == '10.0'
    assert 700.0 < float(values['wheel/speed observed rate [Hz]']) < 1500.0
    assert values['steering/angle observed rate [Hz]'] == 'unknown'


def test_the_loop_is_judged_by_the_figures_it_states():
    """799.96 Hz shows as 800.0 and is OK, as 800 is; 799.94 is WARN."""
    loop = FeedbackLoop()
    levels = []
    for rate in (799.96, 800.0, 799.94):
        window = LoopWindow(ticks=800, elapsed=1.0, rate=rate,
                            worst_gap=0.0059222, work_max=0.005,
                            overruns=0, stale_ticks=0, starting_ticks=0,
                            stale={})
        status = loop_status(loop, window, 1000.0, timeout=0.1,
                             sim_time=False)
        values = {kv.key: kv.value for kv in status.values}
        levels.append((values['rate achieved [Hz]'], status.level))
        assert values['worst gap between ticks [ms]'] == '5.922'
    assert levels == [('800.0', DiagnosticStatus.OK),
                      ('800.0', DiagnosticStatus.OK),
                      ('799.9', DiagnosticStatus.WARN)]
