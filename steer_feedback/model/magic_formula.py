# Copyright 2026 The steer_feedback authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Magic Formula 6.1/6.2 tire in pure side slip: side force and aligning moment.

Pure model: no ROS import, SI units at every public boundary.  The
coefficients, checked, and their reading from a .tir file are in
steer_feedback.model.mf_parameters.

Sources
-------
[Pa] H. B. Pacejka, "Tire and Vehicle Dynamics", 3rd ed., Elsevier 2012,
     sec. 4.3.2.  Equation numbers 4.E* in the comments are his.
[B]  I. J. M. Besselink, A. J. C. Schmeitz, H. B. Pacejka, "An improved
     Magic Formula/Swift tyre model that can handle inflation pressure
     changes", Vehicle System Dynamics 48 (sup1), 2010: the pressure terms
     (A58 for Bt, A60 for Dt) and the MF 6.x relaxation length (eq 19).
[M]  MFeval (M. Furlan), ``Solver.calculateFy0/calculateMz0/calculateRelax``
     and ``readTIR``: the conventions and defaults followed here.

What is modelled
----------------
F_y0 (4.E19-4.E30) and M_z0 (4.E31-4.E47) at zero camber, without turn slip
(all zeta = 1) and, unless a speed is given, without the low-speed
reductions, in the ISO-W axes the coefficients are fitted in: for a usual
file (PKY1 < 0) a positive slip angle gives a negative F_y and, at small
slip, a positive M_z.  The
cornering stiffness K_y alpha (4.E25) and the lateral relaxation length.
Every scaling factor the zero-camber equations contain acts where they put
it (LFZO, LCY, LMUY, LEY, LKY, LHY, LVY, LTR, LRES; LSGAL on the PTY
relaxation length); the camber-only ones (LKYC, LKZC) multiply terms that
vanish at zero camber.

