# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""Run `plot --paper NAME` in-process, for the figure tests."""

import contextlib
import io

from steer_feedback.tools import plot
from support import PARAMS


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
