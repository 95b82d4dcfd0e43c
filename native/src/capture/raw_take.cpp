#include "midimotion/capture/raw_take.h"

#include <string>

#include "midimotion/core/error.h"

namespace midimotion::capture {

namespace {

// The metadata value `key` as a number, or nullopt when it is absent.
std::optional<double> metadata_number(const io::RawRecording& rec, const char* key) {
  const auto it = rec.metadata.find(key);
  if (it == rec.metadata.end()) return std::nullopt;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    core::Location where;
    where.field = std::string("metadata.") + key;
    throw core::Error(core::ErrorKind::kCorrupt, "is not a number: '" + it->second + "'", where);
  }
}

}  // namespace

CapturedTake take_from_raw_recording(const io::RawRecording& rec, double fps, const RawTakeSpan& span) {
  const double begin = span.begin_s ? *span.begin_s : metadata_number(rec, "take_start_s").value_or(-1e300);
  const double end = span.end_s ? *span.end_s : metadata_number(rec, "take_end_s").value_or(1e300);
  std::optional<double> music = span.music_start_s ? span.music_start_s : metadata_number(rec, "music_start_s");
  core::Warnings warnings;
  const auto samples = decode_raw_recording(rec, &warnings);
  if (!music) music = samples.empty() ? 0.0 : samples.front().time_s;
  CapturedTake t = build_take(samples, rec.calibration, fps, *music, begin, end,
                              rec.device_name.empty() ? rec.device_kind : rec.device_name);
  warnings.insert(warnings.end(), t.warnings.begin(), t.warnings.end());
  t.warnings = std::move(warnings);
  return t;
}

}  // namespace midimotion::capture