Conventions (those of MFeval's default, TNO-like, use mode 1x1)
--------------------------------------------------------------
* alpha* = alpha (4.E3 has tan(alpha) sgn(V_cx); MF-Tyre and MFeval's TNO
  mode use alpha itself, which the TNO-fitted coefficients assume).
* Forward rolling, V_cx > 0: sgn(V_cx) = 1 in Dt and Dr; cos(alpha') = cos
  alpha, the limit of 4.E6 for V_c >> epsilon (epsilon = 1e-6 m/s).
* epsilon = 1e-6 in By (4.E26) and K_y alpha' (4.E39), sgn(0) = +1.
* A_mu = 1 in 4.E8 (LMUY' = LMUY*), LMUV = 0 in 4.E7 (LMUY* = LMUY).
* Bt, Dt at zero camber are 4.E40, 4.E42-43 with [B]'s pressure term;
  Et (4.E44) uses 2/pi (not pi/2), Bt and Br use LKY (not LYKA).
* Ey and Et are held at or below 1 (4.E24, 4.E44 say <= 1).
* A negative load is a wheel off the ground: no force, no moment.
* Given a speed V_cx, S_Hy and S_Vy are scaled by 1 - w, w = (1 + cos(pi
  V_cx / VXLOW)) / 2 below VXLOW: the smooth low-speed reduction of [M]
  as NiekvanRossem/TyreDyn ports it (``LowSpeedReduction``, applied to
  S_Hy and S_Vy).  At standstill a tire at zero slip then has no
  ply-steer or conicity force.  ``low_speed_scale`` gives the factor.

Scalar fast path
----------------
``SideSlipAtLoad`` (``MagicFormulaTire.at_load``) holds every term that
depends only on the load and the pressure, so that a call costs a few
trigonometric functions: what a 1 kHz loop evaluating the same tire at the
same load needs.  ``MagicFormulaTire.side_slip`` takes that path for Python
floats; it agrees with the array path to rounding (tested to 1e-12).

Relaxation length
-----------------
PTY1, PTY2 when the file has them (MF 5.2 form, as MFeval for FITTYP 6/21):
sigma = PTY1 sin(2 atan(Fz/(PTY2 Fz0'))) R0 LFZO LSGAL.  Else, when the
file has LATERAL_STIFFNESS (MF 6.x), [B] eq 19 as MFeval: sigma = |K_y
alpha| / C_y with C_y = LATERAL_STIFFNESS (1 + PCFY1 dfz + PCFY2 dfz^2)(1 +
PCFY3 dpi).  Else None.

Known differences from MFeval
-----------------------------
MFeval returns the combined-slip M_z (4.E71): at kappa = 0 it multiplies
the trail by LFZO (no difference when LFZO = 1), drops the cos(alpha')
factor of the residual moment (4.E75 against 4.E36) and adds s F_x with
the F_x that the longitudinal shifts give at kappa = 0.  Its use mode 1xx
also clamps slip, load and pressure to the file's ranges and applies the
low-speed reduction below VXLOW.  A FITTYP 61/62 file with PTY1/PTY2 gets
the PTY relaxation length here, where MFeval uses LATERAL_STIFFNESS.  See
docs/magic_formula.md for the sizes of these.

Validated (test/model/test_magic_formula.py)
--------------------------------------------
The identities of the equations (slope at zero slip = K_y alpha, peak = D_y
+ S_Vy, trail at small slip = D_t, the trail's zero crossing, antisymmetry),
load, pressure and scaling dependence against the formulas written out by
hand, arrays against scalars, and the shipped file's figures.
"""

import math
# math's functions as objects.  In the compiled build, magic_formula.pxd
# cimports C's math as `math`, so that math.f(x) on a float calls C's f;
# a function taken as a value has to come from Python's module.
import math as py_math
from math import pi
from numbers import Real
from typing import NamedTuple

import numpy as np

from steer_feedback.model.mf_parameters import MagicFormulaParameters
from steer_feedback.model.mf_parameters import parameters_from_tir
from steer_feedback.model.tir_file import read_tir

EPSILON = 1e-6  # the small number of 4.E6a, 4.E26 and 4.E39, as in [M]
_TWO_OVER_PI = 2.0 / pi


class SideSlip(NamedTuple):
    """Pure side-slip result: forces [N], moments [N m], trail [m]."""

    lateral_force: object
    aligning_moment: object
    pneumatic_trail: object
    residual_moment: object


class _ScalarMath:
    """Python floats: the math module (fast at 1 kHz)."""

    sin, cos, atan = py_math.sin, py_math.cos, py_math.atan

    @staticmethod
    def sign(x):
        return 1.0 if x >= 0.0 else -1.0

    @staticmethod
    def at_most_one(x):
        return x if x < 1.0 else 1.0

    @staticmethod
    def at_least_zero(x):
        return x if x > 0.0 else 0.0


class _ArrayMath:
    """numpy arrays: the same operations, elementwise."""

    sin, cos, atan = np.sin, np.cos, np.arctan

    @staticmethod
    def sign(x):
        return np.where(x >= 0.0, 1.0, -1.0)

    @staticmethod
    def at_most_one(x):
        return np.minimum(x, 1.0)

    @staticmethod
    def at_least_zero(x):
        return np.maximum(x, 0.0)


def _inputs(*values):
    """Check the inputs; return them, the math to use, whether scalar."""
    if all(isinstance(v, Real) and not isinstance(v, bool) for v in values):
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f'inputs must be finite, got {values!r}')
        return [float(v) for v in values], _ScalarMath, True
    arrays = list(np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                        for v in values)))
    if not all(np.isfinite(a).all() for a in arrays):
        raise ValueError('inputs must be finite (an array holds a NaN or an '
                         'infinity)')
    return arrays, _ArrayMath, False


def _prepare(params, pressure, *values):
    """Check the inputs; return them, dpi of 4.E2b, the math, scalar."""
    if pressure is None:
        pressure = (params.inflation_pressure
                    if params.inflation_pressure is not None
                    else params.nominal_pressure)
    if pressure is None:  # no pressure in the file: no pressure terms
        arrays, m, scalar = _inputs(*values)
        return arrays, 0.0, m, scalar
    arrays, m, scalar = _inputs(*values, pressure)
    pressure = arrays.pop()
    if not (pressure > 0.0 if scalar else np.all(pressure > 0.0)):
        raise ValueError(f'pressure must be positive [Pa], got {pressure!r}')
    if params.nominal_pressure is None:
        return arrays, 0.0, m, scalar
    nominal = params.nominal_pressure
    return arrays, (pressure - nominal) / nominal, m, scalar  # 4.E2b


def _prepare_float(params, load, pressure):
    """_prepare for one float load and a float pressure or None: load, dpi."""
    if pressure is None:
        pressure = (params.inflation_pressure
                    if params.inflation_pressure is not None
                    else params.nominal_pressure)
        if pressure is None:
            if not math.isfinite(load):
                raise ValueError(f'inputs must be finite, got {(load,)!r}')
            return load, 0.0
    if not math.isfinite(load + pressure):
        raise ValueError(f'inputs must be finite, got {(load, pressure)!r}')
    if not pressure > 0.0:
        raise ValueError(f'pressure must be positive [Pa], got {pressure!r}')
    nominal = params.nominal_pressure
    if nominal is None:
        return load, 0.0
    return load, (pressure - nominal) / nominal  # 4.E2b


def _load_terms(load, dpi, p, m):
    """Fz, F'z0, dfz and K_y alpha (4.E1, 4.E2a, 4.E25) at zero camber."""
    fz = m.at_least_zero(load)  # off the ground: no force
    fz0 = p.lfzo * p.nominal_load  # 4.E1
    dfz = (fz - fz0) / fz0  # 4.E2a
    load_ratio = fz / (p.pky2 * (1.0 + p.ppy2 * dpi) * fz0)
    kya = (p.pky1 * fz0 * (1.0 + p.ppy1 * dpi)
           * m.sin(p.pky4 * m.atan(load_ratio))
           * p.lky)  # 4.E25, gamma = 0, zeta3 = 1
    return fz, fz0, dfz, kya


def low_speed_scale(speed: float, vxlow: float) -> float:
    """
    1 - w of [M]'s smooth low-speed reduction, for a scalar speed [m/s].

    0 at standstill, 1 from |speed| >= vxlow (VXLOW [m/s]) on, with w =
    (1 + cos(pi V / VXLOW)) / 2 in between (the w_Vlow shape of eq 26 of
    the steering-moment paper).
    """
    speed = abs(speed)
    if speed >= vxlow:
        return 1.0
    return 0.5 * (1.0 - math.cos(pi * speed / vxlow))


def _offset_scale(speed, vxlow, scalar):
    """low_speed_scale for a scalar or elementwise for an array."""
    if scalar:
        return low_speed_scale(speed, vxlow)
    speed = np.abs(speed)
    return np.where(speed >= vxlow, 1.0,
                    0.5 * (1.0 - np.cos(np.pi * np.minimum(speed, vxlow)
                                        / vxlow)))


def _evaluate(slip_angle, load, dpi, p, m, offset_scale=1.0):
    """Eqs 4.E19-4.E47 at zero camber; see the module header."""
    fz, fz0, dfz, kya = _load_terms(load, dpi, p, m)
    alpha = slip_angle  # alpha* = alpha (4.E3, TNO convention)
    # Side force F_y0, 4.E19-4.E30; offset_scale: [M]'s low-speed reduction
    shy = (p.phy1 + p.phy2 * dfz) * p.lhy * offset_scale  # 4.E27, gamma = 0
    svy = (fz * (p.pvy1 + p.pvy2 * dfz) * p.lvy * p.lmuy
           * offset_scale)  # 4.E29, 4.E28 = 0
    alpha_y = alpha + shy  # 4.E20
    cy = p.pcy1 * p.lcy  # 4.E21
    muy = ((p.pdy1 + p.pdy2 * dfz) * (1.0 + p.ppy3 * dpi + p.ppy4 * dpi * dpi)
           * p.lmuy)  # 4.E23
    dy = muy * fz  # 4.E22, zeta2 = 1
    ey = m.at_most_one((p.pey1 + p.pey2 * dfz)
                       * (1.0 - p.pey3 * m.sign(alpha_y)) * p.ley)  # 4.E24
    by = kya / (cy * dy + EPSILON * m.sign(dy))  # 4.E26
    x = by * alpha_y
    fy0 = dy * m.sin(cy * m.atan(x - ey * (x - m.atan(x)))) + svy  # 4.E19
    # Aligning moment M_z0, 4.E31-4.E47
    sht = p.qhz1 + p.qhz2 * dfz  # 4.E35, gamma = 0
    kya_prime = kya + EPSILON * m.sign(kya)  # 4.E39
    alpha_r = alpha + shy + svy / kya_prime  # 4.E37 with S_Hf of 4.E38
    alpha_t = alpha + sht  # 4.E34
    bt = (p.qbz1 + p.qbz2 * dfz + p.qbz3 * dfz * dfz) * p.lky / p.lmuy  # 4.E40
    ct = p.qcz1  # 4.E41
    dt = ((p.qdz1 + p.qdz2 * dfz) * (1.0 - p.ppz1 * dpi)
          * fz * p.unloaded_radius / fz0 * p.ltr)  # 4.E42-43, [B] A60
    xt = bt * alpha_t
    et = m.at_most_one((p.qez1 + p.qez2 * dfz + p.qez3 * dfz * dfz)
                       * (1.0 + p.qez4 * _TWO_OVER_PI
                          * m.atan(bt * ct * alpha_t)))  # 4.E44
    cos_alpha = m.cos(alpha)  # cos(alpha') of 4.E6 for V_c >> epsilon
    trail = dt * m.cos(ct * m.atan(xt - et * (xt - m.atan(xt)))) \
        * cos_alpha  # 4.E33
    br = p.qbz9 * p.lky / p.lmuy + p.qbz10 * by * cy  # 4.E45, zeta6 = 1
    dr = (fz * p.unloaded_radius * (p.qdz6 + p.qdz7 * dfz) * p.lres
          * p.lmuy * cos_alpha)  # 4.E47, gamma = 0, zeta2 = zeta8 = 1
    residual = dr * m.cos(m.atan(br * alpha_r)) * cos_alpha  # 4.E36, Cr = 1
    mz0 = -trail * fy0 + residual  # 4.E31 with 4.E32
    return fy0, mz0, trail, residual


def _result(values, scalar):
    if scalar:
        return values
    return tuple(v if np.ndim(v) else float(v) for v in values)


def mf_side_slip(slip_angle, vertical_load, pressure,
                 params: MagicFormulaParameters, speed=None) -> SideSlip:
    """
    F_y0, M_z0, trail t_0 and residual M_zr0 of 4.E19-4.E47, ISO-W axes.

    slip_angle alpha [rad], vertical_load F_z [N] (negative: 0),
    pressure p [Pa] or None (the file's INFLPRES, else NOMPRES); speed
    V_cx [m/s] or None (no low-speed reduction of S_Hy and S_Vy, see the
    module header); scalars or numpy arrays (broadcast).  Non-finite
    input raises ValueError.
    """
    if speed is None:
        (alpha, load), dpi, m, scalar = _prepare(params, pressure,
                                                 slip_angle, vertical_load)
        scale = 1.0
    else:
        (alpha, load, speed), dpi, m, scalar = _prepare(
            params, pressure, slip_angle, vertical_load, speed)
        scale = _offset_scale(speed, params.vxlow, scalar)
    return SideSlip(*_result(_evaluate(alpha, load, dpi, params, m, scale),
                             scalar))


def mf_cornering_stiffness(vertical_load, pressure,
                           params: MagicFormulaParameters):
    """
    K_y alpha = dF_y0/d alpha_y at alpha_y = 0 [N/rad], 4.E25.

    Signed as the equations give it: negative for PKY1 < 0 (ISO-W, a
    positive slip angle gives a negative side force).
    """
    (load,), dpi, m, scalar = _prepare(params, pressure, vertical_load)
    return _result((_load_terms(load, dpi, params, m)[3],), scalar)[0]


def mf_relaxation_length(vertical_load, pressure,
                         params: MagicFormulaParameters):
    """
    Lateral relaxation length sigma_alpha [m] > 0, or None.

    From PTY1/PTY2 when the parameters have them, else |K_y alpha| / C_y
    from LATERAL_STIFFNESS (see the module header), else None.
    """
    source = params.relaxation_source
    if source is None:
        return None
    (load,), dpi, m, scalar = _prepare(params, pressure, vertical_load)
    fz, fz0, dfz, kya = _load_terms(load, dpi, params, m)
    p = params
    if source == 'PTY1/PTY2':
        sigma = (p.pty1 * m.sin(2.0 * m.atan(fz / (p.pty2 * fz0)))
                 * p.unloaded_radius * p.lfzo * p.lsgal)
    else:
        stiffness = (p.lateral_stiffness
                     * (1.0 + p.pcfy1 * dfz + p.pcfy2 * dfz * dfz)
                     * (1.0 + p.pcfy3 * dpi))  # [B] eq 18
        if not (stiffness > 0.0 if scalar else np.all(stiffness > 0.0)):
            raise ValueError('the lateral carcass stiffness C_y is not '
                             'positive at this load and pressure')
        sigma = abs(kya) / stiffness  # [B] eq 19
    return _result((sigma,), scalar)[0]


# (params, dpi) -> the load-free factors of SideSlipAtLoad; a few kept.
_LOAD_FREE = {}
_LOAD_FREE_KEPT = 8


def _load_free(params, dpi):
    """
    Return the factors of 4.E19-4.E47 that do not depend on F_z.

    For SideSlipAtLoad: computed once per parameters and pressure, so that
    a new load costs the load terms alone.  The scaling factors are folded
    in where the equations put them (see ``_evaluate``).
    """
    key = (id(params), dpi)
    found = _LOAD_FREE.get(key)
    if found is not None and found[0] is params:
        return found[1]
    p = params
    fz0 = p.lfzo * p.nominal_load  # 4.E1
    lky_over_lmuy = p.lky / p.lmuy
    terms = (
        p.vxlow,
        p.phy1 * p.lhy, p.phy2 * p.lhy,  # 4.E27
        p.pvy1 * p.lvy * p.lmuy, p.pvy2 * p.lvy * p.lmuy,  # 4.E29
        p.pcy1 * p.lcy,  # 4.E21
        p.pdy1, p.pdy2,
        (1.0 + p.ppy3 * dpi + p.ppy4 * dpi * dpi) * p.lmuy,  # 4.E23
        p.pey1 * p.ley, p.pey2 * p.ley,
        1.0 - p.pey3, 1.0 + p.pey3,  # 4.E24, sgn(alpha_y) = +1, -1
        p.qhz1, p.qhz2,  # 4.E35
        p.qbz1 * lky_over_lmuy, p.qbz2 * lky_over_lmuy,
        p.qbz3 * lky_over_lmuy,  # 4.E40
        p.qcz1,  # 4.E41
        p.qdz1, p.qdz2,
        (1.0 - p.ppz1 * dpi) * p.unloaded_radius / fz0 * p.ltr,  # 4.E43
        p.qez1, p.qez2, p.qez3, p.qez4 * _TWO_OVER_PI,  # 4.E44
        p.qbz9 * lky_over_lmuy, p.qbz10,  # 4.E45
        p.unloaded_radius * p.lres * p.lmuy, p.qdz6, p.qdz7)  # 4.E47
    if len(_LOAD_FREE) >= _LOAD_FREE_KEPT:
        _LOAD_FREE.clear()
    _LOAD_FREE[key] = (params, terms)
    return terms


class SideSlipAtLoad:
    """
    F_y0 and M_z0 of one tire at one load and pressure: the scalar path.

    Every term of 4.E19-4.E47 that depends only on F_z and p is computed
    once here (the same formulas as ``mf_side_slip``, written out for
    floats); a call then costs six trigonometric functions.  Built by
    ``MagicFormulaTire.at_load``.  ``cornering_stiffness`` (K_y alpha),
    ``peak_force`` (D_y), ``friction_coefficient`` (mu_y) and ``vxlow``
    report.
    """

    __slots__ = ('vertical_load', 'pressure', 'vxlow', 'cornering_stiffness',
                 'peak_force', 'friction_coefficient', '_shy', '_svy', '_cy',
                 '_dy', '_by', '_ey_up', '_ey_down', '_sht', '_bt', '_ct',
                 '_dt', '_et', '_et_slope', '_btct', '_kya_prime', '_br',
                 '_dr', '_terms')

    def __init__(self, params: MagicFormulaParameters, vertical_load,
                 pressure=None):
        if vertical_load.__class__ is float and (
                pressure is None or pressure.__class__ is float):
            load, dpi = _prepare_float(params, vertical_load, pressure)
        else:
            (load,), dpi, _, scalar = _prepare(params, pressure,
                                               vertical_load)
            if not scalar:
                raise ValueError('SideSlipAtLoad takes one load, not an '
                                 'array')
        fz, fz0, dfz, kya = _load_terms(load, dpi, params, _ScalarMath)
        (vxlow, phy1, phy2, pvy1, pvy2, cy, pdy1, pdy2, pressure_mu, pey1,
         pey2, ey_up, ey_down, qhz1, qhz2, qbz1, qbz2, qbz3, ct, qdz1, qdz2,
         trail_scale, qez1, qez2, qez3, et_slope, br, qbz10,
         residual_scale, qdz6, qdz7) = _load_free(params, dpi)
        self.vertical_load, self.vxlow = load, vxlow
        self.pressure = pressure
        self.cornering_stiffness = kya  # 4.E25
        self._shy = phy1 + phy2 * dfz  # 4.E27
        self._svy = fz * (pvy1 + pvy2 * dfz)  # 4.E29
        self._cy = cy  # 4.E21
        muy = (pdy1 + pdy2 * dfz) * pressure_mu  # 4.E23
        self.friction_coefficient = muy
        self._dy = dy = muy * fz  # 4.E22
        self.peak_force = abs(dy)
        curvature = pey1 + pey2 * dfz
        # 4.E24 for sgn(alpha_y) = +1 and -1
        self._ey_up = min(curvature * ey_up, 1.0)
        self._ey_down = min(curvature * ey_down, 1.0)
        self._by = by = kya / (cy * dy + (
            EPSILON if dy >= 0.0 else -EPSILON))  # 4.E26
        self._sht = qhz1 + qhz2 * dfz  # 4.E35
        self._kya_prime = kya + (
            EPSILON if kya >= 0.0 else -EPSILON)  # 4.E39
        self._bt = bt = qbz1 + (qbz2 + qbz3 * dfz) * dfz  # 4.E40
        self._ct = ct  # 4.E41
        self._btct = bt * ct
        self._dt = (qdz1 + qdz2 * dfz) * fz * trail_scale  # 4.E42-43
        self._et = qez1 + (qez2 + qez3 * dfz) * dfz  # 4.E44
        self._et_slope = et_slope
        self._br = br + qbz10 * by * cy  # 4.E45
        self._dr = fz * (qdz6 + qdz7 * dfz) * residual_scale  # 4.E47
        # (4.E47 without its cos(alpha)); for forces, in one tuple
        self._terms = (self._shy, self._svy, by, dy, cy, self._ey_up,
                       self._ey_down, self._sht, self._et, et_slope,
                       self._btct, bt, self._dt, ct, self._br,
                       self._kya_prime, self._dr)

    def __call__(self, slip_angle: float, offset_scale: float = 1.0):
        """
        (F_y [N], M_z [N m]) at slip_angle [rad], ISO-W; floats in and out.

        offset_scale: the factor on S_Hy and S_Vy (``low_speed_scale``;
        1 without the low-speed reduction).  The caller passes finite
        floats: nothing is checked here.
        """
        return self.forces(slip_angle, offset_scale)

    def forces(self, slip_angle: float, offset_scale: float = 1.0):
        """Return what calling it returns, one call fewer (the hot callers)."""
        (shy, svy, by, dy, cy, ey_up, ey_down, sht, et, et_slope, btct, bt,
         dt, ct, br, kya_prime, dr) = self._terms
        shy *= offset_scale
        svy *= offset_scale
        alpha_y = slip_angle + shy  # 4.E20
        x = by * alpha_y
        force = dy * math.sin(cy * math.atan(x - (
            ey_up if alpha_y >= 0.0 else ey_down
        ) * (x - math.atan(x)))) + svy  # 4.E19, 4.E24
        alpha_t = slip_angle + sht  # 4.E34
        et *= 1.0 + et_slope * math.atan(btct * alpha_t)
        if et > 1.0:  # 4.E44
            et = 1.0
        xt = bt * alpha_t
        cos_alpha = math.cos(slip_angle)
        trail = dt * math.cos(ct * math.atan(
            xt - et * (xt - math.atan(xt)))) * cos_alpha  # 4.E33
        # 4.E36 and 4.E47 with cos(atan(u)) = 1 / sqrt(1 + u^2), u =
        # B_r alpha_r (4.E37)
        u = br * (slip_angle + shy + svy / kya_prime)
        residual = dr * cos_alpha * cos_alpha / math.sqrt(1.0 + u * u)
        return force, residual - trail * force  # 4.E31

    def offset_scale(self, speed: float) -> float:
        """low_speed_scale(speed, VXLOW) of this tire."""
        return low_speed_scale(speed, self.vxlow)


# Loads (and pressures) a tire keeps SideSlipAtLoad objects for.
_AT_LOAD_CACHE = 16


class MagicFormulaTire:
    """
    A Magic Formula tire in pure side slip (zero camber, no turn slip).

    ``MagicFormulaTire.from_tir(path)`` reads a .tir file; ``side_slip``,
    ``cornering_stiffness`` and ``relaxation_length`` evaluate (scalars or
    numpy arrays); the properties report the file's nominal values.
    """

    def __init__(self, params: MagicFormulaParameters, path: str = None):
        if not isinstance(params, MagicFormulaParameters):
            raise TypeError('params must be a MagicFormulaParameters')
        self._params = params
        self._path = path
        self._at_load = {}

    @classmethod
    def from_tir(cls, path) -> 'MagicFormulaTire':
        """Read a property file; TirError (one line) when it is unusable."""
        tir = read_tir(path)
        return cls(parameters_from_tir(tir), path=tir.path)

    @property
    def params(self) -> MagicFormulaParameters:
        return self._params

    @property
    def path(self):
        """Return the property file read, or None."""
        return self._path

    @property
    def fittyp(self) -> int:
        return self._params.fittyp

    @property
    def nominal_load(self) -> float:
        """F_z0 = FNOMIN [N] (before LFZO)."""
        return self._params.nominal_load

    @property
    def unloaded_radius(self) -> float:
        """R_0 = UNLOADED_RADIUS [m]."""
        return self._params.unloaded_radius

    @property
    def nominal_pressure(self):
        """p_i0 = NOMPRES [Pa], or None (the file has no pressure terms)."""
        return self._params.nominal_pressure

    @property
    def inflation_pressure(self):
        """INFLPRES [Pa] (else NOMPRES, else None): used for pressure=None."""
        p = self._params
        return (p.inflation_pressure if p.inflation_pressure is not None
                else p.nominal_pressure)

    @property
    def vxlow(self) -> float:
        """VXLOW [m/s]: below it the low-speed reduction acts."""
        return self._params.vxlow

    def at_load(self, vertical_load, pressure=None) -> SideSlipAtLoad:
        """
        Return the scalar evaluator at this load [N] and pressure [Pa].

        Kept for the last few distinct (load, pressure) pairs, so a loop
        that asks every tick builds it once.
        """
        key = (vertical_load, pressure)
        cache = self._at_load
        evaluator = cache.get(key)
        if evaluator is None:
            evaluator = SideSlipAtLoad(self._params, vertical_load, pressure)
            if len(cache) >= _AT_LOAD_CACHE:
                cache.clear()
            cache[key] = evaluator
        return evaluator

    def side_slip(self, slip_angle, vertical_load, pressure=None,
                  speed=None):
        """
        (F_y [N], M_z [N m]) of 4.E19 and 4.E31; see mf_side_slip.

        Python floats take the scalar path (``at_load``), the same result.
        """
        if (slip_angle.__class__ is float and vertical_load.__class__ is float
                and (pressure is None or pressure.__class__ is float)
                and (speed is None or speed.__class__ is float)
                and math.isfinite(slip_angle + vertical_load)):
            evaluator = self.at_load(vertical_load, pressure)
            if speed is None:
                return evaluator(slip_angle)
            if math.isfinite(speed):
                return evaluator(slip_angle, evaluator.offset_scale(speed))
        result = mf_side_slip(slip_angle, vertical_load, pressure,
                              self._params, speed)
        return result.lateral_force, result.aligning_moment

    def side_slip_terms(self, slip_angle, vertical_load, pressure=None,
                        speed=None) -> SideSlip:
        """F_y, M_z, the pneumatic trail and the residual moment."""
        return mf_side_slip(slip_angle, vertical_load, pressure, self._params,
                            speed)

    def cornering_stiffness(self, vertical_load, pressure=None):
        """K_y alpha [N/rad], 4.E25: negative when PKY1 < 0 (ISO-W)."""
        return mf_cornering_stiffness(vertical_load, pressure, self._params)

    def relaxation_length(self, vertical_load, pressure=None):
        """Lateral relaxation length [m], or None when the file has none."""
        return mf_relaxation_length(vertical_load, pressure, self._params)

    def __repr__(self):
        return (f'MagicFormulaTire({self._params.version}, '
                f'path={self._path!r})')


__all__ = ['EPSILON', 'low_speed_scale', 'MagicFormulaParameters',
           'MagicFormulaTire', 'mf_cornering_stiffness',
           'mf_relaxation_length', 'mf_side_slip', 'parameters_from_tir',
           'SideSlip', 'SideSlipAtLoad']
