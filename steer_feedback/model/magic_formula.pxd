# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the scalar path (SideSlipAtLoad.forces) for the compiled
# build; magic_formula.py is the code, and runs as it is from source.
cimport cython
from libc cimport math

cpdef double low_speed_scale(double speed, double vxlow)


cdef class SideSlipAtLoad:
    cdef public double vertical_load, vxlow, cornering_stiffness
    cdef public double peak_force, friction_coefficient
    cdef public object pressure
    cdef public double _shy, _svy, _cy, _dy, _by, _ey_up, _ey_down, _sht
    cdef public double _bt, _ct, _dt, _et, _et_slope, _btct, _kya_prime
    cdef public double _br, _dr
    cdef public tuple _terms

    @cython.locals(
        shy=cython.double, svy=cython.double, by=cython.double,
        dy=cython.double, cy=cython.double, ey_up=cython.double,
        ey_down=cython.double, sht=cython.double, et=cython.double,
        et_slope=cython.double, btct=cython.double, bt=cython.double,
        dt=cython.double, ct=cython.double, br=cython.double,
        kya_prime=cython.double, dr=cython.double, alpha_y=cython.double,
        x=cython.double, force=cython.double, alpha_t=cython.double,
        xt=cython.double, cos_alpha=cython.double, trail=cython.double,
        u=cython.double, residual=cython.double)
    cpdef tuple forces(self, double slip_angle, double offset_scale=*)
