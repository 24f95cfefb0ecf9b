# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The at-speed stage in the loop: slip, forces, combined friction, moment."""

import math

from feedback_driver import ANYTHING, COMMANDS, DEG, drive, INPUTS, PERIOD
from feedback_driver import run, sine_steer, TICKS, unlimited
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy import integrate
from steer_feedback.feedback import FeedbackConfig, FeedbackLoop
from steer_feedback.feedback.inputs import ODOMETRY
from steer_feedback.feedback.road_wheel import VehicleTire
from steer_feedback.feedback.tire_files import road_tires
from steer_feedback.model import (moment_rate, SteeringMomentModel,
                                  TireParameters, TwistParameters)
from steer_feedback.model.combined import combined_limit_scale
from steer_feedback.model.mf_equations import low_speed_scale

LIMIT = SteeringMomentModel().moment_limit
K = TireParameters().torsional_stiffness
KMH = 1.0 / 3.6


def pair_forces(config, tire, slip, along):
    """F_y and M_z per tire of the steered pair, written out (road_wheel)."""
    mf = config.front_tire
    load, pressure = tire.vertical_load, tire.pressure
    alpha = math.atan(slip)
    force, moment = mf.side_slip(alpha, load, pressure, speed=along)
    mirror_force, mirror_moment = mf.side_slip(-alpha, load, pressure,
                                               speed=along)
    moment = 0.5 * (moment - mirror_moment) * low_speed_scale(along,
                                                              mf.vxlow)
    return 0.5 * (force - mirror_force), -moment if along < 0 else moment


def peak_and_phase(results, frequency=0.5, start=2.0):
    """Peak |M| and its parts in phase with sin and cos of the steer."""
    tail = [(i * PERIOD, r.road_wheel_moment) for i, r in enumerate(results)
            if i * PERIOD >= start]
    times = np.array([t for t, _ in tail])
    moments = np.array([m for _, m in tail])
    omega = 2 * math.pi * frequency
    return (np.abs(moments).max(),
            2 * np.mean(moments * np.sin(omega * times)),
            2 * np.mean(moments * np.cos(omega * times)))


# -- standstill: the paper's moment, exactly ----------------------------------
@pytest.mark.parametrize('source', ['model', 'odometry'])
def test_at_standstill_the_road_wheel_moment_is_the_tanh_closed_form(source):
    loop = FeedbackLoop(config=unlimited(slip_source=source))
    rate = 5 * DEG
    results = run(loop, 2.0, rate=rate, angle=lambda t: rate * t, speed=0.0,
                  odometry=(0.0, 0.0, 0.0))
    for i, result in enumerate(results[1:], start=1):
        expected = -LIMIT * math.tanh(K * rate * i * PERIOD / LIMIT)
        assert result.road_wheel_moment == result.moment
        assert result.moment == pytest.approx(expected, rel=1e-9, abs=1e-9)
        assert result.lateral_force == result.aligning_moment == 0.0
        assert result.slip_source == source
    assert results[-1].torque == results[-1].road_wheel_moment


def test_aligning_false_is_the_paper_alone():
    angle, rate = sine_steer(2 * DEG, 0.5)
    on = FeedbackLoop(config=unlimited())
    off = FeedbackLoop(config=unlimited(aligning=False))
    paper = SteeringMomentModel()
    ons = run(on, 3.0, rate=rate, angle=angle, speed=80 * KMH)
    offs = run(off, 3.0, rate=rate, angle=angle, speed=80 * KMH)
    for i, result in enumerate(offs[1:], start=1):
        paper.step(rate(i * PERIOD), 80 * KMH, PERIOD)
        assert result.moment == pytest.approx(paper.moment, rel=1e-12)
        assert result.road_wheel_moment == result.moment
        assert (result.lateral_force, result.slip_source) == (0.0, 'none')
    assert off.model.limit_scale == 1.0
    # on, the contact patch moment is nearly the same, the torque is not
    assert max(abs(a.moment - b.moment) for a, b in zip(ons, offs)) < 0.01
    assert peak_and_phase(ons)[0] > 20 * peak_and_phase(offs)[0]


