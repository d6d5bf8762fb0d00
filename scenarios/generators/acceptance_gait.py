#!/usr/bin/env python3
"""Writes scenarios/acceptance_gait.yaml: a treadmill gait whose stance is kinematically consistent.

    python3 scenarios/generators/acceptance_gait.py > scenarios/acceptance_gait.yaml
    python3 scenarios/generators/acceptance_gait.py --cycle-s 1.6 --load-kg 10 --cycles 3

Why generated: on a hip-motion bench over a treadmill the foot in stance is held by the belt. A gait
drawn from textbook angle curves moves the foot at a speed that is not the belt's, so the position
controlled joints fight the ground through friction (tens of N at the sole, a lever of ~0.9 m to the
knee), and the DCX 35 L drives (~22 N m at the knee when driving) saturate and trip their
following-error window. So the stance here is solved, not drawn:

  - the knee follows a smooth periodic spline through a few anchors (3 deg at heel strike, ~10 deg of
    stance flexion, 45 deg in swing);
  - foot pitch: 20 deg toe-up at heel strike, rolled flat over the first 10 % of the cycle (heel
    rocker), flat to 45 %;
  - the thigh angle at each instant of stance is solved so that the heel moves backward at exactly the
    belt speed (heel at +0.30 m at heel strike, -0.25 m at 45 %: that fixes the belt speed);
  - ankle_pf = thigh - knee - pitch, and the hip height y_m puts the sole on the ground;
  - the foot leaves the ground flat at 45 % (the weight comes off between 35 and 45 %); the swing
    joins the end of stance to its start by cubic Hermite segments that match slopes, with a bump in
    y_m for toe clearance and the ankle dorsiflexed by up to 8 deg;
  - the heel comes down at LAND_MPS (0.1 m/s, within the 0.1-0.3 m/s of a normal heel strike) with its
    horizontal speed already the belt's: the terminal-swing clearance term is smooth (finite slope) at
    heel strike. (It used to be 0.02 sin(pi u)^0.5 u^3, whose slope is infinite at u = 1: the hip path
    dropped 3.3 mm in the last 0.5 % of the cycle, the via-point spline smeared that into a kink, the
    heel hit at 0.36 m/s (1.8 s cycle; 0.6 m/s at 1.1 s), bounced off for 25 ms and saturated knee and
    ankle_pf at heel strike);
  - in swing (weight fraction 0) the bench's axis spring sags under the leg's weight, m_leg g / k =
    4.42 kg x 9.81 / 2e4 N/m = 2.2 mm (plant-model.md defaults): y_m is raised by that much there, so
    that the heel does not touch early and drag on the belt (blended out over the first 3 % of stance,
    back in over the last 7 %);
  - ankle_ie is held at 0 in stance (an inversion move under load scrubs the sole sideways) and makes
    a 3 deg excursion in swing.
Every path is then sampled every 2.5 % of the cycle as via-points of the scenario's periodic spline.

Checked (re-run both after a change): `legbench plant` on the result (all drives PASS), and
`legbench run` on it in lockstep (PASS; the largest following error 0.008 / 0.024 / 0.002 deg, one
contact per stance, heel strike at phase -0.003, the heel moves < 2 mm on the belt while loaded,
vertical force peak ~200 N at foot flat; the knee touches its current limit for a few ms there).

Natural cadence (1.0-1.2 s) does not fit the shipped drive data, whatever this generator does: with
the drives' rotor + gearhead inertia reflected through N = 120.6 (0.167 kg m^2 at knee and ankle_pf)
the free swing alone needs ~55 N m at the knee at 1.1 s (knee_deg below) and the heel rocker ~25-30
N m at ankle_pf, against ~22 N m (driving) / ~41 N m (braking) at the emulated drives' current limit
of 2 x 4.26 A. Measured with this generator, 10 cycles, shipped drive data: at 1.1 and 1.2 s the knee
trips on following error in mid-swing (2.5 / 2.2 deg at 76 % of the cycle, on its current limit);
`legbench plant` at 1.1 s: knee RMS motor torque 0.120 N m = nominal (FAIL) before any reflected
inertia or contact. With the emulator's current limit raised to 4 x 4.26 A (an experiment, not
shipped) 1.1 s completes but the knee's RMS current is 1.18 x nominal (1.04 at 1.2 s), 30-65 % of it
in the first 20 % of stance, where at these cadences the hip path's vertical acceleration right
after heel strike falls below -g and the foot bounces (stance force 356-437 N).
"""
import argparse
import sys
from math import cos, degrees, pi, radians, sin

