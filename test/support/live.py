# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""`replay live` run into a node started for it, over real DDS."""

import shutil
import subprocess
import sys

from support import PAPER_PARAMS, REPO
from support.bags import inputs_lost
from support.dds import start_node, stop_node


def live_replay(bag_path, output, *args, wait=30):
    """Run `python -m steer_feedback.replay live`; return the process."""
    return subprocess.run(
        [sys.executable, '-m', 'steer_feedback.replay', 'live',
         str(bag_path), '-o', str(output), '--wait', str(wait)]
        + list(args), cwd=REPO, capture_output=True, text=True, timeout=120)


def run_with_node(bag_path, output, node_args, replay_args,
                  params=PAPER_PARAMS):
    """Start the node, replay into it, stop it; return the replay run."""
    node = start_node(*node_args, params=params)
    try:
        done = live_replay(bag_path, output, *replay_args)
    finally:
        code, log = stop_node(node)
    assert 'Traceback' not in done.stderr + log
    assert done.returncode == 0, done.stdout + done.stderr + log
    return done


def run_complete(bag_path, output, node_args, replay_args,
                 params=PAPER_PARAMS):
    """
    Run as run_with_node; once more if the node did not get every input.

    Returns the number of inputs lost in the run kept (0 but on a machine
    that loses messages twice running).
    """
    for attempt in range(2):
        if output.exists():
            shutil.rmtree(output)
        run_with_node(bag_path, output, node_args, replay_args, params)
        lost = inputs_lost(output)
        if not lost:
            break
        print(f'{output.name}: {lost} inputs lost in transit')
    return lost