# -- at speed: a centring moment in phase with the angle ----------------------
def test_at_80_kmh_a_steer_gives_a_centring_moment_in_phase_with_it():
    # 2 deg, 0.5 Hz: the paper's moment alone is 0.84 N m in phase with
    # the steer rate (issue 10); the Magic Formula's at the tire's own 2 deg
    # of slip is 16.4 N m (docs/magic_formula.md).
    angle, rate = sine_steer(2 * DEG, 0.5)
    loop = FeedbackLoop(config=unlimited())
    results = run(loop, 6.0, rate=rate, angle=angle, speed=80 * KMH)
    peak, with_angle, with_rate = peak_and_phase(results)
    mf_at_two_degrees = abs(loop.config.front_tire.side_slip(
        2 * DEG, 1962.0, 250e3)[1])
    assert 1.0 < peak / mf_at_two_degrees < 2.0  # 24.4 N m
    assert with_angle < 0.0 and abs(with_angle) > 1.8 * abs(with_rate)
    paper = FeedbackLoop(config=unlimited(aligning=False))
    paper_peak, paper_angle, paper_rate = peak_and_phase(
        run(paper, 6.0, rate=rate, angle=angle, speed=80 * KMH))
    assert paper_peak < 1.0 and abs(paper_rate) > 5 * abs(paper_angle)
    # the sum: contact patch + M_z - trail F_y, with the signs of a centring
    # tire: steering left (angle > 0) gives F_y > 0 and M_z < 0
    trail = loop.config.mechanical_trail
    for result in results:
        assert result.road_wheel_moment == pytest.approx(
            result.moment + result.aligning_moment
            - trail * result.lateral_force, abs=1e-12)
    left = results[round(2.5 / PERIOD)]  # the angle's crest, 2 deg left
    assert left.lateral_force > 0 and left.aligning_moment < 0
    assert left.slip_angle < 0  # ISO-W: the wheel moves to its right


SPEEDS_KMH = (0, 5, 10, 20, 40, 80, 120)


def test_parking_to_motorway_is_continuous_without_dead_band_or_spike():
    # Peak moment of the 2 deg, 0.5 Hz steer (docs/model.md): 66.4, 13.9,
    # 8.6, 7.2, 11.2, 24.4, 28.1 N m at the speeds above.
    angle, rate = sine_steer(2 * DEG, 0.5)
    peaks = []
    for kmh in SPEEDS_KMH + (1, 2, 3, 15, 25, 30, 50, 60, 70, 100):
        results = run(FeedbackLoop(config=unlimited()), 4.0, rate=rate,
                      angle=angle, speed=kmh * KMH)
        peaks.append((kmh, peak_and_phase(results)[0]))
    peaks.sort()
    values = [peak for _, peak in peaks]
    assert values[0] == pytest.approx(LIMIT * math.tanh(
        K * 2 * 2 * DEG / LIMIT), rel=0.05)  # standstill: the twist's
    assert min(values) > 0.1 * values[0] and min(values) > 5.0  # no dead band
    assert max(values) == values[0]  # no spike above parking
    for (_, a), (_, b) in zip(peaks, peaks[1:]):  # no step between speeds
        assert 0.6 < b / a < 1.5
    paper = FeedbackLoop(config=unlimited(aligning=False))
    paper_peak = peak_and_phase(run(paper, 4.0, rate=rate, angle=angle,
                                    speed=20 * KMH))[0]
    assert paper_peak < 0.5 * dict(peaks)[20]


def test_driving_straight_gives_no_pull():
    # the pair of mirrored tires cancels the file's ply-steer and conicity
    loop = FeedbackLoop(config=unlimited())
    result = run(loop, 2.0, rate=0.0, angle=0.0, speed=100 * KMH)[-1]
    assert result.road_wheel_moment == 0.0 and result.lateral_force == 0.0


# -- combined friction ----------------------------------------------------------
def test_a_held_side_force_lowers_the_limit_the_twist_saturates_at():
    # Roll in a turn (odometry: 2.3 deg of front slip), stop: the deflected
    # tire keeps its side force, so steering at standstill loads the twist
    # to M = -s L tanh(K angle / (s L)), s of eq C1.
    def limit_after_turn(combined):
        loop = FeedbackLoop(config=unlimited(slip_source='odometry',
                                             combined_friction=combined))
        run(loop, 2.0, rate=0.0, angle=0.0, speed=5.0,
            odometry=(5.0, -0.2, 0.0))
        run(loop, 0.1, rate=0.0, angle=0.0, odometry=(0.0, 0.0, 0.0),
            start=2.0)
        held = loop.last.lateral_force
        steered = run(loop, 2.0, rate=20 * DEG,
                      angle=lambda t: 20 * DEG * (t - 2.1),
                      odometry=(0.0, 0.0, 0.0), start=2.1)
        return loop, held, steered
    loop, held, steered = limit_after_turn(True)
    at = loop.config.front_tire.at_load(1962.0, 250e3)
    scale = combined_limit_scale(held, 1962.0, at.friction_coefficient)
    assert held == pytest.approx(965.2, abs=0.1) and scale < 0.83
    for i, result in enumerate(steered, start=1):  # i ticks of steering
        expected = -scale * LIMIT * math.tanh(
            K * 20 * DEG * i * PERIOD / (scale * LIMIT))
        assert result.moment == pytest.approx(expected, rel=1e-9)
        assert result.lateral_force == held  # the patch holds
    assert steered[-1].moment == pytest.approx(-scale * LIMIT)  # 56.8 N m
    _, _, free = limit_after_turn(False)
    assert free[-1].moment == pytest.approx(-LIMIT)  # 68.5 N m


