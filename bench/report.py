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
Markdown tables and target verdicts from a bench results JSON.

Every repeated figure is shown as ``median (min-max)`` over the repeats.
Run alone to redo the tables of a saved run:
    python bench/report.py bench/results/latest.json
"""

import math
import sys

import benchlib

TICK_SHARE = 0.05  # a tick's work under 5 % of its period
P99_SLACK_MS = 0.5  # p99 tick interval within 0.5 ms of the period
REPLAY_X = 1000.0  # offline replay at least 1000x real time (issue 5)
FLEET_PEAK_MB = 150.0  # replay offline of a 1-hour drive (issue 23)
FLEET_GROWTH = 1.3  # the 600 s drive's peak RSS against the 60 s one's
FLEET_JOBS_X = 1.7  # 4 drives, --jobs 2 against --jobs 1, on 2 cores
REPLAY_KEEP_X = 100.0  # at least 100x: the at-speed model on (issue 10), and on
# rosbags' public API (issue 8)
ERROR_SHARE = 0.005  # error under 0.5 % of M_f,lim
FLOOD_RATE_SHARE = 0.9  # in a flood, at least 90 % of loop.rate_hz (issue 9)
FLOOD_RSS_MB = 5.0  # and under 5 MB of memory growth
JOINT_FLOOD_SHARE = 0.9  # 10000-joint JointStates at 500 Hz: 90 % of the rate
# without them, in the same run (issue 20 item 8)


def _fmt(value, digits=3):
    if value is None:
        return 'n/a'
    if isinstance(value, float) and math.isinf(value):
        return 'diverges'
    if value == 0:
        return '0'
    magnitude = abs(value)
    if magnitude >= 100:
        return f'{value:.0f}'
    if magnitude >= 0.01:
        return f'{value:.{digits}g}'
    return f'{value:.2e}'


def mmm(figure, scale=1.0, digits=3):
    """'median (min-max)' of a spread dict."""
    if figure is None or figure.get('median') is None:
        return 'n/a'
    low, mid, high = (figure[k] * scale for k in ('min', 'median', 'max'))
    return f'{_fmt(mid, digits)} ({_fmt(low, digits)}-{_fmt(high, digits)})'


def pct(figure):
    return mmm(figure, 100.0, 2)


def table(header, rows):
    """Return a Markdown table of the header and the rows."""
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(str(c) for c in row) + ' |' for row in rows]
    return '\n'.join(lines)


def yes(flag):
    """Return a target's verdict."""
    return 'met' if flag else '**not met**'


def _us(figure):
    """Show a spread in ns in us."""
    return mmm(figure, 1e-3)


def _kwargs(entry):
    text = ', '.join(f'{k}={v!r}' for k, v in entry['kwargs'].items())
    return f'FeedbackConfig({text})'


def model_section(model):
    names = sorted(model['substep_ns'], key=lambda name: name.startswith('euler'))
    rows = [[f'sub-step, {name}', mmm(model['substep_ns'][name])] for name in names]
    text = '### Model cost\n\n' + table(['work', 'ns per call'], rows)
    configurations = model.get('configurations')
    if not configurations:
        return text
    rows = []
    for name, c in configurations.items():
        share = c['tick_share_of_period']
        rows.append([f'`{name}`', _kwargs(c), c['substeps_per_tick'], c['slip_source'],
                     _us(c['tick']), pct(share), yes(share['max'] < TICK_SHARE),
                     _us(c['two_inputs']), pct(c['tick_with_two_inputs_share_of_period']),
                     _us(c['after_sleep']), pct(c['after_sleep_share_of_period'])])
    return (text + f'\n\nFeedbackLoop.tick at 1 kHz, per configuration: {model["scenario"]}.'
            '  Target: the hot tick under 5 % of the 1 ms period (judged on the worst '
            'repeat).\n\n' + table(
                ['configuration', 'settings', 'sub-steps', 'slip source', 'tick, hot [us]',
                 'share of 1 ms [%]', '< 5 %', 'on_angle + on_speed [us]',
                 'tick + inputs, share [%]', 'tick after a 0.9 ms sleep [us]',
                 'after a sleep, share [%]'], rows))


