# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The checks behind test_conventions, as functions of files and text.

Each returns what it found wrong (an empty list when all is well), so
that the tests can run it on the repository and on a made-up bad case,
and print every offender at once rather than the first.
"""

import ast
import json
import os
import re
import subprocess
import sys
import tempfile

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

# The copyright line, then one of the two licence forms the sources use:
# the full Apache-2.0 notice, or its short form pointing at LICENSE.
COPYRIGHT = re.compile(r'Copyright (\d{4})(-\d{4})? The steer_feedback authors$')
FULL_NOTICE = [
    '',
    'Licensed under the Apache License, Version 2.0 (the "License");',
    'you may not use this file except in compliance with the License.',
    'You may obtain a copy of the License at',
    '',
    '    http://www.apache.org/licenses/LICENSE-2.0',
    '',
    'Unless required by applicable law or agreed to in writing, software',
    'distributed under the License is distributed on an "AS IS" BASIS,',
    'WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or '
    'implied.',
    'See the License for the specific language governing permissions and',
    'limitations under the License.',
]
SHORT_NOTICE = ['Licensed under the Apache License, Version 2.0; see LICENSE.']


def header_problem(text):
    """
    Say what is wrong with the licence header of a '#'-commented file.

    The header is the file's first comment block, after a '#!' line if
    it has one: the copyright line, then the full Apache-2.0 notice or
    its one-line form.  Return None when it is there.
    """
    lines = text.splitlines()
    if lines and lines[0].startswith('#!'):
        lines = lines[1:]
    block = []
    for line in lines:
        if not line.startswith('#'):
            break
        block.append(line[1:].removeprefix(' ').rstrip())
    if not block or not COPYRIGHT.match(block[0]):
        return ('no copyright line "# Copyright YEAR The steer_feedback '
                'authors" at the top')
    notice = block[1:]
    if notice[:len(FULL_NOTICE)] == FULL_NOTICE or \
            notice[:len(SHORT_NOTICE)] == SHORT_NOTICE:
        return None
    return 'the Apache-2.0 licence lines do not follow the copyright line'


def size_offenders(path, source, max_lines=600, max_function=80,
                   max_positional=5):
    """
    List the size limits that one module breaks, each as 'file:line ...'.

    A module over max_lines lines; a function (or method, or nested
    function) spanning more than max_function lines from its def line
    to its last (decorators not counted); a function taking more than max_positional
    positional parameters, self or cls of a method not counted, and
    *args counted as too many whatever the others.
    """
    found = []
    count = len(source.splitlines())
    if count > max_lines:
        found.append(f'{path}:1 module has {count} lines '
                     f'(at most {max_lines})')
    tree = ast.parse(source, filename=path)
    for node, in_class in _functions(tree):
        length = node.end_lineno - node.lineno + 1
        if length > max_function:
            found.append(f'{path}:{node.lineno} {node.name}() has {length} '
                         f'lines (at most {max_function})')
        positional = node.args.posonlyargs + node.args.args
        names = [arg.arg for arg in positional]
        if in_class and names and names[0] in ('self', 'cls') and not \
                _is_static(node):
            names = names[1:]
        if node.args.vararg is not None:
            found.append(f'{path}:{node.lineno} {node.name}() takes '
                         f'*{node.args.vararg.arg} (at most '
                         f'{max_positional} positional parameters)')
        elif len(names) > max_positional:
            found.append(f'{path}:{node.lineno} {node.name}() takes '
                         f'{len(names)} positional parameters (at most '
                         f'{max_positional})')
    return sorted(found, key=lambda line: int(
        line.split(' ', 1)[0].rsplit(':', 1)[1]))


def _functions(tree):
    """Yield each function definition with whether a class holds it."""
    stack = [(tree, False)]
    while stack:
        node, _ = stack.pop()
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                yield child, isinstance(node, ast.ClassDef)
            stack.append((child, False))


def _is_static(node):
    return any(isinstance(d, ast.Name) and d.id == 'staticmethod'
               for d in node.decorator_list)


# Connection failures that mean the registry cannot be reached at all,
# as pip and urllib3 print them.
UNREACHABLE = re.compile(
    r'No route to host|Network is unreachable|Temporary failure in name '
    r'resolution|Name or service not known|NewConnectionError|'
    r'Failed to establish a new connection')
NOT_FOUND = re.compile(r'No matching distribution found for (\S+)')
# How pip names the sdist whose metadata it could not build.
NOT_BUILT = re.compile(r'error while generating package metadata\.\s*'
                       r'\S+\s+(\S+)')


def requirement_lines(path):
    """
    Read a requirements file and the files it includes with -r.

    Return (file name, line number, requirement text) for each
    requirement.  Any other pip option is refused, so that the check
    does not pass over a line it does not understand.
    """
    lines = []
    folder = os.path.dirname(path)
    with open(path) as handle:
        for number, raw in enumerate(handle, 1):
            line = raw.split(' #')[0].strip()
            if not line or line.startswith('#'):
                continue
            include = re.match(r'(-r|--requirement)\s*=?\s*(\S+)$', line)
            if include:
                lines += requirement_lines(
                    os.path.join(folder, include.group(2)))
            elif line.startswith('-'):
                raise ValueError(f'{path}:{number}: option not handled '
                                 f'by this check: {line}')
            else:
                lines.append((os.path.basename(path), number, line))
    return lines


def for_python(lines, version):
    """
    Keep the requirements whose markers hold on Python `version`.

    pip evaluates markers against the interpreter that runs it, not the
    one --python-version names, so they are decided here.  Return
    {requirement without its marker: 'file:line'}.
    """
    environment = {'python_version': version,
                   'python_full_version': version + '.0'}
    kept = {}
    for name, number, text in lines:
        requirement = Requirement(text)
        if requirement.marker is not None and \
                not requirement.marker.evaluate(environment):
            continue
        requirement.marker = None
        kept[str(requirement)] = f'{name}:{number}'
    return kept


def _pip_resolve(requirements, version, folder):
    """Run one pip resolution of `requirements` for Python `version`."""
    listing = os.path.join(folder, f'requirements-{version}.txt')
    with open(listing, 'w') as handle:
        handle.write('\n'.join(requirements) + '\n')
    # --no-deps: each line is checked alone, and pip then allows sdists
    # with --python-version, which the few projects shipping only an
    # sdist need.  Wheels are preferred; an sdist's metadata is built in
    # pip's own isolated environment, with the build backend its
    # pyproject.toml asks for: this venv's setuptools (65 in a Python
    # 3.10 venv) cannot read evdev 2.0's PEP 639 licence string, which
    # the isolated, current setuptools can.  uninstallable() flags an
    # sdist where other Pythons get a wheel.  --dry-run with --report
    # reads the metadata and installs nothing.
    command = [sys.executable, '-m', 'pip', 'install', '--dry-run',
               '--no-deps', '--ignore-installed', '--prefer-binary',
               '--python-version', version, '--target',
               os.path.join(folder, f'target-{version}'),
               '--report', os.path.join(folder, f'report-{version}.json'),
               '--retries', '1', '--timeout', '20',
               '--disable-pip-version-check', '--quiet', '-r', listing]
    return subprocess.Popen(command, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)


def uninstallable(paths, versions):
    """
    Find the requirements that pip cannot satisfy on each Python version.

    The requirements of `paths` (their -r includes followed) are
    resolved one version at a time by pip against the configured
    registry, the versions side by side.  Return (problems, unreachable):
    problems lists 'file:line requirement: Python X.Y: reason';
    unreachable is pip's connection error where the registry could not
    be reached, else None.
    """
    lines = []
    for path in paths:
        lines += requirement_lines(path)
    pending = {version: for_python(lines, version) for version in versions}
    pending = {version: kept for version, kept in pending.items() if kept}
    problems = []
    wheels = {}  # {(requirement, version): whether pip chose a wheel}
    with tempfile.TemporaryDirectory() as folder:
        while pending:
            running = {version: _pip_resolve(list(kept), version, folder)
                       for version, kept in pending.items()}
            for version, process in running.items():
                output, _ = process.communicate()
                kept = pending[version]
                if process.returncode == 0:
                    problems += _unreported(kept, version, os.path.join(
                        folder, f'report-{version}.json'), wheels)
                    del pending[version]
                    continue
                if UNREACHABLE.search(output):
                    return problems, UNREACHABLE.search(output).group(0)
                missing = NOT_FOUND.search(output)
                unbuilt = NOT_BUILT.search(output)
                culprit = (missing and _line_for(missing.group(1), kept)
                           or unbuilt and _line_for(unbuilt.group(1), kept))
                if culprit is None:
                    said = [line for line in output.splitlines()
                            if not line.startswith('WARNING: Location')]
                    problems.append(f'Python {version}: pip failed:\n'
                                    + '\n'.join(said[-20:]))
                    del pending[version]
                    continue
                reason = ('no release matches' + _why(culprit, output)
                          if missing else 'only an sdist, which pip could '
                          'not read without building it')
                problems.append(f'{kept.pop(culprit)} {culprit}: Python '
                                f'{version}: {reason}')
                if not kept:
                    del pending[version]
    # A project with wheels for some Pythons and only its sdist for
    # another would build from source there (a compiler, minutes).
    for (requirement, version), wheel in sorted(wheels.items()):
        if not wheel and any(wheels[key] for key in wheels
                             if key[0] == requirement):
            problems.append(f'{requirement}: Python {version}: only an '
                            f'sdist, where other Pythons get a wheel')
    return problems, None


def _unreported(kept, version, report, wheels):
    """
    List the kept requirements that pip's report does not resolve.

    Note in `wheels` whether pip chose a wheel for each of them.
    """
    with open(report) as handle:
        resolved = {canonicalize_name(item['metadata']['name']):
                    item['download_info']['url'].endswith('.whl')
                    for item in json.load(handle)['install']}
    for requirement in kept:
        name = canonicalize_name(Requirement(requirement).name)
        if name in resolved:
            wheels[requirement, version] = resolved[name]
    return [f'{where} {requirement}: Python {version}: not in the '
            f'resolution pip reported' for requirement, where in kept.items()
            if canonicalize_name(Requirement(requirement).name)
            not in resolved]


def _line_for(printed, kept):
    """Return the kept requirement pip named in its error, or None."""
    name = canonicalize_name(Requirement(printed).name)
    return next((requirement for requirement in kept if canonicalize_name(
        Requirement(requirement).name) == name), None)


def _why(requirement, output):
    """Return the Requires-Python pip printed for a pinned release, if any."""
    pins = [spec.version for spec in Requirement(requirement).specifier
            if spec.operator == '==']
    for version in pins:
        said = re.search(re.escape(version) + r' Requires-Python (\S+?)[;\s]',
                         output + '\n')
        if said:
            return f' (pip: {version} has Requires-Python {said.group(1)})'
    return ''


SECTION = re.compile(r'(\d+\.\d+\.\d+) \((\d{4}-\d{2}-\d{2})\)$')


def changelog_problems(path, package_version):
    """
    Check a REP 132 changelog the way catkin's release tools read it.

    catkin_pkg's parser must take it (what it raises otherwise goes
    through to the caller); its newest version must be
    `package_version`; its sections must run newest first, each dated
    no later than the one above it and holding at least one entry.
    """
    from catkin_pkg.changelog import get_changelog_from_path
    problems = []
    changelog = get_changelog_from_path(path, 'steer_feedback')  # or raises
    if changelog is None:
        return [f'{path}: catkin_pkg found no changelog there']
    parsed = list(changelog.foreach_version(reverse=True))
    if not parsed:
        return [f'{path}: no version sections']
    with open(path) as handle:
        lines = handle.read().splitlines()
    # The sections as the file orders them (catkin_pkg sorts its own).
    titles = [(number, SECTION.match(line)) for number, line in
              enumerate(lines, 1)
              if number < len(lines) and SECTION.match(line)
              and re.fullmatch(r'-+', lines[number])]
    order = [match.group(1) for _, match in titles]
    if order != [version for version, _, _ in parsed]:
        problems.append(f'{path}: sections {order} are not newest first '
                        f'(catkin_pkg reads '
                        f'{[version for version, _, _ in parsed]})')
    dates = [match.group(2) for _, match in titles]
    if dates != sorted(dates, reverse=True):
        problems.append(f'{path}: section dates {dates} go forwards')
    for version, _, content in parsed:
        if not any(str(item).strip() for item in content):
            problems.append(f'{path}: {version} has no entry')
    if parsed[0][0] != package_version:
        problems.append(f'{path}: newest version {parsed[0][0]}, but the '
                        f'package is {package_version}')
    return problems
