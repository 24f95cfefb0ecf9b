# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the source arbiter for the compiled build (admit runs
# once a message); sources.py is the code, and runs as it is from source.
cimport cython

cdef class _Quantity:
    cdef public object sources, setting, in_use
    cdef public dict heard, ignored


cdef class SourceArbiter:
    cdef public dict _quantities
    cdef public double _timeout

    @cython.locals(quantity=_Quantity, heard=dict)
    cpdef bint admit(self, name, source, now) except -1
    @cython.locals(quantity=_Quantity)
    cpdef in_use(self, name)
