# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The scenario bags, their offline replays and output files, made once.

Every tools test that needs a scenario replayed takes it from here: the
bag written by scenario.write_scenario, the ReplayResult of
offline.replay with the shipped parameters (the paper's model), and the output bag (and, for
fig8, the CSV) that the replay command writes.
"""

import pytest
from steer_feedback.tools import scenario
from steer_feedback.tools.bag_io import read_inputs
from steer_feedback.tools.errors import node_settings
from steer_feedback.tools.offline import replay
from steer_feedback.tools.outputs import write_csv, write_output
from steer_feedback.tools.plot import paper_config
from support import PARAMS

# Fig 8 compressed to 3 s (pivot 0-1 s, accelerate to 10 km/h by 1.5 s,
# steer to 2.5 s, hold to 3 s): the live replays' bag.
SHORT = scenario.pivot_accelerate_hold('short', pivot_end=1.0, ramp_end=1.5,
                                       steer_end=2.5, duration=3.0)


@pytest.fixture(scope='session')
def settings():
    """Return the settings of the shipped config/steer_feedback.yaml."""
    return node_settings(PARAMS)


@pytest.fixture(scope='session')
def paper_settings(settings):
    """
    Return the shipped settings with the paper's model alone.

    The scenarios are the paper's, and the replay tests check them against
    the paper's equations: model.aligning false and one steered tire
    (model.steering_system false) with the gain 0.1 of the paper-only node,
    as test/support/paper.yaml (the tire at speed is checked in
    test/feedback, over DDS in test/ros/test_at_speed.py, and replayed in
    test_offline's at-speed test; the axle in test/feedback).
    """
    tire, config, rate_hz = settings
    return tire, paper_config(config), rate_hz


@pytest.fixture(scope='session')
def scenario_bags(tmp_path_factory):
    """Write every scenario as an MCAP bag, and fig8 as sqlite3 too."""
    root = tmp_path_factory.mktemp('scenarios')
    paths = {name: scenario.write_scenario(spec, root / name)
             for name, spec in {**scenario.SCENARIOS, 'short': SHORT}.items()}
    paths['fig8-sqlite3'] = scenario.write_scenario(
        scenario.SCENARIOS['fig8'], root / 'fig8-sqlite3', storage='sqlite3')
    return paths


@pytest.fixture(scope='session')
def inputs(scenario_bags):
    """Return the BagContents read from every scenario bag."""
    return {name: read_inputs(path) for name, path in scenario_bags.items()}


@pytest.fixture(scope='session')
def replays(inputs, paper_settings):
    """Return the offline replay of every scenario bag (the paper's model)."""
    return {name: replay(contents, *paper_settings)
            for name, contents in inputs.items()}


@pytest.fixture(scope='session')
def output_bags(inputs, replays, tmp_path_factory):
    """Write each replay's output bag (name), and fig8's CSV ('fig8.csv')."""
    root = tmp_path_factory.mktemp('outputs')
    paths = {name: write_output(root / name, inputs[name], result.outputs())
             for name, result in replays.items()}
    paths['fig8.csv'] = root / 'fig8.csv'
    write_csv(paths['fig8.csv'], replays['fig8'])
    return paths
