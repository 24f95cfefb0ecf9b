# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The steered axle in the loop: two tires, the steering system, the hands."""

import math

from feedback_driver import ANYTHING, COMMANDS, DEG, drive, INPUTS, PERIOD
from feedback_driver import run, sine_steer, TICKS
from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from steer_feedback.feedback import FeedbackConfig, FeedbackLoop
from steer_feedback.feedback.output import effort
from steer_feedback.model import SteeringMomentModel
from steer_feedback.model.axle import ackermann_levers, wheel_loads
from steer_feedback.model.steering_gear import angle_gain, road_wheel_angle

LIMIT = SteeringMomentModel().moment_limit  # 68.52 N m, Table I


def free(**changes):
    """Return a config whose output passes the hand-wheel torque through."""
    values = {'max_torque': 1000.0, 'hard_max_torque': 1000.0,
              'slew_rate': 1e6, 'fade_time': 0.001, 'max_step': 1000.0}
    values.update(changes)
    return FeedbackConfig(**values)


def test_parking_gives_both_contact_patches_through_the_gear():
    # Standstill, steering left at 10 deg/s from the centre: each patch
    # saturates at M_f,lim (eq 8); through the Ackermann levers and the
    # ratio 15.2 the tires give -(l_l M_l + l_r M_r) eta / 15.2 at the hand
    # (without the assist: test_the_assist_map_takes_three_quarters_...).
    loop = FeedbackLoop(config=free(friction_torque=0.0,
                                    steering_damping=0.0, assist=False))
    rate = 10 * DEG
    results = run(loop, 1.0, rate=rate, angle=lambda t: rate * t)
    last = results[-1]
    assert loop.model.moment == pytest.approx(-LIMIT, rel=1e-6)
    assert loop.right_model.moment == pytest.approx(-LIMIT, rel=1e-6)
    levers = ackermann_levers(loop.axle._mean_angle, loop.axle.geometry)
    expected = (levers[0] * last.left.steering_axis_moment
                + levers[1] * last.right.steering_axis_moment) / 15.2
    parts = last.hand_wheel
    assert parts.tires + parts.trail + parts.gravity_centring == \
        pytest.approx(expected, rel=1e-9)
    # 2 x 68.52 / 15.2 = 9.02 N m from the patches; the rest is gravity
    assert parts.tires == pytest.approx(-2 * LIMIT / 15.2, rel=0.01)
    assert parts.total == pytest.approx(last.torque, rel=1e-12)
    assert last.torque < -8.9  # it resists the steer (positive left)
    assert last.hand_wheel_source == 'road_wheel'
    assert last.hand_wheel_angle == pytest.approx(
        15.2 * loop.axle._mean_angle, rel=1e-12)


def test_the_contact_patches_turn_at_their_own_ackermann_rates():
    # At standstill, 0.3 rad from the centre, 20 ms of steering: the twist
    # is still far from sliding, so each patch's moment grows with its own
    # wheel's steer angle, lever x the mean's (eq 22 at small beta).
    loop = FeedbackLoop(config=free())
    rate = 5 * DEG
    run(loop, 0.2, rate=0.0, angle=0.3, speed=0.0)  # held: both relaxed
    assert loop.model.moment == 0.0 and loop.right_model.moment == 0.0
    run(loop, 0.02, rate=rate, angle=lambda t: 0.3 + rate * (t - 0.2),
        speed=0.0, start=0.2)
    lever_left, lever_right = ackermann_levers(0.3, loop.axle.geometry)
    # far from the centre the inner (left) wheel turns faster than the mean
    assert lever_left > 1.02 and lever_right < 0.98
    assert loop.model.moment / loop.right_model.moment == pytest.approx(
        lever_left / lever_right, rel=2e-3)
    assert loop.model.moment < -0.1


