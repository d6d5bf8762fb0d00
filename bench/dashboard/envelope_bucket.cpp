// EnvelopeBucket: see envelope_bucket.h.

#include <legbench/bench/dashboard/envelope_bucket.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace legbench::dashboard {

void EnvelopeBucket::add(double t_s, std::span<const double> values) {
  if (values.size() != series_) throw std::invalid_argument("EnvelopeBucket::add: wrong number of values");
  if (point_.samples == 0) {
    point_.t_first_s = t_s;
    point_.min.assign(values.begin(), values.end());
    point_.max.assign(values.begin(), values.end());
  } else {
    for (std::size_t i = 0; i < series_; ++i) {
      const double v = values[i];
      if (std::isnan(v)) continue;
      if (std::isnan(point_.min[i]) || v < point_.min[i]) point_.min[i] = v;
      if (std::isnan(point_.max[i]) || v > point_.max[i]) point_.max[i] = v;
    }
  }
  point_.last.assign(values.begin(), values.end());
  point_.t_last_s = t_s;
  ++point_.samples;
}

EnvelopePoint EnvelopeBucket::take() {
  EnvelopePoint out = std::move(point_);
  point_ = EnvelopePoint{};
  return out;
}

}  // namespace legbench::dashboard
