# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The single-track model: analytic steady state, Radau, bounds, bad input."""

import math
import os
import random

import numpy as np
import pytest
from scipy import integrate
from steer_feedback.model import (MagicFormulaTire, VehicleModel,
                                  VehicleParameters)
from steer_feedback.model.contact_patch import GRAVITY
from steer_feedback.model.phi import phi_step
from support import REPO
from support.two_track import axle_forces, two_track_limit
from test_slip import SimpleTire

KMH = 1.0 / 3.6
DEG = math.pi / 180.0
PARAMS = VehicleParameters()
TIR = os.path.join(REPO, 'config', 'tires', 'paper_145_60R13.tir')


def test_defaults_are_a_small_car_on_table_one_front_tires():
    assert PARAMS.mass == 610.0 + 75.0  # kerb + driver
    assert PARAMS.wheelbase == pytest.approx(2.46, abs=1e-12)
    # each front tire carries Table I's 200 kg
    assert PARAMS.front_axle_load == pytest.approx(2 * 200 * 9.81, abs=0.1)
    assert PARAMS.front_axle_load + PARAMS.rear_axle_load == pytest.approx(
        PARAMS.mass * GRAVITY, rel=1e-15)
    # openpilot's Civic-scaled yaw inertia: 2500 kg m^2 at 1462 kg, 2.70 m
    assert PARAMS.yaw_inertia == pytest.approx(
        2500.0 * 685.0 * 2.46 ** 2 / (1462.0 * 2.70 ** 2), abs=0.5)
    model = VehicleModel(SimpleTire())
    assert model.outputs.front_vertical_load == pytest.approx(1962.0,
                                                              abs=0.05)
    assert model.front_relaxation_length == 0.25  # the tire's own


def _understeer_gradient(tire, trail=0.0):
    """
    K [rad per g] of the linear single-track model with axle stiffnesses.

    Without aligning moments K = F_zf / C_f - F_zr / C_r (Pacejka ch. 1).
    With M_z = -t F_y on both axles the yaw balance a F_f - b F_r + M_zf
    + M_zr = 0 moves the axle forces to F_f = m a_y (b + t) / L, F_r = m
    a_y (a - t) / L, and delta - L r / V = F_f / C_f - F_r / C_r gives
        K = K_0 + m g t (1 / C_f + 1 / C_r) / L,
    the aligning-torque term of the understeer gradient in Gillespie's
    "Fundamentals of Vehicle Dynamics" (ch. 6, steady-state cornering: W p
    (C_f + C_r) / (L C_f C_r) for a pneumatic trail p).
    """
    front = -2.0 * tire.cornering_stiffness(PARAMS.front_axle_load / 2.0)
    rear = -2.0 * tire.cornering_stiffness(PARAMS.rear_axle_load / 2.0)
    return (PARAMS.front_axle_load / front - PARAMS.rear_axle_load / rear
            + PARAMS.mass * GRAVITY * trail * (1.0 / front + 1.0 / rear)
            / PARAMS.wheelbase)


def _rolling_share(speed):
    """sign(V) (1 - w(V)), w = (1 + cos(pi V / V_low)) / 2 below V_low."""
    low = PARAMS.low_speed
    weight = 0.5 * (1.0 + math.cos(math.pi * speed / low)) if abs(
        speed) < low else 0.0
    return math.copysign(1.0 - weight, speed)


@pytest.mark.parametrize('speed_kmh', [5, 30, 60, 100, 150, -10, -30, -60])
def test_steady_state_is_the_linear_bicycle_model(speed_kmh):
    # Yaw-rate gain r / delta = V / (L + K V |V| / g) and understeer
    # gradient K (Pacejka ch. 1), with a tire linear in the slip angle and
    # its aligning moment -t F_y in the yaw balance (eq V2): reversing, the
    # trail is ahead (-t), and below low_speed it fades in (eq V8).  No
    # load transfer (cg_height 0), as the linear model has none; a fixed
    # point of the exponential step is exactly a zero of the rate.
    tire = SimpleTire(linear=True)
    model = VehicleModel(tire, parameters=VehicleParameters(cg_height=0.0))
    speed, steer = speed_kmh * KMH, 1e-3
    gradient = _understeer_gradient(
        tire, tire.trail * _rolling_share(speed))
    assert _understeer_gradient(tire) > 0.0  # load-degressive: understeer
    for _ in range(3000):
        out = model.step(steer, speed, 0.01)
    length = PARAMS.wheelbase
    assert out.yaw_rate == pytest.approx(
        speed * steer / (length + gradient * speed * abs(speed) / GRAVITY),
        rel=2e-5)
    assert out.lateral_acceleration == pytest.approx(speed * out.yaw_rate,
                                                     rel=1e-9)
    # delta - L r / V = K a_y / g, and -K a_y / g reversing
    measured = (steer - length * out.yaw_rate / speed) / (
        math.copysign(out.lateral_acceleration, speed) / GRAVITY)
    assert measured == pytest.approx(gradient, rel=2e-3)


