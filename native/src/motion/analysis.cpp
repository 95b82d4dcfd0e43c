#include "midimotion/motion/analysis.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "midimotion/core/limits.h"
#include "midimotion/core/peaks.h"

namespace midimotion::motion {

namespace {

[[noreturn]] void bad_argument(const std::string& field, const std::string& rule) {
  core::Location where;
  where.field = field;
  throw core::Error(core::ErrorKind::kInvalidArgument, rule, where);
}

// One hand of one take on its piece's grid: covered frames a..b.
struct Aligned {
  std::size_t piece = 0, take = 0;
  int hand = 0;  // 0 left, 1 right
  Eigen::Index a = 0, b = -1;
  core::Positions pos;        // rows = b - a + 1
  std::vector<double> dist;   // |pos - c_k|
  std::vector<double> peaks;  // piece frame positions (may be half frames)
  double arm_length = 0.0;
  Eigen::Index count() const { return b - a + 1; }
};

double vec_or(const std::vector<double>& v, std::size_t k, double dflt) {
  return v.empty() ? dflt : v[k];
}

void check_piece(const PieceTakes& p, std::size_t index) {
  const std::string f = "pieces[" + std::to_string(index) + "].";
  const std::size_t n = p.takes.size();
  auto same = [&](std::size_t size, const char* name) {
    if (size != 0 && size != n)
      bad_argument(f + name, "has " + std::to_string(size) + " entries for " + std::to_string(n) + " takes");
  };
  same(p.offset_s.size(), "offset_s");
  same(p.trim_start_s.size(), "trim_start_s");
  same(p.trim_end_s.size(), "trim_end_s");
  same(p.hands.size(), "hands");
  if (p.frames < 0) bad_argument(f + "frames", "must be >= 0");
  for (std::size_t k = 0; k < n; ++k) {
    p.takes[k].validate();
    const std::string t = "[" + std::to_string(k) + "]";
    if (!std::isfinite(vec_or(p.offset_s, k, 0.0))) bad_argument(f + "offset_s" + t, "must be finite");
    const double ts = vec_or(p.trim_start_s, k, 0.0), te = vec_or(p.trim_end_s, k, 0.0);
    if (!(ts >= 0.0) || !std::isfinite(ts)) bad_argument(f + "trim_start_s" + t, "must be finite and >= 0");
    if (!(te >= 0.0) || !std::isfinite(te)) bad_argument(f + "trim_end_s" + t, "must be finite and >= 0");
    const int h = p.hands.empty() ? 0 : p.hands[k];
    if (h < 0 || h > 2) bad_argument(f + "hands" + t, "must be 0 (both), 1 (left) or 2 (right)");
  }
}

// The covered piece frames of take k and its positions there (both hands).
void align(const PieceTakes& p, std::size_t k, double fps, Eigen::Index& a, Eigen::Index& b,
           core::Positions& left, core::Positions& right) {
  const core::Take& take = p.takes[k];
  const Eigen::Index n = take.frames();
  a = 0;
  b = -1;
  if (n < 2 || p.frames == 0) return;
  const double offset = vec_or(p.offset_s, k, 0.0);
  const double first = take.start_s, last = take.start_s + static_cast<double>(n - 1) / take.fps;
  const double lo = first + vec_or(p.trim_start_s, k, 0.0) - offset;  // music seconds
  const double hi = last - vec_or(p.trim_end_s, k, 0.0) - offset;
  if (!(hi >= lo)) return;
  a = core::saturating_round(std::ceil(lo * fps - 1e-9), 0, p.frames);
  b = core::saturating_round(std::floor(hi * fps + 1e-9), -1, p.frames - 1);
  if (b < a) return;
  const Eigen::Index m = b - a + 1;
  left.resize(m, 3);
  right.resize(m, 3);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double tau = static_cast<double>(a + i) / fps + offset;
    double u = (tau - take.start_s) * take.fps;
    u = std::clamp(u, 0.0, static_cast<double>(n - 1));
    Eigen::Index j = std::min<Eigen::Index>(static_cast<Eigen::Index>(u), n - 2);
    const double w = u - static_cast<double>(j);
    left.row(i) = (1.0 - w) * take.left.row(j) + w * take.left.row(j + 1);
    right.row(i) = (1.0 - w) * take.right.row(j) + w * take.right.row(j + 1);
  }
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  q = std::clamp(q, 0.0, 100.0);
  const double pos = q / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(lo);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double x0 = v[lo];
  if (frac == 0.0 || lo + 1 >= v.size()) return x0;
  const double x1 = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
  return x0 + frac * (x1 - x0);
}

namespace {

// Step 1: the checks named in analysis.h.
void check_inputs(const std::vector<PieceTakes>& pieces, const core::MotionParams& params, double fps) {
  params.validate();
  if (!(fps > 0.0) || !std::isfinite(fps)) bad_argument("fps", "must be a finite number > 0");
  for (std::size_t p = 0; p < pieces.size(); ++p) check_piece(pieces[p], p);
}

// Step 2: every take resampled once onto its piece's grid, one entry per
// hand it is used for; a take that covers no frame is left out (a warning).
std::vector<Aligned> align_takes(const std::vector<PieceTakes>& pieces, double fps, core::Warnings& warnings) {
  std::vector<Aligned> al;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const PieceTakes& pc = pieces[p];
    for (std::size_t k = 0; k < pc.takes.size(); ++k) {
      Eigen::Index a, b;
      core::Positions left, right;
      align(pc, k, fps, a, b, left, right);
      if (b < a) {
        core::Location where;
        where.path = pc.takes[k].source;
        where.field = "pieces[" + std::to_string(p) + "].takes[" + std::to_string(k) + "]";
        warnings.push_back({"the take covers no frame of its piece after trims and sync; it is not used", where});
        continue;
      }
      const int hands = pc.hands.empty() ? 0 : pc.hands[k];
      for (int h = 0; h < 2; ++h) {
        if ((h == 0 && hands == 2) || (h == 1 && hands == 1)) continue;
        Aligned x;
        x.piece = p;
        x.take = k;
        x.hand = h;
        x.a = a;
        x.b = b;
        x.pos = h == 0 ? left : right;
        x.arm_length = h == 0 ? pc.takes[k].left_arm_length : pc.takes[k].right_arm_length;
        al.push_back(std::move(x));
      }
    }
  }
  return al;
}

// Step 3: c_k, dist_k and the motion peaks of one hand of one take.
void find_motion_peaks(Aligned& x, const core::MotionParams& params) {
  const core::Vec3 c = x.pos.colwise().mean().transpose();
  const Eigen::Index m = x.count();
  x.dist.resize(static_cast<std::size_t>(m));
  double lo = 1e300, hi = -1e300;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double d = (x.pos.row(i).transpose() - c).norm();
    x.dist[static_cast<std::size_t>(i)] = d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const auto ex = core::find_extrema(x.dist.data(), m, params.peak_prominence * (hi - lo));
  for (const auto& e : ex.maxima) x.peaks.push_back(static_cast<double>(x.a) + e.position);
}

// Step 4: S, the mean interval between consecutive peaks (or the override).
int window_frames(const std::vector<Aligned>& al, const core::MotionParams& params, double fps,
                  core::Warnings& warnings) {
  double interval_sum = 0.0;
  long intervals = 0;
  for (const Aligned& x : al)
    for (std::size_t q = 1; q < x.peaks.size(); ++q) {
      interval_sum += x.peaks[q] - x.peaks[q - 1];
      ++intervals;
    }
  int s = params.window_frames;
  if (s == 0) {
    double mean = intervals > 0 ? interval_sum / static_cast<double>(intervals) : std::round(fps);
    if (intervals == 0)
      warnings.push_back({"no two consecutive motion peaks in any take: the window S falls back to one second", {}});
    s = 2 * static_cast<int>(core::saturating_round(mean / 2.0, 1, 1 << 20));
    s = std::max(2, s);
  }
  return s;
}

// Step 5: centre, arm length and v_max / a_max of hand h over all takes.
HandStats hand_stats(const std::vector<Aligned>& al, int h, const core::MotionParams& params, double fps,
                     core::Warnings& warnings) {
  HandStats st;
  std::vector<double> speed, accel;
  core::Vec3 sum = core::Vec3::Zero();
  double arm_sum = 0.0;
  int arm_count = 0;
  for (const Aligned& x : al) {
    if (x.hand != h) continue;
    sum += x.pos.colwise().sum().transpose();
    st.frames_used += static_cast<long>(x.count());
    st.peak_count += static_cast<long>(x.peaks.size());
    if (x.arm_length > 0.0) {
      arm_sum += x.arm_length;
      ++arm_count;
    }
    for (Eigen::Index i = 1; i + 1 < x.count(); ++i) {
      speed.push_back((x.pos.row(i + 1) - x.pos.row(i - 1)).norm() * fps * 0.5);
      accel.push_back((x.pos.row(i + 1) - 2.0 * x.pos.row(i) + x.pos.row(i - 1)).norm() * fps * fps);
    }
  }
  if (st.frames_used > 0) st.centre = sum / static_cast<double>(st.frames_used);
  st.arm_length = arm_count > 0 ? arm_sum / arm_count : 0.0;
  if (st.frames_used > 0 && arm_count == 0)
    warnings.push_back({std::string("no take gives the ") + (h == 0 ? "left" : "right") +
                            " arm length: it stays 0 (unknown)",
                        {}});
  st.v_max = percentile(std::move(speed), params.limit_percentile);
  st.a_max = percentile(std::move(accel), params.limit_percentile);
  return st;
}

// Step 5 (depth): the elevation of hand h's peaks out of the frontal plane.
void peak_depth(const std::vector<Aligned>& al, int h, HandStats& st) {
  std::vector<double> phi;
  for (const Aligned& x : al) {
    if (x.hand != h) continue;
    for (double p : x.peaks) {
      const auto i = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::llround(p)) - x.a, 0, x.count() - 1);
      const core::Vec3 o = x.pos.row(i).transpose() - st.centre;
      if (o.norm() > 1e-3) phi.push_back(std::atan2(o.z(), std::hypot(o.x(), o.y())));
    }
  }
  if (phi.size() < 2) return;
  const double n = static_cast<double>(phi.size());
  const double mean = std::accumulate(phi.begin(), phi.end(), 0.0) / n;
  double var = 0.0;
  for (double v : phi) var += (v - mean) * (v - mean);
  st.depth_mean_rad = mean;
  st.depth_sd_rad = std::sqrt(var / n);
}

