"""Paths for the scenario generators: splines, blends, and the scenario's via-point text.

SAMPLES points per cycle; a scenario's paths are sampled every VIA_POINT_EVERY of them.
"""
from math import cos, pi

SAMPLES = 200           # solver resolution per cycle
VIA_POINT_EVERY = 5     # samples: every 2.5 % of the cycle


def periodic_spline(xs, ys, period):
    """The C2 periodic cubic spline through (xs, ys), as the scenario loader builds it."""
    n = len(xs)
    h = [((xs[(i + 1) % n] - xs[i]) % period) or period for i in range(n)]
    rows = []
    for i in range(n):
        row = [0.0] * (n + 1)
        im = (i - 1) % n
        row[im] += h[im]
        row[i] += 2 * (h[im] + h[i])
        row[(i + 1) % n] += h[i]
        row[n] = 6 * ((ys[(i + 1) % n] - ys[i]) / h[i] - (ys[i] - ys[im]) / h[im])
        rows.append(row)
    for c in range(n):  # Gauss-Jordan with partial pivoting (n is small)
        pivot = max(range(c, n), key=lambda r: abs(rows[r][c]))
        rows[c], rows[pivot] = rows[pivot], rows[c]
        for r in range(n):
            if r != c and rows[r][c] != 0:
                f = rows[r][c] / rows[c][c]
                rows[r] = [a - f * b for a, b in zip(rows[r], rows[c])]
    m = [rows[i][n] / rows[i][i] for i in range(n)]

    def value(x):
        x %= period
        i = min(int(x / period * n), n - 1) if _uniform(xs, period) else max(j for j in range(n) if xs[j] <= x)
        j = (i + 1) % n
        t, hi = x - xs[i], h[i]
        return (m[i] * (hi - t) ** 3 / (6 * hi) + m[j] * t ** 3 / (6 * hi) +
                (ys[i] / hi - m[i] * hi / 6) * (hi - t) + (ys[j] / hi - m[j] * hi / 6) * t)
    return value


def _uniform(xs, period):
    n = len(xs)
    return all(abs(x - i * period / n) < 1e-12 for i, x in enumerate(xs))


def hermite(p0, v0, p1, v1, u, length):
    return ((2 * u ** 3 - 3 * u ** 2 + 1) * p0 + (u ** 3 - 2 * u ** 2 + u) * length * v0 +
            (-2 * u ** 3 + 3 * u ** 2) * p1 + (u ** 3 - u ** 2) * length * v1)


def eased(x):
    x = min(max(x, 0.0), 1.0)
    return (1 - cos(pi * x)) / 2


def rotated(samples, start_phase, cycle_s):
    """The samples with the one at start_phase first, times from 0 again."""
    shift = round(start_phase * SAMPLES)
    order = samples[shift:] + samples[:shift]
    return [(i / SAMPLES * cycle_s,) + tuple(s[1:]) for i, s in enumerate(order)]


def via_points(samples, column, cycle_s):
    pairs = [(s[0], s[column]) for s in samples[::VIA_POINT_EVERY]] + [(cycle_s, samples[0][column])]
    return "[" + ", ".join("[%.4g, %.4g]" % pair for pair in pairs) + "]"


def weight_via_points(weight_points, start_phase, cycle_s):
    """weight_points (cycle fraction, fraction) moved to the rotated cycle; rest-to-rest cubics between
    them stay within [0, 1]."""
    def w(phase):
        phase %= 1.0
        for (a, wa), (b, wb) in zip(weight_points, weight_points[1:]):
            if a <= phase <= b:
                return wa + (wb - wa) * (phase - a) / (b - a)
        return weight_points[-1][1]
    corners = sorted({((p - start_phase) % 1.0) for p, _ in weight_points} | {0.0})
    pairs = [(c * cycle_s, w(c + start_phase)) for c in corners] + [(cycle_s, w(start_phase))]
    return "[" + ", ".join("[%.4g, %.4g]" % pair for pair in pairs) + "]"


def rest_to_rest_value(points, phase):
    """The value at phase of rest-to-rest cubics through points (cycle fraction, value), as cubic_rest
    draws them."""
    phase %= 1.0
    for (a, va), (b, vb) in zip(points, points[1:]):
        if a <= phase <= b:
            u = (phase - a) / (b - a)
            return va + (vb - va) * (3 * u * u - 2 * u * u * u)
    return 0.0


def cubic_rest_text(points, start_phase, cycle_s):
    """The scenario text of a cubic_rest path through points (cycle fraction, value; first and last at
    phase 0 and 1), its cycle starting at start_phase."""
    inner = sorted((((p - start_phase) % 1.0) * cycle_s, v) for p, v in points[1:-1])
    start = rest_to_rest_value(points, start_phase)
    return "[[0, %.4g], " % start + ", ".join("[%.4g, %.4g]" % pair for pair in inner) + \
           ", [%g, %.4g]]" % (cycle_s, start)
