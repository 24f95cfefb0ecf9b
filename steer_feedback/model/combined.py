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
Combined friction: what the side force leaves of the contact-patch moment.

Pure model: no ROS import, SI units at every public boundary.

Sources
-------
[P] J. Prakash, M. Vignati, E. Sabbioni, "Exponential Decay of
    Contact-patch Friction Steering Moment with Rolling Speed"
    (docs/references.md): "Future work": with
    longitudinal and lateral shear in the patch, less friction is left for
    the torsion, so M_f,lim of eq 8 shrinks and the moment saturates
    earlier.
[G] S. Goyal, A. Ruina, J. Papadopoulos, "Planar sliding with dry
    friction, Part 1: limit surface and moment function", Wear 143 (1991):
    the force and moment a sliding patch can carry together lie on a
    convex "limit surface".
[H] R. D. Howe, M. R. Cutkosky, "Practical force-motion models for
    sliding manipulation", Int. J. Robotics Research 15 (6), 1996: the
    ellipsoid through the pure-force and pure-moment limits as the
    practical approximation of that surface.

What is modelled
----------------
The friction ellipse in force-moment space (eq C1 of
docs/slip_and_vehicle.md):
    M_lim(F) / M_f,lim = sqrt(1 - (|F| / (mu F_z))^2),  |F| = hypot(Fx, Fy)
with a floor, so that the limit never reaches 0 (the contact-patch step
divides by M_f,lim).  ``combined_limit_scale`` returns that scale for
``SteeringMomentModel.set_limit_scale``.

Known differences
-----------------
The exact limit curve of [P]'s patch (eqs 4-8: rectangle 2a x 2b, the
pressure of eq 4, isotropic Coulomb friction, the whole patch sliding about
a pivot on its x axis) lies inside the ellipse: the ellipse overstates the
remaining moment by at most 6.4 % of M_f,lim (at 82 % of the side force
limit) for Table I's patch.  The curve has the ellipse's shape at both ends
(quadratic loss at small force, a square-root approach to zero at the
force limit).

Validated (test/model/test_combined.py)
---------------------------------------
Limits (1 at no force, the floor at and beyond the friction limit),
monotonicity, symmetry, the longitudinal share; the exact limit curve of
Table I's patch by quadrature against the ellipse.
"""

import math

# Floor of the scale: 1 % of M_f,lim (0.69 N m for Table I) keeps the
# contact-patch step's division by the limit well away from zero.
DEFAULT_LIMIT_FLOOR = 0.01


def combined_limit_scale(lateral_force: float, vertical_load: float,
                         friction_coefficient: float,
                         longitudinal_force: float = 0.0,
                         floor: float = DEFAULT_LIMIT_FLOOR) -> float:
    """
    M_lim / M_f,lim in [floor, 1] with the given shear forces, eq C1.

    lateral_force, longitudinal_force: the tire's shear forces [N] (either
    sign); vertical_load: F_z > 0 [N]; friction_coefficient: mu > 0 [-],
    the coefficient whose mu F_z is the force limit (pass the side force's
    own peak over load, D_y / F_z, for a Magic Formula tire, so that the
    scale reaches the floor at that tire's peak); floor in (0, 1].
    Non-finite or out-of-range arguments raise ValueError.
    """
    if not (math.isfinite(lateral_force) and math.isfinite(longitudinal_force)
            and math.isfinite(vertical_load) and vertical_load > 0.0
            and math.isfinite(friction_coefficient)
            and friction_coefficient > 0.0 and 0.0 < floor <= 1.0):
        raise ValueError(
            'combined_limit_scale needs finite forces, vertical_load > 0, '
            'friction_coefficient > 0 and 0 < floor <= 1, got '
            f'lateral_force={lateral_force!r}, longitudinal_force='
            f'{longitudinal_force!r}, vertical_load={vertical_load!r}, '
            f'friction_coefficient={friction_coefficient!r}, '
            f'floor={floor!r}')
    # used share of the force limit; hypot does not overflow
    used = math.hypot(lateral_force, longitudinal_force) / (
        friction_coefficient * vertical_load)
    floor = float(floor)
    if used >= 1.0:
        return floor
    scale = math.sqrt((1.0 - used) * (1.0 + used))  # eq C1, no cancellation
    return scale if scale > floor else floor