def loop_section(loop):
    rows = []
    for c in loop['configurations']:
        rows.append([
            c['label'], f'{c["target_hz"]:g}', mmm(c['achieved_hz']),
            mmm(c['interval_ms.median']), mmm(c['interval_ms.p99']),
            mmm(c['interval_ms.max']), mmm(c['p99_minus_period_ms']),
            mmm(c['received_interval_ms.p99']), pct(c['cpu_share'])])
    timing = table(['executor', 'target [Hz]', 'achieved [Hz]', 'interval median [ms]',
                    'interval p99 [ms]', 'interval max [ms]', 'p99 - period [ms]',
                    'arrival p99 [ms]', 'CPU [% of a core]'], rows)
    rows = []
    for c in loop['configurations']:
        rows.append([
            c['label'], f'{c["target_hz"]:g}', mmm(c['work_us.median']),
            mmm(c['work_us.p99']), pct(c['work_share_median']),
            mmm(c['loop_tick_us.median']), pct(c['loop_tick_share_median']),
            mmm(c['torque_publish_us.median']), mmm(c['moment_publish_us.median'])])
    work = table(['executor', 'rate [Hz]', 'callback median [us]', 'callback p99 [us]',
                  'callback share [%]', 'FeedbackLoop.tick median [us]',
                  'FeedbackLoop.tick share [%]', 'torque publish median [us]',
                  'moment publish median [us]'], rows)
    skipped = (f' Not run here (no permission): {", ".join(loop["skipped"])}.'
               if loop.get('skipped') else '')
    return (f'### Loop timing\n\n{loop["inputs"]}; driver on the '
            f'{loop["driver_executor"]} executor; {loop["window_s"]:g} s window after '
            f'{loop["warmup_s"]:g} s warm-up.{skipped}\n\n' + timing
            + '\n\nWork inside the timer callback (live node, timed from the inside):\n\n'
            + work)


def latency_section(latency):
    rows = []
    for c in latency['configurations']:
        rows.append([
            c['executor'], mmm(c['relay_ms.median']), mmm(c['relay_ms.p99']),
            mmm(c['node_ms.median']), mmm(c['node_ms.p99']),
            mmm(c['added_median_ms']), mmm(c['ratio_median']), mmm(c['bound_median']),
            yes(c['met_median']), mmm(c['ratio_p99']), mmm(c['bound_p99']),
            yes(c['met_p99'])])
    return ('### Latency\n\n' + table(
        ['executor (node and relay)', 'relay median [ms]', 'relay p99 [ms]',
         'node median [ms]', 'node p99 [ms]', 'node - relay, median [ms]',
         'ratio of medians', 'bound 1 + T/relay', 'median target', 'ratio of p99s',
         'bound at p99', 'p99'], rows)
        + f'\n\n{latency["configurations"][0]["probes_per_run"]} steps per run, '
        f'{latency["configurations"][0]["pairs"]} node/relay pairs per executor; prober on '
        f'the {latency["prober_executor"]} executor.')


def _per_tick_us(x, duration, ticks):
    """Median microseconds per tick of a multiple of real time."""
    if not x or not x.get('median'):
        return 'n/a'
    return _fmt(duration / x['median'] / ticks * 1e6)


