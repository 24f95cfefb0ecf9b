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
Run the benchmarks and write the results (`make bench`).

Writes bench/results/latest.json (every figure, every repeat) and
bench/results/latest.md (the tables), and puts the tables into
docs/performance.md between its bench markers.  Not part of the test
suite.  See docs/performance.md for the method.

A section is one entry of SECTIONS: a module of bench/ with
run(**options, log=...) -> dict (saved under the section's name in the
JSON), and the options that run() takes from the command line.  Its
tables come from report.py, or from the module's own markdown(results)
when report.py has none for it.
"""

import argparse
import datetime
import importlib
import os
import sys
import time

import benchlib
import report

# name: (module, its run() options from the command line's repeats and quick)
SECTIONS = {
    'model': ('model_cost', lambda repeats, quick: {}),
    'loop': ('loop', lambda repeats, quick: {
        'repeats': repeats, 'duration': 2.0 if quick else 4.0}),
    'latency': ('latency', lambda repeats, quick: {
        'pairs': repeats, 'probes': 60 if quick else 150}),
    'replay': ('replay_speed', lambda repeats, quick: {'repeats': repeats}),
    'fleet': ('fleet_replay', lambda repeats, quick: {
        'repeats': repeats, 'quick': quick}),
    'accuracy': ('accuracy', lambda repeats, quick: {}),
    'flood': ('flood', lambda repeats, quick: {
        'repeats': repeats, 'duration': 5.0 if quick else 10.0}),
    'parameters': ('parameter_calls', lambda repeats, quick: {
        'repeats': repeats, 'duration': 4.0 if quick else 8.0}),
    'joints': ('joint_flood', lambda repeats, quick: {
        'repeats': repeats, 'duration': 4.0 if quick else 8.0}),
}
DOC = os.path.join(benchlib.REPO, 'docs', 'performance.md')
BEGIN, END = '<!-- bench:results:begin -->', '<!-- bench:results:end -->'


def _log(text):
    print(text, flush=True)


def run_sections(sections, repeats, quick):
    """Run each section; return {name: its results}, and the modules."""
    results, modules = {}, {}
    for name in sections:
        module_name, options = SECTIONS[name]
        modules[name] = module = importlib.import_module(module_name)
        began, load = time.perf_counter(), os.getloadavg()[0]
        _log(f'{name} ...')
        started = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
        results[name] = module.run(**options(repeats, quick), log=_log)
        results[name]['load_average'] = {'start': load, 'end': os.getloadavg()[0]}
        # its own run, told apart from the others' when merged (--merge)
        results[name]['run'] = {'started': started, 'git': benchlib.git_revision(),
                                'repeats': repeats, 'quick': quick}
        _log(f'{name}: {time.perf_counter() - began:.0f} s, load average {load:.2f} '
             f'-> {os.getloadavg()[0]:.2f}')
    return results, modules


def update_doc(tables, path=DOC):
    """Replace the text between the bench markers of docs/performance.md."""
    if not os.path.exists(path):
        return False
    with open(path, encoding='utf-8') as stream:
        text = stream.read()
    if BEGIN not in text or END not in text:
        return False
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(path, 'w', encoding='utf-8') as stream:
        stream.write(f'{head}{BEGIN}\n{tables}{END}{tail}')
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('sections', nargs='*', metavar='SECTION',
                        help=f'what to run: some of {", ".join(SECTIONS)} (default: all)')
    parser.add_argument('--repeats', type=int, default=3,
                        help='repeats of every timed figure (default 3)')
    parser.add_argument('--quick', action='store_true',
                        help='shorter windows and fewer probes: a smoke run')
    parser.add_argument('--out', default=os.path.join(benchlib.BENCH_DIR, 'results'),
                        help='directory for latest.json and latest.md')
    parser.add_argument('--no-doc', action='store_true',
                        help='leave docs/performance.md as it is')
    parser.add_argument('--merge', action='store_true',
                        help='keep the other sections of the existing latest.json: '
                             'replace only those run (each keeps its own "run")')
    args = parser.parse_args(argv)
    unknown = sorted(set(args.sections) - set(SECTIONS))
    if unknown:
        parser.error(f'unknown sections {unknown}; choose from {", ".join(SECTIONS)}')
    sections = [s for s in SECTIONS if s in args.sections] or list(SECTIONS)
    # A domain of our own in 215-232: concurrent test runs use 1-100.
    os.environ.setdefault('BENCH_ROS_DOMAIN_ID', str(215 + os.getpid() % 18))
    benchlib.setup()
    started = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
    began = time.perf_counter()
    results = {'machine': benchlib.machine(), 'started': started, 'repeats': args.repeats,
               'quick': args.quick, 'ros_domain_id': int(os.environ['ROS_DOMAIN_ID']),
               'command': ' '.join(['bench/run.py'] + (argv if argv is not None
                                                       else sys.argv[1:]))}
    found, modules = run_sections(sections, args.repeats, args.quick)
    results.update(found)
    results['seconds'] = time.perf_counter() - began
    results['load_average_end'] = list(os.getloadavg())
    latest = os.path.join(args.out, 'latest.json')
    if args.merge and os.path.exists(latest):
        # the earlier run's header and sections, these sections replaced
        note = (f'{", ".join(found)}: measured alone by {results["command"]} on '
                f'{results["machine"]["git"]}, {results["started"]}')
        results = dict(benchlib.read_json(latest), **found)
        results['notes'] = '; '.join(filter(None, [results.get('notes'), note]))
        modules.update({name: importlib.import_module(SECTIONS[name][0])
                        for name in SECTIONS if name in results and name not in modules})
    benchlib.write_json(latest, results)
    tables = report.markdown(results, {name: module.markdown for name, module in
                                       modules.items() if hasattr(module, 'markdown')})
    with open(os.path.join(args.out, 'latest.md'), 'w', encoding='utf-8') as stream:
        stream.write(tables)
    _log(tables)
    if not args.no_doc and set(sections) == set(SECTIONS) and not args.quick:
        if update_doc(tables):
            _log(f'updated {os.path.relpath(DOC, benchlib.REPO)}')
    _log(f'wrote {os.path.relpath(args.out, benchlib.REPO)}/latest.json and latest.md '
         f'in {time.perf_counter() - began:.0f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
