# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The parameter table, parameter files read as the node reads them, argv."""

import math
import os
import re

import pytest
from steer_feedback.feedback import FeedbackConfig
from steer_feedback.model import ParameterError, TireParameters
from steer_feedback.parameters import check_ros_args, command_line_parameters
from steer_feedback.parameters import load_params_file, node_matches
from steer_feedback.parameters import node_parameters, PARAMETERS
from steer_feedback.parameters import ParameterFileError, ros_arguments
from steer_feedback.parameters import scalar_value, settings_from
from support import PARAMS, REPO

DEFAULTS = {name: spec.default for name, spec in PARAMETERS.items()}


def refusal(values, previous=None):
    """Return the ParameterError settings_from raises for values."""
    with pytest.raises(ParameterError) as error:
        settings_from(values, previous)
    assert '\n' not in str(error.value)
    return error.value


# -- the table and settings_from ---------------------------------------------
def test_no_values_give_the_dataclasses_defaults():
    assert settings_from({}) == (TireParameters(), FeedbackConfig(), 1000.0)


def test_values_go_to_their_fields():
    tire, config, rate_hz = settings_from({
        'road.friction_coefficient': 0.35, 'input.timeout': 0.2,
        'loop.rate_hz': 500.0})
    assert (tire.friction_coefficient, config.input_timeout, rate_hz) == (
        0.35, 0.2, 500.0)


def test_range_bounds_are_accepted():
    tire, config, _ = settings_from({'tire.width': 0.01, 'output.gain': 0.0,
                                     'loop.max_substeps': 100000})
    assert (tire.width, config.gain, config.max_substeps) == (0.01, 0.0,
                                                              100000)


@pytest.mark.parametrize('name, value, message', [
    ('tire.width', 5.0, 'tire.width = 5.0 is outside [0.01, 2] m'),
    ('input.timeout', 0.0, 'input.timeout = 0.0 is outside [0.001, 60] s'),
    ('loop.rate_hz', 1e5, 'loop.rate_hz = 100000.0 is outside [1, 10000] Hz'),
    ('loop.realtime_priority', 100,
     'loop.realtime_priority = 100 is outside [0, 99]'),
    ('output.gain', float('nan'), 'output.gain must be finite, got nan'),
])
def test_a_value_out_of_range_names_the_parameter(name, value, message):
    error = refusal({name: value})
    assert str(error) == message and error.field == name


def test_an_integer_for_a_double_is_refused_as_ros_does():
    error = refusal({'tire.vertical_load': 1962})
    assert str(error) == ('tire.vertical_load must be a double (write '
                          '1962.0, not 1962), got 1962')


@pytest.mark.parametrize('name, value, kind', [
    ('output.gain', True, 'a double'), ('output.gain', '0.1', 'a double'),
    ('loop.max_substeps', 100.0, 'an integer'),
    ('loop.max_substeps', True, 'an integer'),
    ('loop.executor', 1, 'a string')])
def test_a_wrong_type_is_refused(name, value, kind):
    error = refusal({name: value})
    assert str(error).startswith(f'{name} must be {kind}')


@pytest.mark.parametrize('name, value', [('tire.construction', 'tubeless'),
                                         ('input.rate_source', 'rate'),
                                         ('loop.executor', 'multi')])
def test_a_value_outside_the_choices_lists_them(name, value):
    spec = PARAMETERS[name]
    error = refusal({name: value})
    assert str(error) == (f'{name} must be one of {", ".join(spec.choices)}'
                          f', got {value!r}')


def test_max_torque_above_the_hard_limit_names_both_parameters():
    error = refusal({'output.max_torque': 6.0,
                     'output.hard_max_torque': 5.0})
    assert str(error) == ('output.max_torque = 6.0 exceeds the hard limit '
                          'output.hard_max_torque = 5.0')
    assert (error.field, error.other) == ('output.max_torque',
                                          'output.hard_max_torque')


def test_a_tire_beyond_eqs_1_to_3_names_the_load():
    error = refusal({'tire.vertical_load': 40000.0})
    assert error.field == 'tire.vertical_load'
    assert 'beyond eqs 1-3' in str(error)


@pytest.mark.parametrize('name', [name for name, spec in PARAMETERS.items()
                                  if spec.read_only])