def replay_section(replay):
    configurations = replay.get('configurations')
    if not configurations:
        return '### Replay throughput\n\n(no per-configuration figures in this run)'
    duration = replay['duration_s']
    rows = []
    for name, c in configurations.items():
        total, cli = c['offline_total_x_realtime'], c['offline_cli_x_realtime']
        ticks = c['offline_ticks']
        io = {'median': duration / (duration / c['offline_read_x_realtime']['median']
                                    + duration / c['offline_write_x_realtime']['median'])}
        rows.append([
            f'`{name}`', mmm(c['loop_x_realtime']), mmm(total),
            yes(total['min'] >= REPLAY_KEEP_X), mmm(cli), yes(cli['min'] >= REPLAY_KEEP_X),
            mmm(c['offline_read_x_realtime']), mmm(c['offline_loop_x_realtime']),
            mmm(c['offline_write_x_realtime']),
            _per_tick_us(c['offline_loop_x_realtime'], duration, ticks),
            _per_tick_us(io, duration, ticks),
            mmm(c['public_total_x_realtime']), mmm(c['public_cli_x_realtime'])])
    any_entry = next(iter(configurations.values()))
    return ('### Replay throughput\n\n'
            f'{duration:g} s of inputs at {replay["input_rate_hz"]:g} Hz '
            f'({replay.get("scenario", "Fig 7 sinusoid at 10 km/h")}: angle, rate, speed; '
            f'{any_entry["offline_ticks"]} ticks), as multiples of real time, per '
            'configuration; bag to bag through bag_io.read_inputs, offline.replay and '
            'outputs.write_output; the CLI `replay offline` as a whole process (the '
            'configuration as a --params-file override).  Target: >= 100x (judged on '
            'the worst repeat).  The per-tick columns are the medians turned into '
            "microseconds per tick.  The last two columns: on rosbags' public Reader and "
            'Writer alone (STEER_FEEDBACK_BAG_FASTPATH=0).\n\n'
            + table(['configuration', 'FeedbackLoop alone', 'bag to bag', '>= 100x',
                     'CLI, whole process', '>= 100x', 'read', 'loop', 'write',
                     'loop per tick [us]', 'read + write per tick [us]',
                     'public: bag to bag', 'public: CLI'], rows))


def accuracy_section(accuracy):
    rows = []
    for r in accuracy['rows']:
        rows.append([
            r['case'], pct_value(r['peak_moment_1ms']), pct_value(r['exact_1ms']),
            pct_value(r['euler_1ms']), pct_value(r['exact_10ms']),
            pct_value(r['euler_10ms']), pct_value(r['exact_midpoint_10ms']),
            pct_value(r.get('loop_1khz_inputs_10ms')),
            _fmt(max(r['loop_vs_exact_1ms'], r['loop_vs_exact_10ms']) * 100.0),
            _fmt(max(r['reference_spread_1ms'], r['reference_spread_10ms']) * 100.0)])
    return ('### Accuracy\n\nLargest |M - M_ref| over the run, % of M_f,lim = '
            f'{accuracy["moment_limit_nm"]:.2f} N m; inputs sampled at the start of each '
            'step and held (zero-order hold).  Deterministic: one run.\n\n' + table(
                ['scenario', 'peak of M_ref', 'exact 1 ms', 'Euler 1 ms', 'exact 10 ms',
                 'Euler 10 ms', 'exact 10 ms, mid-step inputs',
                 'FeedbackLoop 10 ms, 1 kHz inputs', 'FeedbackLoop vs exact',
                 'Radau vs LSODA'], rows))


def pct_value(value):
    return _fmt(value * 100.0 if value is not None else None)