@pytest.mark.parametrize('slip_deg, peak', [(0, 46.7), (2, 41.5), (4, 30.5),
                                            (6, 21.6)])
def test_in_a_turn_the_contact_patch_moment_saturates_lower(slip_deg, peak):
    # At 1 m/s with the front sliding at slip_deg (odometry), a 30 deg/s
    # steer for 1 s: the side force takes friction from the patch.
    def run_turn(combined):
        loop = FeedbackLoop(config=unlimited(slip_source='odometry',
                                             combined_friction=combined))
        motion = (1.0, -math.tan(slip_deg * DEG), 0.0)
        run(loop, 1.0, rate=0.0, angle=0.0, speed=1.0, odometry=motion)
        steered = run(loop, 1.0, rate=30 * DEG,
                      angle=lambda t: 30 * DEG * (t - 1.0), speed=1.0,
                      odometry=motion, start=1.0)
        return min(r.moment for r in steered)
    assert run_turn(True) == pytest.approx(-peak, abs=0.05)
    assert run_turn(False) == pytest.approx(-47.16, abs=0.05)


# -- the slip sources ---------------------------------------------------------
def test_auto_takes_odometry_while_fresh_and_hands_over_without_a_step():
    angle, rate = sine_steer(2 * DEG, 0.5)
    speed = 60 * KMH
    loop = FeedbackLoop(config=unlimited(input_timeout=0.05,
                                         motion_timeout=0.05))
    model_run = run(loop, 2.0, rate=rate, angle=angle, speed=speed)
    assert model_run[-1].slip_source == 'model'
    vehicle = loop.road_wheel.vehicle

    def measured(t):  # the model's own motion, as odometry would say it
        lateral, yaw_rate, _, _ = vehicle.state
        return speed, lateral, yaw_rate
    with_odometry = run(loop, 1.0, rate=rate, angle=angle, speed=speed,
                        odometry=measured, start=2.0)
    silent = run(loop, 1.0, rate=rate, angle=angle, speed=speed, start=3.0)
    results = model_run + with_odometry + silent
    sources = [r.slip_source for r in results]
    assert sources[2500] == 'odometry' and sources[-1] == 'model'
    assert 'odometry' not in results[-1].stale
    steps = [abs(b.road_wheel_moment - a.road_wheel_moment)
             for a, b in zip(results, results[1:])]
    switches = [i for i in range(2, len(sources))
                if sources[i] != sources[i - 1]]
    # trusted 25 ms after its first message, stale 50 ms after its last
    assert switches == [2026, 3050]
    for i in switches:
        # a tick's change at a hand-over is that of the steering around it
        assert max(steps[i - 6:i + 5]) < 1.2 * max(steps[i - 106:i - 6])


def test_odometry_only_fades_without_odometry_and_model_ignores_it():
    loop = FeedbackLoop(config=unlimited(slip_source='odometry'))
    results = run(loop, 0.5, rate=0.0, angle=0.0, speed=10.0)
    assert ODOMETRY in results[-1].stale and results[-1].fade == 0.0
    loop = FeedbackLoop(config=unlimited(slip_source='model'))
    results = run(loop, 0.5, rate=0.0, angle=2 * DEG, speed=10.0,
                  odometry=(10.0, 5.0, 1.0))
    assert results[-1].slip_source == 'model' and not results[-1].stale


def test_steering_left_at_speed_centres_from_odometry():
    # going straight at 20 m/s, the wheel steered 1 deg left: V_cy < 0
    loop = FeedbackLoop(config=unlimited(slip_source='odometry'))
    result = run(loop, 1.0, rate=0.0, angle=1 * DEG, speed=20.0,
                 odometry=(20.0, 0.0, 0.0))[-1]
    assert result.slip_angle == pytest.approx(-1 * DEG, rel=1e-9)
    assert result.lateral_force > 0 and result.aligning_moment < 0
    assert result.road_wheel_moment < result.aligning_moment < 0


