#include "sim/io/sweep_grid.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include "sim/io/input_error.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

constexpr int kMaxAxisValues = 10000;

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  for (std::size_t start = 0;;) {
    const std::size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

// A range's value as text, rounded to 12 significant digits: the float
// noise of start + i step goes (0.1:0.5:0.1 gives 0.3, not
// 0.30000000000000004, and -1:1:0.5 gives 0, not 1.1e-16), and the point's
// scenario is built from this text, so the rounding is what is run.
std::string RangeValue(double v, double scale) {
  if (std::abs(v) <= 1e-12 * scale) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::vector<std::string> RangeValues(const std::string& text, const std::string& list) {
  const std::vector<std::string> f = Split(list, ':');
  auto bad = [&](const std::string& why) { return InputError("--vary " + text + ": " + why); };
  if (f.size() != 3) throw bad("a range is start:stop:step, start:stop:nCOUNT or start:stop:logCOUNT");
  double start = 0.0, stop = 0.0;
  for (auto [part, value] : {std::pair{&f[0], &start}, std::pair{&f[1], &stop}}) {
    if (!ParseNumberText(*part, *value)) throw bad("'" + Trim(*part) + "' is not a number");
    if (!std::isfinite(*value)) throw bad("'" + Trim(*part) + "' is not a finite number");
  }
  if (stop < start) throw bad("reversed range: stop " + Trim(f[1]) + " < start " + Trim(f[0]) + " (list the values to go down)");
  const std::string third = Trim(f[2]);
  std::vector<std::string> out;
  const double scale = std::max({std::abs(start), std::abs(stop), 1e-300});
  // "n4", "log7" ("nan" is a step, and not a finite one).
  auto counted = [&](const char* prefix) {
    const std::size_t n = std::strlen(prefix);
    return third.size() > n && third.compare(0, n, prefix) == 0 &&
           (std::isdigit(static_cast<unsigned char>(third[n])) || third[n] == '-');
  };
  if (counted("log") || counted("n")) {
    const bool log = counted("log");
    const std::string k_text = third.substr(log ? 3 : 1);
    int k = 0;
    const auto r = std::from_chars(k_text.data(), k_text.data() + k_text.size(), k);
    if (k_text.empty() || r.ec != std::errc() || r.ptr != k_text.data() + k_text.size()) {
      throw bad("'" + third + "': the count after '" + (log ? "log" : "n") + "' must be an integer");
    }
    if (k < 1) throw bad("'" + third + "': an empty range (the count must be >= 1)");
    if (k > kMaxAxisValues) throw bad("'" + third + "': more than " + std::to_string(kMaxAxisValues) + " values");
    if (k == 1 && stop != start) throw bad("'" + third + "': one value cannot span " + Trim(f[0]) + " to " + Trim(f[1]));
    if (log && !(start > 0.0)) throw bad("a log range needs start > 0, found " + Trim(f[0]));
    for (int i = 0; i < k; ++i) {
      const double t = k == 1 ? 0.0 : static_cast<double>(i) / (k - 1);
      double v = log ? start * std::pow(stop / start, t) : start + (stop - start) * t;
      if (i == 0) v = start;
      if (i == k - 1) v = stop;
      out.push_back(RangeValue(v, scale));
    }
    return out;
  }
  double step = 0.0;
  if (!ParseNumberText(third, step)) throw bad("step '" + third + "' is not a number (or nCOUNT, logCOUNT)");
  if (!std::isfinite(step)) throw bad("step '" + third + "' is not a finite number");
  if (step == 0.0) throw bad("a step of 0");
  if (step < 0.0) throw bad("step " + third + " < 0 (ranges go up; list the values to go down)");
  const double steps = std::floor((stop - start) / step * (1.0 + 1e-12) + 1e-9);
  if (steps + 1 > kMaxAxisValues) throw bad("more than " + std::to_string(kMaxAxisValues) + " values");
  for (int i = 0; i <= static_cast<int>(steps); ++i) {
    double v = start + step * i;
    if (std::abs(v - stop) <= 1e-9 * std::abs(step)) v = stop;
    out.push_back(RangeValue(v, std::max(scale, std::abs(step))));
  }
  return out;
}

// The items of `list` at its top level, split at commas outside (...) and
// [...]: "a,(b,c),[x,y,z]" is three items. `inner`: a tuple's inside, where
// '(' may not nest but positions may.
std::vector<std::string> TopLevelItems(const std::string& text, const std::string& list, bool inner = false) {
  std::vector<std::string> out;
  std::string item;
  int round = 0, square = 0;
  auto bad = [&](const std::string& why) { return InputError("--vary " + text + ": " + why); };
  for (char c : list) {
    if (c == '(' && (inner || ++round > 1)) throw bad("nested parentheses");
    if (c == ')' && --round < 0) throw bad("')' without '('");
    if (c == '[' && ++square > 1) throw bad("nested brackets");
    if (c == ']' && --square < 0) throw bad("']' without '['");
    if (c == ',' && round == 0 && square == 0) {
      out.push_back(Trim(item));
      item.clear();
    } else {
      item += c;
    }
  }
  if (round != 0) throw bad("'(' without ')'");
  if (square != 0) throw bad("'[' without ']'");
  out.push_back(Trim(item));
  return out;
}

}  // namespace

std::vector<ScenarioSetting> SweepPointSettings(const std::vector<SweepAxis>& axes, std::size_t index) {
  std::size_t stride = 1;
  for (const SweepAxis& a : axes) stride *= a.values.size();
  std::vector<ScenarioSetting> out;
  std::size_t rest = index;
  for (const SweepAxis& a : axes) {
    stride /= a.values.size();
    const std::size_t step = rest / stride;
    rest %= stride;
    for (std::size_t k = 0; k < a.keys.size(); ++k) out.push_back({a.keys[k], a.values[step][k]});
  }
  return out;
}

std::string SweepAxis::label() const {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ",") + k;
  return out;
}

