# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The figures of the steering system at the hand wheel: what they claim.

Each figure command runs once (module fixture, about 10 s in all); its
printed table must be the one docs/results.md states, and the runs behind
the figures are checked against hand calculations of the steering system
(docs/steering_system.md) and the paper's M_f,lim.
"""

from dataclasses import replace
import math

import matplotlib.image
import numpy as np
import pytest
from steer_feedback.feedback import FeedbackLoop
from steer_feedback.model.axle import (ackermann_levers,
                                       gravity_centring_moment,
                                       road_wheel_angles)
from steer_feedback.tools import figures_steering as fs
from steer_feedback.tools.units import RAD_PER_DEG
from support.figures import NUMBER, results_section, run_paper_figures


@pytest.fixture(scope='module')
def printed(tmp_path_factory):
    """Run every figure command once: {name: (stdout lines, PNG path)}."""
    return run_paper_figures(fs.FIGURES, tmp_path_factory.mktemp('steering_figures'))


@pytest.fixture(scope='module')
def parked(settings):
    return fs.parking(settings)


@pytest.fixture(scope='module')
def weaved(settings):
    return fs.weave(settings)


@pytest.fixture(scope='module')
def changed(settings):
    return fs.lane_change(settings)


# -- the commands, their PNGs and docs/results.md --------------------------
@pytest.mark.parametrize('name', fs.FIGURES)
def test_each_figure_command_writes_a_drawn_png(printed, name):
    lines, target = printed[name]
    image = matplotlib.image.imread(target)
    height, width = image.shape[:2]
    assert 1200 <= width <= 2500 and 550 <= height <= 2000
    assert np.mean(np.any(image[..., :3] < 0.9, axis=-1)) > 0.05
    assert lines[-1] == f'wrote {target}'


def _table(name):
    """Return {first cell: numbers} of the table under the command."""
    part = results_section(name, r'^## |^### ')
    rows = {}
    for line in part.splitlines():
        if line.startswith('|'):
            cells = [c.strip() for c in line.strip('|').split('|')]
            rows[cells[0]] = NUMBER.findall(' '.join(cells[1:]))
    return rows, part


@pytest.mark.parametrize('name', fs.FIGURES)
def test_results_md_states_the_table_the_command_prints(printed, name):
    rows, section = _table(name)
    lines, _ = printed[name]
    for line in lines[:-1]:
        if line.startswith('columns: '):
            continue
        if '|' not in line:  # the heading line: its numbers in the text
            for token in NUMBER.findall(line):
                assert token.lstrip('+-') in section, (name, token)
            continue
        key, value = (cell.strip() for cell in line.split('|'))
        assert rows.get(key) == NUMBER.findall(value), (
            f'{name}: docs say {rows.get(key)} for {key!r}, the code '
            f'{value}')


# -- parking -----------------------------------------------------------------
def test_parking_torque_at_90_deg_is_two_sliding_patches_and_friction(
        settings, parked):
    result, run = parked
    tire, config, _ = settings
    limit = FeedbackLoop(tire, config).model.moment_limit
    assert limit == pytest.approx(68.52, abs=0.01)  # Table I's M_f,lim
    ratio = config.steering.steering_ratio
    efficiency = config.steering.efficiency
    # Steering left through +90 deg, both patches slide at -M_f,lim; the
    # Ackermann levers sum to 2, so the gear gives -2 eta M_f,lim / ratio
    # (9.02 N m) whatever their split (within 0.1 %: the sliding twist
    # approaches M_f,lim, it never passes it); the friction is saturated
    # at 60 deg/s (tanh(20.9) = 1); damping 0.05 x 1.05 rad/s.
    hand = run.hand_wheel_angle
    at_90 = {name: np.mean(fs.crossings(hand, run.part(name), fs.READ_ANGLE,
                                        1))
             for name in ('tires', 'friction', 'damping', 'total')}
    sliding = -2 * efficiency * limit / ratio
    assert 0.999 <= at_90['tires'] / sliding <= 1.0
    assert np.max(np.abs(run.part('tires'))) <= abs(sliding) * (1 + 1e-9)
    rate = fs.PARKING_RATE
    assert at_90['friction'] == pytest.approx(
        -config.friction_torque
        * math.tanh(rate / config.friction_smoothing_rate), rel=1e-6)
    assert at_90['damping'] == pytest.approx(-config.steering_damping * rate,
                                             rel=1e-6)
    # the rest is the gravity centring, which is small at 5.9 deg of
    # road-wheel angle (-2.8 N m at lock, docs/steering_system.md), and
    # the assist, which leaves the driver T with T + A(T) = the road's
    at_90['assist'] = np.mean(fs.crossings(hand, run.part('assist'),
                                           fs.READ_ANGLE, 1))
    rest = at_90['total'] - at_90['tires'] - at_90['friction'] \
        - at_90['damping'] - at_90['assist']
    assert -1.0 < rest < 0.0
    road = at_90['tires'] + rest
    assert at_90['assist'] == pytest.approx(
        config.steering.assist_map.held_torque(road, 0.0) - road, rel=1e-3)
    assert result.at_read_angle[0] == pytest.approx(at_90['total'],
                                                    abs=1e-12)
    # mirror image steering right through -90 deg (to 0.1 %: the first
    # pass through +90 deg, from the centre, is a little short of M_f,lim)
    assert result.at_read_angle[1] == pytest.approx(-at_90['total'],
                                                    rel=1e-3)


def test_parking_hysteresis_at_the_centre_is_twice_the_sliding_torque(
        settings, parked):
    result, run = parked
    config = settings[1]
    # at 0 deg no gravity centring and no end stop: twice (what the
    # driver holds of the patches' torque + friction + damping), the two
    # directions mirror images
    patches = (2 * FeedbackLoop(*settings[:2]).model.moment_limit
               / config.steering.steering_ratio)
    assist_map = config.steering.assist_map
    held = (patches if assist_map is None
            else assist_map.held_torque(patches, 0.0))
    sliding = (held + config.friction_torque
               + config.steering_damping * fs.PARKING_RATE)
    assert result.width == pytest.approx(2 * sliding, rel=1e-4)
    left, right = result.at_centre
    assert left == pytest.approx(-right, rel=1e-6) and left < 0.0


def test_parking_reaches_the_end_stops_and_the_gravity_at_lock(settings,
                                                               parked):
    result, run = parked
    config = settings[1]
    hand, end_stop = run.hand_wheel_angle, run.part('end_stop')
    inside = np.abs(hand) <= config.hand_wheel_angle_limit
    assert np.all(end_stop[inside] == 0.0)
    # past the stop k x + c x rate, pushing back to the centre
    top = int(np.argmax(np.where(run.t < 8.6, hand, -np.inf)))
    assert run.t[top] == pytest.approx(result.stop / fs.PARKING_RATE,
                                       abs=1e-3)
    assert hand[top] == pytest.approx(result.stop, abs=1e-3)
    assert end_stop[top] == pytest.approx(
        -(config.end_stop_stiffness
          * (hand[top] - config.hand_wheel_angle_limit)
          + config.end_stop_damping * fs.PARKING_RATE), rel=1e-6)
    assert result.at_stop == pytest.approx(run.part('total')[top],
                                           abs=1e-12)
    # the gravity centring at the stop: both wheels at their angles turned
    # about their inclined axes (model.axle, against a brute-force disc in
    # test/model/test_axle.py) at the static load, through the levers and
    # the ratio
    mean = hand[top] / 15.2
    geometry = replace(config.axle_geometry, static_front_axle_load=(
        config.vehicle.front_axle_load))
    by_axle = sum(
        lever * gravity_centring_moment(side, angle,
                                        config.vehicle.front_axle_load / 2,
                                        geometry)
        for side, angle, lever in zip(('left', 'right'),
                                      road_wheel_angles(mean, geometry),
                                      ackermann_levers(mean, geometry)))
    assert result.gravity_at_stop == pytest.approx(by_axle / 15.2, rel=1e-3)
    assert -3.3 < result.gravity_at_stop < -2.9
    # and the command is the output stage's: clamped to max_torque
    assert result.command_limit == pytest.approx(config.max_torque,
                                                 abs=1e-9)


# -- the weave ---------------------------------------------------------------
def test_the_weave_is_at_0_2_g_and_centres_with_a_positive_hysteresis(
        weaved):
    result, run = weaved
    assert result.peak_acceleration == pytest.approx(
        0.2 * fs.STANDARD_GRAVITY, rel=0.03)
    assert result.gradient > 0.0 and result.gradient_per_g > 0.0
    assert result.hysteresis > 0.0
    left, right = result.at_centre
    assert left == pytest.approx(-right, rel=1e-3)
    # the gradient is what the loop does: at the largest left angle the
    # torque is to the right and, before the assist (which acts beyond
    # its dead band, near the peak only), about gradient x amplitude
    top = int(np.argmax(run.hand_wheel_angle))
    assert run.part('total')[top] < 0.0
    assert -(run.part('total') - run.part('assist'))[top] == pytest.approx(
        result.gradient * result.hand_wheel, rel=0.15)


def test_the_weave_hysteresis_is_friction_less_the_tires_lag(settings,
                                                             weaved):
    result, run = weaved
    config = settings[1]
    # At 0 deg the hand wheel moves at its peak rate A w: the friction
    # and damping give 2 (T_c tanh(A w / s) + c A w) between the branches
    rate = result.hand_wheel * 2 * math.pi * fs.WEAVE_FREQUENCY
    expected = 2 * (config.friction_torque
                    * math.tanh(rate / config.friction_smoothing_rate)
                    + config.steering_damping * rate)
    assert result.rubbing == pytest.approx(expected, rel=0.01)
    # the tire moments lag the angle (the car's yaw response): at 0 deg
    # they still push the way the wheel came from, a negative width
    assert result.road < 0.0
    assert result.hysteresis == pytest.approx(result.road + result.rubbing,
                                              rel=1e-9)


# -- the lane change -----------------------------------------------------
def test_the_lane_change_parts_sum_to_the_total_at_every_sample(changed):
    result, run = changed
    parts = sum(run.part(name) for name in fs.PARTS)
    np.testing.assert_allclose(parts, run.part('total'), rtol=0, atol=1e-12)
    # the command follows the total inside the output limits
    assert result.peak_torque < 5.0
    assert np.max(np.abs(run.command - run.part('total'))) < 1.0


def test_the_lane_change_goes_one_lane_to_the_left(settings, changed):
    result, run = changed
    assert result.offset == pytest.approx(fs.LANE_OFFSET, rel=1e-3)
    assert abs(result.heading) < 0.5 * RAD_PER_DEG
    # steering left first: the first torque on the hands is to the right
    moving = run.t > fs.LANE_START + 0.05
    assert run.part('total')[moving][0] < 0.0
    # no end stop in a lane; the assist only where the driver's share of
    # the road's torque passes the map's dead band (its first torque)
    assert result.peaks['end_stop'] == 0.0
    road = sum(run.part(name) for name in fs.ROAD)
    dead_band = settings[1].steering.assist_map.hand_wheel_torques[1]
    assert np.all(run.part('assist')[np.abs(road) <= dead_band] == 0.0)
