// Causal generation (issue 15, live mode): a rig dances to the music as it
// is played. One code path for live and offline: LiveDance takes note
// events as they come and computes frame after frame from what has been
// heard; causal_run is a LiveDance fed a whole file.
//
// (Sources: src/generate/live_hand.cpp for LiveHand, live.cpp for the rest.)
//
// LiveHand is one hand's causal generator (generator.h's steps, each made
// from the frames so far). Per frame i, at music time t = i / fps, it takes
// the networks' outputs at that frame and the phrase index of the frame,
// and appends control points to one QuarticChain per body axis (quartic.h),
// which start at the motion centre at time 0 with start acceleration 0.
// Decisions [D]:
//  1. Candidates by integrate-and-fire on the predicted rate: q =
//     clamp(peak, 0, 1)^peak_power (no rescaling to the curve's total mass:
//     the future is unknown; peak_threshold is not used: it was chosen on
//     the whole-file peak trees, which live mode has not); an accumulator
//     A += q per frame; a candidate fires when A >= threshold, then
//     A -= threshold. threshold = w u with
//     w = target_peak_mass (one target peak's mass, generator.h)
//     and u ~ U(0.5, 1.5) from the hand's stream, drawn at the start (that
//     first threshold halved, as the offline median candidate) and after
//     each fire. The expected count follows the predicted mass (about
//     mass / w), the times differ per seed. Live mode always uses this
//     rule: the thesis's hump rule needs the whole hump.
//  2. Trimming: a candidate at t while a peak is pending (decided, not
//     reached: t < its time) is trimmed (counted).
//  3. Amplitudes at t from frame i's outputs as amplitude_sampling says
//     (draws, resampled, or means; generator.h step 3); dist = m + sqrt(v).
//  4. Axes (step 4): r primary axes drawn at the start; a new axis with a
//     new sigma_theta when the frame's phrase index differs from the held
//     axis's (hold_axis_per_phrase and a phrase index >= 0) or else when
//     the hand's way to the peak starts (at max(t, time of the last control
//     point)) in a new axis_hold_s interval: the peak's own time depends on
//     its direction, through T_seg (6). theta ~ N(theta_k, sigma_theta^2);
//     with swing 1 every second peak of the hand at theta + pi (generator.h
//     step 4).
//     Elevation as step 5 (its own stream).
//  5. Control points: the peak point centre + peak_offset(dist, theta, phi)
//     at t_p = max(t, time of the last control point) + T_seg, and the
//     minimum after it at t_p + T_seg, along the peak's direction at
//     distance max(0, m - sqrt(v)) from the centre (with swing 1 the
//     centre at the peak's depth, swing_minimum: the next peak lies on the
//     other end). When the hand is
//     holding (t > time of the last control point) a hold point (t, the
//     last point) is appended first.
//  6. T_seg = min_segment_duration(R, v_max, a_max, speed factor) (the
//     offline T_seg, generator.h step 2) of R = the larger of the rise
//     A = 2 sqrt(max(mu_v(t), 0)) and the distances the two new segments
//     cover (last point -> peak, peak -> minimum), so every segment keeps
//     |velocity| <= v_max / s and |acceleration| <= a_max / s^2 (each axis'
//     quartic stays under 16/9 |D_axis| / T and 12 |D_axis| / T^2, quartic.h,
//     so the 3-D speed under 16/9 |D| / T). At least one frame, 1 / fps,
//     so control times increase strictly. [D] trim_profile does not apply:
//     here T_seg is the segment's duration itself, not only a gap between
//     peaks, so the quartic's own factors keep the bound.
//  7. Causality: appending never changes the curve at or before
//     max(t, time of the last control point) (quartic.h), so after frame i
//     the values up to frame i + 1's time are final: frame i + 1's position
//     is known before its outputs are (LiveDance uses it for the wrist
//     roll's central difference).
//  8. Retarget (step 8) applied to the control points (the quartic is
//     affine-equivariant); distances and limits in the performer's metres.
//
// LiveDance: both hands, a music::CausalMusic, the model and optionally the
// rig (decisions):
//  - Per frame: CausalMusic::next gives the frame's network inputs;
//    learn::Model::predict runs on that one row per trained hand; each
//    LiveHand steps with CausalMusic::phrase(). A hand not trained, or
//    with v_max or a_max 0, rests at its (retargeted) centre, as
//    generate_motion does.
//  - The rig: rig_arms (rig_generation.h), the motion retargeted to its arm
//    lengths as RigGeneration does; frame i's bones come from solve_arm on
//    the armature-space targets [p(i-1), p(i), p(i+1)] ([p0, p1] at frame
//    0), taking its row of frame i, so the wrist roll is the offline central
//    difference, and the elbow side of frame i-1 is carried into the solve
//    (ArmSolveOptions::first_elbow_side), so its hysteresis is the offline
//    one. Per bone its rotation in its own mode: quaternions sign-continuous
//    with the previous frame; Euler angles matrix_to_euler of the rotation
//    against the previous frame's angles (the offline continuity).
//  - Note events in music seconds (the timeline's seconds, music time 0 at
//    timeline 0), non-decreasing. An event at or before the last computed
//    frame's time, or before the previous event, or before 0, is moved to
//    just after the frame (the next representable time), to the previous
//    event's time or to 0, whichever is latest, and counted as late. An
//    event ahead of the computed frames is held until the first frame at
//    or after its time is computed (the music stream takes it then), so
//    events given early and events given on time make the same dance.
//  - The history (positions, bone values, peaks, control points) is kept,
//    so a take can be keyed afterwards.
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "midimotion/capture/midi_input.h"
#include "midimotion/core/meter.h"
#include "midimotion/core/params.h"
#include "midimotion/core/types.h"
#include "midimotion/generate/generator.h"
#include "midimotion/generate/quartic.h"
#include "midimotion/generate/rig_generation.h"
#include "midimotion/learn/model.h"
#include "midimotion/music/causal_features.h"