def verdicts(results):
    """(target, figure, met) for each target of issues 5, 9 and 10."""
    out = []
    model = results.get('model')
    loop = results.get('loop')
    for name, c in ((model or {}).get('configurations') or {}).items():
        share = c['tick_share_of_period']
        out.append((f'tick work < 5 % of the period: FeedbackLoop.tick, hot ({name})',
                    pct(share) + ' %', share['max'] < TICK_SHARE))
        share = c['after_sleep_share_of_period']
        out.append((f'tick work < 5 %: FeedbackLoop.tick after a sleep ({name})',
                    pct(share) + ' %', share['max'] < TICK_SHARE))
    if loop:
        for c in loop['configurations']:
            if c['target_hz'] != 1000.0:
                continue
            share = c['loop_tick_share_median']
            out.append((f'tick work < 5 %: FeedbackLoop.tick in the live node ({c["label"]})',
                        pct(share) + ' %', share['max'] < TICK_SHARE))
            share = c['work_share_median']
            out.append((f'tick work < 5 %: whole timer callback, publishing ({c["label"]})',
                        pct(share) + ' %', share['max'] < TICK_SHARE))
        for c in loop['configurations']:
            if c['target_hz'] != 1000.0:
                continue
            slack = c['p99_minus_period_ms']
            out.append((f'p99 interval within 0.5 ms of 1 ms ({c["label"]})',
                        mmm(slack) + ' ms over', slack['max'] <= P99_SLACK_MS))
    for c in (results.get('latency') or {}).get('configurations', []):
        out.append((f'latency ratio <= 1 + T/relay, medians ({c["executor"]})',
                    f'{mmm(c["ratio_median"])} vs {mmm(c["bound_median"])}',
                    c['met_median']))
    replay = results.get('replay') or {}
    for name, c in (replay.get('configurations') or {}).items():
        for prefix, text in (('offline', ''), ('public', ', public path only')):
            for key, what in (('total', 'bag to bag'), ('cli', 'whole process')):
                x = c.get(f'{prefix}_{key}_x_realtime')
                if x and x.get('median') is not None:
                    out.append((f'replay >= 100x: replay offline, {what}{text} ({name})',
                                mmm(x) + 'x', x['min'] >= REPLAY_KEEP_X))
        x = c['offline_total_x_realtime']
        out.append((f'replay >= 1000x (issue 5): bag to bag ({name})', mmm(x) + 'x',
                    x['min'] >= REPLAY_X))
    for c in (results.get('flood') or {}).get('configurations', []):
        where = f'{c["scenario"]}, {c["executor"]}'
        share = c['rate_ratio']
        out.append((f'flood: torque >= 90 % of loop.rate_hz ({where})',
                    pct(share) + ' %', share['min'] >= FLOOD_RATE_SHARE))
        growth = c['rss_growth_mb']
        out.append((f'flood: RSS growth < 5 MB ({where})', mmm(growth) + ' MB',
                    growth['max'] < FLOOD_RSS_MB))
    out += fleet_verdicts(results.get('fleet'))
    joints = results.get('joints')
    if joints:
        shipped = joints['configurations'][0]
        share = shipped['windows'][-1]['of_quiet']
        ticks = shipped['windows'][-1].get('node_tick_hz')
        ticks = f" (the node's own ticks: {mmm(ticks)} Hz)" if ticks else ''
        out.append((f'large JointStates: torque with {joints["joints"]}-joint messages at '
                    f'{joints["rate_hz"]:g} Hz >= 90 % of the rate without (issue 20, '
                    f'{shipped["configuration"]})', pct(share) + ' %' + ticks,
                    share['min'] >= JOINT_FLOOD_SHARE))
    accuracy = results.get('accuracy')
    if accuracy:
        for key, text in (('exact_1ms', 'exact flow, 1 ms'), ('exact_10ms', 'exact flow, 10 ms'),
                          ('euler_1ms', 'Euler, 1 ms'), ('euler_10ms', 'Euler, 10 ms')):
            worst = max(r[key] for r in accuracy['rows'])
            case = max(accuracy['rows'], key=lambda r: r[key])['case']
            shown = pct_value(worst) + ('' if math.isinf(worst) else ' %')
            out.append((f'error < 0.5 % of M_f,lim, every scenario: {text}',
                        f'worst {shown} ({case})', worst < ERROR_SHARE))
    return out