from gait_paths import (SAMPLES, cubic_rest_text, eased, hermite, periodic_spline, rotated, via_points,
                        weight_via_points)
from leg_kinematics_2d import SPHERE_RADIUS_M, contact_sphere_centres

GROUND_Y_M = -0.946
HEEL_AT_STRIKE_X_M = 0.30
HEEL_AT_LIFT_X_M = -0.25
FOOT_FLAT_FROM = 0.10   # cycle fractions
LIFT_AT = 0.45
# The scenario's t = 0 is at 70 % of the gait, mid-swing: the daemon brings the leg up to its start pose,
# and down again after the last cycle, with the foot in the air (9 cm above the belt), never pressed
# into it by joints that are not powered yet or any more.
START_PHASE = 0.70
# The weight-bearing fraction: 0 at heel strike (the axis still holds the hip), 1 from 8 % to 35 %, off
# again at the lift (45 %); cycle fraction, value.
WEIGHT_POINTS = [(0.0, 0.0), (0.08, 1.0), (0.35, 1.0), (LIFT_AT, 0.0), (1.0, 0.0)]
LAND_MPS = 0.1          # heel's vertical speed at heel strike
CLEARANCE_M = 0.44      # u^3 (1 - u)^2 x this: ~7 mm of heel clearance at 90 % of the cycle, 0 at strike
AXIS_SAG_M = 4.42 * 9.81 / 2e4  # the axis spring under the leg in swing: m_leg g / k (plant-model.md defaults)
SAG_OUT, SAG_IN = 0.03, 0.07    # cycle fractions: blended out after heel strike, in again before the lift


KNEE_DEG = periodic_spline([0, 0.12, 0.45, 0.60, 0.72, 0.86], [3, 9, 5, 20, 45, 20], 1.0)


def foot_pitch_deg(phase):
    if phase <= FOOT_FLAT_FROM:  # heel rocker: 20 deg toe-up rolled flat, cosine-eased
        return 20 * (1 - (1 - cos(pi * phase / FOOT_FLAT_FROM)) / 2)
    return 0.0


def axis_sag_m(phase):
    """How much higher y_m is than the hip is meant to be: the axis's sag in swing, none in stance."""
    if phase >= LIFT_AT:
        return AXIS_SAG_M
    stance = eased(phase / SAG_OUT) if phase < LIFT_AT - SAG_IN else eased((LIFT_AT - phase) / SAG_IN)
    return AXIS_SAG_M * (1 - stance)


def solve_thigh_rad(phase, heel_x_m):
    """The thigh angle that puts the heel sphere at heel_x_m (the heel moves forward with the thigh)."""
    knee, pitch = radians(KNEE_DEG(phase)), radians(foot_pitch_deg(phase))
    lo, hi = radians(-30), radians(40)
    for _ in range(80):
        mid = (lo + hi) / 2
        heel, _ = contact_sphere_centres(mid, knee, mid - knee - pitch)
        if heel[0] > heel_x_m:
            hi = mid
        else:
            lo = mid
    return (lo + hi) / 2