@pytest.mark.parametrize('kmh', [20.0, 80.0, 120.0])
def test_the_axle_is_mirror_symmetric_and_straight_ahead_gives_no_pull(kmh):
    # The right tire is the left one mirrored: steering right is steering
    # left mirrored, to rounding, which the vehicle model's secant Jacobian
    # amplifies (its lateral speed is mirror-symmetric to 1.2e-6 m/s at
    # 120 km/h, 3e-6 N m here); the file's offsets cancel straight on.
    speed = kmh / 3.6
    left = run(FeedbackLoop(config=free()), 3.0, speed=speed,
               angle=sine_steer(1 * DEG, 0.5)[0])
    right = run(FeedbackLoop(config=free()), 3.0, speed=speed,
                angle=sine_steer(-1 * DEG, 0.5)[0])
    for a, b in zip(left, right):
        assert abs(a.torque + b.torque) < 1e-5  # N m
        assert abs(a.left.side_force + b.right.side_force) < 1e-3  # N
    straight = run(FeedbackLoop(config=free()), 3.0, speed=speed, angle=0.0)
    assert abs(straight[-1].torque) < 1e-9
    assert abs(straight[-1].lateral_force) < 1e-6


def test_at_speed_a_held_steer_centres_with_the_aligning_moment_and_trail():
    loop = FeedbackLoop(config=free())
    results = run(loop, 3.0, speed=80 / 3.6, angle=1 * DEG)
    last = results[-1]
    parts = last.hand_wheel
    assert last.torque < -0.5  # centring: against the left steer
    assert parts.tires < 0.0 and parts.trail < 0.0
    assert last.left.side_force > 0.0 and last.right.side_force > 0.0
    # a left turn loads the right wheel: wheel_loads with a_y = u r, at
    # the vehicle's front axle load (m g b / L = 2 x 1962 N)
    motion = loop.axle._motion
    static = loop.config.vehicle.front_axle_load
    assert static == pytest.approx(2 * 1962.0, abs=0.1)
    loads = wheel_loads(static, motion[0] * motion[2], loop.axle.geometry)
    assert (last.left.vertical_load, last.right.vertical_load) == \
        pytest.approx(loads, rel=1e-12)
    assert last.right.vertical_load > last.left.vertical_load
    assert sum(loads) == pytest.approx(static, rel=1e-12)
    assert last.slip_source == 'model'


def test_the_motion_and_the_axle_share_one_set_of_loads_at_0_3_g():
    # Issue 19: the single-track motion's tires and the steered axle's
    # carry the same loads, so in a steady 0.3 g turn the axle's two front
    # tires give the force the motion needs.  The need, from the steady
    # balance of forces and of yaw moments with the aligning moments
    # (Pacejka ch. 1, I_z dr/dt = a F_f cos delta - b F_r + sum M_z = 0):
    #   F_f cos delta = (m a_y b - M_zf - M_zr) / L,
    # M_zr of the rear pair at its loads (Gillespie's transfer, by hand).
    loop = FeedbackLoop(config=free())
    steer, speed = 0.0299, 60 / 3.6
    results = run(loop, 6.0, speed=speed, angle=steer)
    last, vehicle = results[-1], loop.axle.vehicle
    out, yaw_rate = vehicle.outputs, vehicle.state[1]
    lateral = out.lateral_acceleration
    assert 0.29 < lateral / 9.80665 < 0.31
    assert lateral == pytest.approx(speed * yaw_rate, rel=1e-6)  # steady
    mass, a, b = 685.0, 1.0235, 1.4365
    transfer = mass * speed * yaw_rate * 0.50 / 1.42
    front = (mass * 9.81 * b / (a + b) / 2 - 0.6 * transfer,
             mass * 9.81 * b / (a + b) / 2 + 0.6 * transfer)
    assert (last.left.vertical_load, last.right.vertical_load) == \
        pytest.approx(front, rel=1e-9)
    assert loop.config.vehicle.wheel_loads(lateral)[0] == pytest.approx(
        front, rel=1e-6)
    tire, rear_load = loop.config.rear_tire, mass * 9.81 * a / (a + b) / 2
    alpha = out.rear_slip_angle
    rear_moment = (tire.side_slip(alpha, rear_load - 0.4 * transfer)[1]
                   - tire.side_slip(-alpha, rear_load + 0.4 * transfer)[1])
    moments = last.left.aligning_moment + last.right.aligning_moment
    need = (mass * lateral * b - moments - rear_moment) / (a + b)
    axle = (last.left.side_force * math.cos(last.left.road_wheel_angle)
            + last.right.side_force * math.cos(last.right.road_wheel_angle))
    assert axle == pytest.approx(need, rel=5e-3)
    # with the static loads (the motion's before issue 19) it fell 2.4 %
    # short of m a_y b / L; the aligning moments ask 1.2 % more than that
    assert need > 1.005 * mass * lateral * b / (a + b)