def test_a_read_only_parameter_keeps_its_value(name):
    spec = PARAMETERS[name]
    default = spec.default
    changed = ('single' if default == 'events' else default + 1
               if isinstance(default, int) else default - 1.0)
    error = refusal({name: changed}, previous=dict(DEFAULTS))
    assert error.field == name and 'read-only' in str(error)


def test_a_read_only_parameter_may_be_set_without_a_previous_value():
    assert settings_from({'output.hard_max_torque': 9.0,
                          'output.max_torque': 5.0})[1].hard_max_torque == 9.0


def test_a_mistyped_name_of_ours_gives_the_nearest_one():
    error = refusal({'output.max_torqe': 2.0})
    assert str(error) == ("unknown parameter 'output.max_torqe' (did you "
                          "mean 'output.max_torque'?)")


def test_an_unknown_name_far_from_ours_has_no_suggestion():
    assert str(refusal({'road.zzz': 1.0})) == "unknown parameter 'road.zzz'"


def test_names_outside_our_prefixes_are_left_alone():
    assert settings_from({'use_sim_time': True, 'other.gain': 'x',
                          'tires.width': 1})[2] == 1000.0


# -- the at-speed parameters ----------------------------------------------------
AT_SPEED = ('model.aligning', 'model.combined_friction', 'tire.property_file',
            'tire.relaxation_length', 'vehicle.slip_source',
            'vehicle.front_axle_distance', 'vehicle.rear_axle_distance',
            'vehicle.mass', 'vehicle.yaw_inertia', 'vehicle.rear_tire_file',
            'input.max_yaw_rate', 'steering.mechanical_trail')


def test_the_at_speed_parameters_reach_the_config():
    _, config, _ = settings_from({
        'model.aligning': False, 'model.combined_friction': False,
        'vehicle.slip_source': 'odometry', 'vehicle.mass': 900.0,
        'input.max_yaw_rate': 3.0, 'steering.mechanical_trail': -0.01,
        'tire.relaxation_length': 0.3})
    assert (config.aligning, config.combined_friction, config.slip_source,
            config.vehicle_mass, config.max_yaw_rate,
            config.mechanical_trail, config.relaxation_length) == (
        False, False, 'odometry', 900.0, 3.0, -0.01, 0.3)
    assert all(name in PARAMETERS for name in AT_SPEED)


def test_settings_carry_the_tire_read_once():
    _, first, _ = settings_from({})
    _, second, _ = settings_from({'output.gain': 0.2})
    assert first.front_tire is second.front_tire is second.rear_tire
    assert first.front_tire.params.fittyp == 62


@pytest.mark.parametrize('name, value, message', [
    ('model.aligning', 1, 'model.aligning must be a bool (true or false), '
     'got 1'),
    ('model.combined_friction', 'yes', 'model.combined_friction must be a '
     "bool (true or false), got 'yes'"),
    ('tire.property_file', 2.0, 'tire.property_file must be a string, got '
     '2.0'),
    ('vehicle.slip_source', 'gps', 'vehicle.slip_source must be one of '
     "auto, odometry, model, got 'gps'"),
    ('vehicle.mass', 0.5, 'vehicle.mass = 0.5 is outside [1, 100000] kg'),
    ('steering.mechanical_trail', 0.2,
     'steering.mechanical_trail = 0.2 is outside [-0.1, 0.1] m'),
])
def test_an_at_speed_value_is_refused_naming_it(name, value, message):
    error = refusal({name: value})
    assert str(error) == message and error.field == name


def test_an_unusable_property_file_is_refused_naming_the_parameter(tmp_path):
    path = str(tmp_path / 'none.tir')
    error = refusal({'tire.property_file': path})
    assert error.field == 'tire.property_file'
    assert str(error) == (f"tire.property_file = '{path}' is not a usable "
                          f'tire: {path}: cannot read: No such file or '
                          'directory')
    error = refusal({'vehicle.rear_tire_file': path})
    assert error.field == 'vehicle.rear_tire_file'


