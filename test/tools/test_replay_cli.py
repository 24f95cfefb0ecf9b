# Copyright 2026 The steer_feedback authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""The replay command line: offline and compare, outputs, errors."""

import hashlib
import subprocess
import sys

import numpy as np
import pytest
from steer_feedback.tools import replay
from steer_feedback.tools.bag_io import read_topics
from steer_feedback.tools.outputs import CSV_COLUMNS, CSV_COLUMNS_BEFORE
from steer_feedback.tools.outputs import read_outputs
from steer_feedback.tools.topic_map import INPUTS
from steer_feedback.topics import EFFORT_TOPIC, MOMENT_TOPIC, TORQUE_TOPIC
from support import PAPER_PARAMS, REPO
from support.bags import node_topics, START, write_raw


def run_cli(capsys, *args):
    code = replay.main([str(a) for a in args])
    captured = capsys.readouterr()
    assert 'Traceback' not in captured.err
    return code, captured.out, captured.err


@pytest.fixture(scope='module')
def offline_outputs(scenario_bags, tmp_path_factory):
    """Run `replay offline fig7-1kmh -o OUT --csv CSV` once."""
    root = tmp_path_factory.mktemp('cli')
    out, csv = root / 'out', root / 'out.csv'
    assert replay.main(['offline', str(scenario_bags['fig7-1kmh']), '-o',
                        str(out), '--csv', str(csv), '--params-file',
                        PAPER_PARAMS]) == 0
    return out, csv


def test_the_output_bag_holds_the_replay_s_outputs(offline_outputs,
                                                   replays):
    series, start = read_outputs(offline_outputs[0])
    result = replays['fig7-1kmh']
    assert start == START
    np.testing.assert_array_equal(series[MOMENT_TOPIC][0], result.stamps)
    np.testing.assert_array_equal(series[MOMENT_TOPIC][1], result.moment)
    np.testing.assert_array_equal(series[TORQUE_TOPIC][1], result.torque)


def test_the_output_bag_holds_the_inputs_as_recorded(offline_outputs,
                                                     scenario_bags):
    series, _ = read_outputs(offline_outputs[0])
    source = read_topics(scenario_bags['fig7-1kmh'], INPUTS)
    for topic in INPUTS:
        np.testing.assert_array_equal(series[topic][0],
                                      source.series[topic].stamps)
        np.testing.assert_array_equal(series[topic][1],
                                      source.series[topic].values)


def test_the_csv_reads_back_as_the_replay(offline_outputs, replays):
    csv = offline_outputs[1]
    assert csv.read_text().splitlines()[0].split(',') == list(CSV_COLUMNS)
    series, start = read_outputs(csv)
    result = replays['fig7-1kmh']
    assert start == START
    np.testing.assert_array_equal(series[MOMENT_TOPIC][0], result.stamps)
    # repr() of a double reads back as the same double.
    np.testing.assert_array_equal(series[MOMENT_TOPIC][1], result.moment)
    # every Float64 output of the node is a column, read back exactly
    for topic, (stamps, values) in result.outputs().items():
        np.testing.assert_array_equal(series[topic][0], stamps)
        np.testing.assert_array_equal(series[topic][1], values)
    assert np.any(result.effort != 0.0)


def test_a_csv_of_the_first_columns_still_reads_back(offline_outputs,
                                                     tmp_path):
    lines = offline_outputs[1].read_text().splitlines()
    width = len(CSV_COLUMNS_BEFORE)
    old = tmp_path / 'before.csv'
    old.write_text('\n'.join(','.join(line.split(',')[:width])
                             for line in lines) + '\n')
    assert lines[0].split(',')[:width] == list(CSV_COLUMNS_BEFORE)
    series, start = read_outputs(old)
    now, _ = read_outputs(offline_outputs[1])
    assert start == START
    for topic in (MOMENT_TOPIC, TORQUE_TOPIC):
        np.testing.assert_array_equal(series[topic][1], now[topic][1])
    assert EFFORT_TOPIC in now and EFFORT_TOPIC not in series


def test_replay_is_deterministic(scenario_bags, tmp_path):
    digests = []
    for name in ('a', 'b'):
        out = tmp_path / (name + '.mcap')
        assert replay.main(['offline', str(scenario_bags['fig8']), '-o',
                            str(out)]) == 0
        digests.append(hashlib.sha256(out.read_bytes()).hexdigest())
    assert digests[0] == digests[1]


def test_compare_prints_the_difference(offline_outputs, capsys):
    code, out, _ = run_cli(capsys, 'compare', offline_outputs[0],
                           offline_outputs[1])
    assert code == 0
    assert f'{MOMENT_TOPIC}: |diff| max 0, ' in out


