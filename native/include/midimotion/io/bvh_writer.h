// Writing BVH files (the reader is io/bvh.h).
//
// The clip's skeleton must follow the BVH conventions of io/skeleton.h:
// joints parent-first, identity axes, position channels replacing the
// offset, rotations composed in channel order (R = R(c1) R(c2) R(c3)). End
// sites are written as "End Site" blocks. Rotation values are converted
// from the clip's radians_per_unit to degrees; lengths are written in the
// skeleton's file units. The file is written to a temporary file beside
// `path` and renamed, so a failed write leaves nothing half-written.
//
// [D] Numbers are written with 9 significant digits ("%.9g"): a value reads
// back within half a unit of its 9th digit, at most 5e-9 of it (0.5 of a
// unit in the last place; far below what a pose or a mocap device
// resolves), and values under 5e-13 in magnitude as 0 (no "-0" or 1e-17
// noise in the file).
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
