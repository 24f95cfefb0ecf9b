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
The Magic Formula's coefficients: a checked parameter set, from a .tir file.

``MagicFormulaParameters`` holds the coefficients of pure side slip that
steer_feedback.model.magic_formula evaluates, in SI units, each field named
after its .tir key (``pky1`` is PKY1) and checked when the set is built;
``parameters_from_tir`` maps a read file (steer_feedback.model.tir_file) onto
it, and a missing or bad coefficient is one error naming the file's line or
key.  Pure model: no ROS import.  The keys, defaults and their sources are
those of MFeval's ``readTIR`` (see magic_formula's header).
"""

from dataclasses import dataclass, field, fields
import math
from numbers import Real
from typing import Optional

from steer_feedback.model.tir_file import SUPPORTED_FITTYP, TirFile

# Coefficients that the pressure terms multiply: non-zero needs NOMPRES.
_PRESSURE_TERMS = ('ppy1', 'ppy2', 'ppy3', 'ppy4', 'ppz1', 'pcfy3')


_REQUIRED = object()


def _key(name, needed_by=None, section=None):
    """Field metadata: the .tir key and what needs a required key."""
    return {'key': name, 'needed_by': needed_by, 'section': section}


def _coefficient(default=_REQUIRED, needed_by=None):
    """Declare a field read from the .tir key of its name in upper case."""
    if default is _REQUIRED:
        return field(metadata={'needed_by': needed_by})
    return field(default=default, metadata={'needed_by': needed_by})


class _FieldError(ValueError):
    """A parameter outside its range; ``field`` names it."""

    def __init__(self, name, value, reason):
        super().__init__(f'{name} {reason}, got {value!r}')
        self.field, self.value, self.reason = name, value, reason


@dataclass(frozen=True)
class MagicFormulaParameters:
    """
    The coefficients of the zero-camber pure side-slip equations, SI units.

    Coefficient fields carry the .tir name in lower case (pcy1 is PCY1);
    their defaults are the values MFeval's readTIR fills in for an absent
    key (PKY4 = 2 turns 4.E25 into the MF 5.2 form, PDY2 = -0.15, QBZ9 =
    10, scaling factors 1, every other variation 0).  The keys that fix the
    size and shape of the curves (FNOMIN, UNLOADED_RADIUS, PCY1, PDY1,
    PKY1, PKY2, QBZ1, QCZ1, QDZ1) have no default: a file without them is
    refused.  Pressure terms need nominal_pressure (NOMPRES).
    """

    nominal_load: float = field(metadata=_key(
        'FNOMIN', 'F_z0 of 4.E1', 'VERTICAL'))
    unloaded_radius: float = field(metadata=_key(
        'UNLOADED_RADIUS', 'D_t and D_r (4.E42, 4.E47)', 'DIMENSION'))
    pcy1: float = _coefficient(needed_by='C_y (4.E21)')
    pdy1: float = _coefficient(needed_by='mu_y (4.E23)')
    pky1: float = _coefficient(needed_by='K_y alpha (4.E25)')
    pky2: float = _coefficient(needed_by='K_y alpha (4.E25)')
    qbz1: float = _coefficient(needed_by='B_t (4.E40)')
    qcz1: float = _coefficient(needed_by='C_t (4.E41)')
    qdz1: float = _coefficient(needed_by='D_t (4.E42)')
    nominal_pressure: Optional[float] = field(default=None, metadata=_key(
        'NOMPRES', section='OPERATING_CONDITIONS'))
    inflation_pressure: Optional[float] = field(default=None, metadata=_key(
        'INFLPRES', section='OPERATING_CONDITIONS'))
    fittyp: int = field(default=62, metadata=_key('FITTYP', section='MODEL'))
    # MFeval's default when VXLOW is absent
    vxlow: float = field(default=1.0, metadata=_key('VXLOW', section='MODEL'))
    # [LATERAL_COEFFICIENTS]
    pdy2: float = _coefficient(-0.15)
    pey1: float = _coefficient(0.0)
    pey2: float = _coefficient(0.0)
    pey3: float = _coefficient(0.0)
    pky4: float = _coefficient(2.0)
    phy1: float = _coefficient(0.0)
    phy2: float = _coefficient(0.0)
    pvy1: float = _coefficient(0.0)
    pvy2: float = _coefficient(0.0)
    ppy1: float = _coefficient(0.0)
    ppy2: float = _coefficient(0.0)
    ppy3: float = _coefficient(0.0)
    ppy4: float = _coefficient(0.0)
    pty1: Optional[float] = _coefficient(None)
    pty2: Optional[float] = _coefficient(None)
    # [ALIGNING_COEFFICIENTS]
    qbz2: float = _coefficient(0.0)
    qbz3: float = _coefficient(0.0)
    qbz9: float = _coefficient(10.0)
    qbz10: float = _coefficient(0.0)
    qdz2: float = _coefficient(0.0)
    qdz6: float = _coefficient(0.0)
    qdz7: float = _coefficient(0.0)
    qez1: float = _coefficient(0.0)
    qez2: float = _coefficient(0.0)
    qez3: float = _coefficient(0.0)
    qez4: float = _coefficient(0.0)
    qhz1: float = _coefficient(0.0)
    qhz2: float = _coefficient(0.0)
    ppz1: float = _coefficient(0.0)
    # [SCALING_COEFFICIENTS]
    lfzo: float = _coefficient(1.0)
    lcy: float = _coefficient(1.0)
    lmuy: float = _coefficient(1.0)
    ley: float = _coefficient(1.0)
    lky: float = _coefficient(1.0)
    lhy: float = _coefficient(1.0)
    lvy: float = _coefficient(1.0)
    ltr: float = _coefficient(1.0)
    lres: float = _coefficient(1.0)
    lsgal: float = _coefficient(1.0)
    # [STRUCTURAL] (MF 6.x relaxation length)
    lateral_stiffness: Optional[float] = field(default=None, metadata=_key(
        'LATERAL_STIFFNESS', section='STRUCTURAL'))
    pcfy1: float = _coefficient(0.0)
    pcfy2: float = _coefficient(0.0)
    pcfy3: float = _coefficient(0.0)

    def __post_init__(self):
        for item in fields(self):
            value = getattr(self, item.name)
            if value is None and item.default is None:
                continue
            if isinstance(value, bool) or not isinstance(value, Real):
                raise _FieldError(item.name, value, 'must be a number')
            if not math.isfinite(value):
                raise _FieldError(item.name, value, 'must be finite')
        for name in ('nominal_load', 'unloaded_radius', 'pcy1', 'pky2',
                     'pky4', 'qcz1', 'lfzo', 'lcy', 'lmuy',
                     'nominal_pressure', 'inflation_pressure', 'pty1',
                     'pty2', 'lateral_stiffness', 'vxlow'):
            value = getattr(self, name)
            if value is not None and value <= 0.0:
                raise _FieldError(name, value, 'must be positive')
        if self.fittyp not in SUPPORTED_FITTYP:
            raise _FieldError('fittyp', self.fittyp, 'must be one of '
                              f'{sorted(SUPPORTED_FITTYP)}')
        if (self.pty1 is None) != (self.pty2 is None):
            name = 'pty2' if self.pty2 is None else 'pty1'
            other = 'PTY1' if name == 'pty2' else 'PTY2'
            raise _FieldError(name, None, f'is needed with {other}')
        if self.nominal_pressure is None:
            for name in _PRESSURE_TERMS:
                if getattr(self, name) != 0.0:
                    raise _FieldError(name, getattr(self, name),
                                      'is a pressure term: it needs '
                                      'nominal_pressure (NOMPRES)')

    @property
    def version(self) -> str:
        """'MF 6.1', 'MF 6.2' or 'MF 5.2'."""
        return SUPPORTED_FITTYP[self.fittyp]

    @property
    def relaxation_source(self):
        """'PTY1/PTY2', 'LATERAL_STIFFNESS' or None (no relaxation length)."""
        if self.pty1 is not None:
            return 'PTY1/PTY2'
        if self.lateral_stiffness is not None:
            return 'LATERAL_STIFFNESS'
        return None


def _tir_key(item):
    return item.metadata.get('key') or item.name.upper()


def parameters_from_tir(tir: TirFile) -> MagicFormulaParameters:
    """Build the side-slip parameters of a read file (TirError: the key)."""
    values = {}
    for item in fields(MagicFormulaParameters):
        key = _tir_key(item)
        if key in tir:
            values[item.name] = (tir.fittyp if key == 'FITTYP'
                                 else tir.number(key))
        elif item.metadata.get('needed_by'):
            section = item.metadata.get('section') or (
                'ALIGNING_COEFFICIENTS' if key[0] == 'Q'
                else 'LATERAL_COEFFICIENTS')
            raise tir.error(key, f'missing in [{section}]: needed by '
                            f'{item.metadata["needed_by"]}')
    try:
        return MagicFormulaParameters(**values)
    except _FieldError as error:
        key = next(_tir_key(item) for item in fields(MagicFormulaParameters)
                   if item.name == error.field)
        what = (f'missing: {error.reason}' if error.value is None
                else f'= {error.value!r} {error.reason}')
        raise tir.error(key, what) from None
