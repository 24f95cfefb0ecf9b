# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the input stage for the compiled build; inputs.py is the
# code, and runs as it is from source.
cimport cython
from libc cimport math

cdef class InputState:
    cdef public double limit, timeout, span, value, interval_sum
    cdef public object time, fresh_time, run_start
    cdef public object interval_count, accepted, rejected

    @cython.locals(limit=cython.double)
    cpdef accept(self, value, now)
    cpdef bint is_fresh(self, double now, double timeout)


cdef class OdometryState(InputState):
    cdef public double lateral_speed, yaw_rate, yaw_rate_limit


cdef class AngleRate:
    cdef public double rate
    cdef public object _anchor

    @cython.locals(elapsed=cython.double, raw=cython.double,
                   alpha=cython.double, rate=cython.double)
    cpdef update(self, double angle, double now, double time_constant,
                 double limit)


@cython.locals(timeout=cython.double, steer_rate=cython.double,
               speed_value=cython.double, rate_ok=cython.bint,
               speed_ok=cython.bint, state=InputState)
cpdef tuple sample_inputs(InputState rate, InputState angle,
                          InputState speed, double derived_rate, config,
                          double now)
