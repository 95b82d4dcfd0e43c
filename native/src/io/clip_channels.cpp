#include "midimotion/io/clip_channels.h"

#include <cctype>

#include "midimotion/core/error.h"

namespace midimotion::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Channel channel_from_name(const std::string& name) {
  static const Channel all[] = {Channel::kXpos, Channel::kYpos, Channel::kZpos, Channel::kXrot,
                                Channel::kYrot, Channel::kZrot, Channel::kLength};
  static const char* acclaim[] = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
  const std::string low = lower(name);
  for (int k = 0; k < 7; ++k)
    if (low == lower(channel_name(all[k])) || low == acclaim[k]) return all[k];
  core::throw_invalid_argument("channel", "expected Xposition..Zrotation (or tx..rz, l), got '" + name + "'");
}

std::vector<std::string> channel_labels(const Clip& clip) {
  std::vector<std::string> out;
  for (const auto& j : clip.skeleton.joints)
    for (auto ch : j.channels) out.push_back(j.name + "." + channel_name(ch));
  return out;
}

std::vector<double> channel_values(const Clip& clip, const std::string& joint, const std::string& channel) {
  const int col = clip.column(joint, channel_from_name(channel));
  if (col < 0) core::throw_invalid_argument("channel", "joint '" + joint + "' has no channel " + channel);
  std::vector<double> v(static_cast<std::size_t>(clip.frames()));
  for (Eigen::Index f = 0; f < clip.frames(); ++f) v[static_cast<std::size_t>(f)] = clip.values(f, col);
  return v;
}

}  // namespace midimotion::io
