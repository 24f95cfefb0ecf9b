# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The steered axle against hand calculations and a brute-force rotation."""

from dataclasses import replace
import math

import numpy as np
import pytest
from scipy import optimize
from steer_feedback.model import AxleGeometry, contact_patch, TireParameters
from steer_feedback.model.axle import (ackermann_levers, axle_kinematics,
                                       gravity_centring_moment,
                                       road_wheel_angles, steering_axis_moment,
                                       steering_axis_rotation, wheel_loads)

DEG = math.pi / 180.0
GEOMETRY = AxleGeometry()
LOCK = 1.4 * 2 * math.pi / 15.2  # road-wheel lock at the default ratio


def test_defaults_are_the_documented_small_car():
    g = GEOMETRY
    assert (g.wheelbase, g.track_width) == (2.34, 1.42)  # Toyota Aygo
    assert g.static_front_axle_load == pytest.approx(2 * 200 * 9.81)
    assert (g.caster_angle, g.kingpin_inclination) == pytest.approx(
        (2 * DEG, 17 * DEG))
    assert -0.003 <= g.scrub_radius <= 0.019  # docs/references.md range
    # Loaded radius: Table I's D/2 less the deflection of eq 1 at 1962 N.
    tire = TireParameters()
    loaded = tire.diameter / 2 - contact_patch(tire).deflection
    assert g.wheel_radius == pytest.approx(loaded, abs=5e-5)
    # Trail from the caster, R tan(caster), within docs/references.md's 7-9 mm.
    assert g.mechanical_trail is None
    assert g.trail == pytest.approx(g.wheel_radius * math.tan(2 * DEG))
    assert 0.007 <= g.trail <= 0.009
    assert replace(g, mechanical_trail=0.02).trail == 0.02


@pytest.mark.parametrize('name, value', [
    ('wheelbase', 0.0), ('wheelbase', math.nan), ('track_width', -1.0),
    ('wheel_radius', math.inf), ('cg_height', 0.0),
    ('static_front_axle_load', -1.0), ('ackermann_percentage', 250.0),
    ('ackermann_percentage', math.nan), ('caster_angle', 0.6),
    ('kingpin_inclination', -0.8), ('scrub_radius', 0.3),
    ('mechanical_trail', math.nan), ('mechanical_trail', -0.5),
    ('front_weight_fraction', 0.0), ('front_weight_fraction', 1.5),
    ('front_roll_stiffness_share', -0.1), ('cg_height', True),
    ('wheelbase', '2.3'),
])
def test_bad_geometry_is_refused_naming_the_field(name, value):
    with pytest.raises(ValueError, match=name):
        AxleGeometry(**{name: value})


@pytest.mark.parametrize('mean', [0.05, 0.3, LOCK, -0.4])
def test_true_ackermann_turns_both_wheels_about_one_rear_axle_point(mean):
    g = replace(GEOMETRY, ackermann_percentage=100.0)
    left, right = road_wheel_angles(mean, g)
    half = g.track_width / 2
    # Each wheel's axle line (normal to the wheel through its centre, at
    # x = L, y = +-h) meets the rear-axle line x = 0 at y = +-h + L / tan.
    centre_left = half + g.wheelbase / math.tan(left)
    centre_right = -half + g.wheelbase / math.tan(right)
    assert centre_left == pytest.approx(centre_right, rel=1e-12)
    assert (left + right) / 2 == pytest.approx(mean, rel=1e-14)
    inner, outer = (left, right) if mean > 0 else (right, left)
    assert abs(inner) > abs(mean) > abs(outer)


def test_parallel_steer_and_blends_keep_the_mean():
    assert road_wheel_angles(0.3, replace(GEOMETRY, ackermann_percentage=0.0)
                             ) == (0.3, 0.3)
    full = road_wheel_angles(0.3, replace(GEOMETRY,
                                          ackermann_percentage=100.0))
    half = road_wheel_angles(0.3, replace(GEOMETRY,
                                          ackermann_percentage=50.0))
    assert half == pytest.approx(((full[0] + 0.3) / 2, (full[1] + 0.3) / 2),
                                 rel=1e-14)
    left, right = road_wheel_angles(-0.3, GEOMETRY)
    assert (left, right) == pytest.approx(
        tuple(-a for a in reversed(road_wheel_angles(0.3, GEOMETRY))),
        rel=1e-14)
    assert road_wheel_angles(0.0, GEOMETRY) == (0.0, 0.0)