def fleet_verdicts(fleet):
    """(target, figure, met) of the fleet-scale replay (issue 23): two rows."""
    if not fleet:
        return []
    first, second = fleet['drives'][0], fleet['drives'][1]
    longest = fleet['drives'][-1]
    growth = fleet['peak_ratio_second_to_first']
    out = [(f'replay offline peak RSS <= {FLEET_PEAK_MB:g} MB ({longest["duration_s"]:g} s '
            f'drive, 100 Hz) and {second["duration_s"]:g} s <= {FLEET_GROWTH:g}x '
            f'{first["duration_s"]:g} s',
            f'{longest["peak_mb"]:.0f} MB (replay {longest["main_peak_mb"]:.0f} + writer '
            f'{longest["writer_peak_mb"]:.0f}); {growth:.2f}x',
            longest['peak_mb'] <= FLEET_PEAK_MB and growth <= FLEET_GROWTH)]
    ratio, speedup = fleet['write_over_loop'], fleet['jobs_speedup']
    out.append((f'write <= loop ({fleet["default_drive_s"]:g} s drive: read / loop / write / '
                f'wall); {fleet["job_drives"]} drives --jobs 2 >= {FLEET_JOBS_X:g}x --jobs 1',
                f'{fleet["read_s"]["median"]:.2f} / {fleet["loop_s"]["median"]:.2f} / '
                f'{fleet["write_s"]["median"]:.2f} / {fleet["wall_s"]["median"]:.2f} s; '
                f'{mmm(speedup)}x', ratio['max'] <= 1.0 and speedup['min'] >= FLEET_JOBS_X))
    return out


def generic_section(name):
    """Return a renderer of a section's top-level figures, one row each."""
    def render(section):
        rows = []
        for key, value in sorted(section.items()):
            if key == 'load_average':
                continue
            if isinstance(value, dict) and 'median' in value:
                rows.append([key, mmm(value)])
            elif isinstance(value, (int, float)):
                rows.append([key, _fmt(value)])
        return f'### {name}\n\n' + table(['figure', 'median (min-max)'], rows)
    return render


def markdown(results, renderers=None):
    """
    Return the tables of a results JSON.

    renderers: {section: markdown(section results)} for sections this
    module has no table for (a bench module's own markdown function).
    """
    m = results['machine']
    parts = [
        f'Run {results["started"]} on git {m["git"]}: {m["nproc"]} CPUs '
        f'({m["cpu_model"]}), Linux {m["kernel"]}, Python {m["python"]}, rclpy '
        f'{m["rclpy"]}, {m["rmw"]}, numpy {m["numpy"]}, scipy {m["scipy"]}, rosbags '
        f'{m["rosbags"]}; '
        f'load average {m["load_average"][0]:.2f} at the start, '
        f'{results["load_average_end"][0]:.2f} at the end; {results["repeats"]} repeats; '
        f'took {results["seconds"]:.0f} s; ROS domain {results["ros_domain_id"]}.',
        '### Targets\n\n' + table(['target', 'measured', 'verdict'],
                                  [[t, f, yes(ok)] for t, f, ok in verdicts(results)])]
    sections = {'model': model_section, 'loop': loop_section, 'latency': latency_section,
                'replay': replay_section, 'accuracy': accuracy_section}
    sections.update({k: v for k, v in (renderers or {}).items() if k not in sections})
    for key, value in results.items():  # a section with no table of its own
        if isinstance(value, dict) and key not in sections and key != 'machine':
            sections[key] = generic_section(key)
    for key, section in sections.items():
        if results.get(key):
            text = section(results[key])
            load = results[key].get('load_average')
            if load:
                head, _, rest = text.partition('\n')
                text = (f'{head}\n\nLoad average {load["start"]:.2f} before, '
                        f'{load["end"]:.2f} after.\n{rest}')
            parts.append(text)
    return '\n\n'.join(parts) + '\n'


if __name__ == '__main__':
    sys.stdout.write(markdown(benchlib.read_json(sys.argv[1])))