@pytest.fixture(scope='module')
def bad_inputs(tmp_path_factory):
    root = tmp_path_factory.mktemp('bad')
    no_speed = node_topics()
    del no_speed['/wheel/speed']
    custom = node_topics()
    custom['/wheel/speed'] = ('my_msgs/msg/Steer', [])
    truncated = write_raw(root / 'trunc', node_topics(count=3000))
    (inner,) = truncated.glob('*.mcap')
    inner.write_bytes(inner.read_bytes()[:5000])
    bad_params = root / 'bad.yaml'
    bad_params.write_text('/**:\n  ros__parameters:\n    tire:\n'
                          '      width: -1.0\n')
    return {'no speed': [write_raw(root / 'nospeed', no_speed)],
            'custom': [write_raw(root / 'custom', custom)],
            'truncated': [truncated],
            'bad params': ['fig8', '--params-file', bad_params],
            'no params': ['fig8', '--params-file', root / 'none.yaml'],
            'topic map': ['fig8', '--topic-map', 'rate']}


@pytest.mark.parametrize('case,message', [
    ('no speed', 'wheel/speed is not in the bag'),
    ('custom', 'must be std_msgs/msg/Float64'),
    ('truncated', 'truncated'),
    ('bad params', 'tire.width = -1.0 is outside'),
    ('no params', 'none.yaml'),
    ('topic map', 'expected NAME=RECORDED'),
])
def test_bad_input_is_one_line_with_exit_status_2(
        bad_inputs, scenario_bags, tmp_path, capsys, case, message):
    args = [scenario_bags['fig8'] if a == 'fig8' else a
            for a in bad_inputs[case]]
    code, _, err = run_cli(capsys, 'offline', *args, '-o',
                           tmp_path / 'never')
    assert code == 2, err
    assert message in err
    assert len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / 'never').exists()


def test_an_existing_output_needs_force(scenario_bags, tmp_path, capsys):
    (tmp_path / 'exists').mkdir()
    code, _, err = run_cli(capsys, 'offline', scenario_bags['fig8'], '-o',
                           tmp_path / 'exists')
    assert code == 2 and 'exists already' in err


def test_the_input_is_never_the_output(scenario_bags, capsys):
    code, _, err = run_cli(capsys, 'offline', scenario_bags['fig8'], '-o',
                           scenario_bags['fig8'], '--force')
    assert code == 2 and 'is the input' in err


def test_a_csv_that_cannot_be_written_is_an_error_not_a_bag_s(
        scenario_bags, tmp_path, capsys):
    code, _, err = run_cli(capsys, 'offline', scenario_bags['fig8'],
                           '--csv', tmp_path / 'no' / 'o.csv')
    assert code == 2
    assert err == (f'replay: error: {tmp_path / "no" / "o.csv"}: cannot '
                   'write the CSV: No such file or directory\n')


def test_no_command_is_exit_status_2(capsys):
    assert run_cli(capsys)[0] == 2


def test_a_bad_option_value_is_exit_status_2(scenario_bags, tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        replay.main(['offline', str(scenario_bags['fig8']), '--clock-hz',
                     '-1', '-o', str(tmp_path / 'x')])
    assert exit_info.value.code == 2


@pytest.fixture
def two_namespaces(tmp_path):
    topics = node_topics('/a/')
    topics.update(node_topics('/b/'))
    return write_raw(tmp_path / 'two', topics)


def test_two_namespaces_ask_for_a_topic_map(two_namespaces, tmp_path,
                                            capsys):
    code, _, err = run_cli(capsys, 'offline', two_namespaces, '-o',
                           tmp_path / 'x')
    assert code == 2 and '--topic-map steering/angle=RECORDED' in err


def test_the_topic_map_chooses_and_is_reported(two_namespaces, tmp_path,
                                               capsys):
    code, out, err = run_cli(capsys, 'offline', two_namespaces, '-o',
                             tmp_path / 'x',
                             '--topic-map', 'angle=/b/steering/angle',
                             '--topic-map', 'rate=/b/steering/rate',
                             '--topic-map', 'speed=/b/wheel/speed')
    assert code == 0, err
    assert 'steering/rate fed from /b/steering/rate' in err
    assert 'ticks over' in out and 'x real time' in out


def python_m(*args):
    return subprocess.run([sys.executable, '-m', *map(str, args)], cwd=REPO,
                          capture_output=True, text=True, timeout=60)


def test_the_module_runs_as_the_replay_executable(scenario_bags, tmp_path):
    done = python_m('steer_feedback.replay', 'offline',
                    scenario_bags['fig7-10kmh'], '--csv',
                    tmp_path / 'o.csv')
    assert done.returncode == 0, done.stderr
    assert read_outputs(tmp_path / 'o.csv')[1] == START


def test_the_executable_s_error_is_one_line(tmp_path):
    done = python_m('steer_feedback.replay', 'offline', tmp_path / 'missing',
                    '-o', tmp_path / 'x')
    assert done.returncode == 2
    assert done.stderr == (f'replay: error: {tmp_path / "missing"}: no such '
                           'file or directory\n')
