"""The sagittal-plane kinematics of the leg (plant-model.md), for the scenario generators.

With the inversion angle at zero the leg moves in the world's X-Y plane, and the D-H chain reduces to a
few sines and cosines. Frame 0 at the knee: x0 = (sin phi, -cos phi), y0 = (-cos phi, -sin phi); the
ankle at l1 (cos t1 x0 + sin t1 y0); the foot's long axis z3 = sin(s) x0 - cos(s) y0 and its sole
normal x3 = cos(s) x0 + sin(s) y0, s = t1 + t2. The contact spheres' centres sit at [0.07, 0, -0.05]
(heel) and [0.07, 0, 0.20] (toe ball) in frame 3. tests/plant checks the C++ chain; this file was
checked against it point by point (forward_kinematics, hip at the origin).
"""
from math import cos, sin

THIGH_LENGTH_M = 0.42
L1_M = 0.45
SOLE_OFFSET_M = 0.07          # frame 3: sole distal of the ankle axis (+x3)
HEEL_Z3_M = -0.05
TOE_Z3_M = 0.20
SPHERE_RADIUS_M = 0.01


def contact_sphere_centres(thigh_rad, knee_rad, ankle_pf_rad, hip_xy_m=(0.0, 0.0)):
    """World (x, y) of the heel and toe sphere centres: ((heel_x, heel_y), (toe_x, toe_y))."""
    x0 = (sin(thigh_rad), -cos(thigh_rad))
    y0 = (-cos(thigh_rad), -sin(thigh_rad))

    def frame0(a, b):
        return (a * x0[0] + b * y0[0], a * x0[1] + b * y0[1])

    knee = (hip_xy_m[0] + THIGH_LENGTH_M * x0[0], hip_xy_m[1] + THIGH_LENGTH_M * x0[1])
    shank = frame0(L1_M * cos(knee_rad), L1_M * sin(knee_rad))
    ankle = (knee[0] + shank[0], knee[1] + shank[1])
    s = knee_rad + ankle_pf_rad
    x3 = frame0(cos(s), sin(s))
    z3 = frame0(sin(s), -cos(s))

    def on_sole(z):
        return (ankle[0] + SOLE_OFFSET_M * x3[0] + z * z3[0], ankle[1] + SOLE_OFFSET_M * x3[1] + z * z3[1])

    return on_sole(HEEL_Z3_M), on_sole(TOE_Z3_M)
