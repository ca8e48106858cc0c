#include "models/validation.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace uavsec {

FieldChecker FieldChecker::Nested(std::string_view name) const {
  return FieldChecker(sink_, prefix_ + std::string(name) + ".");
}

bool FieldChecker::Require(bool ok, std::string_view field, std::string value, std::string rule) const {
  if (!ok) sink_->push_back({prefix_ + std::string(field), std::move(value), std::move(rule)});
  return ok;
}

bool FieldChecker::Finite(std::string_view field, double value) const {
  return Require(std::isfinite(value), field, Format(value), "must be a finite number");
}

bool FieldChecker::NonNegative(std::string_view field, double value) const {
  return Finite(field, value) && Require(value >= 0.0, field, Format(value), "must be >= 0");
}

bool FieldChecker::Positive(std::string_view field, double value) const {
  return Finite(field, value) && Require(value > 0.0, field, Format(value), "must be > 0");
}

bool FieldChecker::InRange(std::string_view field, double value, double lo, double hi) const {
  return Finite(field, value) &&
         Require(value >= lo && value <= hi, field, Format(value),
                 "must lie in [" + Format(lo) + ", " + Format(hi) + "]");
}

bool FieldChecker::AtLeast(std::string_view field, long long value, long long lo) const {
  return Require(value >= lo, field, std::to_string(value), "must be >= " + std::to_string(lo));
}

std::string FieldChecker::Format(double value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

void ThrowIfIssues(std::string_view what, const std::vector<FieldIssue>& issues) {
  if (issues.empty()) return;
  std::string msg;
  for (const FieldIssue& issue : issues) {
    if (!msg.empty()) msg += '\n';
    msg += "Invalid configuration. " + std::string(what) + "::" + issue.field + " = " + issue.value +
           ". Violated constraint: " + issue.rule;
  }
  throw std::invalid_argument(msg);
}

}  // namespace uavsec
