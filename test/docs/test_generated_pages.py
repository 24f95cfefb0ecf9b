# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""The generated pages of docs/ are what the code gives now."""

import copy
import json
import os

from generator import load
import pytest
from steer_feedback.parameters import PARAMETERS

from support import REPO

generate = load()


@pytest.fixture(scope='module')
def pages():
    """Every generated page, regenerated in memory."""
    return generate.pages()


def test_every_generated_page_is_committed_as_the_code_gives_it(pages):
    for path, text in pages.items():
        with open(os.path.join(REPO, path), encoding='utf-8') as stream:
            assert stream.read() == text, f'{path} is stale: run make docs'


def test_a_page_that_differs_from_the_code_is_found_stale(pages, tmp_path):
    for path, text in pages.items():
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / path).write_text(text, encoding='utf-8')
    assert generate.stale(pages, root=str(tmp_path)) == []
    changed = dict(pages, **{'docs/api.md': pages['docs/api.md'] + 'x'})
    assert generate.stale(changed, root=str(tmp_path)) == ['docs/api.md']
    (tmp_path / 'docs' / 'parameters.md').unlink()
    assert generate.stale(pages, root=str(tmp_path)) == [
        'docs/parameters.md']


def test_the_parameters_page_has_one_row_per_parameter(pages):
    text = pages['docs/parameters.md']
    for name, spec in PARAMETERS.items():
        rows = [line for line in text.splitlines()
                if line.startswith(f'| `{name}` |')]
        assert len(rows) == 1, name
        assert ('| yes |' in rows[0]) == spec.read_only, name


def test_the_api_page_lists_every_public_name_and_each_tool(pages):
    text = pages['docs/api.md']
    for module, name, _ in generate.library():
        assert f'\n### `{name}`\n' in text, (module, name)
    # setup.py's executables from tools/, beside the node
    assert {'scenario', 'replay', 'plot'} <= {t for t, _ in generate.TOOLS}
    for tool, module in generate.TOOLS:
        assert f'### `{tool}`: `{module}.main`' in text
    # the options of replay offline, from its parser
    assert '`replay offline`' in text and '`--params-file YAML`' in text


def test_the_api_page_names_no_machine_path_or_address(pages):
    text = pages['docs/api.md']
    assert REPO not in text and ' at 0x' not in text


def test_the_results_table_follows_the_sections_the_run_has():
    with open(generate.RESULTS, encoding='utf-8') as stream:
        results = json.load(stream)
    whole = generate.results_table(results)
    some = copy.deepcopy(results)
    for section in ('model', 'loop', 'latency', 'replay', 'flood', 'fleet',
                    'joints'):
        some.pop(section, None)
    table = generate.results_table(some)
    rows = [line for line in table.splitlines() if line.startswith('| ')]
    assert rows[0] == '| target | measured | verdict |'
    assert rows[1:] and all('M_f,lim' in row for row in rows[1:])
    assert len(whole.splitlines()) > len(table.splitlines())


def test_the_performance_page_keeps_its_hand_written_text(pages):
    text = pages['docs/performance.md']
    head, rest = text.split(generate.BEGIN)
    table, tail = rest.split(generate.END)
    assert '## Targets' in head and '## Rerun' in tail
    assert '| target | measured | verdict |' in table
    assert len(text.splitlines()) <= 150


def test_a_numpydoc_docstring_renders_its_sections_as_lists():
    text = generate.render_docstring(
        'Return the distance rolled.\n\nParameters\n----------\nspeed : '
        'float\n    Rolling speed\n    [m/s].\n\nReturns\n-------\nfloat\n'
        '    Distance [m].\n\nExamples\n--------\n>>> rolled(2.0)\n')
    assert text == ('Return the distance rolled.\n\n**Parameters**\n\n'
                    '- `speed` (float): Rolling speed [m/s].\n\n'
                    '**Returns**\n\n- `float`: Distance [m].\n\n'
                    '**Examples**\n\n```python\n>>> rolled(2.0)\n```')
