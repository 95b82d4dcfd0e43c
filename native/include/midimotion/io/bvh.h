// BVH (Biovision Hierarchy) motion files.
//
// HIERARCHY: ROOT/JOINT blocks with OFFSET, CHANNELS (any count and order of
// X/Y/Z position and rotation channels per joint) and End Site blocks; MOTION:
// "Frames: N", "Frame Time: T", then N lines of values. LF, CRLF or CR line
// ends, tabs or spaces, blank lines anywhere; joint names may contain ':' and
// other non-blank characters. Rotations are degrees, composed in channel order
// (R = R(c1) R(c2) R(c3), parent before child, see skeleton.h); position
// channels replace the offset (the root's Xposition is its position).
// End sites are named "<parent>_End" (as bvh-toolbox names them).
#pragma once

#include <string>

#include "midimotion/io/skeleton.h"

namespace midimotion::io {

struct BvhOptions {
  // Metres per file unit. 0 = detect from the rest pose's extent E (the
  // standing figure's height in file units; a human is 1.5-1.9 m): E <= 5 ->
  // metres; E <= 40 -> CMU ASF units (inches x 0.45, 0.0254 / 0.45 m, as in
  // CMU conversions that kept the ASF scale); E <= 100 -> inches (0.0254);
  // E <= 400 -> centimetres (0.01); larger -> millimetres (0.001). Give the
  // factor when a figure is far from human size.
  double metres_per_unit = 0.0;
};

// Throws Error (kIo, kNotFormat, kCorrupt with the 1-based line and what was
// expected, e.g. a frame with the wrong number of values).
Clip read_bvh(const std::string& path, const BvhOptions& options = {});
Clip parse_bvh(const std::string& text, const std::string& name, const BvhOptions& options = {});

}  // namespace midimotion::io