def test_reversing_moves_the_trail_and_the_speed_sign_change_is_smooth():
    # The speed swept from +2 to -2 m/s, straight back along x, the wheel
    # held 3 deg left.  Forwards the wheel slides to its right, backwards
    # to its left: F_y changes sign through the transient slip, and the
    # pneumatic trail moves with the rolling direction, so M_z centres
    # both ways (fading out below VXLOW), while -trail F_y (the caster)
    # centres forwards and turns the wheel further backwards.
    def speed(t):
        return 2.0 - 2.0 * max(t - 1.0, 0.0)
    loop = FeedbackLoop(config=unlimited(slip_source='odometry'))
    run(loop, 1.0, rate=0.0, angle=3 * DEG, speed=speed,
        odometry=lambda t: (speed(t), 0.0, 0.0))  # settled at 2 m/s
    results = run(loop, 2.0, rate=0.0, angle=3 * DEG, speed=speed,
                  odometry=lambda t: (speed(t), 0.0, 0.0), start=1.0)
    forwards, standing, backwards = results[500], results[1000], results[-1]
    assert forwards.lateral_force > 0 > backwards.lateral_force
    assert forwards.aligning_moment < 0 and backwards.aligning_moment < 0
    assert standing.aligning_moment == 0.0
    trail = loop.config.mechanical_trail
    assert -trail * forwards.lateral_force < 0 < \
        -trail * backwards.lateral_force
    for a, b in zip(results, results[1:]):
        assert abs(b.road_wheel_moment - a.road_wheel_moment) < 0.1
        assert abs(b.lateral_force - a.lateral_force) < 10.0


def test_odometry_is_checked_counted_and_goes_stale():
    loop = FeedbackLoop(config=FeedbackConfig(max_speed=50.0,
                                              max_yaw_rate=2.0))
    assert loop.on_odometry(10.0, 0.5, 0.1, 0.0) is None
    assert loop.on_odometry(float('nan'), 0.0, 0.0, 0.001) == 'not finite'
    assert loop.on_odometry(10.0, 60.0, 0.0, 0.001) == 'out of range'
    assert loop.on_odometry(10.0, 0.0, 2.5, 0.001) == 'out of range'
    assert loop.on_odometry(10.0, 0.0, float('inf'), 0.001) == 'not finite'
    assert loop.on_odometry(10.0, 'x', 0.0, 0.001) == 'not a number'
    assert loop.on_odometry(10.0, 0.0, 0.0, float('nan')) == 'bad time'
    state = loop.inputs[ODOMETRY]
    assert state.rejected == {'not finite': 2, 'out of range': 2,
                              'not a number': 1, 'bad time': 1}
    assert (state.value, state.lateral_speed, state.yaw_rate,
            state.accepted) == (10.0, 0.5, 0.1, 1)
    # trusted once messages have kept coming for 50 ms, stale 0.1 s after
    assert not state.is_fresh(0.0, 0.1)
    for i in range(1, 7):
        loop.on_odometry(10.0, 0.5, 0.1, i * 0.01)
    assert state.is_fresh(0.06, 0.1) and not state.is_fresh(0.17, 0.1)


# -- the loop against the joined continuous system ----------------------------
def joined_reference(loop, speed, angle, rate, duration):
    """
    Road-wheel moment of the continuous system, inputs held per tick.

    States: the contact-patch moment (eqs 27-28, its limit scaled by eq C1
    of the side force) and the single-track vehicle (eqs V1-V5), each tick
    interval solved by Radau with the tick's angle, rate and speed.
    """
    config, tire = loop.config, loop.model.tire
    twist = loop.model.twist_parameters
    friction = config.front_tire.at_load(
        tire.vertical_load, tire.pressure).friction_coefficient
    vehicle, a = loop.road_wheel.vehicle, config.front_axle_distance

    def forces(state, steer):
        along = speed * math.cos(steer) + (
            state[1] + a * state[2]) * math.sin(steer)
        return pair_forces(config, tire, state[3], along)

    def rhs(t, state, steer_rate, steer):
        scale = combined_limit_scale(forces(state, steer)[0],
                                     tire.vertical_load, friction)
        params = TwistParameters(twist.half_length,
                                 twist.moment_limit * scale,
                                 twist.torsional_stiffness)
        return [moment_rate(state[0], steer_rate, speed, params),
                *vehicle.rate(state[1:], steer, speed)]
    state, moments = np.zeros(5), [0.0]
    for k in range(1, round(duration / PERIOD) + 1):
        t = k * PERIOD
        state = integrate.solve_ivp(
            rhs, (t - PERIOD, t), state, method='Radau', rtol=1e-8,
            atol=1e-10, args=(rate(t), angle(t))).y[:, -1]
        force, moment = forces(state, angle(t))
        moments.append(state[0] + moment - config.mechanical_trail * force)
    return np.array(moments)


