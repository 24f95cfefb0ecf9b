# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the offline replay's inner loop for the compiled build;
# drive.py is the code, and runs as it is from source.
cimport cython

from steer_feedback.feedback.inputs cimport InputState
from steer_feedback.feedback.loop cimport FeedbackLoop

@cython.locals(count=Py_ssize_t, k=Py_ssize_t, j=Py_ssize_t,
               rows=cython.double[:, ::1], tire_rows=cython.double[:, ::1],
               angle=InputState)
cpdef tuple drive(FeedbackLoop loop, tuple feed, list kinds, list values,
                  list times, list fed, list tick_times,
                  Py_ssize_t fed_at_end)

@cython.locals(j=Py_ssize_t, kind=long)
cdef Py_ssize_t _feed(FeedbackLoop loop, tuple feed, list kinds,
                      list values, list times, Py_ssize_t first,
                      Py_ssize_t until) except -1

@cython.locals(row=Py_ssize_t, index=Py_ssize_t, codes=dict,
               offset=Py_ssize_t, field=Py_ssize_t)
cdef int _record(double[:, ::1] table, double[:, ::1] tire_table,
                 Py_ssize_t k, tuple result, double angle) except -1
