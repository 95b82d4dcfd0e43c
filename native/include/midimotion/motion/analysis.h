// Motion analysis (SPEC 2, thesis 3.2): from the takes danced to each piece,
// the per-frame training targets of the two networks (mu_m, sigma_m, mu_v,
// sigma_v, peak) and the performer's limits (v_max, a_max), arm length and
// global motion centre.
//
// Frame grid: frame i of a piece is at music time t_i = i / fps.
// Alignment: music_time = take_time - offset_s, take_time of take frame j
// being take.start_s + j / take.fps. Each take is linearly interpolated onto
// the piece grid once, from its own frames: a take recorded at another rate
// than fps is given as recorded (resampling it first would interpolate twice).
// A take covers piece frame i when take_time(t_i) lies inside
// [first frame + trim_start_s, last frame - trim_end_s] of the take; frames
// outside are not counted for that take. Every per-take quantity (its centre
// c_k, dist range, peaks, windows, speeds) uses only its covered frames.
//
// The steps, in analysis.cpp one function each: check the inputs; align
// (resample) each take onto its piece's grid; find each take's centre, dist
// and peaks; choose S; the hand statistics; per piece and hand the window
// moments m_k, v_k of each take, then the targets across takes.
//
// Decisions [D] taken here:
// - c_k is the mean hand position over the take's covered frames (the
//   trimmed-off seconds are where the dancer was not dancing yet/any more).
// - HandStats::centre is the mean of all covered hand positions of all takes
//   (each frame weighs the same); arm_length is the mean of the takes' known
//   (non-zero) arm lengths for that hand, 0 when none is known (a warning).
// - Motion peaks: core::find_extrema on dist_k with prominence at least
//   peak_prominence x (max - min of dist_k); a plateau gives its middle, so
//   a peak time may fall between frames.
// - S (window_frames): the mean interval between consecutive peaks of the
//   same take and hand, over all takes, both hands and all pieces, in frames,
//   rounded to the nearest even number, at least 2. Without any interval it
//   falls back to round(fps) made even (a warning). MotionParams::window_frames
//   > 0 overrides it.
// - V(t_i) = frames i - S/2 .. i + S/2 clipped to the take's covered frames;
//   m_k and v_k are the mean and the variance (divided by the count) of dist_k
//   there (prefix sums, O(frames)).
// - With MotionParams::hump_windows 1 [issue 10], V(t_i) is instead the
//   oscillation of the take's peak that frame i belongs to: with the take's
//   peaks p_0 < ... < p_{n-1} (frame positions), bounds b_j = (p_{j-1} +
//   p_j) / 2, b_0 = p_0 - (b_1 - p_0) and b_n = p_{n-1} + (p_{n-1} - b_{n-1})
//   (p_0 -+ S/2 for a take's only peak); frame i with b_j <= i < b_{j+1}
//   (i <= b_n for the last) gets the mean and variance over frames
//   ceil(b_j) .. floor(b_{j+1}), clipped to the covered frames; frames
//   outside every oscillation keep the window S. The generator reads m and
//   v at its peaks and puts its minima at the midpoints between them
//   (generate/generator.h steps 3 and 6), so these windows describe the
//   oscillation it builds; a fixed window mixes a peak with its neighbours
//   where peaks are closer than S and with rest where they are further
//   apart, so m + sqrt(v) at a peak depended on the local interval as well
//   as on the reach (on the fidelity benchmark, reach learned 0.89 -> 0.94
//   at the default speed, the pulse performer's 0.80 -> 0.88 at medium; on
//   real dance mocap m + sqrt(v) follows each peak's height with r >= 0.88
//   against 0.65 for the window S: python_tests/test_analysis.py).
// - Across takes: at each frame only the takes covering it count
//   (N_i of them): mu = mean, sigma^2 = sum (x - mu)^2 / (N_i - 1); sigma = 0
//   where N_i = 1.
//   The warning comes when a piece has only one usable take of a hand;
//   frames covered by one of several takes (different sync or trims) get
//   sigma 0 silently.
//   peak(t_i) = mean over the covering takes of peak_k(t_i), peak_k = 1 when a
//   peak of take k lies within [t_i - dt, t_i + dt]. valid[i] = 1 when
//   N_i >= 1; all targets are 0 where it is 0.
// - Depth of the peaks (beyond the thesis, issue 12): the elevation of each
//   motion peak out of the frontal plane, phi = atan2(z, hypot(x, y)) of the
//   hand's position at the peak (the nearest frame) minus the global centre
//   (z = forward), radians; depth_mean_rad and depth_sd_rad (population) over
//   every peak of all takes of the hand farther than 1 mm from the centre;
//   both 0 with fewer than two such peaks. The generator places its peaks
//   at elevations drawn from them (generate/generator.h step 5), so a
//   performer who reaches forward is not flattened onto the frontal plane.
// - v_max / a_max: the limit_percentile (99th) percentile, linear between
//   order statistics (as numpy's default), of |velocity| and |acceleration|
//   from central differences on the piece grid,
//   (h[i+1] - h[i-1]) fps / 2 and (h[i+1] - 2 h[i] + h[i-1]) fps^2, over
//   every covered frame whose two neighbours are covered too, of all takes.
#pragma once