@pytest.mark.parametrize('percentage', [0.0, 60.0, 100.0, -50.0])
@pytest.mark.parametrize('mean', [0.0, 0.2, -LOCK, 0.9])
def test_ackermann_levers_are_the_derivatives_and_sum_to_two(percentage,
                                                             mean):
    g = replace(GEOMETRY, ackermann_percentage=percentage)
    h = 1e-6
    ahead, behind = road_wheel_angles(mean + h, g), road_wheel_angles(
        mean - h, g)
    levers = ackermann_levers(mean, g)
    for i in (0, 1):
        assert levers[i] == pytest.approx((ahead[i] - behind[i]) / (2 * h),
                                          rel=1e-8)
    assert sum(levers) == pytest.approx(2.0, rel=1e-14)
    if mean == 0.0:
        assert levers == pytest.approx((1.0, 1.0), rel=1e-14)


def test_mean_angle_out_of_range_is_refused():
    for bad in (math.nan, math.inf, 1.6, -2.0):
        with pytest.raises(ValueError, match='mean_road_wheel_angle'):
            road_wheel_angles(bad, GEOMETRY)
        with pytest.raises(ValueError, match='mean_road_wheel_angle'):
            ackermann_levers(bad, GEOMETRY)


def test_lateral_load_transfer_by_hand():
    g = GEOMETRY
    assert wheel_loads(3924.0, 0.0, g) == (1962.0, 1962.0)
    # 0.3 g to the left: m = 3924 / (9.81 * 0.6) = 666.67 kg; the front's
    # share 0.6 of m a h / t = 0.6 * 666.67 * 2.943 * 0.5 / 1.42 = 414.51 N.
    transfer = 0.6 * (3924.0 / (9.81 * 0.6)) * (0.3 * 9.81) * 0.5 / 1.42
    assert transfer == pytest.approx(414.51, abs=0.01)
    left, right = wheel_loads(3924.0, 0.3 * 9.81, g)
    assert (left, right) == pytest.approx((1962.0 - transfer,
                                           1962.0 + transfer), rel=1e-14)
    assert right > left  # a left turn loads the right (outer) wheel
    assert wheel_loads(3924.0, -0.3 * 9.81, g) == pytest.approx(
        (right, left), rel=1e-14)
    # The share is a parameter: all on the rear, none on the front.
    assert wheel_loads(3924.0, 3.0, replace(
        g, front_roll_stiffness_share=0.0)) == (1962.0, 1962.0)


@pytest.mark.parametrize('lateral_acceleration', np.linspace(-30, 30, 61))
def test_loads_sum_to_the_axle_load_and_never_go_negative(
        lateral_acceleration):
    left, right = wheel_loads(3924.0, float(lateral_acceleration), GEOMETRY)
    assert left + right == pytest.approx(3924.0, rel=1e-15)
    assert left >= 0.0 and right >= 0.0


def test_the_inner_wheel_lifts_past_the_tipping_acceleration():
    # Lift-off when 0.6 m a h / t = F/2: a = t g / (2 h) = 13.93 m/s^2.
    tipping = 1.42 * 9.81 / (2 * 0.5)
    assert wheel_loads(3924.0, tipping * 1.0001, GEOMETRY) == (0.0, 3924.0)
    assert wheel_loads(3924.0, -tipping * 2, GEOMETRY) == (3924.0, 0.0)
    assert wheel_loads(3924.0, tipping * 0.999, GEOMETRY)[0] > 0.0


def test_bad_load_inputs_are_refused():
    with pytest.raises(ValueError, match='axle_load'):
        wheel_loads(-1.0, 0.0, GEOMETRY)
    with pytest.raises(ValueError, match='lateral_acceleration'):
        wheel_loads(3924.0, math.nan, GEOMETRY)


def forces(side_force=0.0, aligning_moment=0.0, contact_patch_moment=0.0,
           vertical_load=0.0):
    """Return steering_axis_moment's keyword arguments for one tire."""
    return {'side_force': side_force, 'aligning_moment': aligning_moment,
            'contact_patch_moment': contact_patch_moment,
            'vertical_load': vertical_load}


