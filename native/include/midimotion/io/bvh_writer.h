// Writing BVH files (the reader is io/bvh.h).
//
// The clip's skeleton must follow the BVH conventions of io/skeleton.h:
// joints parent-first, identity axes, position channels replacing the
// offset, rotations composed in channel order (R = R(c1) R(c2) R(c3)). End
// sites are written as "End Site" blocks. Rotation values are converted
// from the clip's radians_per_unit to degrees; lengths are written in the
// skeleton's file units. The file is written to a temporary file beside
// `path` and renamed, so a failed write leaves nothing half-written.
#pragma once

#include <string>

#include "midimotion/io/skeleton.h"

namespace midimotion::io {

// BVH text of a clip. Throws InvalidArgument naming the joint when the
// skeleton cannot be written as BVH.
std::string format_bvh(const Clip& clip);
// Throws kIo (with the path) when the file cannot be written.
void write_bvh(const Clip& clip, const std::string& path);

}  // namespace midimotion::io
