# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The package's conventions: headers, package.xml, changelog, sizes, Pythons.

In the spirit of the ament_copyright and ament_xmllint tests of a ROS
package, but offline and written for this package's own header forms:
the checks themselves are in package_checks.py, and each is also run on
a made-up bad case here, so that a check which could not fail would be
seen.
"""

import os
import subprocess
import xml.dom.minidom

from catkin_pkg.package import parse_package
from package_checks import changelog_problems, header_problem
from package_checks import size_offenders, uninstallable
import pytest

from support import REPO

PACKAGE_XML = os.path.join(REPO, 'package.xml')
# The interpreters the README promises (make checks the same range).
PYTHONS = ('3.10', '3.11', '3.12', '3.13')
# catkin_pkg's changelog reader calls a docutils method docutils deprecates.
OLD_DOCUTILS_CALL = pytest.mark.filterwarnings(
    'ignore:nodes.Node.traverse:DeprecationWarning')
REQUIREMENTS = [os.path.join(REPO, 'requirements.txt'),
                os.path.join(REPO, 'requirements-test.txt')]


def _tracked_files():
    """Return the repository's files as git lists them, or as on disk."""
    listed = subprocess.run(['git', 'ls-files', '-co', '--exclude-standard'],
                            cwd=REPO, capture_output=True, text=True)
    if listed.returncode == 0 and listed.stdout.strip():
        names = listed.stdout.splitlines()
    else:
        skip = {'.git', '.venv', 'build', 'install', 'log', '__pycache__'}
        names = [os.path.relpath(os.path.join(root, name), REPO)
                 for root, dirs, files in os.walk(REPO)
                 if not skip & set(os.path.relpath(root, REPO).split(os.sep))
                 for name in files]
    return [name for name in names if os.path.isfile(os.path.join(REPO,
                                                                  name))]


def _is_script(path):
    with open(path, 'rb') as handle:
        first = handle.readline()
    return first.startswith(b'#!') and (b'sh' in first or b'python' in first)


def _source_files():
    """Python sources, the Makefile, CI's script and any shell script."""
    return sorted(
        name for name in _tracked_files()
        if name.endswith(('.py', '.sh', '.bash'))
        or name in ('Makefile', os.path.join('.ci', 'run'))
        or _is_script(os.path.join(REPO, name)))


@pytest.mark.linter
def test_every_source_file_carries_the_copyright_and_licence():
    sources = _source_files()
    assert len(sources) > 100  # the listing found the tree
    assert {'setup.py', 'Makefile', os.path.join('.ci', 'run')} <= set(
        sources)
    missing = []
    for name in sources:
        with open(os.path.join(REPO, name)) as handle:
            problem = header_problem(handle.read())
        if problem:
            missing.append(f'{name}: {problem}')
    assert not missing, '\n'.join(missing)


def test_the_header_check_tells_a_header_from_its_absence():
    short = ('# Copyright 2026 The steer_feedback authors\n'
             '# Licensed under the Apache License, Version 2.0; see '
             'LICENSE.\n\n"""Doc."""\n')
    with open(os.path.join(REPO, 'setup.py')) as handle:
        full = handle.read()
    assert header_problem(short) is None
    assert header_problem('#!/usr/bin/env bash\n' + short) is None
    assert header_problem(full) is None
    assert 'copyright' in header_problem('"""Doc."""\n' + short)
    assert 'copyright' in header_problem(
        short.replace('steer_feedback authors', 'someone else'))
    assert 'licence' in header_problem(short.split('\n')[0] + '\n')
    assert 'licence' in header_problem(
        short.replace('Apache License', 'MIT License'))
    # the full notice with a line dropped is no notice
    assert 'licence' in header_problem(
        full.replace('# You may obtain a copy of the License at\n', ''))


@pytest.mark.linter
def test_package_xml_is_well_formed_format_3_and_valid_for_catkin():
    """
    package.xml parses as XML, is format 3, and catkin_pkg accepts it.

    ament_xmllint would also validate it against the format-3 schema that
    its xml-model line names; that schema is fetched from the ROS site,
    which the tests cannot reach, so what is checked offline is XML
    well-formedness (minidom), and catkin_pkg's parse and validate(),
    the checks bloom and rosdep apply when they read the package.
    """
    document = xml.dom.minidom.parse(PACKAGE_XML)
    root = document.documentElement
    assert root.tagName == 'package' and root.getAttribute('format') == '3'
    models = [node for node in document.childNodes
              if node.nodeType == node.PROCESSING_INSTRUCTION_NODE
              and node.target == 'xml-model']
    assert len(models) == 1 and 'package_format3.xsd' in models[0].data
    warnings = []
    package = parse_package(PACKAGE_XML, warnings=warnings)
    package.validate(warnings=warnings)
    assert warnings == []
    assert package.package_format == 3
    assert package.name == 'steer_feedback'
    test_depends = {depend.name for depend in package.test_depends}
    assert {'python3-catkin-pkg', 'python3-packaging'} <= test_depends


