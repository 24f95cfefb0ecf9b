# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the output stage for the compiled build; output.py is the
# code, and runs as it is from source.
cimport cython

@cython.locals(limit=cython.double, target=cython.double,
               saturated=cython.bint, step=cython.double,
               max_change=cython.double, change=cython.double,
               hard=cython.double)
cpdef tuple shape_output(double moment, double torque, double fade,
                         double goal, config, double dt)

@cython.locals(value=cython.double)
cpdef double effort(double torque, config)
