#include <legbench/plant/trajectory.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include <legbench/plant/number_text.h>

namespace legbench::plant {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

// Tolerance for "the first via-point is at 0" and "the last via-point is at cycle_s": the times are
// typically read from text, so they are exact; this only forgives rounding of computed times.
double end_time_tolerance(double cycle_s) { return 1e-9 * cycle_s; }

void validate(std::vector<ViaPoint>& points, TrajectoryMode mode, double cycle_s) {
  if (!std::isfinite(cycle_s) || cycle_s <= 0.0) {
    fail("cycle_s must be a positive number of seconds (got " + number_text(cycle_s) + ")");
  }
  if (points.size() < 2) {
    fail("a trajectory needs at least 2 via-points (got " + std::to_string(points.size()) + ")");
  }
  for (const ViaPoint& p : points) {
    if (!std::isfinite(p.t_s)) fail("via-point times must be finite (got " + number_text(p.t_s) + ")");
    if (!std::isfinite(p.value)) {
      fail("via-point values must be finite (got " + number_text(p.value) + " at t = " + number_text(p.t_s) + ")");
    }
  }
  const double tolerance = end_time_tolerance(cycle_s);
  if (std::abs(points.front().t_s) > tolerance) {
    fail("first via-point must be at t = 0 (got " + number_text(points.front().t_s) + ")");
  }
  if (std::abs(points.back().t_s - cycle_s) > tolerance) {
    fail("last via-point must be at t = cycle_s = " + number_text(cycle_s) + " (got " +
         number_text(points.back().t_s) + ")");
  }
  points.front().t_s = 0.0;
  points.back().t_s = cycle_s;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!(points[i].t_s > points[i - 1].t_s)) {
      fail("times must increase (" + number_text(points[i].t_s) + " after " + number_text(points[i - 1].t_s) + ")");
    }
  }
  if (mode == TrajectoryMode::periodic_spline && points.back().value != points.front().value) {
    fail("periodic_spline needs the last value equal to the first (" + number_text(points.front().value) + " vs " +
         number_text(points.back().value) + ")");
  }
}

// Second derivatives M_0..M_{n-1} (M_n = M_0) of the periodic cubic spline through the n + 1 points
// (t_n = cycle, y_n = y_0). Row i (cyclic indices, h_i = t_{i+1} - t_i):
//   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 [(y_{i+1} - y_i) / h_i - (y_i - y_{i-1}) / h_{i-1}]
// The matrix is symmetric and strictly diagonally dominant; solved by the Thomas algorithm with a
// Sherman-Morrison correction for the two corner entries (both h_{n-1}).
std::vector<double> periodic_second_derivatives(const std::vector<ViaPoint>& points) {
  const std::size_t n = points.size() - 1;  // segments = unknowns
  std::vector<double> h(n), rhs(n);
  for (std::size_t i = 0; i < n; ++i) h[i] = points[i + 1].t_s - points[i].t_s;
  auto slope = [&](std::size_t i) { return (points[i + 1].value - points[i].value) / h[i]; };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    rhs[i] = 6.0 * (slope(i) - slope(prev));
  }

  std::vector<double> m(n, 0.0);
  if (n == 1) return m;  // equal end values: the only periodic cubic is the constant
  if (n == 2) {
    // Both off-diagonal entries of each row hit the other unknown: [[2H, H], [H, 2H]], H = h0 + h1.
    const double big_h = h[0] + h[1];
    m[0] = (2.0 * rhs[0] - rhs[1]) / (3.0 * big_h);
    m[1] = (2.0 * rhs[1] - rhs[0]) / (3.0 * big_h);
    return m;
  }

  // Tridiagonal part: sub a_i = h_{i-1} (i >= 1), diag b_i = 2 (h_{i-1} + h_i), super c_i = h_i (i < n-1).
  // Corners A[0][n-1] = A[n-1][0] = h_{n-1}. A = T' + u v^T with u = (gamma, 0.., corner),
  // v = (1, 0.., corner / gamma), T' = T with b_0 -= gamma, b_{n-1} -= corner^2 / gamma.
  const double corner = h[n - 1];
  std::vector<double> diag(n);
  for (std::size_t i = 0; i < n; ++i) diag[i] = 2.0 * (h[(i + n - 1) % n] + h[i]);
  const double gamma = -diag[0];
  diag[0] -= gamma;
  diag[n - 1] -= corner * corner / gamma;

  // Thomas algorithm on T' for two right-hand sides at once: rhs -> x, u -> z.
  std::vector<double> u(n, 0.0), c_prime(n), x(rhs), z(n);
  u[0] = gamma;
  u[n - 1] = corner;
  z = u;
  double denom = diag[0];
  c_prime[0] = h[0] / denom;
  x[0] /= denom;
  z[0] /= denom;
  for (std::size_t i = 1; i < n; ++i) {
    const double sub = h[i - 1];
    denom = diag[i] - sub * c_prime[i - 1];
    c_prime[i] = (i + 1 < n) ? h[i] / denom : 0.0;
    x[i] = (x[i] - sub * x[i - 1]) / denom;
    z[i] = (z[i] - sub * z[i - 1]) / denom;
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    x[i] -= c_prime[i] * x[i + 1];
    z[i] -= c_prime[i] * z[i + 1];
  }
  const double v_last = corner / gamma;
  const double factor = (x[0] + v_last * x[n - 1]) / (1.0 + z[0] + v_last * z[n - 1]);
  for (std::size_t i = 0; i < n; ++i) m[i] = x[i] - factor * z[i];
  return m;
}

}  // namespace

