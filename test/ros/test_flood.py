# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
An input flood over real DDS: the timer keeps ticking, memory stays flat.

The node runs as shipped (default executor) in its own process; another
process publishes steering/angle as fast as it can (about 50-100k msg/s),
while this one keeps the model's inputs fresh and counts the torque
messages.  A wall-clock figure cannot be avoided here, so the bars are far
below what is measured: the node holds about 930-970 of its 1000 ticks per
second and its RSS moves by less than 0.1 MB (bench/flood.py, also at a
load average of 7 on 2 cores); the bars are 250 ticks per second and
20 MB, so that the test holds beside two busy loops.  Before the inputs
were taken by the ticks, the events executor queued one event per message:
8-80 ticks per second, and RSS growing by about 2 MB/s.
"""

import math
import time

from support.dds import node_and_peer, Publisher, rss_bytes, stop_node

DEG = math.pi / 180.0
RATE_HZ = 1000.0  # loop.rate_hz of the shipped config


def test_flood_on_one_input_does_not_starve_the_timer_or_grow_memory(
        context):
    with node_and_peer(context) as (node, peer):
        flood = Publisher(4.0, angle=0.01)
        rss_start = rss_bytes(node.pid)
        # The model's inputs stay fresh from this process throughout.
        while flood.process.poll() is None:
            peer.send(rate=20 * DEG, speed=0.0)
            time.sleep(0.005)
        flood.wait()
        rss_end = rss_bytes(node.pid)
        code, output = stop_node(node)
        with peer.lock:
            # The first half second lets DDS reach the flood's full rate.
            during = [t for t, _ in peer.torque
                      if flood.start + 0.5 <= t <= flood.end]
    assert code == 0, output
    # A flood: at least INPUT_DEPTH (10) messages per tick, so the node's
    # reader is full at every tick (the publisher's own rate, 50-100k msg/s
    # here, is the machine's, and drops beside busy loops).
    assert flood.sent / (flood.end - flood.start) > 10 * RATE_HZ, flood.sent
    rate = len(during) / (flood.end - flood.start - 0.5)
    assert rate >= 0.25 * RATE_HZ, rate
    assert rss_end - rss_start < 20e6, (rss_start, rss_end)
