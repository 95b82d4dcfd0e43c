// CSV takes: the text format takes are written and read in (issue 3).
//
//   # fps: 60
//   # left_arm_length: 0.61
//   # right_arm_length: 0.6
//   # source: dance.bvh
//   time,left_x,left_y,left_z,right_x,right_y,right_z
//   0,0.1,-0.3,0.2,-0.1,-0.3,0.2
//   ...
//
// Optional `# key: value` lines come before the header (a `#` line without a
// colon is a plain comment). Times are seconds, positions metres in the body
// frame (SPEC 1.2). Frame i of the take is at start_s + i / fps: `fps` comes
// from the metadata, or else from the median time step; times must increase;
// when they leave the uniform grid by more than 5% of a frame the rows are
// resampled linearly onto it and the metadata gets `resampled: irregular
// times`. Every value must be a finite number.
#pragma once

#include <map>
#include <string>

#include "midimotion/core/types.h"

namespace midimotion::io {

using TakeMetadata = std::map<std::string, std::string>;

struct TakeCsv {
  core::Take take;
  TakeMetadata metadata;  // every `# key: value` line, as text
};

// The header line every CSV take has.
const char* take_csv_header();

// Throws Error (kIo, kNotFormat, kCorrupt with the 1-based line and the field)
// naming the file, the line and what was expected.
TakeCsv read_take_csv(const std::string& path);
TakeCsv parse_take_csv(const std::string& text, const std::string& name);

// Writes the take with `fps`, `left_arm_length`, `right_arm_length`, `source`
// (from the take) and any other metadata keys (letters, digits, _ . -; values
// on one line). Numbers are written in the shortest form that reads back to
// the same double, so a write/read round trip is exact. Written to a
// temporary file beside `path`, then renamed over it.
void write_take_csv(const std::string& path, const core::Take& take, const TakeMetadata& metadata = {});
std::string format_take_csv(const core::Take& take, const TakeMetadata& metadata = {});

}  // namespace midimotion::io
