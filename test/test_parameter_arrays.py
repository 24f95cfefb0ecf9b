# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
Double-array parameters (the ratio and assist tables) in files and -p.

The file reader takes a YAML list of doubles for them, as rclpy's
PARAMETER_DOUBLE_ARRAY does, and refuses a scalar, an empty list or a list
of integers in one line naming the file, the line and the parameter.
"""

import pytest
from steer_feedback.parameters import check_ros_args, command_line_parameters
from steer_feedback.parameters import load_params_file, ParameterFileError
from steer_feedback.parameters import PARAMETERS

RATIOS = 'steering.ratio.ratios'
ANGLES = 'steering.ratio.hand_wheel_angles'


def write(tmp_path, body):
    path = tmp_path / 'params.yaml'
    path.write_text('/**:\n  ros__parameters:\n' + body, encoding='utf-8')
    return path


def test_the_tables_are_double_arrays():
    assert PARAMETERS[RATIOS].ros_type == 'double_array'
    assert PARAMETERS[ANGLES].ros_type == 'double_array'


def test_a_list_of_doubles_is_taken(tmp_path):
    path = write(tmp_path, '    steering:\n      ratio:\n'
                 '        hand_wheel_angles: [-1.0, 0.0, 1.0e0]\n'
                 '        ratios: [14.0, 16.5, 14.0]\n')
    values = load_params_file(path)
    assert values[ANGLES] == [-1.0, 0.0, 1.0]
    assert values[RATIOS] == [14.0, 16.5, 14.0]
    check_ros_args(['--ros-args', '--params-file', str(path)])


@pytest.mark.parametrize('text, problem', [
    ('15.2', 'must be a list of doubles, e.g. [1.0, 2.0], got the double '
     '15.2'),
    ('[15, 16]', 'must be a list of doubles (write 15.0, not 15), got a '
     'list of integers'),
    ('[]', 'must be a list of doubles, got an empty list'),
    ("['a']", 'must be a list of doubles, got a list of strings'),
])
def test_a_wrong_type_is_refused_in_one_line_with_its_place(
        tmp_path, text, problem):
    path = write(tmp_path, f'    steering.ratio.ratios: {text}\n')
    with pytest.raises(ParameterFileError) as error:
        load_params_file(path)
    message = str(error.value)
    assert message == f'{path}:3: {RATIOS} {problem}'
    assert '\n' not in message


def test_a_command_line_list_is_read_and_checked_alike():
    _, values = command_line_parameters(
        ['--ros-args', '-p', f'{RATIOS}:=[13.0, 17.0]', '-p',
         f'{ANGLES}:=[-2.0, 2.0]'])
    assert values[RATIOS][0] == [13.0, 17.0]
    check_ros_args(['--ros-args', '-p', f'{RATIOS}:=[13.0, 17.0]', '-p',
                    f'{ANGLES}:=[-2.0, 2.0]'])
    with pytest.raises(ParameterFileError, match=r'-p steering.ratio.ratios'
                       r':=\[13, 17\]: steering.ratio.ratios must be a list '
                       r'of doubles \(write 13.0, not 13\)'):
        command_line_parameters(['--ros-args', '-p', f'{RATIOS}:=[13, 17]'])
