# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# C types for the compiled build; combined.py is the code.
cimport cython
from libc cimport math

@cython.locals(used=cython.double, scale=cython.double)
cpdef double combined_limit_scale(
    double lateral_force, double vertical_load, double friction_coefficient,
    double longitudinal_force=*, double floor=*)
