#include "sim/io/plan_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sim/io/atomic_file.hpp"
#include "models/nearest_name.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

constexpr int kFixedColumns = 8;  // n, t, x, y, z, phi_x, phi_y, phi_z
// "# uavsec plan for scenario fingerprint <16 hex>; name: <name>": the
// fingerprint first, so that any name (even one with "; name: ") reads back.
constexpr const char* kOriginPrefix = "# uavsec plan for scenario fingerprint ";
constexpr const char* kOriginSeparator = "; name: ";

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t");
    const auto e = cell.find_last_not_of(" \t");
    cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

void AppendNumber(std::string& out, double v) {
  char buf[32];
  // The shortest text that reads back as the same double (Ryu, in
  // libstdc++): exact like %.17g, shorter, and ~10x faster, which matters
  // for the millions of cells of a Monte Carlo trials.csv.
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

void AppendCsvCell(std::string& out, double v) {
  out += ',';
  if (!std::isnan(v)) AppendNumber(out, v);
}

std::vector<std::string> PlanCsvColumns(int num_elements) {
  std::vector<std::string> cols = {"n", "t", "x", "y", "z", "phi_x", "phi_y", "phi_z"};
  for (int k = 0; k < num_elements; ++k) {
    cols.push_back("w" + std::to_string(k) + "_re");
    cols.push_back("w" + std::to_string(k) + "_im");
  }
  return cols;
}

Plan ParsePlanCsv(std::istream& in, const std::string& source, int num_elements, int num_slots,
                  PlanOrigin* origin) {
  const std::vector<std::string> expected = PlanCsvColumns(num_elements);
  std::string line;
  int line_no = 0;
  // Every problem is listed (up to kMaxProblems), so one edit fixes them all.
  std::vector<std::string> problems;
  int more = 0;
  auto problem = [&](int at_line, const std::string& what) {
    if (problems.size() < kMaxPlanProblems) {
      problems.push_back(source + (at_line > 0 ? ":" + std::to_string(at_line) : "") + ": " + what);
    } else {
      ++more;
    }
  };
  auto finish = [&]() {
    if (problems.empty()) return;
    std::string msg;
    for (const std::string& p : problems) msg += (msg.empty() ? "" : "\n") + p;
    if (more > 0) msg += "\n" + source + ": ... and " + std::to_string(more) + " more problems";
    throw InputError(msg);
  };
  // Lines starting with '#' are comments (the origin line uavsec writes).
  auto next_line = [&]() -> bool {
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
      if (line.rfind('#', 0) == 0) {
        if (origin && line.rfind(kOriginPrefix, 0) == 0) {
          const std::string rest = line.substr(std::strlen(kOriginPrefix));
          const auto sep = rest.find(kOriginSeparator);
          if (sep != std::string::npos) {
            origin->fingerprint = rest.substr(0, sep);
            origin->scenario_name = rest.substr(sep + std::strlen(kOriginSeparator));
          }
        }
        continue;
      }
      return true;
    }
    return false;
  };

  bool have_header = false;
  while ((have_header = next_line()) && line.find_first_not_of(" \t") == std::string::npos) {
  }  // blank lines before the header are skipped too
  if (!have_header) throw InputError(source + ": the plan file is empty (expected a header line)");
  const int header_line = line_no;
  const std::vector<std::string> header = SplitCells(line);
  // Column position of each canonical column, found by name.
  std::map<std::string, int> position;
  std::vector<std::string> unknown;
  for (int c = 0; c < static_cast<int>(header.size()); ++c) {
    if (!position.emplace(header[c], c).second) {
      problem(header_line, "duplicate column '" + header[c] + "' (columns " + std::to_string(position[header[c]] + 1) +
                               " and " + std::to_string(c + 1) + ")");
    }
  }
  std::vector<int> column_of(expected.size(), -1);
  std::vector<std::string> missing;
  for (size_t e = 0; e < expected.size(); ++e) {
    const auto it = position.find(expected[e]);
    if (it == position.end()) {
      missing.push_back(expected[e]);
      continue;
    }
    column_of[e] = it->second;
    position.erase(it);
  }
  // Unknown columns first, each with the missing one it most likely is.
  std::vector<std::pair<int, std::string>> unknown_by_column;
  for (const auto& [name, col] : position) unknown_by_column.push_back({col, name});
  std::sort(unknown_by_column.begin(), unknown_by_column.end());
  const std::string layout = "a plan for this scenario's " + std::to_string(num_elements) + "-element array has the " +
                             std::to_string(expected.size()) + " columns n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,...,w" +
                             std::to_string(num_elements - 1) + "_im";
  for (const auto& [col, name] : unknown_by_column) {
    const std::string nearest = NearestName(name, missing);
    problem(header_line, "unknown column '" + name + "' (column " + std::to_string(col + 1) + ")" +
                             (nearest.empty() ? "; " + layout : "; did you mean '" + nearest + "'?"));
  }
  if (!missing.empty()) {
    std::string names;
    for (const std::string& m : missing) names += (names.empty() ? "'" : ", '") + m + "'";
    problem(header_line, std::string(missing.size() == 1 ? "missing column " : "missing columns ") + names + " (" +
                             layout + ")");
  }
  finish();  // without every column in place the rows cannot be read

  Plan plan;
  std::vector<double> values(expected.size());
  int rows_seen = 0;
  while (next_line()) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank lines are ignored
    const int row = rows_seen++;
    const std::vector<std::string> cells = SplitCells(line);
    if (cells.size() != header.size()) {
      problem(line_no, "row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                           " cells, the header has " + std::to_string(header.size()));
      continue;
    }
    bool row_ok = true;
    for (size_t e = 0; e < expected.size(); ++e) {
      const std::string& cell = cells[column_of[e]];
      const char* begin = cell.c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      const std::string where = "row " + std::to_string(row) + ", column '" + expected[e] + "'";
      // strtod also reads hex ("0x1p3"); a plan file holds decimal numbers.
      if (cell.empty() || end != begin + cell.size() || cell.find_first_of("xX") != std::string::npos) {
        problem(line_no, where + ": '" + cell + "' is not a number");
        row_ok = false;
      } else if (!std::isfinite(v)) {  // nan, inf, or overflow to inf
        problem(line_no, where + ": '" + cell + "' is not a finite number");
        row_ok = false;
      }
      values[e] = v;
    }
    if (!row_ok) continue;
    if (values[0] != row) {
      problem(line_no, "row " + std::to_string(row) + ", column 'n': expected n = " + std::to_string(row) +
                           ", found " + cells[column_of[0]] + " (rows must be n = 0, 1, ..., N in order)");
      continue;
    }
    PlanRow r;
    r.t_s = values[1];
    r.q_m = {values[2], values[3], values[4]};
    r.phi_rad = {values[5], values[6], values[7]};
    r.w.resize(num_elements);
    for (int k = 0; k < num_elements; ++k) r.w[k] = {values[kFixedColumns + 2 * k], values[kFixedColumns + 2 * k + 1]};
    plan.rows.push_back(std::move(r));
  }
  if (rows_seen != num_slots + 1) {
    problem(0, std::to_string(rows_seen) + " data rows, the scenario needs N + 1 = " +
                         std::to_string(num_slots + 1) + " (n = 0.." + std::to_string(num_slots) + ")");
  }
  finish();
  return plan;
}

