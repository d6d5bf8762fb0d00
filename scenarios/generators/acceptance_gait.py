#!/usr/bin/env python3
"""Writes the shipped gaits: published normal gait on a hip-motion bench over a treadmill.

    python3 scenarios/generators/acceptance_gait.py > scenarios/acceptance_gait.yaml
    python3 scenarios/generators/acceptance_gait.py --cycle-s 1.1 --name natural_gait > scenarios/natural_gait.yaml
    python3 scenarios/generators/acceptance_gait.py --cycle-s 1.2 --load-kg 10 --cycles 3 --report
    python3 scenarios/generators/acceptance_gait.py --name level_walk --title 'Level walking from heel strike' \
        --start-phase 0 --load-kg 15 --weight-on-at-heel-strike --stance-force-max-n 600 > scenarios/level_walk.yaml

The angles are published data, not drawn: thigh (hip flexion minus pelvis tilt), knee and ankle follow
the mean of 24 young adults walking on a treadmill at their comfortable speed (Fukuchi, Fukuchi and
Duarte 2018, PeerJ 6:e4640; fukuchi2018_t05.py says how the means were made) over the whole stride,
time-scaled to the cycle: 1.3 s (92 steps/min) for the acceptance gait, the fastest cadence at which
the shipped drives pass every check (figures below), and 1.1 s (109 steps/min, the able-bodied
subjects' cadence at their 1.24 m/s) for natural_gait.yaml, which shows what they cannot do yet.
Only the bench's hip translation is solved, so that the foot in stance moves with the belt:

  - stance from heel strike (0 %) to toe-off (TOE_OFF): the foot pivots on its heel sphere while it is
    toe-up (pitch = thigh - knee - ankle_pf > 0), then on its toe-ball sphere; the pivot rolls on the
    belt without slipping (its centre moves backward at the belt speed less its radius times the pitch
    rate, at the height of a sphere resting on the ground), and the hip is put where the published
    angles then place it (x_m, y_m);
  - the belt speed is the one that brings the hip back to where it was at heel strike by toe-off (a
    treadmill walker stays in place): it comes out of the data and the leg's geometry (1.30 m/s at
    1.1 s, against the subjects' 1.24 m/s);
  - swing: hip x joins toe-off to heel strike by a cubic Hermite segment matching the slopes; hip y
    goes by two of them through a level top at MID_SWING, the lowest that keeps SWING_CLEARANCE_M under
    the sole until CLEAR_UNTIL (this leg's shank plus sole is longer than the subjects', so the
    published swing at a fixed hip would drag the toe over the belt); the heel comes down at LAND_MPS;
  - in swing (weight fraction 0) the bench's axis spring sags under the leg's weight, m_leg g / k =
    4.42 kg x 9.81 / 2e4 N/m = 2.2 mm (plant-model.md defaults): y_m is raised by that much there;
  - the bench's load rests on the leg from 8 % to 40 % of the cycle and is lifted off by 55 %, before
    the toe leaves (the other leg takes the weight in a walker; here the bench's axis does);
  - ankle_ie is held at 0 in stance (an inversion move under load scrubs the sole sideways) and makes
    a 3 deg excursion in swing.
Every path is sampled every 2.5 % of the cycle as via-points of the scenario's periodic spline.
`--report` prints what the solution looks like (hip excursion, clearance, speeds) instead of YAML.

Measured (2026-12-18, lockstep, 10 cycles, emulated drives with the drive data's 19 A output current
limit at knee and ankle_pf, the model check with the hip robot's measured position): every cadence
completes with following errors < 0.03 deg and stance force peaks of 126-241 N; the verdict:

    stride s   knee duty  (stance / swing part)   knee residual RMS N m (limit 0.5)   verdict
    1.1        1.26       (0.75 / 1.04)           0.24                                FAIL (duty)
    1.2        1.06       (0.68 / 0.83)           0.18                                FAIL (duty)
    1.3        0.93       (0.60 / 0.73)           0.13                                PASS (shipped)
    1.4        0.83       (0.58 / 0.61)           0.13                                PASS
    1.6        0.70       (0.55 / 0.44)           0.15                                PASS

  - motor_duty_knee: the knee motor's RMS torque over the run against its nominal torque. The swing
    alone needs its full rating at 1.1 s (0.44 of it for the drive's own rotor, 0.167 kg m^2 at the
    joint): the DCX 35 L knee cannot walk continuously at an able-bodied cadence with this
    transmission, whose ratio the gearhead's input speed already caps (8000 rpm / 6.65 rad/s = 126).
  - torque_residual_rms_knee: what the model check leaves of a nominal leg (its own error). At 1.3 s,
    one cycle: nominal 0.13 N m, shank 10 % heavier 0.25, shank 30 % heavier 0.66 (FAIL), knee
    friction 0.2 N m s/rad 0.55 (FAIL), 1 N m s/rad 2.7 (FAIL); tracking passes in every one.
"""
import argparse
import sys
from math import degrees, radians

