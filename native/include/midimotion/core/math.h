// Mathematical constants shared by the native modules.
#pragma once

namespace midimotion::core {

// pi to double precision (M_PI is not standard C++).
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace midimotion::core
