# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The road's grip at the hand wheel (``plot --paper grip``): what it claims.

The command's printed table must be the one docs/results.md states; the
runs behind it must show the physics issue 19 asks for, judged here from
the runs, not from stored numbers: on the wet road the hand-wheel torque
peaks before the car's lateral limit and has lost at least 30 % of its
peak past it; the limit follows the road (the wet limit over the dry one
is the wet mu over the dry one); and it is the tire's friction on that
road that sets it, so that with tire.file_friction_coefficient at the
file's own mu_y the wet limit is mu g within 15 %.
"""

import matplotlib.image
import numpy as np
import pytest
from steer_feedback.feedback.tire_files import road_tires
from steer_feedback.tools import figures_grip as fg
from steer_feedback.tools.figures_steering import STANDARD_GRAVITY
from support.figures import NUMBER, results_section, run_paper_figures
from support.two_track import two_track_limit

G = STANDARD_GRAVITY


@pytest.fixture(scope='module')
def printed(tmp_path_factory):
    """Run the figure command once: {name: (stdout lines, PNG path)}."""
    return run_paper_figures(fg.FIGURES, tmp_path_factory.mktemp('grip'))


@pytest.fixture(scope='module')
def ramps(settings):
    """Return the three steer ramps: dry, wet, wet on the file's own mu."""
    return fg.grip(settings)


def test_the_command_writes_a_drawn_png(printed):
    lines, target = printed['grip']
    image = matplotlib.image.imread(target)
    height, width = image.shape[:2]
    assert 1000 <= width <= 2500 and 500 <= height <= 2000
    assert np.mean(np.any(image[..., :3] < 0.9, axis=-1)) > 0.02
    assert lines[-1] == f'wrote {target}'


def test_results_md_states_the_table_the_command_prints(printed):
    section = results_section('grip', r'^## |^### ')
    rows = {}
    for line in section.splitlines():
        if line.startswith('|'):
            cells = [c.strip() for c in line.strip('|').split('|')]
            rows[cells[0]] = NUMBER.findall(' '.join(cells[1:]))
    lines, _ = printed['grip']
    checked = 0
    for line in lines[:-1]:
        if line.startswith('columns: '):
            continue
        if '|' not in line:  # the heading line: its numbers in the text
            for token in NUMBER.findall(line):
                assert token in section, token
            continue
        key, value = line.split(' | ', 1)
        assert rows.get(key) == NUMBER.findall(value), (
            f'docs say {rows.get(key)} for {key!r}, the code prints {value}')
        checked += 1
    assert checked >= 10


def test_the_wet_torque_peaks_before_the_limit_and_falls_past_it(ramps):
    _, wet, _ = ramps
    grip = wet.grip
    assert grip.road_friction == fg.WET_FRICTION
    assert grip.peak_acceleration < 0.9 * grip.limit  # before the limit
    assert grip.fall >= 0.30
    # and the fall is the tires' (the trail collapsing), not the ramp's
    # end: the torque at the limit itself is already well below the peak
    at_limit = np.abs(wet.torque[np.argmax(wet.acceleration)])
    assert at_limit < 0.8 * grip.peak_torque


def test_the_limit_follows_the_road(ramps):
    dry, wet, _ = ramps
    ratio = wet.grip.limit / dry.grip.limit
    assert ratio == pytest.approx(wet.grip.road_friction
                                  / dry.grip.road_friction, rel=0.05)
    # the dry road is the shipped one: the file's tire, LMUY as written
    assert dry.grip.file_friction == dry.grip.road_friction


def test_the_tires_friction_on_the_road_sets_the_limit(settings, ramps):
    # The car's limit is the tires' friction on the road times g (the
    # front axle saturates first), whatever the file's surface is said to
    # be: with the shipped file mu it is 0.3 x mu_y / 0.7, and with the
    # file's own mu_y as its surface it is the road's 0.3 g.  On the dry
    # road the lateral load transfer takes it further below mu_y g (issue
    # 19, part 3): there it is the two-track steady balance's.
    for ramp in ramps[1:]:
        grip = ramp.grip
        assert grip.limit / G == pytest.approx(grip.tire_friction, rel=0.05)
    dry = ramps[0].grip
    tire = road_tires(settings[1], dry.road_friction)[0]
    assert dry.limit == pytest.approx(
        two_track_limit(tire, fg.SPEED_KMH / 3.6), rel=5e-3)
    assert dry.limit / G < 0.95 * dry.tire_friction
    own = ramps[2].grip
    assert own.file_friction == pytest.approx(ramps[0].grip.tire_friction)
    assert own.limit / G == pytest.approx(fg.WET_FRICTION, rel=0.15)
    assert own.fall >= 0.30 and own.peak_acceleration < 0.9 * own.limit