import fukuchi2018_t05 as published
from gait_paths import (SAMPLES, cubic_rest_text, eased, hermite, periodic_spline, rotated, via_points,
                        weight_via_points)
from leg_kinematics_2d import SPHERE_RADIUS_M, contact_sphere_centres

GROUND_Y_M = -0.946
TOE_OFF = 0.61          # cycle fraction where the toe leaves the belt (the data's toe-off: foot pitch ~ -50 deg)
# The scenario's t = 0 is in mid-swing: the daemon brings the leg up to its start pose, and down again
# after the last cycle, with the foot in the air, never pressed into the belt by joints that are not
# powered yet or any more.
START_PHASE = 0.80
# The weight-bearing fraction: 0 at heel strike (the axis still holds the hip), 1 from 8 % to 40 %, off
# again by 55 %; cycle fraction, value.
WEIGHT_POINTS = [(0.0, 0.0), (0.08, 1.0), (0.40, 1.0), (0.55, 0.0), (1.0, 0.0)]
LAND_MPS = 0.1          # heel's vertical speed at heel strike
MID_SWING = 0.82       # cycle fraction: the hip's highest point in swing (a walker's pelvis: the other leg's mid-stance)
SWING_CLEARANCE_M = 0.01  # the least height of the sole over the belt in swing, 5 % after toe-off to CLEAR_UNTIL
CLEAR_UNTIL = 0.92     # from here the heel comes down to land
AXIS_SAG_M = 4.42 * 9.81 / 2e4  # the axis spring under the leg in swing: m_leg g / k (plant-model.md defaults)
SAG_OUT, SAG_IN = 0.03, 0.07    # cycle fractions: blended out after heel strike, in again before the load comes off
UNLOAD_AT = WEIGHT_POINTS[3][0]
# level_walk's: the load on the leg at heel strike already (the gait-analysis convention's t = 0 with the
# body's weight on the landing leg), off by 55 % as above, on again over the last 3 % of the swing.
WEIGHT_POINTS_AT_HEEL_STRIKE = [(0.0, 1.0), (0.40, 1.0), (0.55, 0.0), (0.97, 0.0), (1.0, 1.0)]


def published_curve(values):
    """A periodic spline over the cycle fraction through the data's 0..99 % points (100 % = 0 %)."""
    return periodic_spline([i / 100 for i in range(100)], values[:100], 1.0)


THIGH_DEG = published_curve([h - p for h, p in zip(published.HIP_FLEXION_DEG, published.PELVIS_TILT_DEG)])
KNEE_DEG = published_curve(published.KNEE_FLEXION_DEG)
ANKLE_PF_DEG = published_curve([-d for d in published.ANKLE_DORSIFLEXION_DEG])  # the leg's + = plantarflexion


def axis_sag_m(phase):
    """How much higher y_m is than the hip is meant to be: the axis's sag in swing, none in stance."""
    if phase >= UNLOAD_AT:
        return AXIS_SAG_M
    stance = eased(phase / SAG_OUT) if phase < UNLOAD_AT - SAG_IN else eased((UNLOAD_AT - phase) / SAG_IN)
    return AXIS_SAG_M * (1 - stance)


def angles_rad(phase):
    return radians(THIGH_DEG(phase)), radians(KNEE_DEG(phase)), radians(ANKLE_PF_DEG(phase))


def pitch_deg(phase):
    thigh, knee, ankle_pf = angles_rad(phase)
    return degrees(thigh - knee - ankle_pf)


def clearance_m(phase, hip_x_m, hip_y_m):
    """The lower contact sphere's height over the belt (negative: in it)."""
    heel, toe = contact_sphere_centres(*angles_rad(phase), (hip_x_m, hip_y_m))
    return min(heel[1], toe[1]) - SPHERE_RADIUS_M - GROUND_Y_M


def pivot_relative_to_hip(phase):
    """(index, (x, y)): the pivot sphere (0 heel, 1 toe) and its centre with the hip at the origin."""
    spheres = contact_sphere_centres(*angles_rad(phase))
    index = 0 if pitch_deg(phase) >= 0 else 1
    return index, spheres[index]


