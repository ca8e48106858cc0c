#pragma once
/// @file
/// "Did you mean ...?" for every name a user types: scenario keys, plan
/// columns, planner names, command-line flags.

#include <cstddef>
#include <string>
#include <vector>

namespace uavsec {

/// The Levenshtein distance (insertions, deletions, substitutions).
std::size_t EditDistance(const std::string& a, const std::string& b);

/// The valid name closest to `name` if it is close enough to be a typo
/// (distance <= max(3, |name| / 2); the first of equals wins), else "".
std::string NearestName(const std::string& name, const std::vector<std::string>& valid);

}  // namespace uavsec
