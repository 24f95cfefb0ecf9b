# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
One drive through FeedbackLoop in each model configuration, as numbers.

A parking steer that goes on while the car speeds up to 30 m/s, so the
contact patch, the slip, the vehicle model, the axle and the steering
system all take part.  `python -m support.drive` prints the same numbers
as JSON, so a child process that runs from source (STEER_FEEDBACK_PURE=1)
can be compared with this one (test/test_compiled.py).
"""

import json
import math

CONFIGURATIONS = {
    'paper': {'aligning': False, 'steering_system': False},
    'at-speed': {'steering_system': False},
    'axle': {},
}


def drive(configuration, ticks=4000, every=10):
    """Torque, road-wheel moment and effort every `every` ticks."""
    from steer_feedback.feedback import FeedbackConfig, FeedbackLoop
    loop = FeedbackLoop(config=FeedbackConfig(
        **CONFIGURATIONS[configuration]))
    rows = []
    for tick in range(ticks):
        now = tick * 1e-3
        angle = 0.3 * math.sin(2.0 * math.pi * 0.5 * now)
        loop.on_angle(angle, now)
        loop.on_rate(0.3 * math.pi * math.cos(2.0 * math.pi * 0.5 * now),
                     now)
        loop.on_speed(min(30.0, 10.0 * now), now)
        result = loop.tick(now)
        if tick % every == 0:
            rows.append([result.torque, result.road_wheel_moment,
                         result.effort, result.moment])
    return rows


if __name__ == '__main__':
    print(json.dumps({name: drive(name) for name in CONFIGURATIONS}))
