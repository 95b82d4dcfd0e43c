// Generation of one hand's motion from predicted curves (SPEC 5 steps 1-8,
// thesis 4.2).
//
// The generator works on plain inputs -- the predicted curves on a frame
// grid, the performer's limits, the musical phrases -- so it is testable
// without a trained model; generate/model_generation.h adds the thin wrapper
// that runs a learn::Model on music features.
//
// Steps, per hand, with a core::Rng seeded from GenerateParams::seed and the
// hand index (so the two hands are independent streams of one seed):
//  1. Candidates: the predicted peak(t) is cut into humps at its valleys
//     (a valley must lie at least min_hump_prominence below both
//     neighbouring maxima, so flat noise does not split a hump [D]); each
//     hump is a candidate with probability equal to its height, at a time
//     drawn within the hump with density proportional to peak(t)
//     (peak_sampling 0, the thesis's rule). With peak_sampling 1 (rate)
//     [D, issue 10]: a target peak(t) is 1 within +-peak_dt_s of each of a
//     take's peaks, so one peak carries a mass of
//     w = target_peak_mass frames of peak(t) (2 peak_dt_s fps + 1 when
//     peak_dt_s fps is whole); a hump of mass M holds
//     e = M / w peaks on average, and gets floor(e) candidates plus one more
//     with probability e - floor(e), at the (j + 1/2) / k quantiles of its
//     mass (k candidates; one candidate sits at the hump's median). The
//     expected count then follows the predicted rate, and the times follow
//     where the mass is rather than a random draw across the hump. The
//     candidate's probability (for trimming) is min(1, e). Before that the
//     curve (clamped to [0, 1]) goes through the ramp of peak_threshold tau
//     when tau > 0, clamp((p - tau) / (2 core::kPeakRampHalfWidth) + 1/2, 0, 1)
//     [D, issue 10: on unseen music the peak trees' outputs at the
//     performer's peaks are well below 1; model_generation.h,
//     kFidelityPeakThreshold], then is raised to peak_power and rescaled to its
//     own total mass (then clamped to 1): the rate of the curve it is given
//     is kept (the ramp itself raises it where p > tau), and the peaks move
//     to where the prediction is confident (on unseen music the networks'
//     peak(t) has a broad floor that would otherwise spread them; power 2
//     won on the fidelity benchmark before the threshold, and with it power
//     1 does as well, 0.88 / 0.87).
//  2. Trimming: a pair of candidates is too close when they are less than
//     2 T_seg apart, T_seg = max(16/9 A / v_max, sqrt(12 A / a_max)) * s with
//     A = 2 sqrt(max mu_v at the two times) [D: SPEC's T_min bounds ONE
//     quartic segment of rise A; between two peaks there are two segments,
//     peak -> minimum -> peak, so the peaks need 2 T_min for the curve to stay
//     within v_max and a_max], and never less than one curve frame (1 / fps:
//     with mu_v <= 0 the segments need no time, and two humps that share
//     their valley frame can both draw it) [D]. Candidates are taken in
//     decreasing probability and kept when they are far enough from every
//     candidate kept before, so of two close candidates the more probable
//     survives. With trim_profile
//     1 (ease) [D, issue 10]: T_seg = max(pi/2 A / v_max, sqrt(pi^2/2 A /
//     a_max)) * s, the limits of a half-cosine ease, a smooth rest-to-rest
//     move as the performer's limits were measured on. The quartic of
//     steepest start asks 1.56 times the ease's duration where acceleration
//     binds (1.13 where speed does), so it dropped peaks that the
//     performer's own limits allow; the quartic chain carries its
//     acceleration across segments and seldom starts at its steepest. With
//     swing 1 a segment's rise is m + sqrt(v) (peak to centre), not A;
//     trimming keeps A, and the bound is measured instead: on the fidelity
//     benchmark, at the medium speed, the generated motion's 99th
//     percentiles of speed and acceleration were at most 0.94 and 1.00 of
//     the performer's limits on every piece (bench/fidelity --limits; 0.80
//     and 0.86 before the peak threshold, which keeps more peaks); at fast,
//     the default, at most 1.23 and 2.19 on some pieces, where the
//     performer's own takes of the same pieces reach 2.47 and 4.79.
//  3. At each kept peak: m ~ N(mu_m, sigma_m^2), m > 0 and v ~ N(mu_v,
//     sigma_v^2), v > 0 (resampled; after 64 tries the mean, floored at 0),
//     dist = m + sqrt(v). With amplitude_sampling 1 (means) [D, issue 10]:
//     m = mu_m and v = mu_v (floored at 0), no draws: on music the model
//     has not seen the predicted sigmas are mostly noise, and following the
//     predicted means won on the fidelity benchmark (reach and peaks).
//  4. r primary axes drawn once per hand uniformly in [-pi, pi); a new axis
//     (one of the r at random, with a new sigma_theta uniform in
//     (0, axis_sigma_max_deg]) whenever a peak enters a new musical phrase
//     (phrases known and hold_axis_per_phrase) or a new axis_hold_s interval;
//     theta(t_q) ~ N(theta_k, sigma_theta^2). With swing 1 [D, issue 10]
//     every second peak of the hand lies on the axis's other end,
//     theta(t_q) + pi: the hand swings through the centre from one end to
//     the other (in the frontal plane; with depth 1 both ends keep their
//     elevation, as the examples' peaks do, step 6). With every peak on one
//     side (the thesis's rule) the motion's own mean, from which the motion
//     analysis (SPEC 2) measures dist, lies near the local motion centre, so
//     the generated hand's dist had a maximum at each minimum point as well
//     as at each peak (1.45 times the peaks asked for, given the performer's
//     own peak times), and its oscillations measured from there were not the
//     predicted ones.
//  5. Peak point relative to the global motion centre, frontal plane:
//     x = dist sin(theta), y = dist cos(theta), z = 0 (body frame). With
//     GenerateParams::depth 1 [D, issue 12] the point leaves the plane by an
//     elevation phi ~ N(depth_mean_rad, depth_sd_rad^2) of the examples
//     (HandLimits), clamped to +-80 degrees: (dist sin(theta) cos(phi),
//     dist cos(theta) cos(phi), dist sin(phi)), the same distance from the
//     centre. phi is drawn from a stream of its own (the hand's seed mixed
//     with a constant), so every other choice is as without depth; a
//     minimum (step 6) lies along its peak's direction.
//  6. Minimum between peaks q and q+1 at the midpoint time: candidate r,
//     dist = m_q - sqrt(v_q) along theta_q, if it is below both peaks' dists;
//     else candidate r+1, dist = m_{q+1} - sqrt(v_{q+1}) along theta_{q+1}, if
//     below both; else the global motion centre. With swing 1 the minimum is
//     the global motion centre in the frontal plane, at the mean depth (z)
//     of the two peaks, which lie on opposite ends (with depth 0, the centre
//     itself): the hand swings through the centre and keeps its elevation,
//     so depth adds no oscillation of its own to dist (a return to z = 0
//     between two forward peaks made about one extra maximum per ten peaks).
//  7. Per-axis quartic interpolation through all control points (see
//     quartic.h). The hand rests at the motion centre before the first and
//     after the last peak; it leaves and returns over one lead segment,
//     T_seg of the rise m + sqrt(v) by the quartic's factors whatever
//     trim_profile says (at least lead_min_s) [D].
//  8. Retarget: body-frame positions p become
//     rig_shoulder + k (p - performer_shoulder), k = rig / performer arm
//     length (the shoulders default to the body origin, i.e. scaling about
//     the midpoint of the shoulders).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "midimotion/core/params.h"
#include "midimotion/core/rng.h"
#include "midimotion/core/types.h"

