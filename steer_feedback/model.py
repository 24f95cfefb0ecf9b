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
Contact-patch friction steering moment of a tire, from standstill to high speed.

Pure model: no ROS import, SI units at every public boundary.

Sources
-------
[P] J. Prakash, M. Vignati, E. Sabbioni, "Exponential Decay of
    Contact-patch Friction Steering Moment with Rolling Speed"
    (shared/reference/steering-moment-paper.md).  Equation numbers in the
    comments are those of [P].
[J] P. van der Jagt, "The road to virtual vehicle prototyping", TU
    Eindhoven, 2000 (pivot-steering model, eqs 22-24 of [P]).
[Pa] H. B. Pacejka, "Tire and Vehicle Dynamics", 3rd ed., ch. 9 (low-speed
    weighting w_Vlow, eq 26 of [P]).

What is modelled
----------------
* Contact patch half length ``a``, half width ``b`` and deflection from the
  empirical formulas eqs 1-3 (their units: 10 N, cm, 100 kPa; converted
  here, inside the formulas only).
* Friction moment limit M_f,lim, eq 8, with the 4th-order longitudinal
  pressure of eq 4 and a uniform lateral pressure (eq 5).
* The twist state beta (eq 25) with the van der Jagt loading law and the
  exponential decay at rate |V| / (5a/6) (eqs 27-28); M = K_torsion * beta.

Integration
-----------
Between two input samples the steer rate and the speed are held, and for
held inputs eqs 27-28 have a closed-form solution: linear relaxation on the
unloading branch (p = 0) and a constant-coefficient Riccati equation on the
loading branch (p = 1), with at most one switch, at beta = 0.
``advance_moment`` uses that exact flow, so a step is unconditionally
stable, never overshoots the friction limit and costs the same at 300 km/h
as at standstill (where explicit Euler needs dt < 2 (5a/6) / V, 1.37 ms at
300 km/h, and oscillates above half that).  The only discretisation error
left is that of holding the inputs.  See docs/model.md.

Known differences from [P]
--------------------------
* Eq 8 gives M_f,lim = 68.52 N m for Table I, not the 69.28 N m printed
  there; see docs/model.md.  The formula is kept as written.
* The text calls eqs 2-3 formulas for "2a" and "2b"; Table I lists their
  values as a and b, which is how they are used here.
* Reversing (V < 0) decays the twist like forward rolling: the decay rate
  uses |V| (eq 18 is derived for forward rolling; the bristle argument is
  symmetric in the rolling direction).