def test_side_force_on_the_trail_by_hand():
    g = replace(GEOMETRY, mechanical_trail=0.02)
    for side in ('left', 'right'):
        m = steering_axis_moment(side, 0.0, **forces(1000.0), geometry=g)
        # F_y = 1000 N to the left, 20 mm behind the axis: 20 N m to the
        # right.
        assert m.trail == pytest.approx(-20.0, rel=1e-14)
        assert m.total == m.trail
    m = steering_axis_moment('left', 0.1, **forces(-500.0),
                             geometry=GEOMETRY)
    assert m.trail == pytest.approx(500.0 * GEOMETRY.trail, rel=1e-14)


def test_the_parts_add_up_and_pass_through():
    m = steering_axis_moment('right', 0.2, **forces(800.0, -12.5, -30.0,
                                                    2100.0),
                             geometry=GEOMETRY)
    assert (m.aligning, m.contact_patch) == (-12.5, -30.0)
    assert m.gravity_centring == gravity_centring_moment('right', 0.2,
                                                         2100.0, GEOMETRY)
    assert m.total == pytest.approx(
        m.aligning + m.contact_patch + m.trail + m.gravity_centring,
        rel=1e-15)


def test_gravity_centring_is_zero_at_the_centre():
    load = 1962.0
    left = gravity_centring_moment('left', 0.0, load, GEOMETRY)
    right = gravity_centring_moment('right', 0.0, load, GEOMETRY)
    assert left + right == 0.0
    # Each side alone: F_z (e x W)_z = -F_z (d tan(caster) + t tan(KPI))
    # / N with N = sqrt(1 + tan^2 caster + tan^2 KPI), a tie-rod preload,
    # about the axis; referred to the road-wheel angle by dphi/ddelta =
    # 1 / e_z = N at the centre.
    tc, tk = math.tan(2 * DEG), math.tan(17 * DEG)
    by_hand = -load * (0.010 * tc + GEOMETRY.trail * tk)
    assert left == pytest.approx(by_hand, rel=1e-12)
    assert by_hand == pytest.approx(-5.67, abs=0.01)
    # Without caster and trail each side is zero by itself.
    plain = replace(GEOMETRY, caster_angle=0.0)
    assert gravity_centring_moment('left', 0.0, load, plain) == 0.0


def test_gravity_centring_at_lock_by_hand():
    # Kingpin inclination only (no caster, no trail): the wheel centre W
    # = (0, d, R) swings about e = (0, -sin k, cos k) and the wheel
    # cambers, n_z = -s (1 - cos p), s = sin k cos k; by hand
    #   M = -F sin k (R sin k + d cos k) sin p                (the centre)
    #       + F R s^2 (1 - cos p) sin p / sqrt(1 - n_z^2)     (the camber)
    # at p = lock = 33.16 deg: -24.846 + 3.254 = -21.59 N m.  The heading
    # delta of the turned wheel: its spin axis (0, 1, 0) turns to n_x =
    # -cos k sin p, n_y = cos p + sin^2 k (1 - cos p), tan delta = -n_x /
    # n_y; the moment conjugate to delta is M dp/ddelta.
    g = replace(GEOMETRY, caster_angle=0.0)
    load, k, d, r, p = 1962.0, 17 * DEG, 0.010, 0.2381, LOCK
    s = math.sin(k) * math.cos(k)
    camber = r * s * s * (1 - math.cos(p)) * math.sin(p) / math.sqrt(
        1 - (s * (1 - math.cos(p))) ** 2)
    by_hand = load * (camber - math.sin(k) * (
        r * math.sin(k) + d * math.cos(k)) * math.sin(p))
    assert by_hand == pytest.approx(-21.59, abs=0.01)
    across = math.cos(k) * math.sin(p)
    along = math.cos(p) + math.sin(k) ** 2 * (1 - math.cos(p))
    delta = math.atan2(across, along)
    rate = (math.cos(k) * math.cos(p) * along + across * math.cos(k) ** 2
            * math.sin(p)) / (across ** 2 + along ** 2)  # ddelta/dp
    assert delta == pytest.approx(31.57 * DEG, abs=0.01 * DEG)
    assert by_hand / rate == pytest.approx(-22.85, abs=0.01)
    for side in ('left', 'right'):
        assert steering_axis_rotation(side, delta, g) == pytest.approx(
            (p, 1 / rate), rel=1e-12)
        assert gravity_centring_moment(side, delta, load, g) == \
            pytest.approx(by_hand / rate, rel=1e-12)
        assert gravity_centring_moment(side, -delta, load, g) == \
            pytest.approx(-by_hand / rate, rel=1e-12)


