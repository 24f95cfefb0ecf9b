"""Steering feedback torque from the tire's contact-patch friction moment."""

from steer_feedback import compiled as _compiled

_compiled.install()  # before any submodule: compiled or source (compiled.py)