Plan ReadPlanCsv(const std::string& path, int num_elements, int num_slots, PlanOrigin* origin) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not a plan file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open plan file: " + std::strerror(errno));
  return ParsePlanCsv(in, path, num_elements, num_slots, origin);
}

Plan ReadPlanCsv(const std::string& path, PlanOrigin* origin) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not a plan file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open plan file: " + std::strerror(errno));
  // The shape from the file: beam columns w<i>_re in the header, rows after it.
  std::string line;
  bool header = false;
  int rows = 0, num_elements = 0;
  for (bool first = true; std::getline(in, line); first = false) {
    if (first && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
    if (line.rfind('#', 0) == 0 || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (header) {
      ++rows;
      continue;
    }
    header = true;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
      if (cell.size() > 4 && cell[0] == 'w' && cell.compare(cell.size() - 3, 3, "_re") == 0) ++num_elements;
    }
  }
  if (!header) throw InputError(path + ": the plan file has no header (n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,...)");
  if (num_elements < 1 || rows < 2) {
    throw InputError(path + ": a plan needs beam columns w0_re, w0_im, ... and rows n = 0..N with N >= 1 (found " +
                     std::to_string(num_elements) + " beam columns and " + std::to_string(rows) + " rows)");
  }
  return ReadPlanCsv(path, num_elements, rows - 1, origin);
}

PlanOrigin PlanOriginOf(const Scenario& scenario) { return {scenario.name, ScenarioFingerprint(scenario)}; }

std::string FormatPlanCsv(const Plan& plan, const PlanOrigin* origin) {
  const int k = plan.rows.empty() ? 0 : static_cast<int>(plan.rows.front().w.size());
  std::string out;
  if (origin) {
    // One line whatever the name holds: control characters (a newline would
    // end the comment) become spaces.
    std::string name = origin->scenario_name;
    for (char& c : name) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    }
    out += kOriginPrefix + origin->fingerprint + kOriginSeparator + name + "\n";
  }
  const std::vector<std::string> cols = PlanCsvColumns(k);
  for (size_t c = 0; c < cols.size(); ++c) out += (c ? "," : "") + cols[c];
  out += '\n';
  for (size_t n = 0; n < plan.rows.size(); ++n) {
    const PlanRow& r = plan.rows[n];
    out += std::to_string(n);
    for (double v : {r.t_s, r.q_m.x(), r.q_m.y(), r.q_m.z(), r.phi_rad.x(), r.phi_rad.y(), r.phi_rad.z()}) {
      out += ',';
      AppendNumber(out, v);
    }
    for (int i = 0; i < k; ++i) {
      out += ',';
      AppendNumber(out, r.w[i].real());
      out += ',';
      AppendNumber(out, r.w[i].imag());
    }
    out += '\n';
  }
  return out;
}

void WritePlanCsv(const std::string& path, const Plan& plan, const PlanOrigin* origin) {
  WriteFileAtomically(path, FormatPlanCsv(plan, origin));
}

}  // namespace uavsec
