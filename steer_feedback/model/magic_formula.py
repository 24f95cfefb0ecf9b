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
The array path, ``mf_side_slip`` and its siblings, is in
steer_feedback.model.mf_equations (importable from here too).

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

from dataclasses import replace
import math

from steer_feedback.model.mf_equations import (_load_terms, _prepare,
                                               _prepare_float, _ScalarMath,
                                               _TWO_OVER_PI, EPSILON,
                                               low_speed_scale,
                                               mf_cornering_stiffness,
                                               mf_relaxation_length,
                                               mf_side_slip, SideSlip)
from steer_feedback.model.mf_parameters import MagicFormulaParameters
from steer_feedback.model.mf_parameters import parameters_from_tir
from steer_feedback.model.tir_file import read_tir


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
                 '_dr')

    def __init__(self, params: MagicFormulaParameters, vertical_load,
                 pressure=None):
        if vertical_load.__class__ is float and (
                pressure is None or pressure.__class__ is float):
            load, dpi = _prepare_float(params, vertical_load, pressure)
        else:
            (load,), dpi, _, scalar = _prepare(params, pressure,
                                               (vertical_load,))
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

    def forces(self, slip_angle: float, offset_scale: float = 1.0):
        """
        Return F_y0 and M_z0 at one slip angle, ISO-W; floats in and out.

        Parameters
        ----------
        slip_angle : float
            alpha [rad].
        offset_scale : float
            The factor on S_Hy and S_Vy [-] (``low_speed_scale``; 1
            without the low-speed reduction).

        Returns
        -------
        tuple of float
            (F_y [N], M_z [N m]) of 4.E19 and 4.E31.  The caller passes
            finite floats: nothing is checked here.

        """
        shy = self._shy * offset_scale
        svy = self._svy * offset_scale
        alpha_y = slip_angle + shy  # 4.E20
        x = self._by * alpha_y
        ey = self._ey_up if alpha_y >= 0.0 else self._ey_down  # 4.E24
        force = self._dy * math.sin(self._cy * math.atan(
            x - ey * (x - math.atan(x)))) + svy  # 4.E19
        alpha_t = slip_angle + self._sht  # 4.E34
        et = self._et * (1.0 + self._et_slope
                         * math.atan(self._btct * alpha_t))
        if et > 1.0:  # 4.E44
            et = 1.0
        xt = self._bt * alpha_t
        cos_alpha = math.cos(slip_angle)
        trail = self._dt * math.cos(self._ct * math.atan(
            xt - et * (xt - math.atan(xt)))) * cos_alpha  # 4.E33
        # 4.E36 and 4.E47 (self._dr is 4.E47 without its cos(alpha)) with
        # cos(atan(u)) = 1 / sqrt(1 + u^2), u = B_r alpha_r (4.E37)
        u = self._br * (slip_angle + shy + svy / self._kya_prime)
        residual = self._dr * cos_alpha * cos_alpha / math.sqrt(1.0 + u * u)
        return force, residual - trail * force  # 4.E31

    __call__ = forces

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

    Parameters
    ----------
    params : MagicFormulaParameters
        The checked coefficients (SI units).
    path : str, optional
        The property file they came from, reported by ``path``.

    """

    def __init__(self, params: MagicFormulaParameters, path: str = None):
        if not isinstance(params, MagicFormulaParameters):
            raise TypeError('params must be a MagicFormulaParameters')
        self._params = params
        self._path = path
        self._at_load = {}

    @classmethod
    def from_tir(cls, path) -> 'MagicFormulaTire':
        """
        Read a tire from a .tir property file.

        Parameters
        ----------
        path : str or os.PathLike
            The property file.

        Returns
        -------
        MagicFormulaTire
            The tire; an unusable file raises TirError (one line).

        """
        tir = read_tir(path)
        return cls(parameters_from_tir(tir), path=tir.path)

    @property
    def params(self) -> MagicFormulaParameters:
        """Return the coefficients, in SI units."""
        return self._params

    @property
    def path(self):
        """Return the property file read, or None."""
        return self._path

    @property
    def fittyp(self) -> int:
        """Return the file's FITTYP (61, 62: MF 6.1, 6.2; 6, 21: MF 5.2)."""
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

    def with_friction_scale(self, scale: float) -> 'MagicFormulaTire':
        """
        Return this tire on another road: LMUY multiplied by scale.

        Pacejka (2012) sec. 4.3.2 gives the user scaling factor LMUY (mu_y,
        4.E23, and where the equations divide by it or multiply by it:
        S_Vy 4.E29, B_t 4.E40, B_r 4.E45, D_r 4.E47) for a road whose
        friction differs from the one the coefficients were measured on;
        scale is that road's friction over the measurement surface's.
        LMUX, the longitudinal one, is not used by pure side slip.

        Parameters
        ----------
        scale : float
            The factor on the file's LMUY [-], finite and > 0.

        Returns
        -------
        MagicFormulaTire
            This tire itself when scale is 1, else a new tire (same
            path) whose LMUY is scale x the file's.  ValueError for a
            scale that is not a positive finite number.

        """
        if not (isinstance(scale, (int, float)) and math.isfinite(scale)
                and scale > 0.0):
            raise ValueError(f'friction scale must be finite and > 0, got '
                             f'{scale!r}')
        if scale == 1.0:
            return self
        params = self._params
        return MagicFormulaTire(replace(params, lmuy=params.lmuy * scale),
                                path=self._path)

    def at_load(self, vertical_load, pressure=None) -> SideSlipAtLoad:
        """
        Return the scalar evaluator at one load and pressure.

        Kept for the last few distinct (load, pressure) pairs, so a loop
        that asks every tick builds it once.

        Parameters
        ----------
        vertical_load : float
            F_z [N] (negative: off the ground, no force).
        pressure : float, optional
            p [Pa]; None takes the file's INFLPRES, else NOMPRES.

        Returns
        -------
        SideSlipAtLoad
            ``forces(slip_angle [rad], offset_scale)`` -> (F_y [N], M_z
            [N m]).  Non-finite inputs raise ValueError.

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
        Return the side force and aligning moment of 4.E19 and 4.E31.

        Python floats take the scalar path (``at_load``), the same result
        to rounding; see mf_side_slip for the array path.

        Parameters
        ----------
        slip_angle : float or numpy.ndarray
            alpha [rad], ISO-W.
        vertical_load : float or numpy.ndarray
            F_z [N] (negative: off the ground, no force).
        pressure : float or numpy.ndarray, optional
            p [Pa]; None takes the file's INFLPRES, else NOMPRES.
        speed : float or numpy.ndarray, optional
            V_cx [m/s] for the low-speed reduction of S_Hy and S_Vy; None
            for none.

        Returns
        -------
        tuple
            (F_y [N], M_z [N m]), floats or arrays (broadcast).
            Non-finite input raises ValueError.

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
        """
        Return F_y, M_z, the pneumatic trail and the residual moment.

        Parameters
        ----------
        slip_angle, vertical_load, pressure, speed
            As for ``side_slip`` [rad, N, Pa, m/s].

        Returns
        -------
        SideSlip
            F_y0 [N], M_z0 [N m], trail t_0 [m], residual M_zr0 [N m].

        """
        return mf_side_slip(slip_angle, vertical_load, pressure, self._params,
                            speed)

    def cornering_stiffness(self, vertical_load, pressure=None):
        """
        Return the cornering stiffness K_y alpha, 4.E25.

        Parameters
        ----------
        vertical_load : float or numpy.ndarray
            F_z [N].
        pressure : float or numpy.ndarray, optional
            p [Pa]; None takes the file's INFLPRES, else NOMPRES.

        Returns
        -------
        float or numpy.ndarray
            K_y alpha [N/rad]: negative when PKY1 < 0 (ISO-W).

        """
        return mf_cornering_stiffness(vertical_load, pressure, self._params)

    def relaxation_length(self, vertical_load, pressure=None):
        """
        Return the lateral relaxation length.

        Parameters
        ----------
        vertical_load, pressure
            F_z [N] and p [Pa], as for ``cornering_stiffness``.

        Returns
        -------
        float or numpy.ndarray or None
            sigma_alpha [m] > 0, or None when the file has none.

        """
        return mf_relaxation_length(vertical_load, pressure, self._params)

    def __repr__(self):
        return (f'MagicFormulaTire({self._params.version}, '
                f'path={self._path!r})')


__all__ = ['EPSILON', 'low_speed_scale', 'MagicFormulaParameters',
           'MagicFormulaTire', 'mf_cornering_stiffness',
           'mf_relaxation_length', 'mf_side_slip', 'parameters_from_tir',
           'SideSlip', 'SideSlipAtLoad']
