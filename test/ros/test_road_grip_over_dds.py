# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
A step of the road's mu over DDS (set_parameters), in lockstep.

The node on simulated time, one tick per /clock step (support.dds
SimClock), turning at 60 km/h; ``road.friction_coefficient`` goes from
0.7 to 0.3 by set_parameters, as ``ros2 param set`` does.  Every torque
message, tick after tick, moves by at most output.max_step, none is NaN,
and once the node has the new mu its Magic Formula tire is the file's on
that road (LMUY x 0.3 / tire.file_friction_coefficient) and the torque
moves toward the wet road's.
"""

import math

import pytest
from steer_feedback.feedback.tire_files import road_tires
from support.dds import stepped_node

DEG = math.pi / 180.0
DT = 0.002  # s per /clock step: one tick each
INPUTS = {'angle': 1.5 * DEG, 'rate': 0.0, 'speed': 60.0 / 3.6}


def test_a_mu_step_by_set_parameters_moves_the_torque_within_max_step(
        context):
    with stepped_node(context) as (node, peer, clock):
        clock.start()
        before = clock.steps(400, DT, **INPUTS)  # 0.8 s: turning
        result, = peer.set_parameters(road__friction_coefficient=0.3)
        assert result.successful, result.reason
        after = []
        while node.loop.model.tire.friction_coefficient != 0.3:
            after.append(clock.step(DT, **INPUTS))
            assert len(after) < 2000, 'the new mu never reached the ticks'
        after += clock.steps(300, DT, **INPUTS)
        torques = before + after
        assert all(math.isfinite(t) for t in torques)
        limit = node.loop.config.max_step + 1e-9
        assert max(abs(b - a) for a, b in zip(torques, torques[1:])) <= limit
        config = node.loop.config
        front = road_tires(config, 0.3)[0]
        assert front.params.lmuy == pytest.approx(
            config.front_tire.params.lmuy * 0.3
            / config.file_friction_coefficient, rel=1e-15)
        assert abs(after[-1] - before[-1]) > 0.05  # the feel changed
