// The MIDI recorder thread and takes as songs (see midi_recorder.h).
#include "midimotion/capture/midi_recorder.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>

#include "internal.h"

namespace midimotion::capture {

namespace {

using internal::invalid;

core::Warning warning(const std::string& field, const std::string& msg) {
  core::Warning w;
  w.message = msg;
  w.where.field = field;
  return w;
}

void push_event(io::ChannelEventArrays& a, double t, int ch, int key, int value) {
  a.time_s.push_back(t);
  a.channel.push_back(static_cast<std::uint8_t>(ch));
  a.key.push_back(static_cast<std::uint8_t>(key));
  a.value.push_back(static_cast<std::int16_t>(value));
}

// Channel messages other than notes go to their arrays of the track.
void add_other(io::Track& tr, const MidiMessage& m, double t) {
  const int ch = m.channel();
  switch (m.kind()) {
    case 0xA0: push_event(tr.poly_aftertouch, t, ch, m.data1, m.data2); break;
    case 0xB0:
      tr.controllers.time_s.push_back(t);
      tr.controllers.channel.push_back(static_cast<std::uint8_t>(ch));
      tr.controllers.controller.push_back(m.data1);
      tr.controllers.value.push_back(m.data2);
      break;
    case 0xC0:
      push_event(tr.program_changes, t, ch, m.data1, m.data1);
      if (std::find(tr.programs.begin(), tr.programs.end(), m.data1) == tr.programs.end())
        tr.programs.push_back(m.data1);
      break;
    case 0xD0: push_event(tr.channel_pressure, t, ch, 0, m.data1); break;
    case 0xE0: push_event(tr.pitch_bends, t, ch, 0, ((m.data2 << 7) | m.data1) - 8192); break;
    default: break;
  }
}

// A held note: when it started (take seconds) and how hard, or that it
// started before the take.
struct Held {
  double onset = 0.0;
  std::uint8_t velocity = 0;
  bool before = false;
};

struct Pairing {
  core::NoteArrays notes;
  std::size_t orphans = 0, before = 0, held = 0;
};

void sort_notes(core::NoteArrays& n) {
  std::vector<std::size_t> idx(n.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    if (n.onset_s[a] != n.onset_s[b]) return n.onset_s[a] < n.onset_s[b];
    if (n.pitch[a] != n.pitch[b]) return n.pitch[a] < n.pitch[b];
    return n.channel[a] < n.channel[b];
  });
  core::NoteArrays out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(n.onset_s[i], n.offset_s[i], n.pitch[i], n.velocity[i], n.channel[i]);
  n = std::move(out);
}

}  // namespace

void MidiTakeOptions::validate() const {
  if (!std::isfinite(begin_s)) throw invalid("begin_s", "must be finite");
  if (!(end_s >= begin_s)) throw invalid("end_s", "must be >= begin_s");
  if (!(bpm >= 1 && bpm <= 1000)) throw invalid("bpm", "must be 1..1000 beats per minute");
  if (ticks_per_quarter < 24 || ticks_per_quarter > 32767) throw invalid("ticks_per_quarter", "must be 24..32767");
  if (numerator < 1 || numerator > 255) throw invalid("numerator", "must be 1..255");
  if (denominator < 1 || denominator > 128 || (denominator & (denominator - 1)))
    throw invalid("denominator", "must be a power of two, 1..128");
}

