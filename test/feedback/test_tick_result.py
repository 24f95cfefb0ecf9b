# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
TickResult's fields hold the quantities they name, in every configuration.

The loop builds TickResult by field name.  Here each field is checked
against the same quantity computed another way: from the inputs fed
(steer rate, speed, the hand wheel through the ratio), from the stages'
own state (the contact patches, RoadWheel, the axle's tire reports and
levers), or from the output stage's definition (gain, clamp, effort).
And the expected values of the floats a configuration sets are checked
to differ from one another beyond the tolerance: so a constructor call
that put one of them into another's field (a swap) fails the test.
"""

from itertools import combinations
import math

import pytest
from steer_feedback.feedback import FeedbackConfig, FeedbackLoop, TickResult
from steer_feedback.feedback.front_axle import TireReport
from steer_feedback.model import HandWheelTorque
from steer_feedback.model.axle import ackermann_levers, road_wheel_angles
from support.drive import CONFIGURATIONS, drive, inputs_at, PERIOD

# The ticks checked: 0.7 s, 1.9 s and 3.4 s into the drive (speed 7, 19
# and 30 m/s, the steer at different phases); the output has faded in.
TICKS = (700, 1900, 3400)
REL = 1e-9
# Fields equal by definition in a configuration (not a swap to catch).
SAME = {'paper': {frozenset(('moment', 'road_wheel_moment'))}}


def _clamped(value, limit):
    return max(-limit, min(limit, value))


def _expected_stage(name, loop, result, angle):
    """Return the stage's fields from the stages' state, and the driver."""
    if name == 'paper':
        return {'moment': loop.model.moment,
                'road_wheel_moment': loop.model.moment}, loop.model.moment
    if name == 'at-speed':
        wheel = loop.road_wheel
        driving = (loop.model.moment + wheel.aligning_moment
                   - loop.config.mechanical_trail * wheel.lateral_force)
        return {'moment': loop.model.moment, 'road_wheel_moment': driving,
                'lateral_force': wheel.lateral_force,
                'aligning_moment': wheel.aligning_moment,
                'slip_angle': math.atan(wheel.slip)}, driving
    left, right = result.left, result.right
    lever_left, lever_right = ackermann_levers(angle, loop.axle.geometry)
    return {'moment': 0.5 * (loop.model.moment + loop.right_model.moment),
            'road_wheel_moment': (lever_left * left.steering_axis_moment
                                  + lever_right
                                  * right.steering_axis_moment),
            'lateral_force': left.side_force + right.side_force,
            'aligning_moment': left.aligning_moment + right.aligning_moment,
            'slip_angle': 0.5 * (left.slip_angle + right.slip_angle),
            'hand_wheel_angle': loop.config.steering_ratios[0] * angle,
            }, result.hand_wheel.total


def _expected(name, loop, result, now):
    """Return {field: value} for the float fields a configuration sets."""
    angle, rate, speed = inputs_at(now)
    cfg = loop.config
    expected, driving = _expected_stage(name, loop, result, angle)
    torque = _clamped(cfg.gain * driving, cfg.max_torque)
    expected.update(torque=torque, steer_rate=rate, speed=speed, fade=1.0,
                    effort=_clamped(torque / cfg.device_rated_torque, 1.0))
    if name == 'axle':
        # the hand wheel moves as the road wheels through the ratio
        expected['hand_wheel_rate'] = cfg.steering_ratios[0] * rate
    return expected, abs(cfg.gain * driving) > cfg.max_torque


def _check_tires(loop, result, angle):
    """Check the axle's two TireReports: each its own tire's quantities."""
    left_angle, right_angle = road_wheel_angles(angle, loop.axle.geometry)
    for report, model, wheel_angle in ((result.left, loop.model, left_angle),
                                       (result.right, loop.right_model,
                                        right_angle)):
        assert isinstance(report, TireReport)
        assert report.contact_patch_moment == model.moment
        assert report.road_wheel_angle == pytest.approx(wheel_angle, rel=REL)
        assert report.vertical_load >= 0.0
    # the lateral load transfer moves load from one tire to the other
    assert result.left.vertical_load + result.right.vertical_load == \
        pytest.approx(loop.config.vehicle.front_axle_load, rel=REL)
    # the inner wheel (the left one, steering left) is steered more
    assert (abs(result.left.road_wheel_angle)
            > abs(result.right.road_wheel_angle)) == (angle > 0.0)


@pytest.mark.parametrize('name', list(CONFIGURATIONS))
def test_each_field_holds_its_own_quantity(name):
    # a gain other than 1, so that the torque is not the moment it scales
    loop = FeedbackLoop(config=FeedbackConfig(gain=0.8,
                                              **CONFIGURATIONS[name]))
    done = 0
    for ticks in TICKS:
        result = drive(loop, ticks, start=done)
        done = ticks
        now = (ticks - 1) * PERIOD
        expected, saturated = _expected(name, loop, result, now)
        for field, value in expected.items():
            assert getattr(result, field) == pytest.approx(
                value, rel=REL, abs=1e-12), (field, now)
        # the floats differ, so any two swapped fail the checks above
        for a, b in combinations(expected, 2):
            if frozenset((a, b)) in SAME.get(name, ()):
                continue
            assert abs(expected[a] - expected[b]) > 1e-6 * (
                1.0 + abs(expected[a])), (a, b, now)
        assert result.saturated is saturated
        assert (result.rate_source, result.stale, result.substeps) == (
            'topic', (), 1)
        if name == 'paper':
            # nothing of the tire at speed: the defaults
            for field, default in TickResult._field_defaults.items():
                if field not in expected:
                    assert getattr(result, field) == default, field
        else:
            assert result.slip_source == 'model'
        if name == 'axle':
            assert isinstance(result.hand_wheel, HandWheelTorque)
            assert result.hand_wheel_source == 'road_wheel'
            _check_tires(loop, result, inputs_at(now)[0])
        else:
            assert (result.hand_wheel, result.left, result.right,
                    result.hand_wheel_source) == (None, None, None, 'none')
