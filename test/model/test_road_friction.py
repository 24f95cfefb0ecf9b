# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
The road's friction as LMUY (MagicFormulaTire.with_friction_scale).

Pacejka's LMUY scales mu_y (4.E23) and S_Vy (4.E29), divides B_t (4.E40)
and B_r (4.E45): so a tire on a road of k times the friction obeys exact
similarity laws, checked here against the unscaled tire rather than
against the code's own formulas: F_y,k(alpha_y) = k F_y,1(alpha_y / k)
with alpha_y = alpha + S_Hy (B_y = K_y alpha / (C_y D_y) falls by k, the
cornering stiffness stays), and the pneumatic trail t_k(alpha_t) =
t_1(alpha_t / k) (only B_t holds LMUY), so on a slippery road the trail
collapses at a smaller slip: the steering goes light sooner.
"""

import math
import os

import numpy as np
import pytest
from steer_feedback.model import MagicFormulaTire
from support import REPO

SHIPPED_TIRE = os.path.join(REPO, 'config', 'tires', 'paper_145_60R13.tir')

LOADS = (981.0, 1962.0, 2943.0)


@pytest.fixture(scope='module')
def tire():
    return MagicFormulaTire.from_tir(SHIPPED_TIRE)


def test_a_scale_of_one_is_the_tire_itself(tire):
    assert tire.with_friction_scale(1.0) is tire


@pytest.mark.parametrize('scale', [0.3 / 0.7, 0.5, 1.6])
def test_the_peak_scales_and_the_cornering_stiffness_does_not(tire, scale):
    wet = tire.with_friction_scale(scale)
    assert wet.params.lmuy == pytest.approx(scale * tire.params.lmuy)
    assert wet.path == tire.path
    for load in LOADS:
        assert wet.at_load(load).peak_force == pytest.approx(
            scale * tire.at_load(load).peak_force, rel=1e-12)
        assert wet.cornering_stiffness(load) == pytest.approx(
            tire.cornering_stiffness(load), rel=1e-12)
        # the curve's own extreme (not the code's D_y): k times as large
        alpha = np.radians(np.linspace(-40.0, 40.0, 40001))
        dry_force = tire.side_slip(alpha, load)[0]
        wet_force = wet.side_slip(alpha, load)[0]
        assert np.max(np.abs(wet_force)) == pytest.approx(
            scale * np.max(np.abs(dry_force)), rel=1e-4)


@pytest.mark.parametrize('scale', [0.3 / 0.7, 1.6])
def test_the_side_force_is_similar_in_slip(tire, scale):
    wet = tire.with_friction_scale(scale)
    for load in LOADS:
        s_hy = _horizontal_shift(tire, load)
        x = np.radians(np.linspace(-15.0, 15.0, 61))  # alpha_y of the dry
        dry = tire.side_slip(x - s_hy, load)[0]
        wet_force = wet.side_slip(scale * x - s_hy, load)[0]
        np.testing.assert_allclose(wet_force, scale * dry, rtol=1e-9,
                                   atol=1e-9 * load)


@pytest.mark.parametrize('scale', [0.3 / 0.7, 1.6])
def test_the_trail_collapses_at_k_times_the_slip(tire, scale):
    wet = tire.with_friction_scale(scale)
    s_ht = tire.params.qhz1  # 4.E35 at the nominal load (dfz = 0)
    load = tire.nominal_load
    x = np.radians(np.linspace(-12.0, 12.0, 49))  # alpha_t of the dry
    dry_alpha, wet_alpha = x - s_ht, scale * x - s_ht
    dry = tire.side_slip_terms(dry_alpha, load).pneumatic_trail
    wet_trail = wet.side_slip_terms(wet_alpha, load).pneumatic_trail
    # 4.E33's cos(alpha) is outside the similarity
    np.testing.assert_allclose(wet_trail / np.cos(wet_alpha),
                               dry / np.cos(dry_alpha), rtol=1e-9,
                               atol=1e-12)


@pytest.mark.parametrize('scale', [0.0, -0.5, math.nan, math.inf, '1'])
def test_a_scale_that_is_not_a_positive_number_is_refused(tire, scale):
    with pytest.raises(ValueError, match='friction scale'):
        tire.with_friction_scale(scale)


def _horizontal_shift(tire, load):
    """S_Hy (4.E27) at a load, from the file's coefficients."""
    p = tire.params
    dfz = (load - p.lfzo * p.nominal_load) / (p.lfzo * p.nominal_load)
    return (p.phy1 + p.phy2 * dfz) * p.lhy