def test_signs_in_a_left_turn():
    tire = SimpleTire()
    model = VehicleModel(tire)
    for _ in range(500):
        out = model.step(3 * DEG, 40 * KMH, 0.01)
    assert out.yaw_rate > 0.0 and out.lateral_acceleration > 0.0
    # ISO-W: the wheel slips to its right, the force pushes left and the
    # aligning moment turns the wheel back to the right
    assert out.front_slip_angle < 0.0 and out.rear_slip_angle < 0.0
    assert out.front_lateral_force > 0.0 and out.rear_lateral_force > 0.0
    assert out.front_aligning_moment < 0.0
    # in steady state the transient slip is the kinematic one
    assert out.front_slip_angle == pytest.approx(
        out.front_kinematic_slip_angle, rel=1e-9)
    # the front tires give the tire's forces at half the axle load -+ the
    # front's share of the steady load transfer, 0.6 m V r h / t (eq V7)
    transfer = 0.6 * 685.0 * 40 * KMH * out.yaw_rate * 0.50 / 1.42
    assert 150.0 < transfer < 400.0  # inner 8-20 % lighter
    inner, outer = (tire.side_slip(out.front_slip_angle, 1962.0 + sign
                                   * transfer) for sign in (-1.0, 1.0))
    assert out.front_vertical_load == pytest.approx(1962.0, abs=0.05)
    assert out.front_lateral_force == pytest.approx(
        (inner[0] + outer[0]) / 2, rel=1e-3)
    assert out.front_aligning_moment == pytest.approx(
        (inner[1] + outer[1]) / 2, rel=1e-3)
    # reversing with the wheels left: yaw to the right, same circle
    model.reset()
    for _ in range(500):
        out = model.step(3 * DEG, -10 * KMH, 0.01)
    assert out.yaw_rate < 0.0 and out.lateral_acceleration > 0.0


def _radau(model, state, steer, speed, step):
    solution = integrate.solve_ivp(lambda t, y: model.rate(y, steer, speed),
                                   (0.0, step), state, method='Radau',
                                   rtol=1e-9, atol=1e-13)
    return solution.y[:, -1]


# step [s] -> bound on radau_errors at every speed; the figures are in
# docs/slip_and_vehicle.md.
ERROR_BOUND = {0.001: 3e-5, 0.01: 3e-3}


@pytest.mark.parametrize('speed_kmh', [0, 1, 10, 30, 100, 200, 300, -10,
                                       -30])
@pytest.mark.parametrize('step', [0.001, 0.01])
def test_step_matches_radau_on_held_inputs(speed_kmh, step):
    assert np.all(radau_errors(SimpleTire(), speed_kmh, step)
                  < ERROR_BOUND[step])


@pytest.mark.parametrize('speed_kmh', [0, 10, 100, 300, -10])
@pytest.mark.parametrize('step', [0.001, 0.01])
def test_step_matches_radau_with_the_shipped_tire(speed_kmh, step):
    assert np.all(radau_errors(MagicFormulaTire.from_tir(TIR), speed_kmh,
                               step) < ERROR_BOUND[step])


def radau_errors(tire, speed_kmh, step):
    """
    Largest error of (v_y, r, s_f, s_r) over a run, over each one's peak.

    A 0.5 Hz steer sine (2 deg up to 100 km/h, 0.2 deg above) held per
    step, for 0.5 s at steps under 5 ms and 2 s else; at 0 km/h, the
    ring-down after a wheel-speed drop-out in a 10 deg turn at 20 km/h.
    The reference is Radau (rtol 1e-9) restarted at every step.
    """
    model = VehicleModel(tire)
    speed = speed_kmh * KMH
    if speed_kmh == 0:
        # a wheel-speed drop-out in a 10 deg turn at 20 km/h: the tires
        # ring down against the mass at standstill (eq V5)
        for _ in range(1000):
            model.step(10 * DEG, 20 * KMH, 0.001)
        amplitude, phase = 10 * DEG, 0.5 * math.pi
    else:
        amplitude = 2 * DEG if abs(speed_kmh) <= 100 else 0.2 * DEG
        phase = 0.0
    state = np.array(model.state)
    ours, reference = [], []
    for i in range(round((0.5 if step < 0.005 else 2.0) / step)):
        steer = amplitude * math.sin(math.pi * i * step + phase)
        ours.append(model.step(steer, speed, step)[:2] + model.state[2:])
        state = _radau(model, state, steer, speed, step)
        reference.append(state)
    ours, reference = np.array(ours), np.array(reference)
    return (np.abs(ours - reference).max(axis=0)
            / np.abs(reference).max(axis=0))