namespace midimotion::generate {

// What the model predicts for one hand, on a frame grid: sample i at time
// i / fps (music time, seconds). Units of the motion targets (SPEC 2):
// peak in [0, 1], mu_m and sigma_m in metres, mu_v and sigma_v in metres^2.
struct PredictedCurves {
  double fps = 60.0;  // > 0
  core::Vector peak, mu_m, sigma_m, mu_v, sigma_v;  // same length >= 1
  Eigen::Index size() const { return peak.size(); }
};

// The performer's hand, from the training examples (SPEC 2).
struct HandLimits {
  double v_max = 1.0;        // hand speed limit, m/s; > 0
  double a_max = 10.0;       // hand acceleration limit, m/s^2; > 0
  double arm_length = 0.6;   // performer's shoulder-to-wrist length, m; > 0
  core::Vec3 centre = core::Vec3::Zero();  // global motion centre, body frame, m
  double depth_mean_rad = 0.0;  // peaks' elevation out of the frontal plane (step 5), rad
  double depth_sd_rad = 0.0;    // its spread, rad; >= 0
};

// Placement on the target rig (SPEC 5 step 8).
struct Retarget {
  double rig_arm_length = 0.0;  // target shoulder-to-wrist length, m; 0 = the performer's
  core::Vec3 performer_shoulder = core::Vec3::Zero();  // body frame, m (0 = body origin)
  core::Vec3 rig_shoulder = core::Vec3::Zero();        // body frame of the rig, m
};

// Everything one hand's generation needs. validate() throws InvalidArgument
// naming the field.
struct HandGenerationJob {
  int hand = 0;  // 0 left, 1 right: selects the random stream
  PredictedCurves curves;
  HandLimits limits;
  Retarget retarget;
  // Musical phrases (start_s, end_s), sorted; empty = unknown.
  std::vector<std::pair<double, double>> phrases;
  core::GenerateParams params;
  Eigen::Index frames = -1;          // output frames at params.fps; -1 = cover the curves
  double min_hump_prominence = 0.02; // peak(t) units; [0, 1)
  double peak_dt_s = 0.1;            // dt of the peak(t) targets (MotionParams), s; > 0
  double lead_min_s = 0.5;           // shortest lead-in / lead-out, s; > 0

