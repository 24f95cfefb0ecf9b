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

"""
The node's parameters, without ROS: names, defaults, units and ranges.

The node declares them with descriptors built from this table; the offline
replay reads the same names from a --params-file YAML, so both refuse the
same values for the same reasons.
"""

from dataclasses import dataclass
import math

from steer_feedback.feedback import FeedbackConfig, RATE_SOURCES
from steer_feedback.model import TireParameters
import yaml

NODE_NAME = 'steer_feedback'


@dataclass(frozen=True)
class Spec:
    """One parameter: where it goes, its default, unit, range and text."""

    target: str  # 'tire', 'config' or 'node'
    field: str
    default: object
    unit: str
    low: float = None
    high: float = None
    text: str = ''
    read_only: bool = False
    choices: tuple = ()


_TIRE = TireParameters()
_CFG = FeedbackConfig()

PARAMETERS = {
    'tire.vertical_load': Spec(
        'tire', 'vertical_load', _TIRE.vertical_load, 'N', 1.0, 1.0e6,
        'vertical load F_z on the tire'),
    'tire.width': Spec(
        'tire', 'width', _TIRE.width, 'm', 0.01, 2.0, 'tire width B'),
    'tire.diameter': Spec(
        'tire', 'diameter', _TIRE.diameter, 'm', 0.1, 5.0,
        'tire diameter D'),
    'tire.pressure': Spec(
        'tire', 'pressure', _TIRE.pressure, 'Pa', 1.0e4, 2.0e6,
        'inflation pressure P'),
    'tire.construction': Spec(
        'tire', 'construction', _TIRE.construction, '', text='tire '
        'construction, sets c in eq 1', choices=('radial', 'bias')),
    'tire.torsional_stiffness': Spec(
        'tire', 'torsional_stiffness', _TIRE.torsional_stiffness, 'N m/rad',
        1.0, 1.0e7, 'torsional stiffness K_torsion of the tire'),
    'road.friction_coefficient': Spec(
        'tire', 'friction_coefficient', _TIRE.friction_coefficient, '',
        0.01, 3.0, 'tire-road friction coefficient mu'),
    'loop.rate_hz': Spec(
        'node', 'rate_hz', 1000.0, 'Hz', 1.0, 10000.0,
        'timer rate; one torque message per tick'),
    'loop.executor': Spec(
        'node', 'executor', 'events', '', text='rclpy executor that spins '
        'the node: events (rclpy.experimental.EventsExecutor, less CPU and '
        'latency) or single (SingleThreadedExecutor); start-up only',
        read_only=True, choices=('events', 'single')),
    'loop.realtime_priority': Spec(
        'node', 'realtime_priority', 0, '', 0, 99, text='SCHED_FIFO '
        'priority for the node process (0: normal scheduling); needs root '
        'or CAP_SYS_NICE, else a warning; start-up only', read_only=True),
    'loop.integration_step': Spec(
        'config', 'integration_step', _CFG.integration_step, 's', 1.0e-6,
        0.1, 'longest model sub-step within a tick'),
    'loop.max_substeps': Spec(
        'config', 'max_substeps', _CFG.max_substeps, '', 1, 100000,
        'most sub-steps one tick may take; a longer interval lengthens '
        'them (the step is exact for held inputs)'),
    'input.timeout': Spec(
        'config', 'input_timeout', _CFG.input_timeout, 's', 0.001, 60.0,
        'silence after which an input is stale and the output fades'),
    'input.rate_source': Spec(
        'config', 'rate_source', _CFG.rate_source, '', text='steer rate '
        'from the steering/rate topic, derived from steering/angle, or '
        'auto: the topic while it is fresh, else the angle',
        choices=RATE_SOURCES),
    'input.rate_filter_time_constant': Spec(
        'config', 'rate_filter_time_constant',
        _CFG.rate_filter_time_constant, 's', 1.0e-4, 10.0,
        'low-pass time constant of the angle-derived steer rate'),
    'input.max_angle': Spec(
        'config', 'max_angle', _CFG.max_angle, 'rad', 1.0e-3, 2.0 * math.pi,
        'largest |road-wheel angle| accepted; beyond it a message is '
        'rejected'),
    'input.max_rate': Spec(
        'config', 'max_rate', _CFG.max_rate, 'rad/s', 1.0e-3, 1000.0,
        'largest |steer rate| accepted'),
    'input.max_speed': Spec(
        'config', 'max_speed', _CFG.max_speed, 'm/s', 0.1, 1000.0,
        'largest |rolling speed| accepted'),
    'output.gain': Spec(
        'config', 'gain', _CFG.gain, 'N m per N m', 0.0, 100.0,
        'wheel torque per unit of contact-patch moment'),
    'output.max_torque': Spec(
        'config', 'max_torque', _CFG.max_torque, 'N m', 0.0, 1000.0,
        'clamp of the published torque, both signs; at most '
        'output.hard_max_torque'),
    'output.hard_max_torque': Spec(
        'config', 'hard_max_torque', _CFG.hard_max_torque, 'N m', 0.001,
        1000.0, 'rating of the device: bounds output.max_torque; set at '
        'start-up only', read_only=True),
    'output.slew_rate': Spec(
        'config', 'slew_rate', _CFG.slew_rate, 'N m/s', 0.001, 1.0e6,
        'largest rate of change of the published torque'),
    'output.max_step': Spec(
        'config', 'max_step', _CFG.max_step, 'N m', 0.001, 1000.0,
        'largest change of the published torque in one tick, however long '
        'the tick (after a stall, on a coarse /clock)'),
    'output.fade_time': Spec(
        'config', 'fade_time', _CFG.fade_time, 's', 0.001, 60.0,
        'time to fade the output fully out or in (stale input, ~/enable)'),
}