def test_phi_step_is_the_exact_flow_of_a_linear_system():
    from scipy import linalg
    rng = np.random.default_rng(7)
    for scale in (0.0, 1e-4, 0.1, 1.0, 30.0, 300.0, 3e4):
        for _ in range(20):
            jacobian = rng.normal(size=(4, 4)) * scale
            jacobian -= np.eye(4) * scale * rng.uniform(0.0, 3.0)
            rate = rng.normal(size=4)
            augmented = np.zeros((5, 5))
            augmented[:4, :4], augmented[:4, 4] = 0.01 * jacobian, 0.01 * rate
            expected = linalg.expm(augmented)[:4, 4]
            got = phi_step(tuple(map(tuple, jacobian)), tuple(rate), 0.01)
            assert got == pytest.approx(expected, rel=1e-10,
                                        abs=1e-12 * np.abs(expected).max())
    with pytest.raises(ValueError, match='out of range'):
        phi_step(((math.inf, 0, 0, 0),) + ((0, 0, 0, 0),) * 3, (0,) * 4, 1.0)


def test_mirrored_pairs_cancel_the_tire_offsets():
    # The shipped file has ply-steer and conicity offsets (F_y = 34 N at
    # zero slip and 1962 N): twice that tire pulls the car to the right at
    # zero steer; a tire and its mirror image do not.
    tire = MagicFormulaTire.from_tir(TIR)
    assert tire.side_slip(0.0, 1962.0)[0] > 30.0
    single = VehicleModel(tire)
    paired = VehicleModel(tire, parameters=VehicleParameters(
        mirrored_pairs=True, cg_height=0.0))  # the pair at equal loads
    for _ in range(1000):
        pull = single.step(0.0, 100 * KMH, 0.01)
        straight = paired.step(0.0, 100 * KMH, 0.01)
    assert pull.yaw_rate < -1e-3 and abs(pull.front_aligning_moment) > 1.0
    assert straight.yaw_rate == 0.0 and straight.front_lateral_force == 0.0
    assert straight.front_aligning_moment == 0.0
    # in a turn: the mean of the tire and its mirror
    for _ in range(500):
        out = paired.step(2 * DEG, 60 * KMH, 0.01)
    left, left_moment = tire.side_slip(out.front_slip_angle, 1962.0)
    right, right_moment = tire.side_slip(-out.front_slip_angle, 1962.0)
    assert out.front_lateral_force == pytest.approx((left - right) / 2,
                                                    rel=1e-3)
    assert out.front_aligning_moment == pytest.approx(
        (left_moment - right_moment) / 2, rel=1e-3)
    with pytest.raises(ValueError, match='mirrored_pairs'):
        VehicleParameters(mirrored_pairs=1)


def test_explicit_euler_diverges_where_the_exponential_step_does_not():
    # At 300 km/h the slip relaxes at V / sigma = 333 /s: Euler at 10 ms
    # multiplies its error by 1 - 3.3 per step.
    model = VehicleModel(SimpleTire())
    speed, step = 300 * KMH, 0.01
    euler = reference = np.zeros(4)
    for _ in range(30):
        euler = euler + step * np.array(model.rate(euler, 0.2 * DEG, speed))
        reference = _radau(model, reference, 0.2 * DEG, speed, step)
        model.step(0.2 * DEG, speed, step)
    assert abs(euler[2]) > 1e3
    assert model.state == pytest.approx(reference, rel=1e-2)