#include <cstdint>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/params.h"
#include "midimotion/core/types.h"

namespace midimotion::motion {

enum class Hands : int { kBoth = 0, kLeft = 1, kRight = 2 };

// The takes danced to one piece. The per-take vectors have one entry per take
// (offset_s, trim_start_s, trim_end_s may also be empty: 0 each; hands empty:
// both).
struct PieceTakes {
  std::vector<core::Take> takes;
  std::vector<double> offset_s;      // music_time = take_time - offset_s
  std::vector<double> trim_start_s;  // seconds excluded at the take's start; >= 0
  std::vector<double> trim_end_s;    // seconds excluded at the take's end; >= 0
  std::vector<int> hands;            // a Hands value per take
  Eigen::Index frames = 0;           // the piece's frames at fps (music duration)
};

struct HandStats {
  double v_max = 0.0;       // m/s, limit_percentile of hand speed
  double a_max = 0.0;       // m/s^2, limit_percentile of hand acceleration
  double arm_length = 0.0;  // m, 0 = unknown
  core::Vec3 centre = core::Vec3::Zero();  // global motion centre, body frame, m
  long frames_used = 0;     // covered frames of all takes for this hand
  long peak_count = 0;      // motion peaks found in all takes
  double depth_mean_rad = 0.0;  // peaks' elevation out of the frontal plane: mean, rad (see above)
  double depth_sd_rad = 0.0;    // and standard deviation, rad; >= 0
};

struct HandTargets {
  core::Vector mu_m, sigma_m;  // m: mean and sd over takes of the window mean of dist
  core::Vector mu_v, sigma_v;  // m^2: mean and sd over takes of the window variance of dist
  core::Vector peak;           // [0, 1]: fraction of covering takes with a peak within dt
  std::vector<std::uint8_t> valid;  // 1 where at least one take covers the frame
  std::vector<int> takes_covering;  // N_i per frame
  // Per take (in the order given; empty for a take that does not use this
  // hand), its motion peak times in music seconds.
  std::vector<std::vector<double>> peak_times_s;
};

struct PieceTargets {
  HandTargets left, right;
};

struct Analysis {
  int window_frames = 0;  // S
  double fps = 60.0;
  HandStats left, right;
  std::vector<PieceTargets> pieces;
  core::Warnings warnings;
};

// Throws core::Error(kInvalidArgument) naming the field for bad params, fps,
// inconsistent per-take vectors or frames < 0, and kInvalidData for a take
// that fails Take::validate().
Analysis analyse(const std::vector<PieceTakes>& pieces, const core::MotionParams& params, double fps);

// Take k of a piece on the piece's grid as the analysis aligns it (step 2):
// the piece frames it covers after sync and trims, first..last (last <
// first when it covers none), and both hands' positions there, body frame,
// metres (rows = last - first + 1; linear between the take's frames). For
// scoring motion against the takes (midimotion.scoring).
struct AlignedTake {
  Eigen::Index first = 0, last = -1;
  core::Positions left, right;
};

// Throws as analyse for a bad piece or fps, and kInvalidArgument (field
// "take") for k out of range.
AlignedTake align_take(const PieceTakes& piece, std::size_t k, double fps);

// The q-th percentile (0..100) of values, linear between order statistics;
// 0 for no values.
double percentile(std::vector<double> values, double q);

}  // namespace midimotion::motion