def test_the_load_grid_matches_the_magic_formula_at_the_load():
    loop = FeedbackLoop(config=free())
    tire = loop.config.front_tire
    grid = loop.axle._forces
    for load in (0.0, 13.7, 955.5, 1962.0, 2400.3, 3900.0):
        for alpha in (-0.2, -0.02, 0.0, 0.01, 0.1):
            exact = tire.at_load(load, 250e3)(alpha, 1.0)
            force, moment = grid(alpha, load, 1.0)
            assert force == pytest.approx(exact[0], rel=1e-4, abs=0.05)
            assert moment == pytest.approx(exact[1], rel=1e-3, abs=0.005)


def test_a_lifted_wheel_leaves_its_contact_patch_no_friction_moment():
    loop = FeedbackLoop(config=free())
    axle = loop.axle
    assert axle._limit_by_load(0.0) == 0.0
    assert axle._limit_by_load(1962.0) == pytest.approx(1.0)
    assert axle._limit_by_load(3000.0) == 1.0  # capped at the static one
    half = axle._limit_by_load(981.0)
    assert half == pytest.approx(30.593 / 68.519, rel=2e-3)  # eq 8 at F_z/2


def test_the_device_motion_drives_friction_and_damping():
    loop = FeedbackLoop(config=free(friction_torque=0.5, steering_damping=0.05))
    for i in range(200):
        t = i * PERIOD
        loop.on_angle(0.0, t)
        loop.on_rate(0.0, t)
        loop.on_speed(0.0, t)
        assert loop.on_hand_wheel(0.2 + 1.0 * t, 1.0, t) is None
        result = loop.tick(t)
    parts = result.hand_wheel
    assert result.hand_wheel_source == 'device'
    assert result.hand_wheel_rate == 1.0
    assert parts.damping == pytest.approx(-0.05)
    assert parts.friction == pytest.approx(-0.5 * math.tanh(1.0 / 0.05))
    # without the device the motion is the road wheels' through the ratio
    for i in range(200, 400):
        t = i * PERIOD
        loop.on_angle(0.01, t)
        loop.on_rate(0.02, t)
        loop.on_speed(0.0, t)
        result = loop.tick(t)
    assert result.hand_wheel_source == 'road_wheel'
    assert result.hand_wheel_rate == pytest.approx(0.02 * 15.2)
    assert result.hand_wheel.damping == pytest.approx(-0.05 * 0.02 * 15.2)


def test_the_end_stop_pushes_back_beyond_the_hand_wheel_limit():
    loop = FeedbackLoop(config=free())
    limit = loop.config.hand_wheel_angle_limit
    for i in range(100):  # trusted after revive_span of arrivals
        t = i * PERIOD
        loop.on_angle(0.0, t)
        loop.on_speed(0.0, t)
        loop.on_hand_wheel(limit + 0.1, 0.0, t)
        result = loop.tick(t)
    assert result.hand_wheel.end_stop == pytest.approx(-50.0 * 0.1)


def test_a_hand_wheel_steering_joint_goes_to_the_road_wheels_by_the_ratio():
    ratios = {'ratio_hand_wheel_angles': (0.0, 3.0, 6.0),
              'steering_ratios': (16.0, 14.0, 12.0)}
    loop = FeedbackLoop(config=free(steering_joint_angle='hand_wheel',
                                    **ratios))
    params = loop.config.steering
    assert loop.on_steering_joint(4.0, 2.0, 0.0) is None
    assert loop.inputs['angle'].value == pytest.approx(
        road_wheel_angle(4.0, params), rel=1e-12)
    assert loop.inputs['rate'].value == pytest.approx(
        2.0 * angle_gain(4.0, params), rel=1e-12)
    # a road-wheel joint is taken as it is; no velocity: rate from angles
    loop = FeedbackLoop(config=free())
    assert loop.on_steering_joint(0.1, None, 0.0) is None
    assert loop.inputs['angle'].value == 0.1
    assert loop.inputs['rate'].time is None
    assert loop.on_steering_joint(float('nan'), None, 0.001) == 'not finite'
    assert loop.on_steering_joint(0.1, float('inf'), 0.002) == 'not finite'
    assert loop.inputs['angle'].rejected == {'not finite': 1}


