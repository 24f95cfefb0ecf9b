# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the at-speed stage for the compiled build; road_wheel.py
# is the code, and runs as it is from source.
cimport cython
from libc cimport math

from steer_feedback.model.combined cimport combined_limit_scale
from steer_feedback.model.magic_formula cimport low_speed_scale
from steer_feedback.model.magic_formula cimport SideSlipAtLoad
from steer_feedback.model.vehicle cimport VehicleModel

cdef class VehicleTire:
    cdef public double unloaded_radius, offset_scale, _vxlow
    cdef public object _tire, _load
    cdef public SideSlipAtLoad _evaluator

    @cython.locals(scale=cython.double)
    cpdef bint roll_at(self, double speed)
    cpdef tuple side_slip(self, double slip_angle, vertical_load)


@cython.locals(front=VehicleTire, rear=VehicleTire)
cpdef bint step_vehicle(VehicleModel vehicle, tuple tires, steer_angle,
                        speed, dt, substeps) except -1


cdef class RoadWheel:
    cdef public double _slip, _along, relaxation_length, _slip_limit
    cdef public double _a, _b, _load, _friction, _vxlow
    cdef public double slip_angle, lateral_force, aligning_moment
    cdef public double limit_scale
    cdef public bint _combined
    cdef public tuple _vehicle_tires
    cdef public object _motion  # any (u, v, r) sequence, as from source
    cdef public VehicleModel _vehicle
    cdef public object source, failed_steps
    cdef public SideSlipAtLoad _evaluator

    @cython.locals(cos_steer=cython.double, sin_steer=cython.double,
                   a=cython.double, longitudinal=cython.double,
                   lateral=cython.double, yaw_rate=cython.double,
                   leftward=cython.double, along=cython.double,
                   across=cython.double)
    cpdef advance(self, double dt, double steer_angle, double speed,
                  odometry, substeps)

    @cython.locals(slip_angle=cython.double, scale=cython.double,
                   force=cython.double, moment=cython.double,
                   mirror_force=cython.double, mirror_moment=cython.double,
                   evaluator=SideSlipAtLoad)
    cpdef _evaluate(self, double along)

    cpdef double moment(self, double contact_patch_moment,
                        double mechanical_trail)