def settings_from(values):
    """
    TireParameters, FeedbackConfig and rate_hz from {parameter: value}.

    Raises ValueError naming the parameter when a value or a combination
    is refused.  Shared by the node and the offline replay.
    """
    tire, config, node = {}, {}, {}
    for name, spec in PARAMETERS.items():
        value = values.get(name, spec.default)
        if spec.choices:
            if value not in spec.choices:
                raise ValueError(f'{name} must be one of '
                                 f'{list(spec.choices)}, got {value!r}')
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f'{name} must be a number, got {value!r}')
        elif not spec.low <= value <= spec.high:
            raise ValueError(f'{name} = {value!r} is outside [{spec.low:g}, '
                             f'{spec.high:g}] {spec.unit}'.rstrip())
        elif isinstance(spec.default, float):
            value = float(value)
        {'tire': tire, 'config': config, 'node': node}[spec.target][
            spec.field] = value
    try:
        return (TireParameters(**tire), FeedbackConfig(**config),
                node['rate_hz'])
    except ValueError as error:
        raise ValueError(_with_parameter_names(str(error))) from None


def _with_parameter_names(message):
    """Say 'tire.width must be ...' where the model says 'width must be'."""
    field, _, rest = message.partition(' ')
    for name, spec in PARAMETERS.items():
        if spec.field == field:
            return f'{name} {rest}'
    return message


def load_params_file(path, node_name=NODE_NAME):
    """
    {parameter: value} for node_name from a ROS 2 --params-file YAML.

    Takes the node's own section and the '/**' wildcard section, flattens
    nested keys with dots as ROS does, and refuses unknown names.
    """
    with open(path, encoding='utf-8') as stream:
        document = yaml.safe_load(stream) or {}
    if not isinstance(document, dict):
        raise ValueError(f'{path}: not a ROS 2 parameter file')
    values = {}
    for key in ('/**', node_name, '/' + node_name):
        section = document.get(key)
        if section is None:
            continue
        if not isinstance(section, dict) or 'ros__parameters' not in section:
            raise ValueError(f'{path}: section {key!r} has no ros__parameters')
        _flatten(section['ros__parameters'], '', values)
    unknown = sorted(set(values) - set(PARAMETERS) - {'use_sim_time'})
    if unknown:
        raise ValueError(f'{path}: unknown parameters {unknown}')
    values.pop('use_sim_time', None)
    return values


def _flatten(tree, prefix, out):
    for key, value in tree.items():
        name = prefix + str(key)
        if isinstance(value, dict):
            _flatten(value, name + '.', out)
        else:
            out[name] = value