// Prefix sums of one take's dist around its mean (for precision), indexed
// from its first covered frame: the mean and variance of any run of frames.
class DistSums {
 public:
  explicit DistSums(const std::vector<double>& dist) : s1_(dist.size() + 1, 0.0), s2_(s1_) {
    ref_ = std::accumulate(dist.begin(), dist.end(), 0.0) / static_cast<double>(dist.size());
    for (std::size_t i = 0; i < dist.size(); ++i) {
      const double d = dist[i] - ref_;
      s1_[i + 1] = s1_[i] + d;
      s2_[i + 1] = s2_[i] + d * d;
    }
  }
  // Mean and variance (divided by the count) of frames lo..hi (lo <= hi).
  void moments(std::size_t lo, std::size_t hi, double& m, double& v) const {
    const double cnt = static_cast<double>(hi + 1 - lo);
    const double mean = (s1_[hi + 1] - s1_[lo]) / cnt;
    m = mean + ref_;
    v = std::max(0.0, (s2_[hi + 1] - s2_[lo]) / cnt - mean * mean);
  }

 private:
  std::vector<double> s1_, s2_;
  double ref_ = 0.0;
};

// Step 6: m_k, v_k over V(t_i) (half = S / 2), indexed from the take's first covered frame.
void window_moments(const Aligned& x, const DistSums& sums, Eigen::Index half, std::vector<double>& mk,
                    std::vector<double>& vk) {
  const Eigen::Index m = x.count();
  mk.resize(static_cast<std::size_t>(m));
  vk.resize(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto lo = static_cast<std::size_t>(std::max<Eigen::Index>(0, i - half));
    const auto hi = static_cast<std::size_t>(std::min<Eigen::Index>(m - 1, i + half));
    sums.moments(lo, hi, mk[static_cast<std::size_t>(i)], vk[static_cast<std::size_t>(i)]);
  }
}