def stance_hip(cycle_s, belt_mps):
    """Hip (x, y) at samples 0..toe-off, hip x = 0 at heel strike: the pivot sphere rolls on the belt
    without slipping (its centre moves at the belt's speed less r times the foot's pitch rate)."""
    lift = int(TOE_OFF * SAMPLES)
    dt = cycle_s / SAMPLES
    index, rel = pivot_relative_to_hip(0.0)
    pivot_x = rel[0]
    hips = []
    for i in range(lift + 1):
        phase = i / SAMPLES
        new_index, rel = pivot_relative_to_hip(phase)
        if i > 0:
            previous = (i - 1) / SAMPLES
            if new_index != index:  # the foot rolls onto the other sphere: where the leg had it a sample ago
                pivot_x = hips[-1][0] + contact_sphere_centres(*angles_rad(previous))[new_index][0]
                index = new_index
            pivot_x -= belt_mps * dt + SPHERE_RADIUS_M * radians(pitch_deg(phase) - pitch_deg(previous))
        hips.append((pivot_x - rel[0], GROUND_Y_M + SPHERE_RADIUS_M - rel[1]))
    return hips


def build(cycle_s):
    # hip x at toe-off is linear in the belt speed: find the speed that brings it back to 0
    a = stance_hip(cycle_s, 0.0)[-1][0]
    b = stance_hip(cycle_s, 1.0)[-1][0]
    belt_mps = a / (a - b)
    hips = stance_hip(cycle_s, belt_mps)
    lift = len(hips) - 1

    def slope(column, i):  # per cycle fraction
        return (hips[i][column] - hips[i - 1][column]) * SAMPLES

    def swing_x(phase):
        u = (phase - TOE_OFF) / (1 - TOE_OFF)
        return hermite(hips[lift][0], slope(0, lift), hips[0][0], slope(0, 1), u, 1 - TOE_OFF)

    def swing_y(phase, top_m):
        """Toe-off to the swing's top (MID_SWING, level) to heel strike, slopes matched; the heel lands at LAND_MPS."""
        if phase <= MID_SWING:
            u = (phase - TOE_OFF) / (MID_SWING - TOE_OFF)
            return hermite(hips[lift][1], slope(1, lift), top_m, 0.0, u, MID_SWING - TOE_OFF)
        u = (phase - MID_SWING) / (1 - MID_SWING)
        return (hermite(top_m, 0.0, hips[0][1], slope(1, 1), u, 1 - MID_SWING) +
                LAND_MPS * cycle_s * (1 - MID_SWING) * (1 - u) * u ** 6)

    def least_clearance_m(top_m):
        return min(clearance_m(phase, swing_x(phase), swing_y(phase, top_m))
                   for phase in [i / SAMPLES for i in range(lift + 10, int(CLEAR_UNTIL * SAMPLES))])

    lo, hi = -0.1, 0.1  # the swing's top: the lowest that keeps SWING_CLEARANCE_M over the belt
    for _ in range(40):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if least_clearance_m(mid) >= SWING_CLEARANCE_M else (mid, hi)
    top_m = hi

    samples = []  # (t_s, knee_deg, thigh_deg, ankle_pf_deg, hip_x_m, hip_y_m)
    for i in range(SAMPLES):
        phase = i / SAMPLES
        hip_x, hip_y = hips[i] if i <= lift else (swing_x(phase), swing_y(phase, top_m))
        samples.append((phase * cycle_s, KNEE_DEG(phase), THIGH_DEG(phase), ANKLE_PF_DEG(phase), hip_x,
                        hip_y + axis_sag_m(phase)))
    return samples, belt_mps


def report(samples, belt_mps, cycle_s):
    lift = int(TOE_OFF * SAMPLES)
    xs = [s[4] for s in samples]
    ys = [s[5] - axis_sag_m(i / SAMPLES) for i, s in enumerate(samples)]
    clearance = [(clearance_m(i / SAMPLES, xs[i], ys[i]), i / SAMPLES) for i in range(lift + 1, SAMPLES)]
    low = min(c for c in clearance if lift + 10 <= c[1] * SAMPLES < CLEAR_UNTIL * SAMPLES)
    first = min(c for c in clearance if c[1] * SAMPLES < lift + 10)
    landing = min(c for c in clearance if c[1] >= CLEAR_UNTIL)
    print(f"cycle {cycle_s:g} s, belt {belt_mps:.3f} m/s, toe-off at {TOE_OFF:g}")
    print(f"hip x: {min(xs) * 1e3:.1f} .. {max(xs) * 1e3:.1f} mm; hip y: {min(ys) * 1e3:.1f} .. {max(ys) * 1e3:.1f} mm")
    print(f"least swing clearance {low[0] * 1e3:.1f} mm at {low[1]:.3f} (5 % after toe-off to {CLEAR_UNTIL:g});"
          f" {first[0] * 1e3:.1f} mm just after toe-off, {landing[0] * 1e3:.1f} mm in the landing (at {landing[1]:.3f})")
    pitches = [pitch_deg(i / SAMPLES) for i in range(SAMPLES)]
    print(f"foot pitch at heel strike {pitches[0]:.1f} deg, at toe-off {pitches[lift]:.1f} deg")


