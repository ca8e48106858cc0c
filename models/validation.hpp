#pragma once
/// @file
/// Collects "field = value breaks rule" findings so that one set of rules
/// serves both the programmatic Validate() of option structs and the YAML
/// loader, which adds file, line and column to each finding.

#include <string>
#include <string_view>
#include <vector>

namespace uavsec {

/// One broken rule: `field` is the full dotted key (e.g. "eve.radius_m").
struct FieldIssue {
  std::string field;
  std::string value;  ///< The offending value as text.
  std::string rule;   ///< The rule broken, e.g. "must be >= 0".
};

/// Appends FieldIssues to a shared list under a key prefix.
class FieldChecker {
 public:
  FieldChecker(std::vector<FieldIssue>* sink, std::string prefix) : sink_(sink), prefix_(std::move(prefix)) {}

  /// A checker for the nested section `name` ("propulsion" -> "propulsion.").
  FieldChecker Nested(std::string_view name) const;

  /// Records an issue unless `ok`. Returns ok.
  bool Require(bool ok, std::string_view field, std::string value, std::string rule) const;
  bool Finite(std::string_view field, double value) const;
  bool NonNegative(std::string_view field, double value) const;  ///< finite and >= 0
  bool Positive(std::string_view field, double value) const;     ///< finite and > 0
  bool InRange(std::string_view field, double value, double lo, double hi) const;  ///< finite, lo <= v <= hi
  bool AtLeast(std::string_view field, long long value, long long lo) const;     ///< integers

  /// Formats a number the way messages show it (shortest round-trip form).
  static std::string Format(double value);

 private:
  std::vector<FieldIssue>* sink_;
  std::string prefix_;
};

/// Throws std::invalid_argument in the Ceres style, one line per issue:
/// "Invalid configuration. <what>::<field> = <value>. Violated constraint: <rule>".
/// Does nothing when `issues` is empty.
void ThrowIfIssues(std::string_view what, const std::vector<FieldIssue>& issues);

/// Validate() of an options struct with a `Check(const FieldChecker&)`:
/// runs its rules and throws (ThrowIfIssues) under the name `what`.
template <typename Options>
void ValidateByCheck(std::string_view what, const Options& options) {
  std::vector<FieldIssue> issues;
  options.Check(FieldChecker(&issues, ""));
  ThrowIfIssues(what, issues);
}

}  // namespace uavsec
