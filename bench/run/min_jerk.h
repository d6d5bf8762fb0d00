#pragma once
// The minimum-jerk blend s(u) = 10 u^3 - 15 u^4 + 6 u^5 from 0 to 1 over [0, 1], with its first two
// derivatives per unit u: rest to rest (s' = s'' = 0 at both ends), jerk bounded by 60 / T^3 over a
// blend of T seconds. Clamped outside [0, 1].

namespace legbench::bench {

struct BlendSample {
  double s = 0.0;
  double ds = 0.0;   // per unit u
  double dds = 0.0;  // per unit u^2
};

constexpr BlendSample min_jerk(double u) noexcept {
  if (!(u > 0.0)) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double u2 = u * u;
  return {u2 * u * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2), 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2)};
}

}  // namespace legbench::bench
