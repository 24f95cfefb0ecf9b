# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""Run `plot --paper NAME` in-process, and find what docs/results.md says."""

import contextlib
import io
import os
import re

from steer_feedback.tools import plot
from support import PARAMS, REPO

RESULTS = os.path.join(REPO, 'docs', 'results.md')
NUMBER = re.compile(r'[-+]?\d+(?:\.\d+)?')


def results_section(name, headings=r'^## '):
    """
    Return the part of docs/results.md that gives `plot --paper name`.

    headings: the regular expression of the headings it is split at (a
    '## ' section by default); the minus signs are turned into '-'.
    """
    text = open(RESULTS).read().replace('\u2212', '-')
    command = f'plot --paper {name} -o docs/figures/{name}.png'
    for part in re.split(headings, text, flags=re.M):
        if command in part:
            return part
    raise AssertionError(f'docs/results.md has no section with {command}')


def run_paper_figures(names, root):
    """Run each figure command into root: {name: (stdout lines, PNG)}."""
    out = {}
    for name in names:
        target = root / f'{name}.png'
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            status = plot.main(['--paper', name, '-o', str(target),
                                '--params-file', str(PARAMS)])
        assert status == 0, name
        out[name] = buffer.getvalue().splitlines(), target
    return out