def test_effort_is_the_torque_over_the_rating_clamped_and_inverted():
    config = FeedbackConfig(device_rated_torque=4.0)
    assert effort(2.0, config) == 0.5
    assert effort(-6.0, config) == -1.0
    assert effort(-2.0, FeedbackConfig(device_rated_torque=4.0,
                                       invert=True)) == 0.5
    loop = FeedbackLoop(config=free(device_rated_torque=20.0, invert=True))
    result = run(loop, 0.5, rate=10 * DEG, angle=lambda t: 10 * DEG * t)[-1]
    assert result.effort == pytest.approx(-result.torque / 20.0, rel=1e-12)
    assert result.effort > 0.0


MOTION = st.tuples(ANYTHING, ANYTHING, ANYTHING)
AXLE_EVENTS = st.one_of(
    INPUTS, TICKS, COMMANDS,
    st.tuples(st.just('twist'), MOTION),
    st.tuples(st.just('odometry'), MOTION),
    st.tuples(st.just('steering_joint'),
              st.tuples(ANYTHING, st.one_of(st.none(), ANYTHING))),
    st.tuples(st.just('hand_wheel'),
              st.tuples(ANYTHING, st.one_of(st.none(), ANYTHING))))


def axle_invariants(loop, result):
    """Check that the hand-wheel torque and its parts are finite and add up."""
    parts = result.hand_wheel
    assert all(math.isfinite(x) for x in parts), parts
    assert parts.total == pytest.approx(sum(parts[1:]), rel=1e-9, abs=1e-9)
    assert -1.0 <= result.effort <= 1.0
    for tire in (result.left, result.right):
        assert all(math.isfinite(x) for x in tire), tire
        assert tire.vertical_load >= 0.0


@settings(max_examples=200, deadline=None)
@given(st.lists(AXLE_EVENTS, min_size=20, max_size=300))
def test_invariants_hold_with_the_full_axle(events):
    loop = FeedbackLoop(config=FeedbackConfig(
        max_torque=4.0, hard_max_torque=6.0, slew_rate=100.0,
        max_substeps=20, assist=True))
    drive(loop, events, axle_invariants)
    assert abs(loop.right_model.moment) <= LIMIT * (1 + 1e-12)
    assert loop.axle.failed_steps == 0


def test_the_assist_map_takes_three_quarters_past_its_dead_band():
    # The shipped map at standstill: none within 1 N m, then factor 3, so
    # the driver holds T with T + 3 (T - 1) = the road's torque, a quarter
    # of it plus 0.75 N m (docs/interface.md, docs/steering_system.md).
    loop = FeedbackLoop(config=free(assist=True, friction_torque=0.0,
                                    steering_damping=0.0))
    rate = 10 * DEG
    parts = run(loop, 1.0, rate=rate,
                angle=lambda t: rate * t)[-1].hand_wheel
    road = parts.tires + parts.trail + parts.gravity_centring
    assert road < -4.0  # both patches sliding: past the dead band
    assert parts.total == pytest.approx(road / 4.0 - 0.75, rel=1e-12)
    assert parts.assist == pytest.approx(-0.75 * road - 0.75, rel=1e-12)


def test_a_wheel_lifted_in_a_hard_turn_keeps_the_loop_running():
    # 300 km/h, steering at 5 deg/s: past 1 g the steady load transfer
    # lifts the inner (left) wheel, which then carries 0 N and leaves its
    # contact patch no friction moment (found by make bench's accuracy).
    loop = FeedbackLoop(config=free())
    results = run(loop, 0.6, rate=5 * DEG, speed=300 / 3.6)
    lifted = [r for r in results if r.left.vertical_load == 0.0]
    assert lifted, min(r.left.vertical_load for r in results)
    assert lifted[-1].right.vertical_load == pytest.approx(
        loop.config.vehicle.front_axle_load)  # m g b / L = 2 x 1962 N
    assert loop.axle.limit_scales[0] == 0.0
    assert loop.model.effective_moment_limit == 0.0
    assert all(math.isfinite(r.torque) for r in results)
