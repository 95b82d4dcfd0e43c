// A clip's channels by name: parsing a channel name as users type it, the
// "joint.channel" label of every column, and one channel's values.
//
// Decisions [D]:
// - Channel names are case-insensitive and take both spellings: BVH's
//   (Xposition .. Zrotation) and Acclaim's (tx, ty, tz, rx, ry, rz, l).
#pragma once

#include <string>
#include <vector>

#include "midimotion/io/skeleton.h"

namespace midimotion::io {

// The channel named `name` ([D] above); throws Error(kInvalidArgument),
// field "channel", for any other name.
Channel channel_from_name(const std::string& name);

// "joint.Channel" of every column of clip.values, in column order.
std::vector<std::string> channel_labels(const Clip& clip);

// The values (file units, degrees) of `joint`'s channel named `channel` over
// all frames; throws Error(kInvalidArgument), field "channel", when the joint
// has no such channel.
std::vector<double> channel_values(const Clip& clip, const std::string& joint, const std::string& channel);

}  // namespace midimotion::io
