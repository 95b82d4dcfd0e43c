#include "midimotion/learn/peak_context.h"

#include <algorithm>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::learn {

core::RowMatrix peak_context_columns(const std::vector<double>& times_s, const core::Vector& p) {
  const auto n = static_cast<Eigen::Index>(times_s.size());
  if (p.size() != n)
    core::throw_invalid_argument("p", "must have one entry per time (" + std::to_string(n) + ")");
  core::RowMatrix c = core::RowMatrix::Zero(n, kPeakContextInputs);
  c.col(0) = p;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = times_s[static_cast<std::size_t>(i)];
    for (std::size_t w = 0; w < kContextWindows_s.size(); ++w) {
      const double width = kContextWindows_s[w];
      double before = 0.0, after = 0.0;
      for (Eigen::Index j = i - 1; j >= 0 && times_s[static_cast<std::size_t>(j)] >= t - width; --j)
        before = std::max(before, p(j));
      for (Eigen::Index j = i + 1; j < n && times_s[static_cast<std::size_t>(j)] <= t + width; ++j)
        after = std::max(after, p(j));
      c(i, static_cast<Eigen::Index>(1 + 2 * w)) = before;
      c(i, static_cast<Eigen::Index>(2 + 2 * w)) = after;
    }
  }
  return c;
}

}  // namespace midimotion::learn