def test_standstill_damping_stops_the_ringing():
    def drop_out(ratio):
        model = VehicleModel(SimpleTire(), parameters=VehicleParameters(
            low_speed_damping_ratio=ratio))
        for _ in range(200):
            model.step(10 * DEG, 20 * KMH, 0.01)
        start = abs(model.outputs.front_lateral_force)
        for _ in range(1000):  # 1 s at standstill
            out = model.step(10 * DEG, 0.0, 0.001)
        return start, out
    start, damped = drop_out(1.0)
    assert start > 400.0
    assert abs(damped.front_lateral_force) < 1e-3 * start
    assert abs(damped.yaw_rate) < 1e-4 and abs(damped.lateral_speed) < 1e-4
    _, ringing = drop_out(0.0)  # the undamped tire-on-mass mode
    assert abs(ringing.front_lateral_force) > 0.01 * start
    # at rest, steering alone moves nothing
    model = VehicleModel(SimpleTire())
    for i in range(1000):
        out = model.step(30 * DEG * math.sin(i / 100), 0.0, 0.001)
    assert out.front_lateral_force == 0.0 and out.yaw_rate == 0.0


@pytest.mark.parametrize('step', [0.001, 0.01, 0.1])
def test_random_driving_stays_finite_and_bounded(step):
    rng = random.Random(int(step * 1e4))
    tire = SimpleTire(relaxation=1e-3)  # a stiff tire: sigma 1 mm
    model = VehicleModel(tire, parameters=VehicleParameters(
        low_speed_damping_ratio=0.0))
    steer, speed = 0.0, 0.0
    for _ in range(round(20.0 / step)):
        steer = max(-0.6, min(0.6, steer + rng.gauss(0.0, 0.05)))
        speed = max(-300 * KMH, min(300 * KMH, speed + rng.gauss(0.0, 3.0)))
        out = model.step(steer, speed, step)
        assert all(math.isfinite(x) for x in out)
        assert abs(out.front_slip_angle) <= 80 * DEG
        assert abs(out.rear_slip_angle) <= 80 * DEG
        assert abs(out.front_lateral_force) <= out.front_vertical_load


def test_substeps_are_shorter_steps():
    one, many = VehicleModel(SimpleTire()), VehicleModel(SimpleTire())
    for _ in range(20):
        one.step(2 * DEG, 50 * KMH, 0.01, substeps=5)
        for _ in range(5):
            many.step(2 * DEG, 50 * KMH, 0.002)
    assert one.state == pytest.approx(many.state, rel=1e-12, abs=1e-15)


def test_bad_input_is_refused_and_the_state_kept():
    model = VehicleModel(SimpleTire())
    model.step(2 * DEG, 50 * KMH, 0.5)
    before, outputs = model.state, model.outputs
    for args in ((math.nan, 10.0, 0.001), (0.0, math.inf, 0.001),
                 (0.0, 10.0, -0.001), (0.0, 10.0, math.nan),
                 (math.pi / 2, 10.0, 0.001), (-2.0, 10.0, 0.001)):
        with pytest.raises(ValueError):
            model.step(*args)
    for substeps in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match='substeps'):
            model.step(0.0, 10.0, 0.001, substeps)
    # speeds past any vehicle: a result is finite, or refused
    for speed in (1e30, -1e200, 1.7e308):
        try:
            out = model.step(0.1, speed, 0.001)
        except ValueError as error:
            assert 'state kept' in str(error)
            assert model.state == before and model.outputs == outputs
        else:
            assert all(math.isfinite(x) for x in out)
            model.reset()
            model.step(2 * DEG, 50 * KMH, 0.5)
            before, outputs = model.state, model.outputs


def test_configure_refuses_unusable_tires_and_keeps_the_old_ones():
    model = VehicleModel(SimpleTire())
    model.step(2 * DEG, 50 * KMH, 0.5)
    before = model.state
    for tire, match in ((SimpleTire(pky1=15.0), 'front tire cornering'),
                        (SimpleTire(relaxation=None, unloaded_radius=None),
                         'front relaxation length'),
                        (SimpleTire(relaxation=-0.2), 'front relaxation')):
        with pytest.raises(ValueError, match=match):
            model.configure(tire)
    assert model.state == before and model.front_relaxation_length == 0.25
    with pytest.raises(ValueError, match='rear tire'):
        model.configure(SimpleTire(), SimpleTire(pky1=0.0))
    with pytest.raises(TypeError):
        model.configure(SimpleTire(), parameters={'mass': 700.0})
    # no relaxation length in the tire: its radius
    model.configure(SimpleTire(relaxation=None))
    assert model.front_relaxation_length == 0.2521
    assert model.state == before  # the motion carries over
    model.configure(SimpleTire(), parameters=VehicleParameters(
        front_relaxation_length=0.4))
    assert model.front_relaxation_length == 0.4
    assert model.rear_relaxation_length == 0.25