ViaPointTrajectory::ViaPointTrajectory(std::vector<ViaPoint> points, TrajectoryMode mode, double cycle_s)
    : points_(std::move(points)), mode_(mode), cycle_s_(cycle_s) {
  validate(points_, mode_, cycle_s_);
  const std::size_t n = points_.size() - 1;
  segments_.reserve(n);
  if (mode_ == TrajectoryMode::cubic_rest) {
    // Equations 18-26: s0 = th0, s1 = 0, s2 = 3 (thf - th0) / T^2, s3 = -2 (thf - th0) / T^3.
    for (std::size_t i = 0; i < n; ++i) {
      const double duration = points_[i + 1].t_s - points_[i].t_s;
      const double delta = points_[i + 1].value - points_[i].value;
      segments_.push_back({points_[i].t_s, points_[i].value, 0.0, 3.0 * delta / (duration * duration),
                           -2.0 * delta / (duration * duration * duration)});
    }
  } else {
    const std::vector<double> m = periodic_second_derivatives(points_);
    for (std::size_t i = 0; i < n; ++i) {
      const double duration = points_[i + 1].t_s - points_[i].t_s;
      const double m0 = m[i];
      const double m1 = m[(i + 1) % n];
      const double slope = (points_[i + 1].value - points_[i].value) / duration;
      segments_.push_back({points_[i].t_s, points_[i].value, slope - duration * (2.0 * m0 + m1) / 6.0, 0.5 * m0,
                           (m1 - m0) / (6.0 * duration)});
    }
  }
}

TrajectorySample ViaPointTrajectory::sample(double t_s) const noexcept {
  // Map t to (0, c]; t <= 0 and NaN to 0. std::fmod is exact, so t = k c maps to c exactly.
  double t = t_s;
  if (!(t > 0.0)) {
    t = 0.0;
  } else if (t > cycle_s_) {
    t = std::fmod(t, cycle_s_);
    if (t == 0.0) t = cycle_s_;
    if (!(t >= 0.0)) t = 0.0;  // t_s = +inf
  }
  // Last segment whose start is <= t (segments_[0].t_start = 0 <= t).
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                                   [](double value, const Segment& segment) { return value < segment.t_start; });
  const Segment& seg = *(it == segments_.begin() ? it : it - 1);
  const double s = t - seg.t_start;
  TrajectorySample out;
  out.value = seg.c0 + s * (seg.c1 + s * (seg.c2 + s * seg.c3));
  out.rate = seg.c1 + s * (2.0 * seg.c2 + s * 3.0 * seg.c3);
  out.acceleration = 2.0 * seg.c2 + 6.0 * seg.c3 * s;
  return out;
}

}  // namespace legbench::plant