def test_a_bad_property_file_on_the_command_line_names_its_origin(tmp_path):
    path = str(tmp_path / 'none.tir')
    with pytest.raises(ParameterError, match=f'^-p tire.property_file:={path}'
                       ': tire.property_file ='):
        check_ros_args(['node', '--ros-args', '-p',
                        f'tire.property_file:={path}'])
    check_ros_args(['node', '--ros-args', '-p', 'model.aligning:=false'])


@pytest.mark.parametrize('name, ros_type, has_range, constraints', [
    ('model.aligning', 'bool', False, ''),
    ('tire.property_file', 'string', False, ''),
    ('vehicle.slip_source', 'string', False,
     'one of: auto, odometry, model'),
    ('loop.max_substeps', 'integer', True, ''),
    ('vehicle.mass', 'double', True, '')])
def test_a_spec_says_what_a_descriptor_needs(name, ros_type, has_range,
                                             constraints):
    spec = PARAMETERS[name]
    assert (spec.ros_type, spec.has_range, spec.constraints) == (
        ros_type, has_range, constraints)
    if spec.has_range:
        assert spec.low < spec.high
    if ros_type == 'bool':  # a builder that takes it for an int still works
        assert (spec.low, spec.high) == (0, 1)


def test_the_parameters_page_lists_every_parameter_with_its_default():
    table = open(os.path.join(REPO, 'docs', 'parameters.md'),
                 encoding='utf-8').read()
    rows = {match[0]: match[1] for match in re.findall(
        r'^\| `([a-z_.]+)` \| ([^|]*) \|', table, flags=re.MULTILINE)}
    assert set(rows) == set(PARAMETERS)
    for name, spec in PARAMETERS.items():
        written = rows[name].strip().strip('`')
        if isinstance(spec.default, bool):
            assert written == str(spec.default).lower(), name
        elif isinstance(spec.default, str):
            assert written == (spec.default or "''"), name
        elif spec.ros_type == 'string_array':
            assert written == '[' + ', '.join(spec.default) + ']', name
        elif isinstance(spec.default, tuple):
            values = tuple(float(x) for x in
                           written.strip('[]').split(','))
            assert values == spec.default, name
        else:
            assert float(written) == spec.default, name


# -- parameter files -----------------------------------------------------------
def write(tmp_path, text, name='params.yaml'):
    """Write a parameter file; return its path."""
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def gain_file(tmp_path, section, gain=0.5):
    """Write a file that sets output.gain in one section."""
    return write(tmp_path, f'{section}:\n  ros__parameters:\n    output:\n'
                 f'      gain: {gain}\n')


def test_the_shipped_file_gives_the_defaults():
    values = load_params_file(PARAMS)
    # a YAML list is a double array; the table keeps tuples
    assert {name: tuple(value) if isinstance(value, list) else value
            for name, value in values.items()} == DEFAULTS


@pytest.mark.parametrize('section, namespace', [
    ('/steer_feedback', '/'), ('steer_feedback', '/'), ('/**', '/'),
    ('/**', '/front_left'), ('/**/steer_feedback', '/'),
    ('/**/steer_feedback', '/front_left'), ('/*', '/'),
    ('/front_left/*', '/front_left'), ('/front_left/**', '/front_left'),
    ('/*/steer_feedback', '/front_left'),
    ('/front_left/steer_feedback', '/front_left'),
    ('front_left/steer_feedback', '/front_left')])
def test_a_section_applies_to_the_node_it_names(tmp_path, section, namespace):
    path = gain_file(tmp_path, section)
    assert load_params_file(path, namespace=namespace) == {'output.gain': 0.5}


@pytest.mark.parametrize('section, namespace', [
    ('/steer_feedback', '/front_left'), ('/*', '/front_left'),
    ('/front_left/*', '/'), ('/*/steer_feedback', '/'), ('/other', '/'),
    ('/steer_feedback_2', '/')])
def test_a_file_without_a_section_for_the_node_is_refused(tmp_path, section,
                                                          namespace):
    path = gain_file(tmp_path, section)
    with pytest.raises(ParameterFileError) as error:
        load_params_file(path, namespace=namespace)
    assert str(error.value).startswith(f'{path}: no section for node ')
    assert section in str(error.value)


def test_nested_namespaces_join_into_the_node_name(tmp_path):
    path = write(tmp_path, '/front_left:\n  steer_feedback:\n'
                 '    ros__parameters:\n      output: {gain: 0.5}\n')
    assert load_params_file(path, namespace='/front_left') == {
        'output.gain': 0.5}