  void validate() const;
};

// Counts of one hand's generation (and the IK's, filled by the caller).
struct GenerationReport {
  int humps = 0;         // humps of the predicted peak(t)
  int candidates = 0;    // humps that became candidates (step 1)
  int peaks = 0;         // kept after trimming (step 2)
  int trimmed = 0;       // candidates - peaks
  int clamps = 0;        // quartic accelerations clamped, all axes (step 7)
  int minima_first = 0;  // minimum from peak q (rule 1)
  int minima_second = 0; // from peak q+1 (rule 2)
  int minima_centre = 0; // at the motion centre (rule 3, and every minimum with swing 1)
  int axis_changes = 0;  // new theta_k choices
  int resampled = 0;     // m or v draws rejected for being <= 0
  int unreachable = 0;   // IK targets clamped to the reachable shell (filled by the IK)
  double t_seg_min_s = 0.0;  // shortest segment duration allowed (at the median mu_v), s
};

struct HandMotion {
  core::Positions positions;   // frames x 3, body frame, retargeted, m
  core::Positions velocities;  // frames x 3, m/s (analytic derivative of the curve)
  std::vector<double> peak_times_s;      // kept peaks, increasing
  std::vector<double> peak_probability;  // their hump heights
  std::vector<double> control_times_s;   // all control points (rest, peaks, minima)
  core::Positions control_points;        // body frame, retargeted
  std::vector<double> axes_rad;          // the r primary axes theta_1..theta_r
  GenerationReport report;
  double fps = 60.0;
};

// The random stream of one hand: the same (seed, hand) gives the same motion.
std::uint64_t hand_stream_seed(std::uint64_t seed, int hand);

// The frames on each side of a peak's frame that a target peak(t) marks:
// floor(peak_dt_s fps + 1e-9), the frames within +-peak_dt_s of a peak on a
// frame, as the motion analysis marks them (motion/analysis.cpp,
// peak_hits; 6 at 0.1 s and 60 fps). predicted_curves (model_generation.h)
// holds each onset group's output over as many [D, issue 10].
Eigen::Index target_peak_half_width(double peak_dt_s, double fps);
// The mass (frames x height) of one target peak of height 1 in peak(t):
// 2 target_peak_half_width + 1 frames (13 at 0.1 s and 60 fps), at least 1.
double target_peak_mass(double peak_dt_s, double fps);

// The half-cosine ease's factors (trim_profile 1): peak |velocity| = pi/2
// |D| / T and peak |acceleration| = pi^2/2 |D| / T^2.
inline constexpr double kEaseSpeedFactor = 1.5707963267948966;
inline constexpr double kEaseAccelFactor = 4.934802200544679;

// Minimum duration of one segment of rise `amplitude` (m) within the limits,
// times the speed factor s (SPEC 5 step 2): profile 0 the quartic of
// steepest start (quartic.h's factors), 1 the half-cosine ease (step 2).
double min_segment_duration(double amplitude, double v_max, double a_max, double speed_factor, int profile = 0);

HandMotion generate_hand(const HandGenerationJob& job);

// ---- Steps shared with the causal generator (generate/live.h) ----------

// Throw InvalidArgument naming the field ("limits.v_max", "retarget", ...),
// as HandGenerationJob::validate does.
void validate_limits(const HandLimits& limits);
void validate_retarget(const Retarget& retarget);

// The random stream of one hand's depth draws (step 5): the hand's seed
// mixed with a constant, so the other choices are as without depth.
std::uint64_t depth_stream_seed(std::uint64_t seed, int hand);
// A peak's elevation out of the frontal plane (step 5), rad, +-80 degrees at most.
double peak_elevation(const HandLimits& limits, core::Rng& rng);
// A normal draw > 0 by resampling (step 3); after 64 rejections (each
// counted in *rejected) the mean, floored at 0.
double positive_normal(double mean, double sd, core::Rng& rng, int* rejected);

// The primary axis held for a phrase or an axis_hold_s interval (step 4).
struct HeldAxis {
  double theta = 0.0;  // theta_k, rad
  double sigma = 0.0;  // sigma_theta, rad, in (0, axis_sigma_max_deg]
};
// One of `axes_rad` at random and a new sigma_theta (two draws, in that order).
HeldAxis draw_held_axis(const std::vector<double>& axes_rad, double axis_sigma_max_deg, core::Rng& rng);
// The axis_hold_s interval that holds time t_s (step 4), floor(t_s / axis_hold_s).
long axis_interval(double t_s, double axis_hold_s);

// Step 4 with swing 1: the direction of the hand's peak number `peak_index`
// (0 the first), theta + pi for every second one; theta otherwise.
double swung(double theta, long peak_index, int swing);
// Step 6 with swing 1: the minimum between the peak offsets a and b, the
// centre in the frontal plane at their mean depth (z).
core::Vec3 swing_minimum(const core::Vec3& a, const core::Vec3& b);

// The offset from the motion centre at distance `dist` (m) in direction
// theta (from body y towards body x) and elevation phi (rad), body frame (step 5).
core::Vec3 peak_offset(double dist, double theta, double phi);
// Step 8 for one body-frame point: rig_shoulder + k (p - performer_shoulder).
core::Vec3 retarget_point(const Retarget& retarget, const HandLimits& limits, const core::Vec3& body);
// k of step 8: rig / performer arm length (1 when the rig's is 0).
double retarget_scale(const Retarget& retarget, const HandLimits& limits);

}  // namespace midimotion::generate
