#pragma once
#include <numbers>

namespace maglev {
inline constexpr double kMu0 = 4.0e-7 * std::numbers::pi;  // vacuum permeability, H/m
inline constexpr double kStandardGravity = 9.81;           // m/s², as both seeds use
}  // namespace maglev
