#pragma once
// The parameter directions of a surface. An iso curve, and a pass cut along it, runs in
// one parameter at a fixed value of the other: Direction::U runs along u at fixed v.
namespace regionmill {

/// The running parameter of an iso curve or a pass.
enum class Direction { U, V };

/// The other parameter (the one held fixed).
constexpr Direction opposite(Direction d) {
  return d == Direction::U ? Direction::V : Direction::U;
}

/// The running parameter's index in (u, v): 0 for U, 1 for V.
constexpr int param_index(Direction d) {
  return d == Direction::U ? 0 : 1;
}

/// 'u' or 'v', as report.json, APT and G-code comments write it.
constexpr char to_char(Direction d) {
  return d == Direction::U ? 'u' : 'v';
}

}  // namespace regionmill