namespace {

// Pairs the notes of messages sorted by time (take seconds = time_s - begin_s)
// and sends the other channel messages to the track's arrays.
Pairing pair_notes(const std::vector<MidiMessage>& msgs, const MidiTakeOptions& o, bool open_end, io::Track& tr,
                   double& duration) {
  Pairing p;
  double last = 0.0;
  std::map<int, std::deque<Held>> held;  // channel * 128 + pitch
  for (const MidiMessage& m : msgs) {
    if (!open_end && m.time_s > o.end_s) break;
    const double t = m.time_s - o.begin_s;
    const bool before = t < 0;
    const int key = m.channel() * 128 + m.data1;
    if (m.is_note_on()) {
      held[key].push_back({t, m.data2, before});
    } else if (m.is_note_off()) {
      auto& q = held[key];
      if (q.empty()) {
        p.orphans += before ? 0 : 1;
        continue;
      }
      const Held h = q.front();
      q.pop_front();
      if (before) continue;  // began and ended before the take
      if (h.before) ++p.before;
      else p.notes.push_back(h.onset, t, m.data1, h.velocity, m.channel());
    } else if (!before) {
      add_other(tr, m, t);
    }
    if (!before) last = std::max(last, t);
  }
  duration = open_end ? last : o.end_s - o.begin_s;
  for (auto& [key, q] : held)
    for (const Held& h : q) {
      if (h.before) {
        ++p.before;
        continue;
      }
      ++p.held;
      p.notes.push_back(h.onset, duration, key % 128, h.velocity, key / 128);
    }
  sort_notes(p.notes);
  return p;
}

// A type 1 song of one tempo and time signature at tick 0, and no track yet.
io::Song song_header(const MidiTakeOptions& o) {
  io::Song song;
  song.path = "<recorded>";
  song.format = 1;
  song.header_tracks = 1;
  song.division.ticks_per_quarter = o.ticks_per_quarter;
  io::TempoChange tempo;
  tempo.us_per_quarter = static_cast<std::int32_t>(std::llround(60e6 / o.bpm));
  song.tempo_map.push_back(tempo);
  io::TimeSignature sig;
  sig.numerator = o.numerator;
  sig.denominator = o.denominator;
  song.time_signatures.push_back(sig);
  return song;
}

void warn_pairing(const Pairing& p, core::Warnings& out) {
  if (p.held)
    out.push_back(warning("notes", std::to_string(p.held) + " note(s) still held when the take ended end there"));
  if (p.before)
    out.push_back(warning("notes", std::to_string(p.before) + " note(s) begun before the take (during the "
                                                              "count-in) are left out"));
  if (p.orphans)
    out.push_back(warning("notes", std::to_string(p.orphans) + " note-off(s) without a note-on are left out"));
}

}  // namespace

io::Song song_from_midi(const std::vector<MidiMessage>& timeline_messages, const MidiTakeOptions& o) {
  o.validate();
  for (std::size_t i = 0; i < timeline_messages.size(); ++i)
    if (!std::isfinite(timeline_messages[i].time_s))
      throw invalid("messages[" + std::to_string(i) + "].time_s", "must be a finite time in seconds");
  std::vector<MidiMessage> msgs = timeline_messages;
  std::stable_sort(msgs.begin(), msgs.end(), [](const MidiMessage& a, const MidiMessage& b) { return a.time_s < b.time_s; });
  const bool open_end = !std::isfinite(o.end_s) || o.end_s >= 1e299;
  io::Track tr;
  tr.name = o.name;
  double duration = 0.0;
  Pairing p = pair_notes(msgs, o, open_end, tr, duration);
  tr.notes = std::move(p.notes);
  for (std::uint8_t c : tr.notes.channel) tr.channels.push_back(c);
  for (std::uint8_t c : tr.controllers.channel) tr.channels.push_back(c);
  std::sort(tr.channels.begin(), tr.channels.end());
  tr.channels.erase(std::unique(tr.channels.begin(), tr.channels.end()), tr.channels.end());
  tr.end_s = duration;

  io::Song song = song_header(o);
  warn_pairing(p, song.warnings);
  song.duration_s = duration;
  song.tracks.push_back(std::move(tr));
  song.tracks[0].end_tick = song.tick_at(duration);
  song.tracks[0].notes.pedal = io::pedal_of(song, 0);
  return song;
}

// ------------------------------------------------------------- MidiRecorder

MidiRecorder::MidiRecorder(std::unique_ptr<Device> device, std::shared_ptr<Clock> clock, double read_timeout_s)
    : device_(std::move(device)), clock_(std::move(clock)), read_timeout_s_(read_timeout_s) {
  if (!device_) throw invalid("device", "no device");
  if (!clock_) throw invalid("clock", "no clock");
  if (!(read_timeout_s_ > 0 && read_timeout_s_ <= 1)) throw invalid("read_timeout_s", "must be in (0, 1] s");
  info_ = device_->info();
  if (info_.kind != "midi") throw invalid("device", "a '" + info_.kind + "' tracker is not a MIDI input");
  raw_.device_kind = "midi";
  raw_.device_name = info_.name;
  raw_.sensors = 1;
}

MidiRecorder::~MidiRecorder() { stop(); }

void MidiRecorder::start() {
  internal::ReaderThread{thread_, running_, stop_requested_, mutex_, state_, message_}.start(*device_,
                                                                                           [this] { run(); });
}

void MidiRecorder::stop() {
  stop_requested_ = true;
  if (thread_.joinable()) thread_.join();
  if (device_) device_->stop();
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_ == "running") state_ = "stopped";
}

void MidiRecorder::finish(const std::string& state, const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = state;
  message_ = why;
  if (state == "disconnected" || state == "failed") {
    warnings_.push_back(warning("device", info_.name + (state == "failed" ? " failed: " : " disconnected: ") + why +
                                              "; what was recorded until then is kept"));
    const std::string text = state + ": " + why;
    raw_.chunks.push_back({clock_->now(), io::RawChunk::kEvent, std::vector<std::uint8_t>(text.begin(), text.end())});
  }
}

