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
What every bench script shares: the DDS environment, statistics, the machine.

setup() comes first in every bench entry point (bench/run.py,
bench/profiling.py, bench/rosprocs.py): it pins DDS discovery to loopback
and the ROS domain to the bench's own (215-232, the upper Linux range; the
tests take 1-100), so a bench never talks to a test or to another host,
and makes the repository importable here and in the processes the bench
starts.  Importing this module changes nothing.
"""

import importlib
import json
import os
import pkgutil
import platform
import signal
import subprocess
import sys
import time

BENCH_DIR = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(BENCH_DIR)
BENCH_DOMAINS = range(215, 233)

# The model configurations that bench/model_cost.py and bench/replay_speed.py
# time side by side: name -> FeedbackConfig keyword arguments.  The replay
# CLI gets the same settings as a --params-file override (params_override).
# A new configuration is one more line here.
MODEL_CONFIGURATIONS = {
    # the paper's contact-patch moment alone, one tire
    'paper': {'aligning': False, 'steering_system': False},
    # one steered tire at speed (issue 10)
    'at-speed': {'steering_system': False},
    # FeedbackConfig(): the default, two tires and the steering system
    'axle': {},
}


def setup():
    """Set loopback discovery, the bench's ROS domain, the repository on the path."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    domain = os.environ.get('BENCH_ROS_DOMAIN_ID', str(BENCH_DOMAINS[0]))
    if not domain.isdigit() or int(domain) not in BENCH_DOMAINS:
        raise SystemExit(f'BENCH_ROS_DOMAIN_ID must be in 215-232, got {domain!r}')
    os.environ['BENCH_ROS_DOMAIN_ID'] = os.environ['ROS_DOMAIN_ID'] = domain
    os.environ.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '0')
    if REPO not in sys.path:
        sys.path.insert(0, REPO)
    paths = os.environ.get('PYTHONPATH', '').split(os.pathsep)
    if REPO not in paths:  # for the processes the bench starts
        os.environ['PYTHONPATH'] = os.pathsep.join([REPO] + [p for p in paths if p])


def percentile(values, q):
    """Return the q-th percentile, 0 to 100, interpolated; None if empty."""
    data = sorted(values)
    if not data:
        return None
    position = (len(data) - 1) * q / 100.0
    low = int(position)
    high = min(low + 1, len(data) - 1)
    return data[low] + (data[high] - data[low]) * (position - low)


def distribution(values):
    """Median, p99, max and count of a sample."""
    return {'n': len(values), 'median': percentile(values, 50),
            'p99': percentile(values, 99), 'max': max(values) if values else None}


def spread(values):
    """Min, median and max over repeats (the figure every table shows)."""
    values = [v for v in values if v is not None]
    if not values:
        return {'min': None, 'median': None, 'max': None, 'runs': []}
    return {'min': min(values), 'median': percentile(values, 50),
            'max': max(values), 'runs': list(values)}


def cpu_model():
    try:
        with open('/proc/cpuinfo', encoding='utf-8') as stream:
            for line in stream:
                if line.startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or 'unknown'


def _version(distribution_name):
    from importlib import metadata
    try:
        return metadata.version(distribution_name)
    except metadata.PackageNotFoundError:
        return None


