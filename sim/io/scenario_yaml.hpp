#pragma once
/// @file
/// Scenario YAML (schema: docs/scenario.md). Loading is strict: unknown keys
/// (with the closest valid name suggested), missing required keys, wrong
/// types, duplicate keys, non-finite numbers and every rule of
/// Scenario::Check() are errors that name the file, line and column.

#include <functional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "models/scenario.hpp"

namespace uavsec {

/// Loads and validates a scenario file. @throws InputError listing every
/// problem found, one "file:line:col: error: ..." line each.
Scenario LoadScenarioFile(const std::string& path);

/// Same, from text; `source` names it in messages.
Scenario LoadScenarioYaml(const std::string& text, const std::string& source);

/// The scenario as YAML in the schema's layout, every key present with its
/// one-line comment, every number in the shortest form that round-trips
/// exactly (LoadScenarioYaml inverts it).
std::string ScenarioToYaml(const Scenario& scenario);

/// A scenario value as the schema types it.
using ScenarioValue = std::variant<double, int, std::string, Eigen::Vector3d>;

/// Calls `visit(section, key, value)` for every schema key in schema order;
/// `section` is "" for top-level keys. Writers (YAML, JSON) share it so that
/// they cannot drift from the loader.
void ForEachScenarioKey(const Scenario& scenario,
                        const std::function<void(const char* section, const char* key, const ScenarioValue& value)>& visit);

/// One obstacle of environment.boxes or environment.cylinders, as the
/// schema lists its keys: (key, value) in schema order.
using ObstacleValue = std::variant<double, Eigen::Vector2d>;
using ObstacleFields = std::vector<std::pair<const char*, ObstacleValue>>;

/// Calls `visit(list, obstacles)` for each obstacle list of the schema
/// ("boxes", then "cylinders"), empty ones too: the writers (YAML, JSON)
/// share it with the loader's key table, as ForEachScenarioKey does.
void ForEachObstacleList(const Scenario& scenario,
                         const std::function<void(const char* list, const std::vector<ObstacleFields>& obstacles)>& visit);

/// The keys SetScenarioKey takes, in schema order: "section.key" for every
/// schema key ("name" for the top-level one), and "section.key[i]"
/// (i = 0, 1, 2) for each coordinate of a position.
std::vector<std::string> ScenarioKeyPaths();

/// Sets one key of `scenario` from text, typed as the schema types it: a
/// number (finite, the whole text), an integer, a position "[x, y, z]" or
/// one coordinate of it ("eve.nominal_position_m[0]"), or a string.
/// Checks the type only; Scenario::Check() has the range rules.
/// @return "" on success, else what is wrong with the value ("must be an
///   integer, found '2.5'"), or for a key that is not in the schema that it
///   is unknown, naming the nearest valid key.
std::string SetScenarioKey(Scenario& scenario, const std::string& key, const std::string& value);

/// The whole of `text` (spaces around it aside) as a double, as --set and
/// --vary read numbers: std::from_chars' general format with one optional
/// '+'; "nan" and "inf" are numbers here (callers check finiteness).
bool ParseNumberText(const std::string& text, double& out);

/// A short fingerprint of what the scenario says (every key but `name`,
/// the obstacle lists and the map file's path; not the map file's bytes):
/// 16 hex digits of a 64-bit FNV-1a hash of its keys in schema order, the
/// numbers in round-trip form. Two scenarios with one fingerprint describe
/// the same mission; plan files record it (sim/io/plan_csv.hpp).
std::string ScenarioFingerprint(const Scenario& scenario);

/// Name shown for the built-in scenario in messages and outputs.
inline constexpr const char* kBuiltInScenarioName = "<built-in paper scenario>";

}  // namespace uavsec