# ankle_ie, deg: 0 in stance, a 3 deg excursion in swing.
IE_POINTS = [(0.0, 0.0), (TOE_OFF, 0.0), (0.78, 3.0), (0.95, 0.0), (1.0, 0.0)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cycle-s", type=float, default=1.3)
    parser.add_argument("--name", default="acceptance_gait", help="the scenario's name")
    parser.add_argument("--load-kg", type=float, default=5.0)
    parser.add_argument("--cycles", type=int, default=10)
    parser.add_argument("--start-phase", type=float, default=START_PHASE,
                        help="where in the gait (0 = heel strike) the scenario's cycle starts")
    parser.add_argument("--title", default="The acceptance gait", help="the file's first words")
    parser.add_argument("--weight-on-at-heel-strike", action="store_true",
                        help="the load on the leg from heel strike (WEIGHT_POINTS_AT_HEEL_STRIKE), not from 8 %%")
    parser.add_argument("--stance-force-max-n", type=float, default=None,
                        help="the acceptance's stance force limit (default: the bench's 400 N)")
    parser.add_argument("--report", action="store_true", help="print the solution's figures, not the scenario")
    args = parser.parse_args()
    T = args.cycle_s
    samples, belt_mps = build(T)
    if args.report:
        report(samples, belt_mps, T)
        return
    samples = rotated(samples, args.start_phase, T)
    ie_text = cubic_rest_text(IE_POINTS, args.start_phase, T)
    weights = WEIGHT_POINTS_AT_HEEL_STRIKE if args.weight_on_at_heel_strike else WEIGHT_POINTS
    title = args.title
    start = ("swing" if 0.61 <= args.start_phase % 1.0 < 1.0 else "stance")
    options = "" if args.name == "acceptance_gait" else f" --cycle-s {T:g} --name {args.name}"
    if args.title != "The acceptance gait":
        options += f" --title '{args.title}'"
    if args.start_phase != START_PHASE:
        options += f" --start-phase {args.start_phase:g}"
    if args.load_kg != 5.0:
        options += f" --load-kg {args.load_kg:g}"
    if args.weight_on_at_heel_strike:
        options += " --weight-on-at-heel-strike"
    if args.stance_force_max_n is not None:
        options += f" --stance-force-max-n {args.stance_force_max_n:g}"
    stance_force = ("" if args.stance_force_max_n is None else
                    f"  stance_force_max_N: {args.stance_force_max_n:g}  # {args.load_kg:g} kg and the leg, landing\n")
    sys.stdout.write(f"""# {title}: level treadmill walking on a hip-motion bench, {args.cycles} cycles of {T:g} s
# ({120 / T:.0f} steps/min), {args.load_kg:g} kg of the bench's load on the leg in stance, stance on heel and toe.
# Thigh, knee and ankle angles: published normal gait, the mean of 24 young adults on a treadmill at
# their comfortable speed: Fukuchi CA, Fukuchi RK, Duarte M (2018), "A public dataset of overground and
# treadmill walking kinematics and kinetics in healthy individuals", PeerJ 6:e4640,
# doi:10.7717/peerj.4640; data doi:10.6084/m9.figshare.5722711 (CC BY 4.0), files WBDS01-24walkT05ang.
# The hip's path is solved so that the foot moves with the belt in stance. The cycle starts in {start}
# ({args.start_phase:g} of the gait; heel strike at t = {((1 - args.start_phase) % 1.0) * T:.4g} s).
# GENERATED by scenarios/generators/acceptance_gait.py; edit the generator, not this file:
#   python3 scenarios/generators/acceptance_gait.py{options} > scenarios/{args.name}.yaml
# Run: ./legbench plant scenarios/{args.name}.yaml --plot out/{args.name}.png
name: {args.name}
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
  x_m:       {{mode: periodic_spline, points: {via_points(samples, 4, T)}}}
  y_m:       {{mode: periodic_spline, points: {via_points(samples, 5, T)}}}
  thigh_deg: {{mode: periodic_spline, points: {via_points(samples, 2, T)}}}
  weight_fraction: {{mode: cubic_rest, points: {weight_via_points(weights, args.start_phase, T)}}}
contact:
  ground_y_m: {GROUND_Y_M}
  treadmill_speed_mps: {belt_mps:.4f}
acceptance:                     # what `legbench run` judges the run by
  following_error_max_deg: {{knee: 0.5, ankle_pf: 0.5, ankle_ie: 0.25}}
  overruns_max: 0
  wakeup_latency_p999_max_us: 500
  telemetry_loss_max: 0
{stance_force}""")


if __name__ == "__main__":
    main()
