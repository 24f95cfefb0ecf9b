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
Tire property files for the loop: found as the node finds them, read once.

A relative path is taken against the package's share directory, so that
``ros2 run`` finds the shipped file wherever it is started: the directory
ament_index_python reports for steer_feedback when the package is
installed, else the root of the source tree this module lies in (where
``config/tires/`` is).  An absolute path is used as it is.  A file is read
and checked once per distinct path string and kept; a file that cannot be
used raises the reader's one-line TirError (a ValueError) and is not kept,
so a corrected file is read again.

road_tire gives a file's tire on the road of the contact patch: its LMUY
scaled by road.friction_coefficient / tire.file_friction_coefficient
(docs/magic_formula.md, "The road's friction"), one object per tire and
scale, so that the stages and their caches see the same tire each time.

check_at_load evaluates the steered tire of a FeedbackConfig where the
stages will evaluate it (at the contact-patch load and on its road), so
that a coefficient set that is accepted also evaluates at every tick.
"""

import functools
import logging
import math
import os

from steer_feedback.model import MagicFormulaTire, ParameterError
from steer_feedback.model.combined import combined_limit_scale
from steer_feedback.model.quantities import escape, literal

PACKAGE = 'steer_feedback'
# The paper's tire as a property file (docs/magic_formula.md).
SHIPPED_TIRE = 'config/tires/paper_145_60R13.tir'

_TIRES = {}  # path as given -> MagicFormulaTire
_LOG = logging.getLogger(PACKAGE)  # the reader's notes, once per file
# Where check_at_load evaluates the steered tire: shares of the static
# load (a lifted wheel to twice the load: the axle's load transfer), and
# slip angles [rad] over the loop's whole range.
_LOAD_SHARES = (0.25, 0.5, 1.0, 1.5, 2.0)
_SLIP_ANGLES = (-1.5, -0.5, -0.1, -0.01, 0.0, 0.01, 0.1, 0.5, 1.5)
_AT_LOAD = {}  # (tire, load, pressure) -> None or the reason
_ON_ROAD = {}  # (file's tire, LMUY scale) -> the tire on that road
_ON_ROAD_KEPT = 32


@functools.lru_cache(maxsize=1)
def share_directory() -> str:
    """Return where relative tire paths start: the share or source root."""
    try:
        from ament_index_python.packages import get_package_share_directory
        return get_package_share_directory(PACKAGE)
    except (ImportError, LookupError, OSError, ValueError):
        # not installed (or no ament environment): the source tree
        here = os.path.dirname(os.path.abspath(__file__))
        return os.path.dirname(os.path.dirname(here))


def resolve_tire_path(path: str) -> str:
    """Return the file a tire path names (see the module text)."""
    path = os.path.expanduser(path)
    if os.path.isabs(path):
        return path
    return os.path.join(share_directory(), path)


def load_tire(path: str) -> MagicFormulaTire:
    """
    Return the tire of a property file, read once per path string.

    Raises the one-line TirError (a ValueError) of a file that cannot be
    read or has no usable side-slip coefficients; nothing is kept then.
    """
    tire = _TIRES.get(path)
    if tire is None:
        if not path:
            raise ValueError('no tire property file given (empty path)')
        tire = MagicFormulaTire.from_tir(resolve_tire_path(path))
        for note in tire.params.notes:  # defaults, unused keys: said once
            _LOG.warning(note)
        _TIRES[path] = tire
    return tire


def road_tire(tire, road_friction, file_friction):
    """
    Return a file's tire on a road: LMUY x road_friction / file_friction.

    The Magic Formula's friction follows the road as the contact patch's
    does (eq 8 takes road_friction itself): on the surface the file's data
    stand on (file_friction) the file's tire is unchanged.  Kept per tire
    and scale (the latest few), so a scale seen before costs a lookup.

    Parameters
    ----------
    tire : model.MagicFormulaTire
        The tire as its file gives it.
    road_friction : float
        road.friction_coefficient, the road's mu [-].
    file_friction : float
        tire.file_friction_coefficient, the mu [-] of the surface the
        file's coefficients were measured on.

    Returns
    -------
    model.MagicFormulaTire
        tire itself when the two are equal, else the scaled tire.

    """
    scale = road_friction / file_friction
    if scale == 1.0:
        return tire
    key = (tire, scale)
    found = _ON_ROAD.get(key)
    if found is None:
        if len(_ON_ROAD) >= _ON_ROAD_KEPT:
            _ON_ROAD.clear()
        found = _ON_ROAD[key] = tire.with_friction_scale(scale)
    return found


def road_tires(config, road_friction):
    """
    Return the (front, rear) tires of a FeedbackConfig on a road.

    Parameters
    ----------
    config : FeedbackConfig
        Its front_tire, rear_tire and file_friction_coefficient [-].
    road_friction : float
        road.friction_coefficient [-].

    Returns
    -------
    tuple of model.MagicFormulaTire
        road_tire of each.

    """
    file_friction = config.file_friction_coefficient
    return (road_tire(config.front_tire, road_friction, file_friction),
            road_tire(config.rear_tire, road_friction, file_friction))


def check_at_load(tire, config):
    """
    Refuse a steered tire whose forces fail at the contact-patch load.

    What the stages evaluate at every tick, evaluated once here: the peak
    friction mu_y = D_y / F_z at tire.vertical_load and tire.pressure, on
    the road of tire.friction_coefficient (road_tire; the combined friction
    limit and the side force's B_y divide by it), F_y and
    M_z at 0.25-2 times that load over |alpha| <= 1.5 rad, and the combined
    limit scale at each (model.combined_limit_scale).  A coefficient set
    that passes evaluates; one that does not is refused naming the file's
    key, so it never reaches a tick.

    Parameters
    ----------
    tire : model.TireParameters
        The contact-patch tire: its vertical_load [N] and pressure [Pa].
    config : FeedbackConfig
        The settings, with the front tire read from tire_file.

    Returns
    -------
    None
        ParameterError naming ``tire_file`` when the tire fails.

    """
    front = road_tires(config, tire.friction_coefficient)[0]
    key = (front, tire.vertical_load, tire.pressure)
    if key not in _AT_LOAD:
        if len(_AT_LOAD) > 64:
            _AT_LOAD.clear()
        _AT_LOAD[key] = _evaluate_at_load(front, tire.vertical_load,
                                          tire.pressure)
    reason = _AT_LOAD[key]
    if reason is not None:
        path = config.tire_file
        raise ParameterError(
            'tire_file', path, f'{{field}} = {literal(path)} is not a usable '
            f'tire at {{other}} = {tire.vertical_load:g} N and '
            f'{tire.pressure:g} Pa: {escape(reason)}', 'vertical_load')


def _friction_key(params, load, pressure):
    """Return the .tir key that makes mu_y (4.E23) not positive."""
    if not params.lmuy > 0.0:
        return 'LMUY', params.lmuy
    if not params.pdy1 > 0.0:
        return 'PDY1', params.pdy1
    nominal = params.nominal_pressure
    if nominal and pressure:
        dpi = (pressure - nominal) / nominal
        if not 1.0 + params.ppy3 * dpi + params.ppy4 * dpi * dpi > 0.0:
            return ('PPY3', params.ppy3) if abs(params.ppy3 * dpi) >= abs(
                params.ppy4 * dpi * dpi) else ('PPY4', params.ppy4)
    return 'PDY2', params.pdy2


def _evaluate_at_load(front, load, pressure):
    """Return why the front tire cannot be evaluated at load, or None."""
    try:
        mu = front.at_load(float(load), float(pressure)).friction_coefficient
        if not (math.isfinite(mu) and mu > 0.0):
            key, value = _friction_key(front.params, load, pressure)
            return (f'{key} = {value!r} gives a peak friction mu_y = {mu:g} '
                    '(4.E23), which must be finite and > 0')
        for share in _LOAD_SHARES:
            evaluator = front.at_load(share * load, float(pressure))
            for alpha in _SLIP_ANGLES:
                force, moment = evaluator.forces(alpha, 1.0)
                if not (math.isfinite(force) and math.isfinite(moment)):
                    return (f'F_y or M_z is not finite at {share * load:g} N '
                            f'and alpha = {alpha:g} rad (F_y = {force!r}, '
                            f'M_z = {moment!r}): check its coefficients')
                combined_limit_scale(force, share * load, mu)
    except (ValueError, ArithmeticError) as error:
        return f'it does not evaluate: {error}'
    return None
