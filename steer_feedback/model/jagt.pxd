# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the contact-patch step for the compiled build; jagt.py is
# the code, and runs as it is from source.
cimport cython
from libc cimport math

cpdef double decay_rate(double speed, double half_length)

@cython.locals(x=cython.double)
cpdef double _one_minus_exp_over(double rate, double dt)

@cython.locals(lam=cython.double, m=cython.double, w=cython.double,
               t_zero=cython.double, q=cython.double, m_eq=cython.double,
               y=cython.double, decay=cython.double)
cpdef double _advance(double moment, double steer_rate, double speed,
                      double dt, double half_length, double moment_limit,
                      double torsional_stiffness)

cdef class SteeringMomentModel:
    cdef public double _twist, _limit_scale, _moment_limit, _effective_limit
    cdef public double _torsional_stiffness, _half_length
    cdef public object _tire, _params, _patch

    @cython.locals(stiffness=cython.double, half_length=cython.double,
                   limit=cython.double, moment=cython.double,
                   h=cython.double, _=Py_ssize_t)
    cpdef step(self, steer_rate, speed, dt, substeps=*)
    cpdef set_limit_scale(self, scale)

    @cython.locals(limit=cython.double, stiffness=cython.double,
                   moment=cython.double)
    cpdef _slide_to_limit(self)
