# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# FeedbackLoop as an extension type for the compiled build, its per-tick
# helpers called in C; loop.py is the code, and runs as it is from source.
# The instance keeps a __dict__, so that a caller may still wrap its
# public methods on the instance (bench/rosprocs.py times loop.tick).
cimport cython

from steer_feedback.feedback.inputs cimport AngleRate, InputState
from steer_feedback.feedback.inputs cimport OdometryState
from steer_feedback.feedback.road_wheel cimport RoadWheel
from steer_feedback.feedback.sources cimport SourceArbiter
from steer_feedback.model.jagt cimport SteeringMomentModel

cdef class FeedbackLoop:
    cdef dict __dict__
    cdef public SteeringMomentModel model, right_model
    cdef public RoadWheel road_wheel
    cdef public object inputs, config, axle
    cdef public InputState _angle, _rate, _speed, _hand_angle, _hand_rate
    cdef public OdometryState _odometry, _twist
    cdef public AngleRate _hand_angle_rate, _angle_rate
    cdef public SourceArbiter _arbiter
    cdef public object _last_tick, _fade_out_from
    cdef public object last, ticks, clock_resets, capped_ticks
    cdef public double _steer_angle, _torque, _fade
    cdef public bint _enabled, _reset_requested
    # settings kept by _configure
    cdef public double _input_timeout, _rate_filter_time_constant
    cdef public double _max_rate, _max_angle, _mechanical_trail
    cdef public bint _derives_rate, _steering_system, _aligning
    cdef public bint _combined_friction
    cdef public object _slip_source

    cpdef on_angle(self, value, now)
    cpdef on_rate(self, value, now)
    cpdef on_speed(self, value, now)
    @cython.locals(rate=InputState, speed_state=InputState,
                   state=InputState, dt=cython.double)
    cpdef tick(self, now)
    cdef _take_angle(self, value, now)
    cdef _motion_state(self)
    cdef _hand_wheel_motion(self, now)
    cdef double _held_steer(self, double now, double last, double steer_rate,
                            double rate_until) except? -1.0
    cdef _measured_motion(self, motion, fresh)
    cdef bint _advance_stage(self, stage, now, last, dt, steer_rate, speed,
                             rate_until, motion) except -1
    cdef tuple _odometry_stale(self, motion, now)
    @cython.locals(wheel=RoadWheel, moment=cython.double,
                   road_wheel_moment=cython.double, goal=cython.double)
    cdef _at_speed(self, now, last, dt, steer_rate, speed, rate_until,
                   source, stale, steps, motion)
    cdef _axle(self, now, last, dt, steer_rate, speed, rate_until, source,
               stale, steps, motion, hand)