// Step 6 with hump_windows 1: the frames of each peak's oscillation get its
// moments (bounds in analysis.h); the others keep window_moments'.
void hump_moments(const Aligned& x, const DistSums& sums, Eigen::Index half, std::vector<double>& mk,
                  std::vector<double>& vk) {
  const std::size_t n = x.peaks.size();
  if (n == 0) return;
  const auto a = static_cast<double>(x.a);
  std::vector<double> bound(n + 1);  // frames from the first covered one
  for (std::size_t j = 1; j < n; ++j) bound[j] = 0.5 * (x.peaks[j - 1] + x.peaks[j]) - a;
  const double first = x.peaks.front() - a, last = x.peaks.back() - a;
  bound[0] = first - (n > 1 ? bound[1] - first : static_cast<double>(half));
  bound[n] = last + (n > 1 ? last - bound[n - 1] : static_cast<double>(half));
  const double top = static_cast<double>(x.count() - 1);
  for (std::size_t j = 0; j < n; ++j) {
    const double lo = std::max(0.0, std::ceil(bound[j] - 1e-9));
    const double hi = std::min(top, std::floor(bound[j + 1] + 1e-9));
    if (hi < lo) continue;
    double m = 0.0, v = 0.0;
    sums.moments(static_cast<std::size_t>(lo), static_cast<std::size_t>(hi), m, v);
    // The frames b_j <= i < b_{j+1} (the last hump's own bound included).
    const double end = j + 1 == n ? hi : std::min(hi, std::ceil(bound[j + 1] - 1e-9) - 1.0);
    for (auto i = static_cast<std::size_t>(lo); static_cast<double>(i) <= end; ++i) {
      mk[i] = m;
      vk[i] = v;
    }
  }
}

