# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the single-track model's step for the compiled build;
# vehicle.py is the code, and runs as it is from source.
cimport cython
from libc cimport math

cdef class VehicleModel:
    cdef public tuple _state, _inputs, _tires, _speed_values
    cdef public object _parameters, _speed_key, _previous, _outputs
    cdef public object _front_side_slip, _rear_side_slip
    cdef public bint _mirrored
    cdef public double _a, _b, _mass, _yaw_inertia, _front_load, _rear_load
    cdef public double _sigma_front, _stiffness_front, _damping_front
    cdef public double _sigma_rear, _stiffness_rear, _damping_rear
    cdef public double _slip_limit

    @cython.locals(front_angle=cython.double, rear_angle=cython.double,
                   front_load=cython.double, rear_load=cython.double)
    cpdef tuple _evaluate_tires(self, double front_slip, double rear_slip)

    @cython.locals(slope_f=cython.double, slope_r=cython.double,
                   change=cython.double)
    cpdef tuple _tire_slopes(self, double front_slip, double rear_slip)

    @cython.locals(b=cython.double, sigma_r=cython.double,
                   damp_f=cython.double, damp_r=cython.double,
                   ss=cython.double)
    cpdef tuple _speed_terms(self, double speed)

    @cython.locals(
        a=cython.double, b=cython.double, sigma_f=cython.double,
        sigma_r=cython.double, damp_f=cython.double, damp_r=cython.double,
        damp_r_ss=cython.double, drv=cython.double, drr=cython.double,
        ss=cython.double, hrv=cython.double, hrr=cython.double,
        hss=cython.double, hv=cython.double, hm=cython.double,
        hi=cython.double, lateral_speed=cython.double,
        yaw_rate=cython.double, front_slip=cython.double,
        rear_slip=cython.double, front_lateral=cython.double,
        along=cython.double, across=cython.double, front_rate=cython.double,
        rear_rate=cython.double, front_force=cython.double,
        rear_force=cython.double, side=cython.double, v0=cython.double,
        v1=cython.double, v2=cython.double, v3=cython.double,
        g=cython.double, ff=cython.double, hg=cython.double,
        hff=cython.double, slope_f=cython.double, slope_r=cython.double,
        dfv=cython.double, side_f=cython.double, j00=cython.double,
        j01=cython.double, j02=cython.double, j03=cython.double,
        j10=cython.double, j11=cython.double, j12=cython.double,
        j13=cython.double, norm=cython.double, w0=cython.double,
        w1=cython.double, w2=cython.double, w3=cython.double,
        inverse=cython.double, limit=cython.double, term=Py_ssize_t)
    cpdef tuple _advance(self, double cos_steer, double sin_steer,
                         double speed, double h)

    @cython.locals(h=cython.double, cos_steer=cython.double,
                   sin_steer=cython.double, _=Py_ssize_t,
                   lateral_speed=cython.double, yaw_rate=cython.double,
                   front_slip=cython.double, rear_slip=cython.double,
                   front_force=cython.double, front_moment=cython.double,
                   rear_force=cython.double)
    cpdef step(self, steer_angle, longitudinal_speed, dt, substeps=*,
               report=*)