@pytest.mark.parametrize('speed_kmh, duration', [(0, 1.0), (5, 1.0),
                                                 (40, 1.0), (120, 0.5),
                                                 (300, 0.25)])
def test_the_loop_follows_the_joined_system_at_every_speed(speed_kmh,
                                                           duration):
    # 2 deg, 0.5 Hz (0.2 deg at 300 km/h); the shipped 1 ms step.  The
    # largest error seen is 1e-7 of the peak (docs/model.md).
    amplitude = (2 if speed_kmh <= 120 else 0.2) * DEG
    angle, rate = sine_steer(amplitude, 0.5)
    loop = FeedbackLoop(config=unlimited())
    speed = speed_kmh * KMH
    ticks = run(loop, duration + PERIOD, rate=rate, angle=angle, speed=speed)
    ours = np.array([r.road_wheel_moment for r in ticks])
    reference = joined_reference(loop, speed, angle, rate, duration)
    assert np.abs(ours - reference).max() < 1e-5 * np.abs(reference).max()
    assert ticks[-1].slip_source == 'model'


# -- any input, any timing ------------------------------------------------------
small = st.floats(min_value=-200.0, max_value=200.0)
event = st.one_of(
    INPUTS, TICKS, COMMANDS,
    st.tuples(st.sampled_from(['angle', 'speed']), small),
    st.tuples(st.just('odometry'), st.tuples(ANYTHING, ANYTHING, ANYTHING)),
    st.tuples(st.just('odometry'), st.tuples(small, small, small)),
    st.tuples(st.just('tire'), st.fixed_dictionaries({
        'friction_coefficient': st.floats(0.05, 2.0),
        'vertical_load': st.floats(100.0, 8000.0),
        'pressure': st.floats(1e5, 5e5)})),
    st.tuples(st.just('config'), st.fixed_dictionaries({
        'aligning': st.booleans(), 'combined_friction': st.booleans(),
        'slip_source': st.sampled_from(['auto', 'odometry', 'model']),
        'mechanical_trail': st.floats(-0.1, 0.1),
        'relaxation_length': st.sampled_from([0.0, 0.01, 1.0])})),
)


def at_speed_invariants(loop, result):
    """Check the at-speed outputs: finite, bounded, summed as stated."""
    assert all(math.isfinite(x) for x in result[9:13]), result
    if not loop.config.aligning:
        assert result.road_wheel_moment == result.moment
        return
    assert result.road_wheel_moment == pytest.approx(
        result.moment + result.aligning_moment
        - loop.config.mechanical_trail * result.lateral_force,
        rel=1e-12, abs=1e-9)
    assert abs(result.slip_angle) <= 80 * DEG + 1e-12
    tire = loop.model.tire  # the file's tire on this road (its LMUY)
    peak = road_tires(loop.config, tire.friction_coefficient)[0].at_load(
        tire.vertical_load, tire.pressure).peak_force
    assert abs(result.lateral_force) <= 2.0 * peak


@settings(max_examples=300, deadline=None)
@given(st.lists(event, min_size=20, max_size=300))
def test_invariants_hold_with_the_tire_at_speed(events):
    loop = FeedbackLoop(config=FeedbackConfig(
        gain=0.5, max_torque=4.0, hard_max_torque=6.0, slew_rate=100.0,
        max_substeps=20, steering_system=False))
    drive(loop, events, at_speed_invariants)
    assert loop.road_wheel.failed_steps == 0


def test_the_vehicle_tire_is_the_magic_formula_at_any_load():
    # The vehicle model's tires at the load transfer's loads: linear on a
    # grid of 1 % of the static load, exact at the static load.
    tire = FeedbackConfig().front_tire
    vehicle_tire = VehicleTire(tire, 1962.0)
    for load in (0.0, 13.7, 955.5, 1962.0, 2400.3, 3900.0):
        for alpha in (-0.2, -0.02, 0.0, 0.01, 0.1):
            exact = tire.at_load(load)(alpha, 1.0)
            force, moment = vehicle_tire.side_slip(alpha, load)
            assert force == pytest.approx(exact[0], rel=1e-4, abs=0.05)
            assert moment == pytest.approx(exact[1], rel=1e-3, abs=0.005)
    assert vehicle_tire.side_slip(0.05, 1962.0) == tire.at_load(1962.0)(
        0.05, 1.0)