// Step 7a: peak_k, 1 on the covered frames within dt of a peak of the take
// (a take adds at most 1 per frame), indexed from its first covered frame.
std::vector<std::uint8_t> peak_hits(const Aligned& x, double dt, double fps) {
  std::vector<std::uint8_t> hit(static_cast<std::size_t>(x.count()), 0);
  for (double pk : x.peaks) {
    const double tp = pk / fps;
    const auto f0 = core::saturating_round(std::ceil((tp - dt) * fps - 1e-9), x.a, x.b + 1);
    const auto f1 = core::saturating_round(std::floor((tp + dt) * fps + 1e-9), x.a - 1, x.b);
    for (Eigen::Index i = f0; i <= f1; ++i) hit[static_cast<std::size_t>(i - x.a)] = 1;
  }
  return hit;
}

// Step 7b: the targets of one hand of a piece across its takes `mine`
// (their m_k and v_k in mk, vk): N_i, the means, then the sample sds.
void combine_takes(const std::vector<const Aligned*>& mine, const std::vector<std::vector<double>>& mk,
                   const std::vector<std::vector<double>>& vk, double dt, double fps, HandTargets& tg) {
  const auto n = static_cast<Eigen::Index>(tg.valid.size());
  for (std::size_t q = 0; q < mine.size(); ++q) {
    const Aligned& x = *mine[q];
    const std::vector<std::uint8_t> hit = peak_hits(x, dt, fps);
    for (Eigen::Index i = x.a; i <= x.b; ++i) {
      tg.peak(i) += hit[static_cast<std::size_t>(i - x.a)];
      tg.mu_m(i) += mk[q][static_cast<std::size_t>(i - x.a)];
      tg.mu_v(i) += vk[q][static_cast<std::size_t>(i - x.a)];
      tg.takes_covering[static_cast<std::size_t>(i)] += 1;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const int c = tg.takes_covering[static_cast<std::size_t>(i)];
    if (c == 0) continue;
    tg.valid[static_cast<std::size_t>(i)] = 1;
    tg.mu_m(i) /= c;
    tg.mu_v(i) /= c;
    tg.peak(i) /= c;
  }
  for (std::size_t q = 0; q < mine.size(); ++q) {
    const Aligned& x = *mine[q];
    for (Eigen::Index i = x.a; i <= x.b; ++i) {
      tg.sigma_m(i) += std::pow(mk[q][static_cast<std::size_t>(i - x.a)] - tg.mu_m(i), 2);
      tg.sigma_v(i) += std::pow(vk[q][static_cast<std::size_t>(i - x.a)] - tg.mu_v(i), 2);
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const int c = tg.takes_covering[static_cast<std::size_t>(i)];
    if (c >= 2) {
      tg.sigma_m(i) = std::sqrt(tg.sigma_m(i) / (c - 1));
      tg.sigma_v(i) = std::sqrt(tg.sigma_v(i) / (c - 1));
    } else {
      tg.sigma_m(i) = 0.0;
      tg.sigma_v(i) = 0.0;
    }
  }
}

// Steps 6 and 7: the targets of hand h on piece p (all 0 without takes).
HandTargets piece_hand_targets(const std::vector<Aligned>& al, std::size_t p, int h, const PieceTakes& piece,
                               const core::MotionParams& params, int s, double fps, core::Warnings& warnings) {
  const Eigen::Index n = piece.frames;
  HandTargets tg;
  tg.mu_m.setZero(n);
  tg.sigma_m.setZero(n);
  tg.mu_v.setZero(n);
  tg.sigma_v.setZero(n);
  tg.peak.setZero(n);
  tg.valid.assign(static_cast<std::size_t>(n), 0);
  tg.takes_covering.assign(static_cast<std::size_t>(n), 0);
  tg.peak_times_s.assign(piece.takes.size(), {});
  std::vector<const Aligned*> mine;
  for (const Aligned& x : al)
    if (x.piece == p && x.hand == h) mine.push_back(&x);
  if (mine.empty()) return tg;
  std::vector<std::vector<double>> mk(mine.size()), vk(mine.size());
  for (std::size_t q = 0; q < mine.size(); ++q) {
    const DistSums sums(mine[q]->dist);
    window_moments(*mine[q], sums, s / 2, mk[q], vk[q]);
    if (params.hump_windows == 1) hump_moments(*mine[q], sums, s / 2, mk[q], vk[q]);
    auto& times = tg.peak_times_s[mine[q]->take];
    for (double pk : mine[q]->peaks) times.push_back(pk / fps);
  }
  combine_takes(mine, mk, vk, params.peak_dt_s, fps, tg);
  if (mine.size() == 1) {
    core::Location where;
    where.field = "pieces[" + std::to_string(p) + "]";
    warnings.push_back({std::string("the piece has one usable take of the ") + (h == 0 ? "left" : "right") +
                            " hand: sigma_m and sigma_v are 0 (variation needs at least two takes)",
                        where});
  }
  return tg;
}

}  // namespace

Analysis analyse(const std::vector<PieceTakes>& pieces, const core::MotionParams& params, double fps) {
  check_inputs(pieces, params, fps);
  Analysis out;
  out.fps = fps;
  std::vector<Aligned> al = align_takes(pieces, fps, out.warnings);
  for (Aligned& x : al) find_motion_peaks(x, params);
  out.window_frames = window_frames(al, params, fps, out.warnings);
  out.left = hand_stats(al, 0, params, fps, out.warnings);
  out.right = hand_stats(al, 1, params, fps, out.warnings);
  peak_depth(al, 0, out.left);
  peak_depth(al, 1, out.right);
  out.pieces.resize(pieces.size());
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    out.pieces[p].left = piece_hand_targets(al, p, 0, pieces[p], params, out.window_frames, fps, out.warnings);
    out.pieces[p].right = piece_hand_targets(al, p, 1, pieces[p], params, out.window_frames, fps, out.warnings);
  }
  return out;
}

AlignedTake align_take(const PieceTakes& piece, std::size_t k, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) bad_argument("fps", "must be a finite number > 0");
  check_piece(piece, 0);
  if (k >= piece.takes.size())
    bad_argument("take", "is " + std::to_string(k) + "; the piece has " + std::to_string(piece.takes.size()) +
                             " takes");
  AlignedTake out;
  align(piece, k, fps, out.first, out.last, out.left, out.right);
  if (out.last < out.first) {
    out.left.resize(0, 3);
    out.right.resize(0, 3);
  }
  return out;
}

}  // namespace midimotion::motion