def test_a_later_section_overrides_an_earlier_one(tmp_path):
    specific_last = write(tmp_path, '/**:\n  ros__parameters:\n'
                          '    output: {gain: 0.2}\n/steer_feedback:\n'
                          '  ros__parameters:\n    output: {gain: 0.5}\n')
    wildcard_last = write(tmp_path, '/steer_feedback:\n  ros__parameters:\n'
                          '    output: {gain: 0.5}\n/**:\n'
                          '  ros__parameters:\n    output: {gain: 0.2}\n',
                          'other.yaml')
    assert load_params_file(specific_last) == {'output.gain': 0.5}
    assert load_params_file(wildcard_last) == {'output.gain': 0.2}


def test_names_of_other_nodes_and_use_sim_time_are_left_out(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    use_sim_time: true'
                 '\n    camera: {fps: 30}\n    output: {gain: 0.5}\n')
    assert load_params_file(path) == {'output.gain': 0.5}


def test_node_parameters_keep_every_name_and_its_file(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    camera.fps: 30\n')
    assert node_parameters([path]) == {'camera.fps': (30, path)}


@pytest.mark.parametrize('text, where, problem', [
    ('/steer_feedback:\n  ros__parameters:\n    output:\n      max_torqe: 2.0'
     '\n', '', "unknown parameter 'output.max_torqe' (did you mean "
     "'output.max_torque'?)"),
    ('/steer_feedback:\n  ros__parameters:\n    x: [1\n', ':4',
     'YAML syntax error'),
    ('- 1\n- 2\n', ':1', 'the document is a list, not a mapping'),
    ('hello\n', ':1', 'the document is a single value'),
    ('/steer_feedback:\n  x: 1\n', ':2', "section '/steer_feedback' has no "
     "ros__parameters (found 'x: 1')"),
    ('/steer_feedback: 3\n', ':1', "section '/steer_feedback' has no "
     'ros__parameters'),
    ('/steer_feedback:\n  ros__parameters: 3\n', ':2', 'must be a mapping'),
    ('ros__parameters:\n  x: 1\n', ':1', 'without a node name above it'),
    ('/steer_feedback:\n  ros__parameters:\n    x: 1\n  other: 2\n', ':4',
     "has 'other' beside ros__parameters"),
    ('/steer_*:\n  ros__parameters:\n    x: 1\n', ':2',
     'is not a valid node name'),
    ('/**:\n  ros__parameters:\n    x: &a 1\n    y: *a\n', ':4',
     'aliases are not supported'),
    ('/**:\n  ros__parameters:\n    x: [1, a]\n', ':3',
     'a list must hold values of one type, got integer, string'),
    ('/**:\n  ros__parameters:\n    x:\n', ':3', 'x has no value'),
    ('/**:\n  ros__parameters:\n    x: [[1]]\n', ':3', 'only plain values'),
    ('', '', 'no section for node /steer_feedback (sections: none)'),
    ('? [1]\n: 2\n', ':1', 'a key must be a non-empty name'),
    ('/**:\n  ros__parameters:\n    x: "\x07"\n', '', 'YAML error'),
])
def test_a_bad_file_is_refused_in_one_line_naming_it(tmp_path, text, where,
                                                     problem):
    path = write(tmp_path, text)
    with pytest.raises(ParameterFileError) as error:
        load_params_file(path)
    message = str(error.value)
    assert message.startswith(f'{path}{where}: ') and problem in message
    assert '\n' not in message


def test_a_file_that_is_not_utf8_is_refused(tmp_path):
    path = tmp_path / 'latin1.yaml'
    path.write_bytes('/**:\n  ros__parameters:\n    x: \xe9\n'.encode(
        'latin-1'))
    with pytest.raises(ParameterFileError, match='not UTF-8'):
        load_params_file(str(path))


def test_the_documents_of_a_stream_add_up(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    output: '
                 '{gain: 0.5}\n---\n/**:\n  ros__parameters:\n'
                 '    input: {timeout: 0.2}\n')
    assert load_params_file(path) == {'output.gain': 0.5,
                                      'input.timeout': 0.2}


def test_a_missing_file_is_refused_in_one_line(tmp_path):
    path = str(tmp_path / 'nonexistent.yaml')
    with pytest.raises(ParameterFileError) as error:
        load_params_file(path)
    assert str(error.value) == (f'{path}: cannot read: No such file or '
                                'directory')


def test_a_parameter_file_error_is_a_value_error():
    assert issubclass(ParameterFileError, ValueError)


@pytest.mark.parametrize('text, value', [
    ('1962', 1962), ('1962.0', 1962.0), ('1e3', 1000.0), ('.5', 0.5),
    ('-2', -2), ('0x10', 16), ('010', 8), ('yes', True), ('Off', False),
    ('y', True), ('~', '~'), ('null', 'null'), ('1_000', '1_000'),
    ('.inf', math.inf), ('-.Inf', -math.inf), ('inf', math.inf),
    ('9223372036854775808', 9223372036854775808.0), ('1e999', '1e999'),
    ('0x1p3', 8.0), ('radial', 'radial')])
def test_plain_scalars_are_typed_as_rcl_types_them(text, value):
    result = scalar_value(text)
    assert result == value and result.__class__ is value.__class__


def test_a_quoted_scalar_is_a_string():
    assert scalar_value('1.0', quoted=True) == '1.0'


def test_nan_is_a_double():
    assert math.isnan(scalar_value('.nan')) and math.isnan(
        scalar_value('nan'))


def test_a_file_value_of_the_wrong_ros_type_is_refused_by_settings(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    tire:\n'
                 '      vertical_load: 1962\n')
    with pytest.raises(ParameterError, match='must be a double'):
        settings_from(load_params_file(path))


@pytest.mark.parametrize('pattern, fqn, matches', [
    ('/**', '/a/b/c', True), ('/*', '/a', True), ('/*', '/a/b', False),
    ('/a/**', '/a', True), ('/a/**', '/a/b/c', True), ('/a/*', '/a', False),
    ('/**/c', '/c', True), ('/**/c', '/a/b/c', True), ('/a', '/ab', False)])
def test_node_patterns_match_whole_names(pattern, fqn, matches):
    assert node_matches(pattern, fqn) is matches


# -- the command line ------------------------------------------------------
def test_ros_arguments_are_those_inside_ros_args_blocks():
    argv = ['node', 'x', '--ros-args', '-p', 'a:=1', '--', 'y', '--ros-args',
            '-r', '__ns:=/n']
    assert ros_arguments(argv) == ['-p', 'a:=1', '-r', '__ns:=/n']


def test_flags_without_a_value_are_passed_over():
    assert check_ros_args(['n', '--ros-args', '--disable-rosout-logs',
                           '--log-level', 'debug', '-p',
                           'output.gain:=0.2']) is None


def test_the_shipped_file_on_a_namespaced_node_passes():
    assert check_ros_args(['node', '--ros-args', '-r', '__ns:=/front_left',
                           '--params-file', PARAMS]) is None


def test_the_namespace_remap_decides_the_section(tmp_path):
    path = gain_file(tmp_path, '/front_left/steer_feedback')
    check_ros_args(['n', '--ros-args', '-r', '__ns:=/front_left',
                    '--params-file', path])
    with pytest.raises(ParameterFileError, match='no section for node '
                       '/steer_feedback'):
        check_ros_args(['n', '--ros-args', '--params-file', path])


def test_the_node_name_remap_decides_the_section(tmp_path):
    path = gain_file(tmp_path, '/wheel_feel')
    assert check_ros_args(['n', '--ros-args', '-r', '__node:=wheel_feel',
                           '--params-file', path]) is None


def test_a_remap_for_another_node_changes_nothing(tmp_path):
    path = gain_file(tmp_path, '/steer_feedback')
    assert check_ros_args(['n', '--ros-args', '-r', 'other:__ns:=/x',
                           '--params-file', path]) is None


def test_a_bad_value_in_a_file_names_the_file(tmp_path):
    path = gain_file(tmp_path, '/**', gain=500.0)
    with pytest.raises(ParameterError) as error:
        check_ros_args(['n', '--ros-args', '--params-file', path])
    assert str(error.value) == (f'{path}: output.gain = 500.0 is outside '
                                '[0, 100] N m per N m')


def test_a_mistyped_name_in_a_file_names_the_file(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    output:\n'
                 '      max_torqe: 2.0\n')
    with pytest.raises(ParameterFileError, match=f'^{path}: unknown '
                       "parameter 'output.max_torqe'"):
        check_ros_args(['n', '--ros-args', '--params-file', path])


def test_a_missing_file_on_the_command_line_is_one_line():
    with pytest.raises(ParameterFileError, match='^/nonexistent.yaml: '
                       'cannot read'):
        check_ros_args(['n', '--ros-args', '--params-file',
                        '/nonexistent.yaml'])


def test_a_bad_override_names_the_argument():
    with pytest.raises(ParameterError) as error:
        check_ros_args(['n', '--ros-args', '-p', 'output.max_torque:=20.0'])
    assert str(error.value).startswith('-p output.max_torque:=20.0: ')


@pytest.mark.parametrize('argv', [['--params-file'], ['-p', 'gain'],
                                  ['-r', ':=x'], ['-p', 'output.gain:=[1'],
                                  ['-p', 'output.gain:={a: 1}']])
def test_a_malformed_argument_is_refused(argv):
    with pytest.raises(ValueError):
        check_ros_args(['n', '--ros-args'] + argv)


def test_an_override_after_a_file_wins_over_it(tmp_path):
    path = gain_file(tmp_path, '/steer_feedback', gain=0.5)
    _, values = command_line_parameters(['n', '--ros-args', '--params-file',
                                         path, '-p', 'output.gain:=0.7'])
    assert values['output.gain'][0] == 0.7


def test_a_node_section_after_an_override_wins_over_it(tmp_path):
    path = gain_file(tmp_path, '/steer_feedback', gain=0.5)
    _, values = command_line_parameters(['n', '--ros-args', '-p',
                                         'output.gain:=0.7', '--params-file',
                                         path])
    assert values['output.gain'] == (0.5, path)


# -- the same files through real rclpy ---------------------------------------
CROSS_CHECKS = [
    ('/**:\n  ros__parameters:\n    a: 1\n/steer_feedback:\n'
     '  ros__parameters:\n    a: 2\n    b: 1e3\n', '/'),
    ('/steer_feedback:\n  ros__parameters:\n    a: 2\n/**:\n'
     '  ros__parameters:\n    a: 1\n', '/'),
    ('/front_left:\n  steer_feedback:\n    ros__parameters:\n'
     '      tire: {width: 0.2}\n/**/steer_feedback:\n'
     '  ros__parameters:\n    c: "x"\n', '/front_left'),
    ('/front_left/*:\n  ros__parameters:\n    d: [1.5, 2.0]\n    e: yes\n'
     '    f: 0x10\n    g: ~\n', '/front_left'),
    ('/*:\n  ros__parameters:\n    h: 010\n/other:\n  ros__parameters:\n'
     '    i: 1\n', '/'),
    ('/steer_feedback/**:\n  ros__parameters:\n    j: -.inf\n'
     '/steer_feedback/*:\n  ros__parameters:\n    k: 1\n', '/'),
    ('/**:\n  ros__parameters:\n    l: 1\n---\n/**:\n  ros__parameters:\n'
     '    l: 2\n    m: 1\n', '/'),
]


@pytest.mark.parametrize('text, namespace', CROSS_CHECKS)
def test_the_reader_gives_what_rclpy_gives(tmp_path, text, namespace):
    rclpy = pytest.importorskip('rclpy')
    from rclpy.context import Context
    from rclpy.node import Node
    path = write(tmp_path, text)
    context = Context()
    rclpy.init(args=['--ros-args', '--params-file', path], context=context)
    try:
        node = Node('steer_feedback', namespace=namespace, context=context,
                    automatically_declare_parameters_from_overrides=True)
        theirs = {name: parameter.value for name, parameter in
                  node.get_parameters_by_prefix('').items()}
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    ours = {name: value for name, (value, _) in node_parameters(
        [path], namespace=namespace).items()}
    theirs = {name: value for name, value in theirs.items()
              if name in ours or name not in ('use_sim_time',
                                              'start_type_description_service')}
    assert theirs == ours
