#include "midimotion/generate/live.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"
#include "midimotion/core/math.h"
#include "midimotion/generate/model_generation.h"

namespace midimotion::generate {

// ---- LiveDance -------------------------------------------------------------

// The rig's arms and what each bone's continuity needs from the frame before.
struct LiveDance::Rig {
  RigAtRest rig;
  RigArms arms;
  std::array<ArmSolveOptions, 2> options;
  std::array<double, 2> elbow_side = {0.0, 0.0};  // of the last solved frame
  std::array<std::vector<double>, 6> values;      // roles 1..6: frames x width, row-major
  std::array<int, 6> width = {4, 4, 4, 4, 4, 4};
};

namespace {

const core::GenerateParams& validated(const core::GenerateParams& params) {
  params.validate();
  return params;
}

const learn::Model& live_model(const learn::Model& model) {
  if (model.learn.peak_rows != 0)
    core::throw_invalid_argument("model.learn.peak_rows",
                                 "this model predicts peaks at the onsets of a whole file; dance live with a "
                                 "model of the causal preset");
  return model;
}

}  // namespace

LiveDance::LiveDance(const learn::Model& model, const core::GenerateParams& params, int program, core::Meter meter,
                     const RigAtRest* rig)
    : model_(live_model(model)),
      params_(params_for_preset(validated(params), model.learn.preset)),
      music_(model.music, program, params_.fps, std::move(meter)) {
  RigPlacement placement;
  if (rig != nullptr) {
    rig_ = std::make_unique<Rig>();
    rig_->rig = *rig;
    rig_->arms = rig_arms(*rig);
    placement.arm_length = rig_->arms.arm_length;
    for (int side = 0; side < 2; ++side) rig_->options[side] = arm_solve_options(*rig, side, params_);
    for (int role = 1; role < kRigRoles; ++role)
      rig_->width[role - 1] = rig->bones[role].rotation_mode == "QUATERNION" ? 4 : 3;
  }
  for (int h = 0; h < 2; ++h) {
    const HandPlan plan = hand_plan(model_, h, placement);
    rest_[h] = plan.rest;
    if (!plan.moves) continue;
    LiveHandSetup setup;
    setup.hand = h;
    setup.limits = plan.limits;
    setup.retarget = plan.retarget;
    setup.params = params_;
    setup.peak_dt_s = model_.motion.peak_dt_s;
    hands_[h] = std::make_unique<LiveHand>(setup);
  }
}

LiveDance::~LiveDance() = default;
LiveDance::LiveDance(LiveDance&&) noexcept = default;
LiveDance& LiveDance::operator=(LiveDance&&) noexcept = default;

double LiveDance::time_s() const { return static_cast<double>(frames_ - 1) / params_.fps; }

// [D] late events: moved to just after the last computed frame and the
// previous event.
double LiveDance::event_time(double t_s, bool* late) {
  if (!std::isfinite(t_s)) core::throw_invalid_argument("t_s", "a note event's time must be finite");
  const double after_frame = frames_ > 0 ? std::nextafter(time_s(), std::numeric_limits<double>::infinity()) : 0.0;
  const double t = std::max({t_s, after_frame, last_event_s_});
  *late = t != t_s;
  return t;
}

bool LiveDance::note_on(double t_s, int pitch, int velocity) {
  if (pitch < 0 || pitch > 127) core::throw_invalid_argument("pitch", "must be 0..127");
  if (velocity < 1 || velocity > 127) core::throw_invalid_argument("velocity", "must be 1..127");
  bool late = false;
  const double t = event_time(t_s, &late);
  held_.push_back({t, pitch, velocity});
  last_event_s_ = t;
  late_ += late ? 1 : 0;
  return late;
}

bool LiveDance::note_off(double t_s, int pitch) {
  if (pitch < 0 || pitch > 127) core::throw_invalid_argument("pitch", "must be 0..127");
  bool late = false;
  const double t = event_time(t_s, &late);
  held_.push_back({t, pitch, 0});
  last_event_s_ = t;
  late_ += late ? 1 : 0;
  return late;
}

// The held events at or before t_s, to the music stream (before its frame at t_s).
void LiveDance::give_events_until(double t_s) {
  while (!held_.empty() && held_.front().t_s <= t_s) {
    const HeldEvent& e = held_.front();
    if (e.velocity > 0) {
      music_.note_on(e.t_s, e.pitch, e.velocity);
    } else {
      music_.note_off(e.t_s, e.pitch);
    }
    held_.pop_front();
  }
}

int LiveDance::feed(const std::vector<capture::MidiMessage>& messages) {
  int late = 0;
  for (const capture::MidiMessage& m : messages) {
    if (m.is_note_on()) {
      late += note_on(m.time_s, m.data1, m.data2) ? 1 : 0;
    } else if (m.is_note_off()) {
      late += note_off(m.time_s, m.data1) ? 1 : 0;
    }
  }
  return late;
}

Eigen::Index LiveDance::advance(double t_s) {
  if (std::isnan(t_s)) core::throw_invalid_argument("t_s", "must be a number");
  const double fps = params_.fps;
  if (t_s >= 0.0) {
    core::Location where;
    where.field = "t_s";
    const double last = std::floor(std::min(t_s * fps, static_cast<double>(core::kMaxFrames) + 1.0));
    core::check_frame_count(static_cast<std::int64_t>(last) + 1, core::ErrorKind::kInvalidArgument, where);
  }
  Eigen::Index computed = 0;
  while (static_cast<double>(frames_) / fps <= t_s) {
    compute_frame();
    ++computed;
  }
  return computed;
}

void LiveDance::compute_frame() {
  const double fps = params_.fps;
  const double t = static_cast<double>(frames_) / fps;
  core::RowMatrix spatial(1, music_.spatial_width()), temporal(1, music_.temporal_width());
  give_events_until(t);
  music_.next(spatial.data(), temporal.data());
  const int phrase = music_.phrase();
  for (int h = 0; h < 2; ++h) {
    core::Vec3 p = rest_[h];
    if (LiveHand* hand = hands_[h].get()) {
      const learn::Prediction y = model_.predict(h, spatial, temporal);
      hand->step({y.peak[0], y.mu_m[0], y.sigma_m[0], y.mu_v[0], y.sigma_v[0]}, phrase);
      p = hand->position(t);
    }
    positions_[h].insert(positions_[h].end(), p.data(), p.data() + 3);
  }
  if (rig_) solve_bones(frames_);
  ++frames_;
}

namespace {

// Row `row` of a solved bone as the next frame of `values` (width 4: the
// quaternion, sign-continuous with the last frame; 3: Euler angles of its
// rotation, continuous with the last frame's).
void append_rotation(const ArmSolution& s, int bone, Eigen::Index row, EulerOrder order, int width,
                     std::vector<double>& values) {
  Eigen::Quaterniond q(s.quaternion[bone](row, 0), s.quaternion[bone](row, 1), s.quaternion[bone](row, 2),
                       s.quaternion[bone](row, 3));
  const bool first = values.empty();
  if (width == 4) {
    if (!first) {
      const double* prev = values.data() + values.size() - 4;
      if (q.w() * prev[0] + q.x() * prev[1] + q.y() * prev[2] + q.z() * prev[3] < 0.0) q.coeffs() = -q.coeffs();
    }
    values.insert(values.end(), {q.w(), q.x(), q.y(), q.z()});
    return;
  }
  core::Vec3 prev;
  if (!first) prev = core::Vec3(values[values.size() - 3], values[values.size() - 2], values[values.size() - 1]);
  const core::Vec3 e = matrix_to_euler(q.toRotationMatrix(), order, first ? nullptr : &prev);
  values.insert(values.end(), {e[0], e[1], e[2]});
}

}  // namespace

// [D] frame i's bones from the targets [p(i-1), p(i), p(i+1)] ([p0, p1] at 0).
void LiveDance::solve_bones(Eigen::Index frame) {
  const double fps = params_.fps;
  const Eigen::Index first = frame > 0 ? frame - 1 : 0, rows = frame > 0 ? 3 : 2, row = frame - first;
  for (int side = 0; side < 2; ++side) {
    core::Positions body(rows, 3);
    for (Eigen::Index r = 0; r + 1 < rows; ++r)
      for (int k = 0; k < 3; ++k) body(r, k) = positions_[side][static_cast<std::size_t>(3 * (first + r) + k)];
    const core::Vec3 next =
        hands_[side] ? hands_[side]->position(static_cast<double>(frame + 1) / fps) : rest_[side];
    body.row(rows - 1) = next.transpose();
    ArmSolveOptions opt = rig_->options[side];
    opt.first_elbow_side = frame > 0 ? rig_->elbow_side[side] : 0.0;
    const core::Positions targets = body_to_armature(body, rig_->arms.body);
    const ArmSolution s =
        solve_arm(rig_->arms.arm[side], targets, held_parent_pose(rig_->arms, side, rows), opt);
    rig_->elbow_side[side] = s.elbow_side[row];
    for (int b = 0; b < 3; ++b) {
      const int k = arm_role(side, b) - 1;
      append_rotation(s, b, row, opt.euler[b], rig_->width[k], rig_->values[k]);
    }
  }
}

core::Vec3 LiveDance::position(int hand, Eigen::Index frame) const {
  if (hand != 0 && hand != 1) core::throw_invalid_argument("hand", "must be 0 (left) or 1 (right)");
  if (frame < 0 || frame >= frames_)
    core::throw_invalid_argument("frame", "frame " + std::to_string(frame) + " of " + std::to_string(frames_));
  const double* p = positions_[hand].data() + 3 * frame;
  return {p[0], p[1], p[2]};
}

std::vector<double> LiveDance::bone(int role, Eigen::Index frame) const {
  if (!rig_) core::throw_invalid_argument("rig", "this live dance has no rig");
  if (role < 1 || role >= kRigRoles) core::throw_invalid_argument("role", "must be 1..6, not " + std::to_string(role));
  if (frame < 0 || frame >= frames_)
    core::throw_invalid_argument("frame", "frame " + std::to_string(frame) + " of " + std::to_string(frames_));
  const int w = rig_->width[role - 1];
  const double* v = rig_->values[role - 1].data() + w * frame;
  return std::vector<double>(v, v + w);
}

const std::string& LiveDance::bone_mode(int role) const {
  if (!rig_) core::throw_invalid_argument("rig", "this live dance has no rig");
  if (role < 1 || role >= kRigRoles) core::throw_invalid_argument("role", "must be 1..6, not " + std::to_string(role));
  return rig_->rig.bones[role].rotation_mode;
}

LiveResult LiveDance::result() const {
  LiveResult out;
  out.fps = params_.fps;
  for (int h = 0; h < 2; ++h) {
    out.positions[h] = Eigen::Map<const core::Positions>(positions_[h].data(), frames_, 3);
    out.trained[h] = hands_[h] != nullptr;
    if (!hands_[h]) continue;
    out.peak_times_s[h] = hands_[h]->peak_times_s();
    out.control_times_s[h] = hands_[h]->control_times_s();
    out.control_points[h] = hands_[h]->control_points();
    out.reports[h] = hands_[h]->report();
  }
  out.late = late_;
  out.stray_offs = music_.stray_offs();
  out.rigged = rig_ != nullptr;
  if (rig_) {
    for (int k = 0; k < 6; ++k) {
      out.bones[k] = Eigen::Map<const core::RowMatrix>(rig_->values[k].data(), frames_, rig_->width[k]);
      out.modes[k] = rig_->rig.bones[k + 1].rotation_mode;
    }
  }
  return out;
}

// ---- causal_run ------------------------------------------------------------

LiveResult causal_run(const learn::Model& model, const core::NoteArrays& notes, const core::GenerateParams& params,
                      Eigen::Index frames, int program, const core::Meter* meter, const RigAtRest* rig) {
  LiveDance dance(model, params, program, meter ? *meter : notes.meter, rig);
  const double fps = dance.fps();
  const std::vector<music::NoteEvent> events = music::note_events(notes);
  const Eigen::Index n = generated_frames(notes, fps, frames);
  const double end_s = static_cast<double>(n - 1) / fps;  // the last frame's time
  for (const music::NoteEvent& e : events) {
    // The frames before the event, then the event (so it is never late).
    dance.advance(std::min(std::nextafter(e.time, -std::numeric_limits<double>::infinity()), end_s));
    if (e.type == 1) {
      dance.note_off(e.time, notes.pitch[e.note]);
    } else {
      dance.note_on(e.time, notes.pitch[e.note], notes.velocity[e.note]);
    }
  }
  dance.advance(end_s);
  return dance.result();
}

}  // namespace midimotion::generate
