# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The road's mu reaches the Magic Formula, at start-up and at run time.

road.friction_coefficient scales LMUY of every tire by road mu over
tire.file_friction_coefficient (tire_files.road_tire); at the shipped
road the tire is the file's own object, so nothing the shipped defaults
do changes.  A step of mu at run time (FeedbackLoop.set_tire, what the
node does for ``ros2 param set``) moves the torque within the output's
step limits, never by a jump and never to NaN, and the loop ends where a
loop started on the new road is; with input.link_blend_time the mu ramp
reaches the Magic Formula as well as the contact patches.
"""

from dataclasses import replace
import math

from feedback_driver import DEG, PERIOD, run
import pytest
from steer_feedback.feedback import FeedbackConfig, FeedbackLoop
from steer_feedback.feedback.tire_files import road_tire, road_tires
from steer_feedback.model import TireParameters
from steer_feedback.parameters import settings_from
from steer_feedback.tools.errors import node_settings
from support import PARAMS

SPEED = 60.0 / 3.6  # m/s
STEER = 4.0 * DEG  # road wheel: 0.6 g dry, past the wet car's limit
BELOW = 1.5 * DEG  # road wheel: 0.27 g, within the wet car's limit


def test_the_shipped_road_keeps_the_files_tire():
    tire, config, _ = node_settings(PARAMS)
    assert config.file_friction_coefficient == tire.friction_coefficient
    assert road_tires(config, tire.friction_coefficient) == (
        config.front_tire, config.rear_tire)
    assert road_tire(config.front_tire, 0.7, 0.7) is config.front_tire


def test_another_road_scales_lmuy_by_road_over_file_friction():
    config = FeedbackConfig(file_friction_coefficient=0.8)
    front, rear = road_tires(config, 0.3)
    file_lmuy = config.front_tire.params.lmuy
    assert front.params.lmuy == pytest.approx(file_lmuy * 0.3 / 0.8)
    assert rear is front  # the rear file is the steered tire's here
    assert road_tires(config, 0.3)[0] is front  # kept: one object


def test_the_parameter_is_in_the_table_and_checked():
    tire, config, _ = settings_from({'tire.file_friction_coefficient': 0.9,
                                     'road.friction_coefficient': 0.45})
    assert config.file_friction_coefficient == 0.9
    assert tire.friction_coefficient == 0.45
    for bad in (0.0, 3.5, 1):
        with pytest.raises(ValueError,
                           match='tire.file_friction_coefficient'):
            settings_from({'tire.file_friction_coefficient': bad})


def _turning_loop(friction, steer=STEER, **config):
    loop = FeedbackLoop(TireParameters(friction_coefficient=friction),
                        FeedbackConfig(**config))
    run(loop, 6.0, rate=0.0, angle=steer, speed=SPEED)
    return loop


@pytest.mark.parametrize('steering_system', [True, False])
def test_the_wet_road_lowers_the_side_force_the_tires_give(steering_system):
    dry = _turning_loop(0.7, steering_system=steering_system)
    wet = _turning_loop(0.3, steering_system=steering_system)
    dry_force, wet_force = (abs(loop.last.lateral_force)
                            for loop in (dry, wet))
    # the dry turn at 4 deg takes more side force than the front tires'
    # peak scaled to mu 0.3 can give; on the wet road they give at most it
    file_tire = FeedbackConfig().front_tire
    wet_peak = (0.3 / 0.7) * file_tire.at_load(1962.0).peak_force
    tires = 2 if steering_system else 1
    assert wet_force <= 1.01 * tires * wet_peak < dry_force


def _step_torques(blend_time, steer=BELOW, ticks=3000, step_at=1.0):
    """Turn on the dry road, then mu 0.7 -> 0.3 via set_tire at step_at."""
    loop = FeedbackLoop(TireParameters(),
                        FeedbackConfig(link_blend_time=blend_time))
    wet = replace(loop.model.tire, friction_coefficient=0.3)
    torques = []
    for k in range(ticks + 4000):
        now = k * PERIOD
        if k == 4000 + round(step_at / PERIOD):
            loop.set_tire(wet)
        loop.on_angle(steer, now)
        loop.on_rate(0.0, now)
        loop.on_speed(SPEED, now)
        torques.append(loop.tick(now).torque)
    return torques[4000:], loop


def _within_step_limits(torques, config):
    assert all(math.isfinite(t) for t in torques)
    step_limit = min(config.max_step, config.slew_rate * PERIOD) + 1e-12
    assert max(abs(b - a) for a, b in zip(torques, torques[1:])) \
        <= step_limit


@pytest.mark.parametrize('blend_time', [0.0, 0.5])
def test_a_mu_step_at_run_time_stays_within_the_output_limits(blend_time):
    torques, loop = _step_torques(blend_time)
    _within_step_limits(torques, loop.config)
    before, after = torques[999], torques[-1]
    assert abs(after - before) > 0.05  # the feel changed
    # and it is the wet road's feel: where a loop started on it settles
    wet = _turning_loop(0.3, BELOW, link_blend_time=blend_time)
    assert after == pytest.approx(wet.last.torque, abs=2e-3)


def test_a_mu_step_past_the_wet_limit_slides_the_car_without_a_jump():
    # 0.6 g on a road that gives 0.38 g: the car slides off its turn
    # (where it ends depends on how it got there), the torque only slews
    torques, loop = _step_torques(0.0, steer=STEER)
    _within_step_limits(torques, loop.config)
    assert abs(torques[-1]) < abs(torques[999])


def test_a_blended_mu_ramp_reaches_the_magic_formula():
    stepped, _ = _step_torques(0.0)
    blended, loop = _step_torques(0.5)
    assert loop.model.tire.friction_coefficient == 0.3

    def largest_change(torques, ticks=20):
        return max(abs(b - a) for a, b in zip(torques[900:],
                                              torques[900 + ticks:]))
    assert largest_change(blended) < 0.5 * largest_change(stepped)
    assert blended[-1] == pytest.approx(stepped[-1], abs=1e-6)
    # the same turn takes more slip from a tire of less friction; half-way
    # through the ramp the front slip lies between the two roads'
    wet = _turning_loop(0.3, BELOW)
    dry = _turning_loop(0.7, BELOW)
    _, loop = _step_torques(0.5, ticks=1250)
    slip = abs(loop.last.slip_angle)
    assert abs(dry.last.slip_angle) < slip < abs(wet.last.slip_angle)


def test_the_stage_switched_to_after_a_mu_ramp_is_on_the_new_road():
    # a ramp's steps reach the stage in use; the other takes the road
    # when model.steering_system switches to it
    _, loop = _step_torques(0.5)
    loop.update_config(steering_system=False)
    start = 8.0
    run(loop, 6.0, rate=0.0, angle=BELOW, speed=SPEED, start=start)
    wet = _turning_loop(0.3, BELOW, steering_system=False)
    dry = _turning_loop(0.7, BELOW, steering_system=False)
    moment = loop.last.road_wheel_moment  # (the torque is at max_torque)
    assert moment == pytest.approx(wet.last.road_wheel_moment, abs=1e-3)
    assert abs(moment - dry.last.road_wheel_moment) > 0.05