SweepAxis ParseSweepAxis(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--vary '" + text + "': expected KEY=LIST (e.g. jammer.power_w=1,5,10 or eve.radius_m=10:50:10)");
  }
  SweepAxis axis;
  for (const std::string& k : Split(text.substr(0, eq), ',')) {
    const std::string key = Trim(k);
    if (key.empty()) throw InputError("--vary " + text + ": an empty key");
    if (std::find(axis.keys.begin(), axis.keys.end(), key) != axis.keys.end()) {
      throw InputError("--vary " + text + ": key '" + key + "' twice");
    }
    axis.keys.push_back(key);
  }
  const std::string list = Trim(text.substr(eq + 1));
  if (list.empty()) throw InputError("--vary " + text + ": an empty list of values");
  const bool range = list.find(':') != std::string::npos && list.find(',') == std::string::npos &&
                     list.find('(') == std::string::npos && list.find('[') == std::string::npos;
  if (range) {
    for (const std::string& v : RangeValues(text, list)) axis.values.push_back(std::vector<std::string>(axis.keys.size(), v));
    return axis;
  }
  for (const std::string& item : TopLevelItems(text, list)) {
    if (item.empty()) throw InputError("--vary " + text + ": an empty value in the list");
    if (item.front() == '(') {
      if (item.back() != ')') throw InputError("--vary " + text + ": '" + item + "' is not a tuple (a,b)");
      const std::vector<std::string> parts = TopLevelItems(text, item.substr(1, item.size() - 2), true);
      if (parts.size() != axis.keys.size()) {
        throw InputError("--vary " + text + ": tuple " + item + " has " + std::to_string(parts.size()) +
                         " values for " + std::to_string(axis.keys.size()) + " keys");
      }
      for (const std::string& p : parts) {
        if (p.empty()) throw InputError("--vary " + text + ": an empty value in " + item);
      }
      axis.values.push_back(std::move(parts));
    } else {
      axis.values.push_back(std::vector<std::string>(axis.keys.size(), item));
    }
  }
  if (axis.values.size() > static_cast<std::size_t>(kMaxAxisValues)) {
    throw InputError("--vary " + text + ": more than " + std::to_string(kMaxAxisValues) + " values");
  }
  return axis;
}

std::vector<SweepPoint> BuildSweepPoints(const Scenario& base, const std::vector<SweepAxis>& axes) {
  if (axes.empty()) throw InputError("sweep: at least one --vary KEY=LIST is needed");
  // Keys first: an unknown key would otherwise be reported at every point.
  const std::vector<std::string> valid = ScenarioKeyPaths();
  std::vector<std::string> problems;
  std::set<std::string> seen;
  for (const SweepAxis& a : axes) {
    for (const std::string& k : a.keys) {
      if (!seen.insert(k).second) problems.push_back("--vary: key '" + k + "' is varied twice");
      if (std::find(valid.begin(), valid.end(), k) != valid.end()) continue;
      Scenario probe = base;
      problems.push_back("--vary " + a.label() + ": " + SetScenarioKey(probe, k, "0"));
    }
  }
  std::size_t count = 1;
  for (const SweepAxis& a : axes) {
    count *= a.values.size();
    if (count > static_cast<std::size_t>(kMaxAxisValues)) {
      problems.push_back("sweep: more than " + std::to_string(kMaxAxisValues) + " points");
      break;
    }
  }
  if (!problems.empty()) {
    std::string msg;
    for (const std::string& p : problems) msg += (msg.empty() ? "" : "\n") + p;
    throw InputError(msg);
  }
  std::vector<SweepPoint> points;
  for (std::size_t i = 0; i < count; ++i) {
    SweepPoint p;
    p.index = static_cast<int>(i);
    p.settings = SweepPointSettings(axes, i);
    p.scenario = base;
    for (const std::string& why : ApplyScenarioSettings(p.scenario, p.settings)) {
      problems.push_back("sweep point " + std::to_string(i) + " (" + DescribeSettings(p.settings) + "): " + why);
    }
    points.push_back(std::move(p));
  }
  if (!problems.empty()) {
    std::string msg;
    for (const std::string& p : problems) msg += (msg.empty() ? "" : "\n") + p;
    throw InputError(msg + "\n(" + std::to_string(problems.size()) + " problem" + (problems.size() > 1 ? "s" : "") +
                     "; nothing was run or written)");
  }
  return points;
}

std::string SweepFigureName(const SweepAxis& axis) {
  std::string name = "sweep_" + axis.keys.at(0);
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  }
  while (name.back() == '_') name.pop_back();
  return name + ".png";
}

}  // namespace uavsec
