#pragma once
/// @file
/// "Did you mean ...?" for every name a user types: scenario keys, plan
/// columns, planner names, command-line flags.

#include <cstddef>
#include <string>
#include <vector>

namespace uavsec {

/// NearestName's default: max(3, |name| / 2).
inline constexpr std::size_t kDefaultTypoDistance = static_cast<std::size_t>(-1);

/// The Levenshtein distance (insertions, deletions, substitutions).
std::size_t EditDistance(const std::string& a, const std::string& b);

/// The valid name closest to `name` if it is close enough to be a typo
/// (distance <= max_distance; by default max(3, |name| / 2), generous for
/// long YAML keys; the first of equals wins), else "".
std::string NearestName(const std::string& name, const std::vector<std::string>& valid,
                        std::size_t max_distance = kDefaultTypoDistance);

}  // namespace uavsec