def _axis(side, g):
    outboard = 1.0 if side == 'left' else -1.0
    e = np.array([-math.tan(g.caster_angle),
                  -outboard * math.tan(g.kingpin_inclination), 1.0])
    return e / np.linalg.norm(e), outboard


def _rotation(e, angle):
    """Rodrigues: v turned by angle about e (through the origin)."""
    return lambda v: (v * math.cos(angle) + np.cross(e, v) * math.sin(angle)
                      + e * (e @ v) * (1 - math.cos(angle)))


def _turned_by(side, road_wheel_angle, g):
    """Return the rotation about the axis whose wheel heads at the angle."""
    e, _ = _axis(side, g)

    def heading(angle):  # the wheel plane meets the road along n x z
        n = _rotation(e, angle)(np.array([0.0, 1.0, 0.0]))
        return math.atan2(-n[0], n[1]) - road_wheel_angle
    return optimize.brentq(heading, -1.5, 1.5, xtol=1e-15, rtol=1e-15)


def _lift_by_rotation(side, road_wheel_angle, g):
    """Car height change H: the lowest rim point of the turned disc."""
    e, outboard = _axis(side, g)
    r = g.wheel_radius
    centre = np.array([-g.trail, outboard * g.scrub_radius, r])
    rotate = _rotation(e, _turned_by(side, road_wheel_angle, g))

    def height(t):  # rim point at t (wheel plane x-z at the centre)
        rim = centre + r * np.array([math.cos(t), 0.0, math.sin(t)])
        return rotate(rim)[2]
    low = optimize.minimize_scalar(height, bounds=(-math.pi, 0.0),
                                   method='bounded',
                                   options={'xatol': 1e-12})
    return -low.fun  # the road pushes the car up by the lowest point's drop


@pytest.mark.parametrize('side', ['left', 'right'])
@pytest.mark.parametrize('angle', [0.0, 0.1, -0.3, LOCK, -LOCK])
def test_gravity_centring_against_a_brute_force_disc_rotation(side, angle):
    # -F_z dH/ddelta: the disc turned about the axis until it heads at
    # the road-wheel angle (a root-finder), its lowest point's drop
    g = replace(GEOMETRY, caster_angle=6 * DEG, scrub_radius=-0.005,
                mechanical_trail=0.03)  # every term switched on
    h = 1e-5
    by_rotation = -1962.0 * (_lift_by_rotation(side, angle + h, g)
                             - _lift_by_rotation(side, angle - h, g)) / (
                                 2 * h)
    assert gravity_centring_moment(side, angle, 1962.0, g) == pytest.approx(
        by_rotation, rel=1e-5, abs=1e-5)


def _lift_turned(side, rotation, g):
    """H for a rotation about the axis itself [rad] (not a heading)."""
    e, _ = _axis(side, g)
    heading = _rotation(e, rotation)(np.array([0.0, 1.0, 0.0]))
    return _lift_by_rotation(side, math.atan2(-heading[0], heading[1]), g)


def test_gravity_centring_at_360_deg_of_hand_wheel_is_the_exact_one():
    # Issue 19: 360 deg of hand wheel at the default ratio 15.2, both
    # wheels at 1962 N; the gravity part at the hand wheel, sum of lever x
    # -F_z dH/ddelta / ratio, against the brute-force disc turned until it
    # heads at each wheel's angle.  Taking the rotation about the axis as
    # the road-wheel angle (the model before issue 19: -F_z dH/dphi at phi
    # = delta) gave 8.6 % less.
    mean = 2 * math.pi / 15.2
    angles = road_wheel_angles(mean, GEOMETRY)
    levers = ackermann_levers(mean, GEOMETRY)
    h, load = 1e-5, 1962.0
    exact = old = ours = 0.0
    for side, angle, lever in zip(('left', 'right'), angles, levers):
        exact += lever * -load * (
            _lift_by_rotation(side, angle + h, GEOMETRY)
            - _lift_by_rotation(side, angle - h, GEOMETRY)) / (2 * h)
        old += lever * -load * (_lift_turned(side, angle + h, GEOMETRY)
                                - _lift_turned(side, angle - h, GEOMETRY)
                                ) / (2 * h)
        ours += lever * gravity_centring_moment(side, angle, load, GEOMETRY)
    assert ours == pytest.approx(exact, rel=5e-3)
    assert exact / 15.2 == pytest.approx(-2.48, abs=0.01)  # N m, hands
    assert 1 - old / exact == pytest.approx(0.086, abs=0.002)
    # the rotation about the axis is 4.6 % more than the heading at the
    # centre (1 / e_z), and the heading 4.4 % less than the rotation
    e_z = 1 / math.sqrt(1 + math.tan(2 * DEG) ** 2 + math.tan(17 * DEG) ** 2)
    assert steering_axis_rotation('left', 0.0, GEOMETRY)[1] == \
        pytest.approx(1 / e_z, rel=1e-12)
    assert (1 / e_z - 1, 1 - e_z) == pytest.approx((0.046, 0.044), abs=5e-4)