Validated (test/test_model.py)
------------------------------
Table I a and b; eq 8 against an adaptive 2-D quadrature to 1e-6; the
tanh loading branch at V = 0; the exponential decay exp(-V t / (5a/6)); the
exact step against a tight-tolerance implicit ODE solution at 0-300 km/h.
"""

from dataclasses import dataclass
import math

__all__ = [
    'ContactPatch',
    'SteeringMomentModel',
    'TireParameters',
    'WeightedJagtModel',
    'advance_moment',
    'contact_patch',
    'decay_rate',
    'euler_step',
    'friction_moment_limit',
    'low_speed_weight',
    'moment_rate',
]

GRAVITY = 9.81  # m/s^2, only to express Table I's 200 kg as a load

# Empirical coefficients of eqs 1-3 [P].
_CONSTRUCTION_FACTOR = {'radial': 1.5, 'bias': 1.15}  # c in eq 1
_LENGTH_EXPONENT = 0.557  # s in eq 2
_WIDTH_COEFFICIENT = 122.7  # t in eq 3, per cm of deflection


@dataclass(frozen=True)
class TireParameters:
    """
    Tire and road parameters, SI units; the defaults are Table I of [P].

    Attributes
    ----------
    vertical_load: F_z [N] (Table I: 200 kg).
    width: tire width B [m].
    diameter: tire diameter D [m].
    pressure: inflation pressure P [Pa].
    construction: 'radial' or 'bias' (sets c in eq 1).
    torsional_stiffness: K_torsion [N m/rad].
    friction_coefficient: mu [-], static equal to dynamic (eq 8).

    """

    vertical_load: float = 200.0 * GRAVITY
    width: float = 0.145
    diameter: float = 0.5042
    pressure: float = 250.0e3
    construction: str = 'radial'
    torsional_stiffness: float = 3000.0
    friction_coefficient: float = 0.7

    def __post_init__(self):
        for name in ('vertical_load', 'width', 'diameter', 'pressure',
                     'torsional_stiffness', 'friction_coefficient'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f'{name} must be a number, got {value!r}')
            if not math.isfinite(value) or value <= 0.0:
                raise ValueError(
                    f'{name} must be finite and positive, got {value!r}')
        if self.construction not in _CONSTRUCTION_FACTOR:
            raise ValueError(
                f'construction must be one of {sorted(_CONSTRUCTION_FACTOR)},'
                f' got {self.construction!r}')
        # Eqs 1-3 are empirical: outside a tire's range they give a patch
        # longer than the tire or a deflection past its radius.
        patch = contact_patch(self)
        radius = 0.5 * self.diameter
        if patch.deflection >= 0.5 * radius or patch.half_length >= radius:
            raise ValueError(
                f'vertical_load {self.vertical_load!r} N on this tire (width '
                f'{self.width!r} m, diameter {self.diameter!r} m, pressure '
                f'{self.pressure!r} Pa) gives a deflection of '
                f'{patch.deflection:.3f} m and a half length of '
                f'{patch.half_length:.3f} m: beyond eqs 1-3 (deflection must '
                f'stay under half the radius)')


@dataclass(frozen=True)
class ContactPatch:
    """Contact patch geometry [m]: half length a, half width b, deflection."""

    half_length: float
    half_width: float
    deflection: float


def contact_patch(tire: TireParameters) -> ContactPatch:
    """Contact patch from the empirical formulas, eqs 1-3 of [P]."""
    load_10n = tire.vertical_load / 10.0  # F_z in 10 N
    width_cm = tire.width * 100.0  # B in cm
    diameter_cm = tire.diameter * 100.0  # D in cm
    pressure_100kpa = tire.pressure / 100.0e3  # P in 100 kPa
    k = 0.015 * width_cm + 0.42
    c = _CONSTRUCTION_FACTOR[tire.construction]
    # eq 1: deflection in cm
    deflection_cm = (c * k * load_10n ** 0.85
                     / (width_cm ** 0.7 * diameter_cm ** 0.43
                        * pressure_100kpa ** 0.6))
    # eq 2: D/100 turns cm into m
    half_length = (diameter_cm / 100.0
                   * (deflection_cm / diameter_cm) ** _LENGTH_EXPONENT)
    # eq 3: B/200 is half the width in m; t multiplies the deflection in cm
    half_width = (width_cm / 200.0
                  * -math.expm1(-_WIDTH_COEFFICIENT * deflection_cm))
    return ContactPatch(half_length=half_length, half_width=half_width,
                        deflection=deflection_cm / 100.0)


def _gauss_legendre(n):
    """Nodes and weights of n-point Gauss-Legendre quadrature on [0, 1]."""
    # Newton iteration on P_n, as in any numerical recipes text; done once.
    nodes, weights = [], []
    for i in range(1, n + 1):
        x = math.cos(math.pi * (i - 0.25) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, x
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
            dp = n * (x * p1 - p0) / (x * x - 1.0)
            dx = p1 / dp
            x -= dx
            if abs(dx) < 1e-16:
                break
        nodes.append(0.5 * (1.0 - x))
        weights.append(1.0 / ((1.0 - x * x) * dp * dp))
    return nodes, weights


_QUADRATURE = _gauss_legendre(48)


def friction_moment_limit(tire: TireParameters) -> float:
    """
    Friction moment limit M_f,lim [N m], eq 8 of [P].

    The y integral of sqrt(x^2 + y^2) over [-b, b] is done in closed form,
    b r + x^2 asinh(b/|x|) with r = sqrt(x^2 + b^2); the x integral, even
    in x, by Gauss-Legendre on [0, a] after x = a u^2, which removes the
    x^2 log|x| kink at the patch centre.
    """
    patch = contact_patch(tire)
    a, b = patch.half_length, patch.half_width
    total = 0.0
    for u, w in zip(*_QUADRATURE):
        x = a * u * u
        r = math.hypot(x, b)
        lateral = b * r + (x * x * math.asinh(b / x) if x > 0.0 else 0.0)
        pressure_shape = 1.0 - (x / a) ** 4  # eq 4 without 5 F_z / (8 a)
        total += w * pressure_shape * lateral * 2.0 * a * u  # dx = 2 a u du
    # eqs 4-8: mu * 2 (both x halves) * 5 F_z/(8 a) / (2 b) * integral
    return (tire.friction_coefficient * 2.0 * 5.0 * tire.vertical_load
            / (8.0 * a) / (2.0 * b) * total)


def decay_rate(speed: float, half_length: float) -> float:
    """Twist decay rate |V| / (5a/6) [1/s], eqs 18 and 21 of [P]."""
    return abs(speed) / (5.0 * half_length / 6.0)


def moment_rate(moment, steer_rate, speed, half_length, moment_limit,
                torsional_stiffness):
    """
    dM/dt [N m/s] of eqs 27-28: f(x, u, p) for reference solvers.

    moment: M = K beta [N m]; steer_rate: d(delta_wheelHub)/dt [rad/s];
    speed: V [m/s].
    """
    beta = moment / torsional_stiffness
    # eq 28: p = 1 when sgn(beta) == -sgn(steer rate), i.e. while loading
    loading = (beta > 0.0 and steer_rate < 0.0) or (
        beta < 0.0 and steer_rate > 0.0)
    ratio = moment / moment_limit
    beta_rate = (-(1.0 - (ratio * ratio if loading else 0.0)) * steer_rate
                 - decay_rate(speed, half_length) * beta)  # eq 27
    return torsional_stiffness * beta_rate  # eq 23


def euler_step(moment, steer_rate, speed, dt, half_length, moment_limit,
               torsional_stiffness):
    """One explicit Euler step of eqs 27-28: the naive baseline."""
    return moment + dt * moment_rate(moment, steer_rate, speed, half_length,
                                     moment_limit, torsional_stiffness)


def _one_minus_exp_over(rate, dt):
    """(1 - exp(-rate dt)) / rate, continuous at rate = 0."""
    x = rate * dt
    if x < 1e-9:
        return dt * (1.0 - 0.5 * x)
    return -math.expm1(-x) / rate


def advance_moment(moment, steer_rate, speed, dt, half_length, moment_limit,
                   torsional_stiffness):
    """
    Exact solution of eqs 27-28 after dt seconds with inputs held [N m].

    Written in m = M / M_f,lim with drive w = -K d(delta)/dt / M_f,lim and
    decay rate lam = |V| / (5a/6):
      unloading (p = 0, m w <= 0):  dm/dt = w - lam m         (linear)
      loading   (p = 1, m w > 0):   dm/dt = w (1 - m^2) - lam m  (Riccati)
    The unloading branch reaches m = 0 in finite time, after which the
    loading branch holds until the end of the step (inputs are held).
    """
    if dt <= 0.0:
        return moment
    lam = decay_rate(speed, half_length)
    m = moment / moment_limit
    w = -torsional_stiffness * steer_rate / moment_limit
    if w == 0.0:  # no steering: pure exponential decay, eq 21
        return moment * math.exp(-lam * dt)
    if m * w < 0.0:  # unloading, p = 0
        if lam > 0.0:
            # m(t) = w/lam + (m0 - w/lam) exp(-lam t) = 0
            # <=> t = log(1 - m0 lam / w) / lam
            t_zero = math.log1p(-m * lam / w) / lam
        else:
            t_zero = -m / w
        if t_zero >= dt:
            m = m * math.exp(-lam * dt) + w * _one_minus_exp_over(lam, dt)
            return m * moment_limit
        dt -= t_zero
        m = 0.0
    # loading, p = 1: roots of w m^2 + lam m - w = 0 are m_eq and -1/m_eq;
    # y = m - m_eq obeys dy/dt = -q y - w y^2, q = sqrt(lam^2 + 4 w^2).
    q = math.hypot(lam, 2.0 * w)  # no underflow for a vanishing drive
    m_eq = 2.0 * w / (lam + q)  # stable equilibrium, |m_eq| < 1
    y = m - m_eq
    decay = math.exp(-q * dt)
    # Denominator >= 1/2 on this branch (|w m_eq| / q <= 1/2).
    y = y * decay / (1.0 + w * y * _one_minus_exp_over(q, dt))
    m = m_eq + y
    if m > 1.0:  # rounding only: |m| <= 1 holds for the exact flow
        m = 1.0
    elif m < -1.0:
        m = -1.0
    return m * moment_limit


class SteeringMomentModel:
    """
    Van der Jagt pivot-steering model with exponential decay, eqs 27-28.

    ``step`` integrates and returns the moment; ``moment``, ``twist``,
    ``patch`` and ``moment_limit`` report.  Sign convention of [P] and REP
    103: steering to the left (positive steer rate) from rest gives a
    negative, resisting moment.
    """

    def __init__(self, tire: TireParameters = None):
        self._twist = 0.0
        self.set_tire(tire if tire is not None else TireParameters())

    def set_tire(self, tire: TireParameters):
        """Recompute a, b and M_f,lim; keep the moment, within the limit."""
        if not isinstance(tire, TireParameters):
            raise TypeError('tire must be a TireParameters')
        moment = self.moment if hasattr(self, '_tire') else 0.0
        self._tire = tire
        self._patch = contact_patch(tire)
        self._moment_limit = friction_moment_limit(tire)
        # The moment carries over (a new stiffness does not step it); a lower
        # limit makes the contact patch slide at once, to the new limit.
        limit = self._moment_limit
        self._twist = max(-limit, min(limit, moment)) / tire.torsional_stiffness

    @property
    def tire(self) -> TireParameters:
        return self._tire

    @property
    def patch(self) -> ContactPatch:
        return self._patch

    @property
    def moment_limit(self) -> float:
        """M_f,lim [N m], eq 8."""
        return self._moment_limit

    @property
    def twist(self) -> float:
        """Twist beta = delta_contactPatch - delta_wheelHub [rad], eq 25."""
        return self._twist

    @property
    def moment(self) -> float:
        """M_contactPatch = K_torsion beta [N m], eqs 19 and 25."""
        return self._tire.torsional_stiffness * self._twist

    def reset(self):
        """Return to zero twist (a relaxed tire)."""
        self._twist = 0.0

    def step(self, steer_rate: float, speed: float, dt: float,
             substeps: int = 1) -> float:
        """
        Advance by dt [s] with steer rate [rad/s] and speed [m/s] held.

        The interval is taken in `substeps` equal exact steps (the same
        result as one, to rounding, since the inputs are held; a caller that
        changes inputs between steps calls step again).  Returns the moment
        M [N m] at the end.  Non-finite or negative dt, or non-finite
        inputs, raise ValueError: the state is never fed a NaN.
        """
        # One sum checks all three (an overflowing sum is refused too).
        if not math.isfinite(steer_rate + speed + dt) or dt < 0.0:
            raise ValueError(
                'step needs finite steer_rate and speed and a finite dt >= 0,'
                f' got steer_rate={steer_rate!r}, speed={speed!r}, dt={dt!r}')
        if substeps.__class__ is not int or substeps < 1:  # bool refused
            raise ValueError(f'substeps must be an integer >= 1, got '
                             f'{substeps!r}')
        stiffness = self._tire.torsional_stiffness
        half_length, limit = self._patch.half_length, self._moment_limit
        moment = stiffness * self._twist
        h = dt / substeps
        for _ in range(substeps):
            moment = advance_moment(moment, steer_rate, speed, h,
                                    half_length, limit, stiffness)
        if not math.isfinite(moment):  # inputs past float range
            raise ValueError(f'step overflowed with steer_rate={steer_rate!r}'
                             f', speed={speed!r}, dt={dt!r}; state kept')
        self._twist = moment / stiffness
        return moment


def low_speed_weight(speed: float, low_speed: float) -> float:
    """Pacejka's w_Vlow, eq 26 of [P]: 1 at standstill, 0 beyond V_low."""
    if abs(speed) >= low_speed:
        return 0.0
    return 0.5 * (1.0 + math.cos(math.pi * speed / low_speed))


class WeightedJagtModel:
    """
    Pacejka's alternative: van der Jagt without decay, weighted by w_Vlow.

    The moment of eqs 22-24 is scaled by w_Vlow of eq 26.

    Only the Jagt share of Pacejka's blend is modelled: the magic-formula
    aligning moment that takes the (1 - w_Vlow) share is outside [P]'s
    torsional model, so the comparison shows what each approach keeps of
    the torsional moment as speed rises.
    """

    def __init__(self, tire: TireParameters = None, low_speed: float = 2.5):
        if not (math.isfinite(low_speed) and low_speed > 0.0):
            raise ValueError(
                f'low_speed must be finite and positive, got {low_speed!r}')
        self.low_speed = low_speed
        self._jagt = SteeringMomentModel(tire)
        self._speed = 0.0

    @property
    def moment(self) -> float:
        return self._jagt.moment * low_speed_weight(self._speed,
                                                    self.low_speed)

    def reset(self):
        self._jagt.reset()

    def step(self, steer_rate: float, speed: float, dt: float) -> float:
        """Advance the Jagt state at V = 0 (eqs 22-24); return w_Vlow M."""
        self._jagt.step(steer_rate, 0.0, dt)
        self._speed = speed
        return self.moment
