# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
Inputs at the rate their source has (issue 20, item 4).

A 2 deg, 0.5 Hz road-wheel sine at 60 km/h, fed as a 10 Hz joint state
(with velocities, as ros2_control's broadcaster, and positions only) and
a 10 Hz speed, against the same drive at 1 kHz: the torque must not
fade, its largest tick-to-tick change must be at most twice the 1 kHz
drive's, and its peak within 25 % of it, all with the shipped
parameters: the steering's timeout, input.timeout (0.1 s), scales to
2.5 observed periods of a slow source (0.25 s at 10 Hz, at most 3 x
input.timeout); the speed's is its own input.speed_timeout, whose
default takes 10 Hz.
"""

import math

import numpy as np
import pytest
from steer_feedback.feedback import FeedbackLoop
from steer_feedback.feedback.reconstruct import Reconstruction
from steer_feedback.parameters import settings_from

SPEED = 60 / 3.6  # m/s
SECONDS = 8.0


def drive(hz, velocities, overrides=None):
    """Return the TickResults of the drive with inputs at ``hz``."""
    loop = FeedbackLoop(*settings_from(overrides or {})[:2])
    every = round(1000 / hz)
    results = []
    for ms in range(int(SECONDS * 1000) + 1):
        t = ms / 1000
        if ms % every == 0:
            angle = math.radians(2.0) * math.sin(math.pi * t)
            rate = math.radians(2.0) * math.pi * math.cos(math.pi * t)
            loop.on_steering_joint(angle, rate if velocities else None, t)
            loop.on_speed(SPEED, t)
        results.append(loop.tick(t))
    return results


def figures(results):
    """Return (largest tick-to-tick change, peak) [N m] after 2 s."""
    torque = np.array([r.torque for r in results])[2000:]
    return np.max(np.abs(np.diff(torque))), np.max(np.abs(torque))


@pytest.mark.parametrize('velocities', [True, False],
                         ids=['position-velocity', 'positions-only'])
def test_a_10_hz_drive_feels_like_the_1_khz_drive(velocities):
    fast, slow = drive(1000, velocities), drive(10, velocities)
    fast_step, fast_peak = figures(fast)
    slow_step, slow_peak = figures(slow)
    assert fast_peak > 1.0  # N m: the drive is felt
    after_start = slow[1000:]
    assert not any(r.stale for r in after_start)
    assert all(r.fade == 1.0 for r in after_start)
    assert not any(r.torque == 0.0 for r in after_start)
    assert slow_step <= 2.0 * fast_step, (slow_step, fast_step)
    assert abs(slow_peak - fast_peak) <= 0.25 * fast_peak


def test_a_slow_input_is_reconstructed_one_sample_period_late():
    recon = Reconstruction()
    recon.add((0.0,), 0.0, 0.5)
    recon.add((1.0,), 0.1, 0.5)
    assert recon.slow and math.isclose(recon.rate_hz(), 10.0)
    # from the value at the sample's arrival to the sample, in a period
    assert recon.at(0.1) == (0.0,) and recon.at(0.2) == (1.0,)
    assert math.isclose(recon.at(0.15)[0], 0.5)
    # the slope ramps from the last ramp's (0) to this one's (10/s)
    assert math.isclose(recon.slope(0.15), 5.0)
    assert math.isclose(recon.slope(0.25), 10.0)  # held until the next
    recon.add((1.0,), 0.2, 0.5)  # still: the slope falls back to 0
    assert math.isclose(recon.slope(0.3), 0.0, abs_tol=1e-12)
    assert recon.at(0.3) == (1.0,)
    recon.add((5.0,), 1.0, 0.5)  # after a silence: starts at the sample
    assert recon.at(1.0) == (5.0,) and not recon.slow


def test_the_speed_has_its_own_timeout():
    tire, config, _ = settings_from({})
    assert config.input_timeout == 0.1 and config.speed_timeout == 0.5
    loop = FeedbackLoop(tire, config)
    for ms in range(0, 1051):
        t = ms / 1000
        loop.on_rate(0.01, t)
        if ms % 100 == 0 and ms <= 500:
            loop.on_speed(SPEED, t)
        result = loop.tick(t)
        if ms == 800:  # 300 ms after the last speed: still fresh
            assert 'speed' not in result.stale
    assert 'speed' in result.stale  # 550 ms after it


def test_a_fast_input_is_used_as_it_comes():
    recon = Reconstruction()
    for ms in range(10):
        recon.add((float(ms),), ms / 1000, 0.1)
    assert not recon.slow and recon.at(0.0095) == (9.0,)
    assert recon.slope(0.0095) == 0.0


@pytest.mark.parametrize('hz, timeout', [(1000, 0.1), (20, 0.125),
                                         (10, 0.25), (5, 0.3)])
def test_the_steering_timeout_follows_the_source_s_period(hz, timeout):
    # Shipped parameters: input.timeout 0.1 s, scaled to 2.5 observed
    # periods up to 3 x 0.1 s.  The steering source stops at 2 s (the
    # speed goes on): stale exactly its timeout after its last message.
    loop = FeedbackLoop(*settings_from({})[:2])
    every, first_stale = round(1000 / hz), None
    for ms in range(0, 3001):
        t = ms / 1000
        if ms % every == 0 and ms <= 2000:
            loop.on_steering_joint(0.01 * math.sin(t), None, t)
        loop.on_speed(SPEED, t)
        stale = loop.tick(t).stale
        if 1000 <= ms <= 2000:
            assert stale == (), ms  # never faded while it comes
        if ms > 2000 and stale and first_stale is None:
            first_stale = t
    assert loop.inputs['angle'].timeout == pytest.approx(timeout)
    # the first tick past the timeout (1 ms ticks; float times)
    assert timeout - 1e-9 < first_stale - 2.0 < timeout + 0.001 + 1e-9


def test_a_source_slower_than_the_longest_timeout_is_never_fresh():
    # 2 Hz: each 0.5 s gap is a silence (over 3 x input.timeout): stale.
    loop = FeedbackLoop(*settings_from({})[:2])
    for ms in range(0, 3001):
        t = ms / 1000
        if ms % 500 == 0:
            loop.on_steering_joint(0.01, None, t)
        loop.on_speed(SPEED, t)
        assert 'angle' in loop.tick(t).stale, ms