namespace midimotion::generate {

// One frame's network outputs for one hand (learn::Prediction's units).
struct FramePrediction {
  double peak = 0.0;     // probability of a peak within +-peak_dt_s; used clamped to [0, 1]
  double mu_m = 0.0;     // m
  double sigma_m = 0.0;  // m; used floored at 0
  double mu_v = 0.0;     // m^2
  double sigma_v = 0.0;  // m^2; used floored at 0
};

// Everything one hand's causal generation needs. validate() throws
// InvalidArgument naming the field.
struct LiveHandSetup {
  int hand = 0;  // 0 left, 1 right: selects the random stream (hand_stream_seed)
  HandLimits limits;
  Retarget retarget;
  // params.fps is the frame rate of the outputs and of the predictions.
  // peak_sampling is not used ([D] 1); amplitude_sampling 1 = means, else
  // draws; peak_power <= 1 (0 unresolved) = 1; depth 1 = elevation, else flat;
  // swing 1 = alternate ends, else one side; trim_profile ([D] 6) and
  // peak_threshold ([D] 1) are not used (params_for_preset resolves them for
  // a model).
  core::GenerateParams params;
  double peak_dt_s = 0.1;  // dt of the peak(t) targets (MotionParams), s; > 0

  void validate() const;
};

class LiveHand {
 public:
  explicit LiveHand(const LiveHandSetup& setup);

  // Frame frames() (time frames() / fps): its outputs and the phrase index
  // of the frame (CausalMusic::phrase(); -1 = unknown). Throws
  // InvalidArgument naming the field for a non-finite output.
  void step(const FramePrediction& prediction, int phrase = -1);

  Eigen::Index frames() const { return frames_; }  // frames stepped
  double fps() const { return fps_; }
  // Body frame, retargeted, m and m/s. Final for t_s <= frames() / fps.
  core::Vec3 position(double t_s) const;
  core::Vec3 velocity(double t_s) const;

  const std::vector<double>& peak_times_s() const { return peak_times_; }  // increasing
  const std::vector<double>& control_times_s() const { return chain_[0].times(); }
  core::Positions control_points() const;  // body frame, retargeted
  const std::vector<double>& axes_rad() const { return axes_; }
  const QuarticChain& chain(int axis) const { return chain_[static_cast<std::size_t>(axis)]; }
  // Counts: candidates (fires), peaks, trimmed, clamps (all axes),
  // minima_first (a minimum off the centre), minima_centre (at the centre),
  // axis_changes, resampled, t_seg_min_s (the shortest T_seg used; 0 before
  // the first peak). humps and minima_second stay 0.
  GenerationReport report() const;

 private:
  void fire(double t, const FramePrediction& p, int phrase);
  void draw_threshold(bool first);
  void choose_axis(double t_peak, int phrase);
  void append_point(double t, const core::Vec3& offset);