def test_gravity_centring_grows_and_centres_both_ways():
    angles = np.linspace(0.0, LOCK, 50)
    axle = [gravity_centring_moment('left', float(a), 1962.0, GEOMETRY)
            + gravity_centring_moment('right', float(a), 1962.0, GEOMETRY)
            for a in angles]
    assert axle[0] == 0.0
    assert all(m1 < m0 for m0, m1 in zip(axle, axle[1:]))  # more centring
    mirrored = [gravity_centring_moment('left', -float(a), 1962.0, GEOMETRY)
                + gravity_centring_moment('right', -float(a), 1962.0,
                                          GEOMETRY) for a in angles]
    assert mirrored == pytest.approx([-m for m in axle], rel=1e-12)


def test_first_order_terms_are_gillespies():
    # Gillespie's caster term, in REP 103 axes: (F_zr - F_zl) d sin(caster)
    # at the centre; exact here without kingpin inclination.
    g = replace(GEOMETRY, kingpin_inclination=0.0)
    left = gravity_centring_moment('left', 0.0, 1500.0, g)
    right = gravity_centring_moment('right', 0.0, 2400.0, g)
    # (about the axis; referred to the road-wheel angle by dphi/ddelta =
    # 1 / e_z = 1 / cos(caster) at the centre)
    assert left + right == pytest.approx(
        (2400.0 - 1500.0) * 0.010 * math.sin(2 * DEG) / math.cos(2 * DEG),
        rel=1e-12)
    # The kingpin term's slope at the centre: -F_z sin k cos k times the
    # wheel centre's offset d + R tan k about the axis; Gillespie writes
    # -F_z d sin k with the ground offset d alone.  Per road-wheel angle,
    # twice divided by e_z = cos k (phi = delta / e_z, and the lever).
    g = replace(GEOMETRY, caster_angle=0.0)
    k, h = 17 * DEG, 1e-6
    slope = (gravity_centring_moment('left', h, 1962.0, g)
             - gravity_centring_moment('left', -h, 1962.0, g)) / (2 * h)
    assert slope == pytest.approx(
        -1962.0 * math.sin(k) * math.cos(k) * (0.010 + 0.2381 * math.tan(k))
        / math.cos(k) ** 2, rel=1e-8)


def test_bad_axis_moment_inputs_are_refused():
    with pytest.raises(ValueError, match='side'):
        steering_axis_moment('front', 0.0, **forces(), geometry=GEOMETRY)
    with pytest.raises(ValueError, match='side'):
        gravity_centring_moment('L', 0.0, 0.0, GEOMETRY)
    for bad in ((math.nan, 0.0, 0.0, 0.0, 1.0), (0.0, math.inf, 0.0, 0.0, 1.0),
                (0.0, 0.0, 0.0, -math.inf, 1.0), (0.0, 0.0, 0.0, 0.0, -1.0)):
        with pytest.raises(ValueError, match='steering_axis_moment'):
            steering_axis_moment('left', bad[0], **forces(*bad[1:]),
                                 geometry=GEOMETRY)
    with pytest.raises(ValueError, match='vertical_load'):
        gravity_centring_moment('left', 0.1, -5.0, GEOMETRY)


@pytest.mark.parametrize('mean', [0.0, 0.1, -0.4, 1.2])
def test_axle_kinematics_is_road_wheel_angles_and_levers_at_once(mean):
    geometry = AxleGeometry()
    assert axle_kinematics(mean, geometry) == (
        road_wheel_angles(mean, geometry), ackermann_levers(mean, geometry))
