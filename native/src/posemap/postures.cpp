#include "midimotion/posemap/postures.h"

#include <cmath>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::posemap {

namespace {

[[noreturn]] void bad_data(long frame, long bone, const std::string& what) {
  throw core::field_error(core::ErrorKind::kInvalidData,
                          "postures[frame " + std::to_string(frame) + ", bone " + std::to_string(bone) + "]", what);
}

double dot4(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

// Rotation angle between unit quaternions a and b, in [0, pi].
double rotation_angle(const double* a, const double* b) {
  const double s = dot4(a, b) < 0.0 ? -1.0 : 1.0;
  double minus = 0.0, plus = 0.0;
  for (int c = 0; c < 4; ++c) {
    const double m = a[c] - s * b[c], p = a[c] + s * b[c];
    minus += m * m;
    plus += p * p;
  }
  return 4.0 * std::atan2(std::sqrt(minus), std::sqrt(plus));
}

}  // namespace

void prepare_postures(core::RowMatrix& quats, const std::vector<long>& sequence_starts) {
  if (quats.cols() % 4 != 0 || quats.cols() == 0)
    core::throw_invalid_argument("postures",
                                 "expected 4 columns (w, x, y, z) per bone, got " + std::to_string(quats.cols()));
  const long n = static_cast<long>(quats.rows());
  for (std::size_t s = 0; s < sequence_starts.size(); ++s) {
    const long at = sequence_starts[s];
    if (at < 0 || at >= std::max(n, 1L) || (s == 0 && at != 0) || (s > 0 && at <= sequence_starts[s - 1]))
      core::throw_invalid_argument("sequence_starts", "must start at 0 and ascend within the frames");
  }
  const long bones = static_cast<long>(quats.cols() / 4);
  std::size_t next_seq = 0;
  for (long i = 0; i < n; ++i) {
    bool first = (i == 0);
    if (next_seq < sequence_starts.size() && sequence_starts[next_seq] == i) {
      first = true;
      ++next_seq;
    }
    for (long b = 0; b < bones; ++b) {
      double* q = quats.row(i).data() + 4 * b;
      const double len = std::sqrt(dot4(q, q));
      if (!std::isfinite(len)) bad_data(i, b, "the quaternion is not finite");
      if (!(len > 1e-12)) bad_data(i, b, "the quaternion is zero");
      double s = 1.0 / len;
      if (first ? q[0] < 0.0 : dot4(q, quats.row(i - 1).data() + 4 * b) < 0.0) s = -s;
      for (int c = 0; c < 4; ++c) q[c] *= s;
    }
  }
}

double posture_distance(const double* a, const double* b, int bones, const double* weights) {
  double d = 0.0;
  for (int j = 0; j < bones; ++j) {
    const double w = weights ? weights[j] : 1.0;
    if (w != 0.0) d += w * rotation_angle(a + 4 * j, b + 4 * j);
  }
  return d;
}

void blend_postures(const core::RowMatrix& quats, const std::vector<long>& rows,
                    const std::vector<double>& weights, double* out) {
  if (rows.empty() || rows.size() != weights.size())
    core::throw_invalid_argument("weights", "expected one weight per row, and at least one row");
  std::size_t heaviest = 0, nonzero = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
      core::throw_invalid_argument("weights", "must be finite and >= 0");
    if (rows[i] < 0 || rows[i] >= quats.rows()) core::throw_invalid_argument("rows", "row out of range");
    if (weights[i] > 0.0) ++nonzero;
    if (weights[i] > weights[heaviest]) heaviest = i;
  }
  if (nonzero == 0) core::throw_invalid_argument("weights", "all weights are 0");
  const long width = static_cast<long>(quats.cols());
  const double* ref = quats.row(rows[heaviest]).data();
  if (nonzero == 1) {
    std::copy(ref, ref + width, out);
    return;
  }
  std::fill(out, out + width, 0.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (weights[i] == 0.0) continue;
    const double* q = quats.row(rows[i]).data();
    for (long b = 0; b < width; b += 4) {
      const double w = dot4(q + b, ref + b) < 0.0 ? -weights[i] : weights[i];
      for (int c = 0; c < 4; ++c) out[b + c] += w * q[b + c];
    }
  }
  for (long b = 0; b < width; b += 4) {
    const double len = std::sqrt(dot4(out + b, out + b));
    // Antipodal halves cannot cancel after the flip into ref's hemisphere
    // (every term has a non-negative component along ref), so len > 0.
    for (int c = 0; c < 4; ++c) out[b + c] /= len;
  }
}

double posture_distance(const core::RowMatrix& a, const core::RowMatrix& b, const std::vector<double>& weights) {
  auto refuse = [](const char* field, const char* rule) {
    core::Location where;
    where.field = field;
    throw core::Error(core::ErrorKind::kInvalidArgument, rule, where);
  };
  if (a.size() != b.size() || a.size() % 4 != 0) refuse("postures", "expected two postures of the same bones");
  const int bones = static_cast<int>(a.size() / 4);
  if (!weights.empty() && static_cast<int>(weights.size()) != bones) refuse("weights", "expected one per bone");
  return posture_distance(a.data(), b.data(), bones, weights.empty() ? nullptr : weights.data());
}

}  // namespace midimotion::posemap
