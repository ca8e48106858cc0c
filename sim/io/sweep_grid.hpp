#pragma once
/// @file
/// The points of `uavsec sweep`: each --vary axis (a key, or keys moved
/// together, and their values) parsed, and the grid of their values turned
/// into one scenario per point (sim/io/scenario_settings.hpp), every point
/// checked before anything runs.

#include <cstddef>
#include <string>
#include <vector>

#include "models/scenario.hpp"
#include "sim/io/scenario_settings.hpp"

namespace uavsec {

/// One --vary: keys moved together (a tie) and their values, as text.
struct SweepAxis {
  std::vector<std::string> keys;
  /// values[i][k]: key k's value at the axis' i-th step.
  std::vector<std::vector<std::string>> values;
  /// "jammer.nx,jammer.ny".
  std::string label() const;
};

/// Parses "KEY[,KEY...]=LIST". LIST is
///   v1,v2,...         the values (for a tie of k keys, an item may be a
///                     tuple "(a,b)" of k values, one per key);
///   start:stop:step   start, start + step, ... up to stop (inclusive);
///   start:stop:nK     K values evenly spaced from start to stop;
///   start:stop:logK   K values geometrically spaced (start, stop > 0).
/// Values of a range are written in their shortest exact form. Only the
/// form is checked here; BuildSweepPoints checks keys and values.
/// @throws InputError naming the text and what is wrong (an empty or
/// reversed range, a step of 0, a non-finite number, ...).
SweepAxis ParseSweepAxis(const std::string& text);

struct SweepPoint {
  int index{0};
  std::vector<ScenarioSetting> settings;  ///< each axis' keys at this point, in axis order
  Scenario scenario;
};

/// Every point of the grid of `axes` (the first axis outermost), each
/// point's scenario built from `base` and checked before anything runs.
/// @throws InputError listing every bad point (its settings, the key, the
/// value and the rule) and every unknown key with the nearest valid one.
std::vector<SweepPoint> BuildSweepPoints(const Scenario& base, const std::vector<SweepAxis>& axes);

/// Point `index`'s settings: mixed radix over the axes, the first outermost.
std::vector<ScenarioSetting> SweepPointSettings(const std::vector<SweepAxis>& axes, std::size_t index);

/// The figure `uavsec sweep` draws for axis `axis` (tools/plot_compare.py
/// names it the same way): "sweep_" and the axis' first key, with every
/// character but letters, digits, '.', '-' and '_' as '_'.
std::string SweepFigureName(const SweepAxis& axis);

}  // namespace uavsec