void MidiRecorder::read_loop() {
  std::vector<io::RawChunk> chunks;
  while (!stop_requested_.load()) {
    chunks.clear();
    const ReadStatus st = device_->read(read_timeout_s_, chunks);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (io::RawChunk& c : chunks) {
        if (!raw_.chunks.empty()) c.time_s = std::max(c.time_s, raw_.chunks.back().time_s);
        if (c.kind == io::RawChunk::kBytes) {
          raw_bytes_ += c.bytes.size();
          decode_midi_bytes(parser_, c.bytes.data(), c.bytes.size(), c.time_s, history_);
        } else {
          warnings_.push_back(warning("device", std::string(c.bytes.begin(), c.bytes.end())));
        }
        raw_.chunks.push_back(std::move(c));
      }
    }
    if (st == ReadStatus::kDisconnected) {
      finish("disconnected", device_->message());
      break;
    }
    if (st == ReadStatus::kEnded) {
      finish("ended", "");
      break;
    }
  }
}

void MidiRecorder::run() {
  internal::run_guarded(running_, "unknown error in the MIDI input thread", [this] { read_loop(); },
                        [this](const char* what) noexcept {
                          try {
                            finish("failed", what);
                          } catch (...) {  // no memory for the message: the state alone (a short string)
                            std::lock_guard<std::mutex> lock(mutex_);
                            state_ = "failed";
                          }
                        });
}

void MidiRecorder::anchor(double timeline_s) { anchor_at(clock_->now(), timeline_s); }

void MidiRecorder::anchor_at(double clock_s, double timeline_s) {
  if (!std::isfinite(clock_s) || !std::isfinite(timeline_s)) throw invalid("anchor", "times must be finite");
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = std::upper_bound(anchors_.begin(), anchors_.end(), clock_s,
                             [](double c, const std::pair<double, double>& a) { return c < a.first; });
  anchors_.insert(it, {clock_s, timeline_s});
  raw_.metadata["anchor_clock_s"] = std::to_string(anchors_.front().first);
  raw_.metadata["anchor_timeline_s"] = std::to_string(anchors_.front().second);
}

double MidiRecorder::timeline_time(double clock_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (anchors_.empty()) {
    core::Location where;
    where.field = "anchor";
    throw core::Error(core::ErrorKind::kInvalidData, "the recorder's clock is not tied to a timeline yet (anchor)",
                      where);
  }
  auto it = std::upper_bound(anchors_.begin(), anchors_.end(), clock_s,
                             [](double c, const std::pair<double, double>& a) { return c < a.first; });
  const auto& a = it == anchors_.begin() ? *it : *(it - 1);
  return a.second + (clock_s - a.first);
}

std::size_t MidiRecorder::poll(std::vector<MidiMessage>& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t n = history_.size() - polled_;
  out.insert(out.end(), history_.begin() + static_cast<std::ptrdiff_t>(polled_), history_.end());
  polled_ = history_.size();
  return n;
}

void MidiRecorder::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  history_.clear();
  polled_ = 0;
  raw_.chunks.clear();
  raw_bytes_ = 0;
  warnings_.clear();
  const MidiParserState keep = parser_;
  parser_ = MidiParserState{};
  parser_.running = keep.running;  // a message split over the clear still completes
  parser_.have = keep.have;
  parser_.data[0] = keep.data[0];
  parser_.data[1] = keep.data[1];
  parser_.in_sysex = keep.in_sysex;
  parser_.skip = keep.skip;
}

MidiRecorderStatus MidiRecorder::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  MidiRecorderStatus s;
  s.state = state_;
  s.messages = history_.size();
  s.raw_bytes = raw_bytes_;
  s.realtime_bytes = parser_.realtime;
  s.sysex_messages = parser_.sysex_messages;
  s.system_common = parser_.system_common;
  s.stray_bytes = parser_.stray_bytes;
  s.last_time_s = history_.empty() ? 0.0 : history_.back().time_s;
  s.message = message_;
  s.warnings = warnings_;
  return s;
}

std::vector<MidiMessage> MidiRecorder::messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return history_;
}

std::vector<MidiMessage> MidiRecorder::timeline_messages() const {
  std::vector<MidiMessage> out = messages();
  for (MidiMessage& m : out) m.time_s = timeline_time(m.time_s);
  return out;
}

io::RawRecording MidiRecorder::raw_recording() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return raw_;
}

}  // namespace midimotion::capture
