# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""Drivers shared by the loop's tests: feed inputs, tick at 1 kHz."""

import math

from hypothesis import strategies as st
import pytest
from steer_feedback.feedback import FeedbackConfig, FeedbackLoop
from steer_feedback.model import TireParameters

DEG = math.pi / 180.0
PERIOD = 0.001


def run(loop, duration, rate=None, speed=0.0, angle=None, start=0.0,
        period=PERIOD, inputs=True, odometry=None):
    """
    Feed inputs and tick every period; return the tick results.

    odometry: (longitudinal speed, lateral speed, yaw rate), or a function
    of time returning them (or None: no message).
    """
    results = []
    steps = round(duration / period)
    for i in range(steps):
        t = start + i * period
        if inputs:
            if rate is not None:
                loop.on_rate(rate(t) if callable(rate) else rate, t)
            if angle is not None:
                loop.on_angle(angle(t) if callable(angle) else angle, t)
            loop.on_speed(speed(t) if callable(speed) else speed, t)
            motion = odometry(t) if callable(odometry) else odometry
            if motion is not None:
                loop.on_odometry(*motion, t)
        results.append(loop.tick(t))
    return results


def sine_steer(amplitude, frequency):
    """Return (angle, rate) functions of a sinusoidal steer from straight."""
    omega = 2.0 * math.pi * frequency
    return (lambda t: amplitude * math.sin(omega * t),
            lambda t: amplitude * omega * math.cos(omega * t))


def unlimited(**changes):
    """
    Return a config whose output stage passes M straight through.

    One steered tire (steering_system False): the torque is its moment
    about the steering axis; test_front_axle tests the axle.
    """
    values = {'gain': 1.0, 'max_torque': 1000.0, 'hard_max_torque': 1000.0,
              'slew_rate': 1e6, 'fade_time': 0.001, 'steering_system': False}
    values.update(changes)
    return FeedbackConfig(**values)


def saturated_loop(**changes):
    """Return a loop at -5 N m after 1 s of steering at 1 kHz."""
    values = {'gain': 1.0, 'max_torque': 5.0, 'steering_system': False}
    values.update(changes)
    loop = FeedbackLoop(config=FeedbackConfig(**values))
    run(loop, 1.0, rate=5 * DEG)
    assert loop.torque == pytest.approx(-5.0)
    return loop


# Events for the property tests: any float as an input, ticks of any
# length (and backwards), commands, tire changes.
ANYTHING = st.one_of(st.floats(width=64), st.sampled_from([1e308, -1e308]))
INPUTS = st.tuples(st.sampled_from(['angle', 'rate', 'speed']), ANYTHING)
TICKS = st.tuples(st.just('tick'), st.one_of(
    st.floats(min_value=-1.0, max_value=5.0),
    st.floats(min_value=0.0, max_value=0.002), st.just(0.0)))
COMMANDS = st.tuples(st.sampled_from(['reset', 'disable', 'enable']),
                     st.none())


def drive(loop, events, check=None):
    """
    Apply events to loop; check the safety invariants at every tick.

    Events: (input name, value), ('odometry', (u, v, r)), ('tick', dt),
    ('reset' | 'disable' | 'enable', None), ('tire', TireParameters
    fields), ('config', FeedbackConfig changes).  check(loop, result) adds
    assertions of its own.
    """
    cfg = loop.config
    now, previous = 0.0, 0.0
    for kind, value in events:
        if kind == 'tick':
            now += value
            result = loop.tick(now)
            assert math.isfinite(result.torque)
            assert math.isfinite(result.moment)
            assert abs(result.moment) <= loop.model.moment_limit * (1 + 1e-12)
            assert abs(result.torque) <= cfg.max_torque + 1e-12
            assert abs(result.torque - previous) <= \
                cfg.slew_rate * max(value, 0.0) + 1e-9
            previous = result.torque
            if check is not None:
                check(loop, result)
        elif kind == 'tire':
            loop.set_tire(TireParameters(**value))
        elif kind == 'config':
            loop.update_config(**value)
        elif kind == 'reset':
            loop.request_reset()
        elif kind in ('disable', 'enable'):
            loop.set_enabled(kind == 'enable')
        elif kind == 'odometry':
            loop.on_odometry(*value, now)
        else:
            getattr(loop, 'on_' + kind)(value, now)
            assert math.isfinite(loop.inputs[kind].value)