def git_revision():
    """HEAD and whether the tracked tree differs from it."""
    try:
        head = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=REPO,
                              capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(['git', 'status', '--porcelain', '--untracked-files=no'],
                               cwd=REPO, capture_output=True, text=True,
                               check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return 'unknown'
    return head + (' (modified)' if dirty else '')


def machine():
    """Return the facts docs/performance.md states about where it ran."""
    return {
        'nproc': os.cpu_count(),
        'cpus_usable': len(os.sched_getaffinity(0)),
        'cpu_model': cpu_model(),
        'kernel': platform.release(),
        'python': platform.python_version(),
        'rclpy': _version('ros-jazzy-rclpy') or _version('rclpy'),
        'rmw': os.environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp (default)'),
        'numpy': _version('numpy'),
        'scipy': _version('scipy'),
        'rosbags': _version('rosbags'),
        'load_average': list(os.getloadavg()),
        'git': git_revision(),
    }


def profiled_modules(with_node=False):
    """
    Return the modules of the per-tick path, for LineProfiler.add_module.

    Every module of steer_feedback.feedback and steer_feedback.model (and
    of steer_feedback.ros with the node): line_profiler then times every
    function and method they define, private or not, without naming them.
    """
    packages = ['steer_feedback.feedback', 'steer_feedback.model']
    if with_node:
        packages.append('steer_feedback.ros')
    modules = []
    for name in packages:
        package = importlib.import_module(name)
        modules.append(package)
        for info in pkgutil.walk_packages(package.__path__, name + '.'):
            modules.append(importlib.import_module(info.name))
    return modules


def line_profiler(modules):
    """Return a LineProfiler (bench/requirements.txt) watching the modules."""
    from line_profiler import LineProfiler
    profiler = LineProfiler()
    for module in modules:
        profiler.add_module(module)
    return profiler


def write_json(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'w', encoding='utf-8') as stream:
        json.dump(data, stream, indent=1, sort_keys=True)
        stream.write('\n')


def read_json(path):
    with open(path, encoding='utf-8') as stream:
        return json.load(stream)


def feedback_config(name):
    """Return the FeedbackConfig of one of MODEL_CONFIGURATIONS."""
    from steer_feedback.feedback import FeedbackConfig
    return FeedbackConfig(**MODEL_CONFIGURATIONS[name])


def params_override(name):
    """
    Return {ROS parameter: value} that gives configuration `name`.

    Through the node's parameter table: each FeedbackConfig keyword of the
    configuration becomes the parameter that sets that field.
    """
    from steer_feedback.parameters import PARAMETERS
    names = {spec.field: parameter for parameter, spec in PARAMETERS.items()
             if spec.target == 'config'}
    changes = MODEL_CONFIGURATIONS[name]
    missing = sorted(set(changes) - set(names))
    if missing:
        raise ValueError(f'configuration {name!r}: no parameter sets {missing}')
    return {names[key]: value for key, value in changes.items()}


def write_params_file(path, name):
    """Write configuration `name` as a ROS 2 params file; None if no override."""
    import yaml
    values = params_override(name)
    if not values:
        return None
    tree = {}
    for parameter, value in values.items():
        *groups, leaf = parameter.split('.')
        branch = tree
        for group in groups:
            branch = branch.setdefault(group, {})
        branch[leaf] = value
    with open(path, 'w', encoding='utf-8') as stream:
        yaml.safe_dump({'/**': {'ros__parameters': tree}}, stream)
    return path


def child_command(script, *args):
    """Command line running a bench script with this interpreter."""
    return [sys.executable, os.path.join(BENCH_DIR, script), *map(str, args)]


# -- the node under test and the processes beside it --------------------------
def start_node(*ros_args):
    """
    Run the node as shipped (config/steer_feedback.yaml) in its own process.

    ros_args: more ROS arguments after the params file ('-p', 'name:=value').
    Its output is discarded; stop it with stop_processes.
    """
    return subprocess.Popen(
        [sys.executable, '-m', 'steer_feedback.node', '--ros-args', '--params-file',
         os.path.join(REPO, 'config', 'steer_feedback.yaml'), *map(str, ros_args)],
        cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        env=dict(os.environ, PYTHONPATH=REPO))


def parameter_arguments(overrides):
    """Return the ROS arguments ('-p', 'name:=value', ...) of {name: value}."""
    return [arg for name, value in overrides.items() for arg in ('-p', f'{name}:={value}')]


def wait_for_torque(node, monitor, what, timeout=30.0):
    """Wait until monitor (flood.TorqueMonitor) has a torque message of node."""
    deadline = time.monotonic() + timeout
    while not monitor.times:
        if time.monotonic() > deadline or node.poll() is not None:
            raise RuntimeError(f'{what}: the node did not start')
        time.sleep(0.05)


def stop_processes(node, *helpers):
    """Kill the helper processes that run; stop the node as Ctrl-C does."""
    for helper in helpers:
        if helper is not None and helper.poll() is None:
            helper.kill()
            helper.wait()
    if node.poll() is None:
        node.send_signal(signal.SIGINT)
    try:
        node.wait(timeout=20)
    except subprocess.TimeoutExpired:
        node.kill()
        node.wait()


def run_role(parser, argv, helpers):
    """
    Parse a bench script's command line and set up DDS; run a helper role.

    helpers: {role: function(args)} of the processes the bench starts as
    itself ('publisher', 'caller', ...).  Return the arguments when the
    role is the bench's own, None when a helper ran.
    """
    args = parser.parse_args(argv)
    setup()  # loopback DDS and the bench's domain, before rclpy
    helper = helpers.get(args.role)
    if helper is None:
        return args
    helper(args)
    return None


def spread_windows(runs, labels, figures):
    """
    Return, per window label, each figure's spread over the runs.

    runs: [{label: {figure: value}}], one dict a repeat; labels: the
    windows in order.  Each entry: {'window', 'repeats', figure: spread}.
    """
    windows = []
    for label in labels:
        entry = {'window': label, 'repeats': len(runs)}
        for name in figures:
            entry[name] = spread([run[label][name] for run in runs])
        windows.append(entry)
    return windows
