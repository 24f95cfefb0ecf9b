# Copyright 2026 The steer_feedback authors
# Licensed under the Apache License, Version 2.0; see LICENSE.

"""
A two-track steady state of the default car, written from the textbook.

Independent of steer_feedback's vehicle code: Gillespie's steady lateral
load transfer and the balance of forces and yaw moments with the tires'
aligning moments (Pacejka ch. 1), on any tire with ``side_slip(alpha,
F_z)`` for arrays.  For test/model/test_vehicle.py and the figures' tests.
"""

import math

import numpy as np

GRAVITY = 9.81  # m/s^2, as model.contact_patch's (Table I's loads)


def axle_forces(tire, alpha, static_load, transfer):
    """Return a tire and its mirror at static -+ transfer: (F_y, M_z)."""
    left = tire.side_slip(alpha, np.full_like(alpha, static_load - transfer))
    right = tire.side_slip(-alpha, np.full_like(alpha,
                                                static_load + transfer))
    return left[0] - right[0], left[1] - right[1]


def two_track_limit(tire, speed, transfer=True):
    """
    Return the largest steady a_y [m/s^2] of the default car on a tire.

    A two-track balance at each a_y: the loads by Gillespie's steady
    transfer with the roll centres at the ground, chi m a_y h / t front
    and (1 - chi) m a_y h / t rear; the axle forces from the balance of
    forces and yaw moments with the tires' aligning moments, F_f cos
    delta = (m a_y b - M_zf - M_zr) / L, F_r = (m a_y a + M_zf + M_zr) /
    L, iterated with the slips (the pre-peak inverse of each axle's
    force) and delta = L a_y / V^2 - alpha_f + alpha_r; a_y is feasible
    while neither axle needs more than its peak.  Bisection on a_y.
    """
    mass, a, b = 685.0, 1.0235, 1.4365
    length, lever = a + b, 0.50 / 1.42 if transfer else 0.0
    alpha = -np.linspace(0.0, 0.35, 3501)

    def feasible(lateral):
        front, front_moment = axle_forces(
            tire, alpha, mass * GRAVITY * b / length / 2,
            0.6 * mass * lateral * lever)
        rear, rear_moment = axle_forces(
            tire, alpha, mass * GRAVITY * a / length / 2,
            0.4 * mass * lateral * lever)
        top_f, top_r = np.argmax(front) + 1, np.argmax(rear) + 1
        moments = steer = 0.0
        for _ in range(30):
            need_f = (b * mass * lateral - moments) / length / math.cos(
                steer)
            need_r = (a * mass * lateral + moments) / length
            if need_f > front[top_f - 1] or need_r > rear[top_r - 1]:
                return False
            slip_f = np.interp(need_f, front[:top_f], alpha[:top_f])
            slip_r = np.interp(need_r, rear[:top_r], alpha[:top_r])
            moments = (np.interp(slip_f, alpha[::-1], front_moment[::-1])
                       + np.interp(slip_r, alpha[::-1], rear_moment[::-1]))
            steer = length * lateral / speed ** 2 - slip_f + slip_r
        return True
    low, high = 1.0, 15.0
    for _ in range(40):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if feasible(middle) else (low, middle)
    return low