  LiveHandSetup setup_;
  double fps_ = 60.0, speed_ = 1.0, per_peak_ = 1.0;
  core::Rng rng_, depth_rng_;
  std::vector<double> axes_;
  double accumulated_ = 0.0, threshold_ = 1.0;
  double pending_s_ = -1.0;  // time of the last peak decided
  long epoch_ = 0;
  bool has_axis_ = false;
  HeldAxis axis_;
  core::Vec3 last_offset_ = core::Vec3::Zero();  // last control point, performer's offset from the centre
  std::array<QuarticChain, 3> chain_;
  std::vector<double> peak_times_;
  GenerationReport report_;
  Eigen::Index frames_ = 0;
};

// What a LiveDance has computed so far (or causal_run): frames 0..n-1.
struct LiveResult {
  double fps = 60.0;
  std::array<core::Positions, 2> positions;  // per hand: n x 3, body frame, retargeted, m
  std::array<std::vector<double>, 2> peak_times_s;
  std::array<std::vector<double>, 2> control_times_s;
  std::array<core::Positions, 2> control_points;  // body frame, retargeted
  std::array<GenerationReport, 2> reports;
  std::array<bool, 2> trained = {false, false};  // false: the hand rests at its centre
  bool rigged = false;                            // bones below are filled
  // Roles 1..6 (rig_role_name(1 + k) for bones[k]): n x 4 (QUATERNION,
  // w x y z) or n x 3 (Euler, x y z by axis, radians), local rotations.
  std::array<core::RowMatrix, 6> bones;
  std::array<std::string, 6> modes;               // their rotation modes
  int late = 0;                                   // note events moved (see [D])
  int stray_offs = 0;                             // note-offs without a held note
};

class LiveDance {
 public:
  // The model (copied), params (the model's preset resolves its "as the
  // model" fields), the track's General MIDI program (0-based), its meter
  // (empty: none) and the rig (nullptr: none; copied). Throws core::Error
  // naming the field, also for a model trained at onset groups
  // (LearnParams::peak_rows 1: its peak(t) needs every onset of the piece in
  // advance).
  LiveDance(const learn::Model& model, const core::GenerateParams& params, int program = 0, core::Meter meter = {},
            const RigAtRest* rig = nullptr);
  ~LiveDance();
  LiveDance(LiveDance&&) noexcept;
  LiveDance& operator=(LiveDance&&) noexcept;

  // A note begins (pitch 0..127, velocity 1..127) or ends at music time t_s
  // (finite). Late events are moved ([D]); returns true when this one was.
  // Throws InvalidArgument naming the field.
  bool note_on(double t_s, int pitch, int velocity);
  bool note_off(double t_s, int pitch);
  // Note-ons and note-offs of `messages` (timeline seconds; a note-on of
  // velocity 0 is an off; other messages are ignored), in order. Returns the
  // late events among them.
  int feed(const std::vector<capture::MidiMessage>& messages);
  // Computes every frame with time <= t_s; returns how many. Throws
  // InvalidArgument (field "t_s") past the frame limit (core/limits.h).
  Eigen::Index advance(double t_s);

  Eigen::Index frames() const { return frames_; }  // computed so far
  double fps() const { return params_.fps; }
  double time_s() const;  // the last computed frame's time; -1 / fps before any
  bool rigged() const { return rig_ != nullptr; }
  bool trained(int hand) const { return hands_[static_cast<std::size_t>(hand)] != nullptr; }
  int late() const { return late_; }

  // Frame `frame` (< frames()): hand 0/1's position, body frame, retargeted, m.
  core::Vec3 position(int hand, Eigen::Index frame) const;
  // Frame `frame`'s rotation of role 1..6 in its mode (rigged only).
  std::vector<double> bone(int role, Eigen::Index frame) const;
  const std::string& bone_mode(int role) const;
  LiveResult result() const;

 private:
  struct Rig;  // the rig's arms and the bones' continuity (live.cpp)
  void compute_frame();
  void solve_bones(Eigen::Index frame);
  double event_time(double t_s, bool* late);
  void give_events_until(double t_s);

  struct HeldEvent {
    double t_s;
    int pitch;
    int velocity;  // 0: a note-off
  };

  learn::Model model_;
  core::GenerateParams params_;
  music::CausalMusic music_;
  std::array<std::unique_ptr<LiveHand>, 2> hands_;
  std::array<core::Vec3, 2> rest_ = {core::Vec3::Zero(), core::Vec3::Zero()};
  std::unique_ptr<Rig> rig_;
  std::array<std::vector<double>, 2> positions_;  // per hand: frames x 3, row-major
  std::deque<HeldEvent> held_;  // events not yet given to music_, in time order
  Eigen::Index frames_ = 0;
  double last_event_s_ = -1e300;
  int late_ = 0;
};

// The offline causal run: a LiveDance fed every note of `notes` in the
// order extract_causal_features feeds them (music::note_events), each event
// given before the first frame at or after its time, advanced over `frames`
// frames (-1: cover the notes; at most core::kMaxGeneratedFrames,
// generated_frames in model_generation.h); meter nullptr: the
// notes' own. Throws core::Error naming the field.
LiveResult causal_run(const learn::Model& model, const core::NoteArrays& notes,
                      const core::GenerateParams& params = {}, Eigen::Index frames = -1, int program = 0,
                      const core::Meter* meter = nullptr, const RigAtRest* rig = nullptr);

}  // namespace midimotion::generate