def test_setup_py_and_package_xml_give_one_version():
    version = parse_package(PACKAGE_XML).version
    with open(os.path.join(REPO, 'setup.py')) as handle:
        assert f"version='{version}'," in handle.read()


@OLD_DOCUTILS_CALL
def test_changelog_parses_and_its_newest_version_is_the_package_s():
    version = parse_package(PACKAGE_XML).version
    assert changelog_problems(os.path.join(REPO, 'CHANGELOG.rst'),
                              version) == []


@OLD_DOCUTILS_CALL
def test_the_changelog_check_finds_a_wrong_order_and_version(tmp_path):
    path = tmp_path / 'CHANGELOG.rst'
    path.write_text('Changelog for package steer_feedback\n'
                    '====================================\n\n'
                    '0.1.0 (2026-12-15)\n------------------\n* First.\n\n'
                    '0.2.0 (2026-12-22)\n------------------\n* Second.\n')
    problems = '\n'.join(changelog_problems(str(path), '0.3.0'))
    assert 'not newest first' in problems
    assert 'dates' in problems
    assert 'newest version 0.2.0, but the package is 0.3.0' in problems


def _package_modules():
    root = os.path.join(REPO, 'steer_feedback')
    return sorted(os.path.join(folder, name)
                  for folder, _, names in os.walk(root)
                  for name in names if name.endswith('.py'))


def test_modules_and_functions_keep_to_the_size_limits():
    """
    Issue 18's limits: modules 600 lines, functions 80, 5 positional.

    self or cls does not count; *args counts as too many.  The failure
    lists every offender as file:line.
    """
    modules = _package_modules()
    assert len(modules) > 30
    offenders = []
    for path in modules:
        with open(path) as handle:
            offenders += size_offenders(os.path.relpath(path, REPO),
                                        handle.read())
    assert not offenders, (f'{len(offenders)} over the limits:\n'
                           + '\n'.join(offenders))


def test_the_size_check_counts_lines_and_parameters():
    body = '\n'.join(f'    x{i} = {i}' for i in range(78))
    source = (
        'def five(a, b, c, d, e, *, f=1):\n    pass\n\n\n'
        'def six(a, b, c, d, e, f=1):\n    pass\n\n\n'
        'def star(a, *rest):\n    pass\n\n\n'
        'class K:\n'
        '    def method(self, a, b, c, d, e):\n        pass\n\n'
        '    @classmethod\n'
        '    def build(cls, a, b, c, d, e, f):\n        pass\n\n'
        '    @staticmethod\n'
        '    def static(self, a, b, c, d, e):\n        pass\n\n\n'
        f'@staticmethod\ndef long80():\n{body}\n    return x0\n\n\n'
        f'def long81():\n{body}\n    x = 1\n    return x0\n')
    found = size_offenders('m.py', source)
    assert [line.split(' ', 1)[0] for line in found] == [
        'm.py:5', 'm.py:9', 'm.py:18', 'm.py:22', 'm.py:109'], found
    assert 'six() takes 6 positional' in found[0]
    assert 'star() takes *rest' in found[1]
    assert 'build() takes 6' in found[2]
    assert 'static() takes 6' in found[3]
    assert 'long81() has 81 lines' in found[4]
    assert size_offenders('m.py', 'x = 1\n' * 600) == []
    assert size_offenders('m.py', 'x = 1\n' * 601) == [
        'm.py:1 module has 601 lines (at most 600)']


def _resolve_or_skip(paths):
    problems, unreachable = uninstallable(paths, PYTHONS)
    if unreachable:
        pytest.skip(f'the package registry is unreachable ({unreachable}): '
                    'the Python-version check of the requirement files '
                    'did not run')
    return problems


def test_both_requirement_files_resolve_on_each_promised_python():
    """
    Every line of both files has a release for each of Python 3.10-3.13.

    pip resolves the lines (markers decided for each version, each line
    alone) against the configured registry without installing; a pin
    whose release has left a Python behind needs an environment marker
    and a second pin for that Python.  The four versions run in
    parallel, each sdist's metadata built in pip's isolated environment
    (not this venv's setuptools); skipped, saying so, only when the
    registry is unreachable.
    """
    problems = _resolve_or_skip(REQUIREMENTS)
    assert not problems, '\n'.join(problems)


def test_the_python_check_finds_a_pin_that_left_a_python_behind(tmp_path):
    path = tmp_path / 'requirements-test.txt'
    path.write_text('# made up\ncoverage==7.18.0\n'
                    'pydocstyle==6.3.0; python_version < "3.10"\n')
    problems, unreachable = uninstallable([str(path)], ('3.10',))
    if unreachable:
        pytest.skip(f'the package registry is unreachable ({unreachable})')
    assert problems == [
        'requirements-test.txt:2 coverage==7.18.0: Python 3.10: no release '
        'matches (pip: 7.18.0 has Requires-Python >=3.11)']
