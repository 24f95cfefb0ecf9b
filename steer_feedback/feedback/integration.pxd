# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.
#
# The C types of the integration step for the compiled build;
# integration.py is the code, and runs as it is from source.  (math stays
# Python's here: substep_count's ceil is an int of any size.)
cimport cython

from steer_feedback.model.jagt cimport SteeringMomentModel

cpdef substep_count(double span, double integration_step)

cpdef tuple capped_substeps(double span, config)

@cython.locals(driven_end=cython.double, span=cython.double)
cpdef tuple integrate(SteeringMomentModel model, double start, double end, double steer_rate,
                      double speed, double rate_until, config)
