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
The node's /diagnostics: one builder per status, each a pure function.

inputs_status   accepted and rejected counts, the steer rate source, and
                staleness as the ticks decided it over the window
sources_status  which source each quantity is taken from (steer, speed,
                motion, hand wheel), and a WARN naming the two sources
                when both publish at once
loop_status     achieved rate and the worst gap between ticks, against
                loop.rate_hz and input.timeout; work, clock resets
output_status   torque, moment, fade, enable, saturation
model_status    contact patch, friction moment limit, twist

Each takes the FeedbackLoop, and the LoopWindow of ros/loop_statistics.py
where it judges a window, and returns a diagnostic_msgs/DiagnosticStatus
with its level and message.  The levels judge what the wheel felt over the
window (a rate, a gap, ticks that faded), not single late ticks.
"""

from dataclasses import dataclass, field

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

from steer_feedback.feedback.inputs import ANGLE, ODOMETRY, RATE, SPEED
from steer_feedback.topics import ANGLE_TOPIC, HAND_WHEEL_TOPIC
from steer_feedback.topics import ODOMETRY_TOPIC, RATE_TOPIC, SPEED_TOPIC
from steer_feedback.topics import STEERING_JOINT_TOPIC, TWIST_TOPIC

INPUT_TOPICS = {ANGLE: ANGLE_TOPIC, RATE: RATE_TOPIC, SPEED: SPEED_TOPIC,
                ODOMETRY: ODOMETRY_TOPIC}
# The topics of each source of each quantity (FeedbackLoop.sources).
SOURCE_TOPICS = {
    ('steer', 'topic'): f'{ANGLE_TOPIC}, {RATE_TOPIC}',
    ('steer', 'joint_state'): STEERING_JOINT_TOPIC,
    ('speed', 'topic'): SPEED_TOPIC,
    ('speed', 'odometry'): ODOMETRY_TOPIC,
    ('speed', 'twist'): TWIST_TOPIC,
    ('motion', 'odometry'): ODOMETRY_TOPIC,
    ('motion', 'twist'): TWIST_TOPIC,
    ('hand_wheel', 'joint_state'): HAND_WHEEL_TOPIC,
}
HARDWARE_ID = 'steer_feedback'
# Achieved share of loop.rate_hz below which the loop is WARN and ERROR.
WARN_RATE, ERROR_RATE = 0.8, 0.5
OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, \
    DiagnosticStatus.ERROR


def _status(name):
    return DiagnosticStatus(name=f'steer_feedback: {name}',
                            hardware_id=HARDWARE_ID)


def _kv(status, key, value):
    status.values.append(KeyValue(key=key, value=str(value)))


def _level(status, level, message):
    status.level = level
    status.message = message
    return status


@dataclass(slots=True)
class InputCount:
    """What the node took of one input topic, counted per message."""

    accepted: int = 0  # taken by the loop, or ignored for another source
    rejected: dict = field(default_factory=dict)  # reason -> count
    time: float = None  # loop time of the latest accepted message [s]
    rejected_time: float = None  # loop time of the latest refusal [s]
    reason: str = None  # why the latest refused message was refused
    # the observed rate: messages over at least 1 s of arrival time
    window_start: float = None  # s
    window_count: int = 0  # messages after the window's first
    rate: float = None  # Hz, over the latest full window

    def observe(self, now):
        """Count a message accepted at ``now`` [s]; follow its rate."""
        start = self.window_start
        if start is None or now < start:
            self.window_start, self.window_count = now, 0
        else:
            self.window_count += 1
            if now - start >= 1.0:
                self.rate = self.window_count / (now - start)
                self.window_start, self.window_count = now, 0
        self.accepted += 1
        self.time = now

    def rate_text(self):
        """Return the observed rate [Hz] as reported, or 'unknown'."""
        rate = self.rate
        if rate is None and self.window_count:
            span = self.time - self.window_start
            rate = self.window_count / span if span > 0.0 else None
        return 'unknown' if rate is None else f'{rate:.1f}'


def refused_inputs(counts):
    """
    Return 'topic (reason)' of each input whose latest message was refused.

    counts: {topic: InputCount}.  Such an input feeds nothing (and, under
    'auto', is no quantity's source) until a message of it is accepted.
    """
    return [f'{topic} ({count.reason})' for topic, count in counts.items()
            if count.rejected_time is not None and (
                count.time is None or count.rejected_time > count.time)]


def _topic(name):
    return INPUT_TOPICS.get(name, name)


# The quantity (FeedbackLoop.sources) that each input of the loop carries.
INPUT_QUANTITIES = {ANGLE: 'steer', RATE: 'steer', SPEED: 'speed'}


def stale_topics(loop, names, tick_time):
    """
    Return the topics of the stale inputs `names`, once each.

    An input fed by another source than its Float64 topic (the steer angle
    and rate from steering/joint_states, the speed from the odometry or
    the twist) is named by the topic of the source in use at tick_time.
    """
    in_use = {} if tick_time is None else {
        quantity: status.in_use
        for quantity, status in loop.sources(tick_time).items()}
    topics = []
    for name in sorted(names):
        quantity = INPUT_QUANTITIES.get(name)
        topic = SOURCE_TOPICS.get((quantity, in_use.get(quantity)))
        if topic is None or in_use.get(quantity) == 'topic':
            topic = _topic(name)
        if topic not in topics:
            topics.append(topic)
    return topics


def waiting_inputs(loop):
    """Return the topics the model needs that have had no message yet."""
    return [_topic(name) for name in loop.last.stale
            if name in loop.inputs and loop.inputs[name].time is None]


def inputs_status(loop, counts, window, tick_time, *, new_rejections,
                  input_quiet, timeout, queue_depth=None):
    """
    Build the inputs status over a window: ERROR when ticks faded for them.

    counts: {topic: InputCount} of the node's inputs; tick_time: the loop
    time of the latest tick [s] (ages are given at it); input_quiet:
    steady seconds since the latest input message; timeout: input.timeout
    [s]; queue_depth: input.queue_depth, reported when given (what a
    replay compares its clock steps with).
    """
    status = _status('inputs')
    result = loop.last
    keys = {topic: key for key, topic in INPUT_TOPICS.items()}
    for topic, count in counts.items():
        age = 'never' if count.time is None or tick_time is None else \
            f'{tick_time - count.time:.3f}'
        _kv(status, f'{topic} age at the last tick [s]', age)
        _kv(status, f'{topic} accepted', count.accepted)
        _kv(status, f'{topic} observed rate [Hz]', count.rate_text())
        _kv(status, f'{topic} rejected', sum(count.rejected.values()))
        for reason, number in sorted(count.rejected.items()):
            _kv(status, f'{topic} rejected: {reason}', number)
        if topic in keys:
            _kv(status, f'{topic} stale ticks',
                window.stale.get(keys[topic], 0))
    _kv(status, 'steer rate source', result.rate_source)
    _kv(status, 'slip source', result.slip_source)
    _kv(status, 'ticks faded for stale input', window.stale_ticks)
    _kv(status, 'ticks in the period', window.ticks)
    if queue_depth is not None:
        _kv(status, 'kept of each input between ticks', queue_depth)
    refused = refused_inputs(counts)
    for text in refused:
        _kv(status, 'refusing', text)
    refusing = ('; refusing every message of ' + ', '.join(refused)
                if refused else '')
    waiting = waiting_inputs(loop)
    if waiting:
        return _level(status, WARN, 'waiting for the first message on '
                      + ', '.join(waiting) + refusing + '; output zero')
    if window.stale_ticks:
        stale = ', '.join(stale_topics(loop, window.stale, tick_time))
        return _level(status, ERROR, f'stale in {window.stale_ticks} of '
                      f'{window.ticks} ticks ({stale}){refusing}; output '
                      'faded')
    if not window.ticks and input_quiet > timeout:
        return _level(status, ERROR, f'no input for {input_quiet:.1f} s of '
                      'steady time')
    if new_rejections:
        return _level(status, WARN, f'{new_rejections} messages rejected '
                      'in the last period' + refusing)
    return _level(status, OK, 'inputs fresh' if window.ticks else
                  'inputs arriving; no tick to use them')


def rejected_total(counts):
    """Return the messages rejected on all inputs ({topic: InputCount})."""
    return sum(sum(count.rejected.values()) for count in counts.values())


def _source_topics(quantity, source):
    return SOURCE_TOPICS.get((quantity, source), source)


def sources_status(loop, tick_time):
    """
    Build the sources status: each quantity's source; WARN on a conflict.

    For each quantity of loop.sources (at the latest tick's time,
    tick_time [s]): the source in use, the setting (auto or pinned), the
    sources heard within input.timeout and the messages ignored.  Two
    sources publishing at once under auto, or a pinned source's rival
    publishing, is a WARN that names both, never a silent mix.
    """
    status = _status('sources')
    if tick_time is None:
        return _level(status, OK, 'no tick yet')
    conflicts, in_use = [], []
    for quantity, source in loop.sources(tick_time).items():
        _kv(status, f'{quantity} source', source.in_use)
        _kv(status, f'{quantity} setting', source.setting)
        _kv(status, f'{quantity} publishing',
            ', '.join(source.publishing) or 'none')
        for name, count in sorted(source.ignored.items()):
            _kv(status, f'{quantity} ignored from {name}', count)
        _kv(status, f'{quantity} conflict', source.conflict)
        in_use.append(f'{quantity} from {source.in_use}')
        if source.conflict:
            heard = ' and '.join(
                f'{name} ({_source_topics(quantity, name)})'
                for name in source.publishing)
            pinned = ('' if source.setting == 'auto' else
                      f', pinned to {source.setting}')
            conflicts.append(f'{quantity}: {heard} publish at once; '
                             f'using {source.in_use}{pinned}')
    if conflicts:
        return _level(status, WARN, '; '.join(conflicts))
    return _level(status, OK, ', '.join(in_use))


def loop_status(loop, window, rate_hz, *, timeout, sim_time,
                stalled_for=None):
    """
    Build the loop status from the window's rate and its worst gap.

    On wall time: ERROR below 50 % of rate_hz or with a gap longer than
    timeout (input.timeout: the torque was held as long as a silent input
    may be), WARN below 80 % or over half of it.  A busy machine's late
    ticks are not warned of: below 80 % the mean update interval is still
    only 1.25 periods.  On simulated time the ticks follow /clock: only a
    gap is judged.  stalled_for: steady seconds the watchdog has faded
    the output (no tick, no input): ERROR.
    """
    status = _status('loop')
    # Judged as stated: the rate to 0.1 Hz and the gap to 1 us, so that a
    # report at 799.96 Hz, shown as 800.0, is not WARN below 800.
    rate, gap = round(window.rate, 1), round(window.worst_gap, 6)
    _kv(status, 'rate target [Hz]', f'{rate_hz:g}')
    _kv(status, 'rate achieved [Hz]', f'{rate:.1f}')
    _kv(status, 'worst gap between ticks [ms]', f'{gap * 1e3:.3f}')
    _kv(status, 'tick work max [ms]', f'{window.work_max * 1e3:.3f}')
    _kv(status, 'ticks overran', window.overruns)
    _kv(status, 'ticks with lengthened sub-steps', loop.capped_ticks)
    _kv(status, 'clock resets', loop.clock_resets)
    if stalled_for is not None:
        return _level(status, ERROR, f'no tick and no input for '
                      f'{stalled_for:.1f} s of steady time (is /clock '
                      'running?): output faded to zero on the steady clock')
    if window.ticks == 0:
        return _level(status, WARN, 'no ticks (is /clock running?)') \
            if sim_time else _level(status, ERROR, 'no ticks')
    figures = f'worst gap {gap * 1e3:.1f} ms'
    if sim_time:
        if gap > timeout:
            return _level(status, WARN, f'simulated time: {figures} of '
                          'steady time between ticks (/clock slow or '
                          'paused)')
        return _level(status, OK, f'simulated time: {window.ticks} ticks '
                      f'on /clock, {figures}')
    ratio = rate / rate_hz
    figures = f'loop at {ratio:.0%} of its rate, {figures}'
    if ratio < ERROR_RATE or gap > timeout:
        return _level(status, ERROR, figures)
    if ratio < WARN_RATE or gap > 0.5 * timeout:
        return _level(status, WARN, figures)
    return _level(status, OK, figures)


def output_status(loop, stalled=False):
    """Build the output status: WARN waiting, disabled, fading, saturated."""
    status = _status('output')
    cfg, result = loop.config, loop.last
    _kv(status, 'torque [N m]', f'{result.torque:.4f}')
    _kv(status, 'moment [N m]', f'{result.moment:.4f}')
    _kv(status, 'fade', f'{result.fade:.3f}')
    _kv(status, 'enabled', loop.enabled)
    _kv(status, 'saturated', result.saturated)
    _kv(status, 'max torque [N m]', f'{cfg.max_torque:g}')
    _kv(status, 'hard max torque [N m]', f'{cfg.hard_max_torque:g}')
    if stalled:
        return _level(status, ERROR, 'faded out on the steady clock: no '
                      'tick and no input')
    if waiting_inputs(loop):
        return _level(status, WARN, 'zero until the inputs arrive')
    if not loop.enabled:
        return _level(status, WARN, 'disabled by ~/enable')
    if result.fade < 1.0:
        return _level(status, WARN, 'fading')
    if result.saturated:
        return _level(status, WARN, 'saturated at max torque')
    return _level(status, OK, 'ok')


def model_status(loop):
    """Build the model status: contact patch, M_f,lim, twist; always OK."""
    status = _status('model')
    patch = loop.model.patch
    _kv(status, 'contact patch half length a [m]', f'{patch.half_length:.5f}')
    _kv(status, 'contact patch half width b [m]', f'{patch.half_width:.5f}')
    _kv(status, 'friction moment limit [N m]',
        f'{loop.model.moment_limit:.3f}')
    _kv(status, 'twist [rad]', f'{loop.model.twist:.6f}')
    result = loop.last
    _kv(status, 'tire at speed (model.aligning)', loop.config.aligning)
    _kv(status, 'slip source', result.slip_source)
    _kv(status, 'slip angle [rad]', f'{result.slip_angle:.6f}')
    _kv(status, 'lateral force [N]', f'{result.lateral_force:.2f}')
    _kv(status, 'road-wheel moment [N m]', f'{result.road_wheel_moment:.4f}')
    _kv(status, 'friction limit scale',
        f'{loop.model.limit_scale:.4f}')
    return _level(status, OK, 'ok')