def build(cycle_s):
    belt_mps = (HEEL_AT_STRIKE_X_M - HEEL_AT_LIFT_X_M) / (LIFT_AT * cycle_s)
    lift = int(LIFT_AT * SAMPLES)
    stance = []  # (thigh_deg, ankle_pf_deg, hip_y_m) at samples 0..lift
    for i in range(lift + 1):
        phase = i / SAMPLES
        thigh = solve_thigh_rad(phase, HEEL_AT_STRIKE_X_M - belt_mps * phase * cycle_s)
        knee = radians(KNEE_DEG(phase))
        ankle_pf = thigh - knee - radians(foot_pitch_deg(phase))
        heel, toe = contact_sphere_centres(thigh, knee, ankle_pf)
        sole_y = min(heel[1], toe[1]) - SPHERE_RADIUS_M
        stance.append((degrees(thigh), degrees(ankle_pf), GROUND_Y_M - sole_y))

    def slope(column, i):  # per cycle fraction
        return (stance[i][column] - stance[i - 1][column]) * SAMPLES

    def swing(column, phase, bump):
        u = (phase - LIFT_AT) / (1 - LIFT_AT)
        value = hermite(stance[lift][column], slope(column, lift), stance[0][column], slope(column, 1),
                        u, 1 - LIFT_AT) + bump * sin(pi * u) ** 2
        if column == 2:  # hip height: ~7 mm of heel clearance in terminal swing, landing at LAND_MPS
            value += CLEARANCE_M * u ** 3 * (1 - u) ** 2 + LAND_MPS * cycle_s * (1 - LIFT_AT) * (1 - u) * u ** 6
        return value

    samples = []  # (t_s, knee_deg, thigh_deg, ankle_pf_deg, hip_y_m)
    for i in range(SAMPLES):
        phase = i / SAMPLES
        if i <= lift:
            thigh, ankle_pf, hip_y = stance[i]
        else:
            thigh, ankle_pf, hip_y = swing(0, phase, 0.0), swing(1, phase, -8.0), swing(2, phase, 0.14)
        samples.append((phase * cycle_s, KNEE_DEG(phase), thigh, ankle_pf, hip_y + axis_sag_m(phase)))
    return samples, belt_mps


# ankle_ie, deg: 0 in stance, a 3 deg excursion in swing.
IE_POINTS = [(0.0, 0.0), (0.55, 0.0), (0.75, 3.0), (0.95, 0.0), (1.0, 0.0)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cycle-s", type=float, default=1.8)
    parser.add_argument("--load-kg", type=float, default=5.0)
    parser.add_argument("--cycles", type=int, default=5)
    parser.add_argument("--start-phase", type=float, default=START_PHASE,
                        help="where in the gait (0 = heel strike) the scenario's cycle starts")
    args = parser.parse_args()
    T = args.cycle_s
    samples, belt_mps = build(T)
    samples = rotated(samples, args.start_phase, T)
    ie_text = cubic_rest_text(IE_POINTS, args.start_phase, T)
    sys.stdout.write(f"""# The acceptance gait: a treadmill walk on a hip-motion bench, stance on heel and toe, {args.load_kg:g} kg of
# the bench's load on the leg in stance. The cycle starts mid-swing ({args.start_phase:g} of the gait; heel strike at
# t = {((1 - args.start_phase) % 1.0) * T:.4g} s). GENERATED by scenarios/generators/acceptance_gait.py (its header says
# how the stance is solved so that the foot moves with the belt); edit the generator, not this file:
#   python3 scenarios/generators/acceptance_gait.py > scenarios/acceptance_gait.yaml
# Run: ./legbench plant scenarios/acceptance_gait.yaml --plot out/acceptance_gait.png
name: acceptance_gait
cycle_s: {T:g}
cycles: {args.cycles}
sample_period_s: 0.001
trajectory:
  mode: periodic_spline
  joints:
    knee:     {via_points(samples, 1, T)}
    ankle_pf: {via_points(samples, 3, T)}
    ankle_ie: {{mode: cubic_rest, points: {ie_text}}}
hip:
  mode: loaded
  load_mass_kg: {args.load_kg:g}
  x_m:       [[0, 0], [{T:g}, 0]]
  y_m:       {{mode: periodic_spline, points: {via_points(samples, 4, T)}}}
  thigh_deg: {{mode: periodic_spline, points: {via_points(samples, 2, T)}}}
  weight_fraction: {{mode: cubic_rest, points: {weight_via_points(WEIGHT_POINTS, args.start_phase, T)}}}
contact:
  ground_y_m: {GROUND_Y_M}
  treadmill_speed_mps: {belt_mps:.4f}
acceptance:                     # what `legbench run` judges the run by
  following_error_max_deg: {{knee: 0.5, ankle_pf: 0.5, ankle_ie: 0.25}}   # emulated: 0.008 / 0.024 / 0.002
  overruns_max: 0
  wakeup_latency_p999_max_us: 500
  telemetry_loss_max: 0
""")


if __name__ == "__main__":
    main()