@pytest.mark.parametrize('field, value', [
    ('mass', 0.0), ('yaw_inertia', -1.0), ('front_axle_distance', math.nan),
    ('rear_axle_distance', math.inf), ('front_relaxation_length', 0.0),
    ('slip_angle_limit', 2.0), ('low_speed_damping_ratio', -0.1),
    ('low_speed', 0.0), ('mass', '700'),
])
def test_invalid_parameters_name_field_and_value(field, value):
    with pytest.raises(ValueError) as error:
        VehicleParameters(**{field: value})
    assert field in str(error.value)
    assert repr(value) in str(error.value)


# -- against a two-track steady state (support/two_track.py) ------------
def _ramp_peak(tire, parameters, speed):
    """Peak a_y [m/s^2] of a 30 s steer ramp from 0 to 10 deg."""
    model = VehicleModel(tire, parameters=parameters)
    step, peak = 0.002, 0.0
    for k in range(round(30.0 / step)):
        out = model.step(10 * DEG * k / 15000, speed, step)
        peak = max(peak, out.lateral_acceleration)
    return peak


def test_the_dry_limit_is_the_two_track_balance_s():
    # Issue 19: with the static loads the single-track motion's limit was
    # 5.5 % above the two-track one (the loads the steered axle uses);
    # with eq V7's loads the ramp peaks at the two-track limit.
    tire = MagicFormulaTire.from_tir(TIR)
    speed = 60 * KMH
    limit = two_track_limit(tire, speed)
    assert 0.80 * GRAVITY < limit < 0.85 * GRAVITY
    paired = VehicleParameters(mirrored_pairs=True)
    assert _ramp_peak(tire, paired, speed) == pytest.approx(limit, rel=2e-3)
    static = _ramp_peak(tire, VehicleParameters(mirrored_pairs=True,
                                                cg_height=0.0), speed)
    assert static == pytest.approx(two_track_limit(tire, speed, False),
                                   rel=2e-3)
    assert static > 1.04 * limit


def _linear_axle(tire, load):
    """Axle stiffness C [N/rad] and pneumatic trail t [m] at small slip."""
    h = 1e-5
    force, moment = axle_forces(tire, np.array([-h, h]), load, 0.0)
    slope = (force[1] - force[0]) / (2 * h)
    return slope, -(moment[1] - moment[0]) / (2 * h) / slope


def test_aligning_moments_add_the_understeer_of_their_trails():
    # Issue 19: the tires' M_z enter the yaw balance (eq V2).  In the
    # steady state of a linear axle, F = C alpha and M_z = -t F, the yaw
    # balance (a - t_f) F_f = (b + t_r) F_r gives
    #   K = m g ((b + t_r) / |C_f| - (a - t_f) / |C_r|) / (L - t_f + t_r),
    # which for t_f = t_r = t is K_0 + m g t (1/|C_f| + 1/|C_r|) / L
    # (Gillespie's aligning-torque understeer).  The shipped tire's
    # slopes at zero slip, by finite differences of the file's tire.
    tire = MagicFormulaTire.from_tir(TIR)
    stiff_f, trail_f = _linear_axle(tire, PARAMS.front_axle_load / 2)
    stiff_r, trail_r = _linear_axle(tire, PARAMS.rear_axle_load / 2)
    mass_g, a, b = PARAMS.mass * GRAVITY, 1.0235, 1.4365
    length = a + b
    plain = mass_g * (b / -stiff_f - a / -stiff_r) / length
    expected = mass_g * ((b + trail_r) / -stiff_f - (a - trail_f) / -stiff_r
                         ) / (length - trail_f + trail_r)
    # the shipped file: trails of 2-3 cm, about 0.0025 rad/g (issue 19)
    assert 0.015 < trail_r < trail_f < 0.035
    assert 0.0015 < expected - plain < 0.0035
    # docs/slip_and_vehicle.md's figures: K_0, the trails' part, K
    assert (plain, expected - plain, expected) == pytest.approx(
        (0.0093, 0.0024, 0.0117), abs=5e-5)
    model = VehicleModel(tire, parameters=VehicleParameters(
        mirrored_pairs=True, cg_height=0.0))
    speed, steer = 100 * KMH, 1e-3
    for _ in range(1000):
        out = model.step(steer, speed, 0.01)
    measured = (steer - length * out.yaw_rate / speed) / (
        out.lateral_acceleration / GRAVITY)
    assert measured == pytest.approx(expected, rel=5e-3)
    assert measured - plain > 0.0  # the aligning moments understeer
