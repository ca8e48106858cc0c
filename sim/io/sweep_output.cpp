#include "sim/io/sweep_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_error.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/linked_libraries.hpp"

namespace uavsec {
namespace {

constexpr const char* kCheckpointMagic = "uavsec sweep checkpoint 1";
// compare.csv's columns that measure the run, not its result: run-info.json.
const std::set<std::string> kTimingColumns = {"planning_time_s", "wall_time_s"};

// A whole cell as a finite number (the cells are AppendCsvCell's exact numbers).
bool CellNumber(const std::string& text, double& out) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return !text.empty() && r.ec == std::errc() && r.ptr == text.data() + text.size() && std::isfinite(out);
}

// A setting's value in JSON: a number where it is one, else its text.
nlohmann::json ValueJson(const std::string& text) {
  double v = 0.0;
  if (CellNumber(text, v)) return v;
  return text;
}

std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

CsvTable ParseCsv(const std::string& text) {
  CsvTable t;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (first) {
      t.header = CsvCells(line);
      first = false;
    } else {
      t.rows.push_back(CsvCells(line));
    }
  }
  return t;
}

const std::vector<std::pair<const char*, const char*>>& McColumns() {
  static const std::vector<std::pair<const char*, const char*>> cols = {
      {"mc_trials", "trials"},
      {"mc_mean_see_bit_per_hz_per_j", "mean_see"},
      {"mc_ci95_low_see_bit_per_hz_per_j", "ci95_low_see"},
      {"mc_ci95_high_see_bit_per_hz_per_j", "ci95_high_see"},
      {"mc_sd_see_bit_per_hz_per_j", "sd_see"},
      {"mc_p5_see_bit_per_hz_per_j", "p5_see"},
      {"mc_p50_see_bit_per_hz_per_j", "p50_see"},
      {"mc_p95_see_bit_per_hz_per_j", "p95_see"},
      {"mc_worst_see_bit_per_hz_per_j", "worst_see"},
      {"mc_outage_mission_probability", "outage_mission_probability"}};
  return cols;
}

// What is wrong with a point's record, or "" if every field the outputs
// read (SweepCsv, SweepJson) is there with its type: a checkpoint line is
// read back by code that trusts it. An integer must be a JSON integer: a
// float such as 1e110 read as int is undefined behaviour (found by
// fuzz_sweep_checkpoint).
std::string PointRecordProblem(const nlohmann::json& j, std::size_t num_points) {
  if (!j.is_object()) return "not a JSON object";
  if (!j.contains("index") || !j["index"].is_number_integer()) return "no integer \"index\"";
  if (!j.contains("csv") || !j["csv"].is_string()) return "no \"csv\" text";
  if (!j.contains("ceiling_bit_per_hz_per_j") || !j["ceiling_bit_per_hz_per_j"].is_number()) {
    return "no number \"ceiling_bit_per_hz_per_j\"";
  }
  if (!j.contains("planners") || !j["planners"].is_array()) return "no \"planners\" list";
  // nlohmann reads a non-negative integer as unsigned, a negative one as signed.
  const nlohmann::json& index = j["index"];
  if (!index.is_number_unsigned() || index.get<std::uint64_t>() >= num_points) {
    return "point " + index.dump() + " out of range";
  }
  const CsvTable t = ParseCsv(j["csv"].get<std::string>());
  if (t.rows.size() != j["planners"].size()) return "the csv's rows and the planners differ in number";
  for (const nlohmann::json& q : j["planners"]) {
    if (!q.is_object()) return "a planner entry that is not an object";
    if (q.contains("error") && !q["error"].is_string()) return "a planner's \"error\" that is not text";
    if (!q.contains("mc") || q["mc"].is_null()) continue;
    const nlohmann::json& m = q["mc"];
    if (!m.is_object()) return "a planner's \"mc\" that is not an object";
    for (const auto& [name, key] : McColumns()) {
      if (!m.contains(key)) return std::string("a planner's \"mc\" without \"") + key + "\"";
      const bool ok = std::string(key) == "trials" ? m[key].is_number_integer() : m[key].is_number() || m[key].is_null();
      if (!ok) return std::string("a planner's \"mc\" \"") + key + "\" of the wrong type";
    }
  }
  return "";
}

}  // namespace

SweepCheckpointContents ReadSweepCheckpoint(const std::string& path, const std::string& description, int rank,
                                            int ranks, std::size_t num_points) {
  SweepCheckpointContents st;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (std::filesystem::exists(path)) throw InputError("checkpoint " + path + ": cannot be read: " + std::strerror(errno));
    return st;
  }
  std::ostringstream all;
  all << in.rdbuf();
  const std::string text = all.str();
  std::size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string& line) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) return false;  // none, or a torn tail
    line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!next_line(line) || line != kCheckpointMagic) {
    throw InputError("checkpoint " + path + ": not a uavsec sweep checkpoint (remove it, or give another --checkpoint)");
  }
  if (!next_line(line) || line != description) {
    throw InputError("checkpoint " + path + ": written by another sweep (other scenario, --vary, planners, options, "
                     "--mc-samples or --seed); remove it to start over");
  }
  st.valid_bytes = pos;
  while (next_line(line)) {
    nlohmann::json j;
    std::string problem;
    try {
      j = nlohmann::json::parse(line);
      problem = PointRecordProblem(j, num_points);
    } catch (const nlohmann::json::exception& e) {
      problem = e.what();
    }
    if (!problem.empty()) {
      throw InputError("checkpoint " + path + ":" + std::to_string(line_no) + ": not a point's result (" + problem +
                       "); remove the file to start over");
    }
    const int index = j["index"].get<int>();  // in [0, num_points): PointRecordProblem
    if (index % ranks != rank || st.done.count(index)) {
      throw InputError("checkpoint " + path + ":" + std::to_string(line_no) + ": point " + std::to_string(index) +
                       " does not belong here (or twice); remove the file to start over");
    }
    st.done.emplace(index, line);
    st.valid_bytes = pos;
  }
  return st;
}

SweepCheckpointWriter::SweepCheckpointWriter(std::string path, const std::string& description, std::uint64_t keep_bytes)
    : path_(std::move(path)), header_(std::string(kCheckpointMagic) + "\n" + description + "\n") {
  if (path_.empty() || keep_bytes == 0) return;
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) Fail("open", errno);
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0) Fail("truncate", errno);
  if (::lseek(fd_, 0, SEEK_END) < 0) Fail("seek", errno);
  RecordFileWritten(path_);
}

SweepCheckpointWriter::~SweepCheckpointWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void SweepCheckpointWriter::Append(const std::string& line) {
  if (path_.empty()) return;
  if (fd_ < 0) {
    // A new file appears whole, with its first point.
    WriteFileAtomically(path_, header_ + line + "\n");
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) Fail("open", errno);
    return;
  }
  const std::string piece = line + "\n";
  for (std::size_t off = 0; off < piece.size();) {
    const ssize_t n = ::write(fd_, piece.data() + off, piece.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail("write", n == 0 ? ENOSPC : errno);
    off += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd_) != 0) Fail("sync", errno);
}

void SweepCheckpointWriter::Fail(const char* operation, int err) const {
  ThrowCannotWrite(path_, operation, err, "checkpoint ");
}

namespace {

// A CSV cell for a setting's value: quoted if it holds a comma or a quote
// (a whole position, "[100,50,0]").
std::string CsvText(const std::string& v) {
  if (v.find_first_of(",\"") == std::string::npos) return v;
  std::string out = "\"";
  for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<std::string>& points) {
  // The columns: the widest compare.csv header of all points (compare adds
  // the certificate's two columns only where a planner was certified), by name.
  std::vector<nlohmann::json> parsed;
  std::vector<CsvTable> tables;
  std::vector<std::string> columns;
  bool mc = false;
  for (const std::string& text : points) {
    parsed.push_back(nlohmann::json::parse(text));
    tables.push_back(ParseCsv(parsed.back().at("csv").get<std::string>()));
    if (tables.back().header.size() > columns.size()) columns = tables.back().header;
    for (const nlohmann::json& r : parsed.back().at("planners")) mc = mc || r.contains("mc");
  }
  std::string out;
  for (const SweepAxis& a : axes) {
    for (const std::string& k : a.keys) out += CsvText(k) + ",";
  }
  out += "point";
  for (const std::string& h : columns) {
    if (!kTimingColumns.count(h)) out += "," + h;
  }
  out += ",ceiling_bit_per_hz_per_j";
  if (mc) {
    for (const auto& [name, key] : McColumns()) out += std::string(",") + name;
  }
  out += "\n";
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    const nlohmann::json& p = parsed[i];
    const CsvTable& t = tables[i];
    const nlohmann::json& runs = p.at("planners");
    // The point's values, as given (axis order = the settings' order).
    std::string values;
    const int index = p.at("index").get<int>();
    for (const ScenarioSetting& v : SweepPointSettings(axes, static_cast<std::size_t>(index))) values += CsvText(v.value) + ",";
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      out += values + std::to_string(index);
      for (const std::string& h : columns) {
        if (kTimingColumns.count(h)) continue;
        const auto at = std::find(t.header.begin(), t.header.end(), h);
        const std::size_t c = static_cast<std::size_t>(at - t.header.begin());
        out += "," + (at != t.header.end() && c < t.rows[r].size() ? t.rows[r][c] : std::string());
      }
      AppendCsvCell(out, p.at("ceiling_bit_per_hz_per_j").get<double>());
      if (mc) {
        const nlohmann::json& m = runs.at(r).contains("mc") ? runs.at(r).at("mc") : nlohmann::json();
        for (const auto& [name, key] : McColumns()) {
          if (m.is_null()) {
            out += ",";
          } else if (std::string(key) == "trials") {
            out += "," + std::to_string(m.at(key).get<std::int64_t>());
          } else {
            AppendCsvCell(out, m.at(key).is_null() ? std::nan("") : m.at(key).get<double>());
          }
        }
      }
      out += "\n";
    }
  }
  return out;
}

std::string SweepJson(const std::vector<SweepAxis>& axes, const std::vector<std::string>& points,
                      const std::string& source, const nlohmann::json& run) {
  nlohmann::json root = {{"uavsec_version", UAVSEC_VERSION},
                         {"linear_algebra", LinearAlgebraJson()},
                         {"scenario", source}};
  root.update(run);
  nlohmann::json& ax = root["axes"] = nlohmann::json::array();
  for (const SweepAxis& a : axes) {
    nlohmann::json values = nlohmann::json::array();
    for (const std::vector<std::string>& v : a.values) {
      nlohmann::json row = nlohmann::json::array();
      for (const std::string& s : v) row.push_back(ValueJson(s));
      values.push_back(std::move(row));
    }
    ax.push_back({{"keys", a.keys}, {"values", values}});
  }
  nlohmann::json& pts = root["points"] = nlohmann::json::array();
  for (const std::string& text : points) {
    const nlohmann::json p = nlohmann::json::parse(text);
    const CsvTable t = ParseCsv(p.at("csv").get<std::string>());
    const int index = p.at("index").get<int>();
    nlohmann::json settings = nlohmann::json::object();
    for (const ScenarioSetting& v : SweepPointSettings(axes, static_cast<std::size_t>(index))) settings[v.key] = ValueJson(v.value);
    nlohmann::json planners = nlohmann::json::array();
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      nlohmann::json q = nlohmann::json::object();
      for (std::size_t c = 0; c < t.header.size() && c < t.rows[r].size(); ++c) {
        const std::string& h = t.header[c];
        const std::string& v = t.rows[r][c];
        if (kTimingColumns.count(h)) continue;
        double x = 0.0;
        if (h == "planner" || h == "status") q[h == "planner" ? "name" : h] = v;
        else if (v.empty()) q[h] = nullptr;
        else if (CellNumber(v, x)) q[h] = x;
        else q[h] = v;
      }
      const nlohmann::json& planned = p.at("planners").at(r);
      if (planned.contains("error")) q["error"] = planned.at("error");
      if (planned.contains("mc")) q["mc"] = planned.at("mc");
      planners.push_back(std::move(q));
    }
    pts.push_back({{"index", index},
                   {"settings", settings},
                   {"ceiling_bit_per_hz_per_j", p.at("ceiling_bit_per_hz_per_j")},
                   {"planners", planners}});
  }
  return root.dump(2) + "\n";
}

std::string SweepRunInfo(const std::vector<std::string>& points, double wall_time_s, int workers_per_rank, int ranks,
                         std::int64_t resumed_points) {
  nlohmann::json root = {{"uavsec_version", UAVSEC_VERSION},
                         {"wall_time_s", wall_time_s},
                         {"workers_per_rank", workers_per_rank},
                         {"ranks", ranks},
                         {"resumed_points", resumed_points}};
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) == 0) root["host"] = host;
  nlohmann::json& pts = root["points"] = nlohmann::json::array();
  for (const std::string& text : points) {
    const nlohmann::json p = nlohmann::json::parse(text);
    nlohmann::json runs = nlohmann::json::array();
    for (const nlohmann::json& r : p.at("planners")) {
      runs.push_back({{"name", r.at("name")}, {"planning_time_s", r.at("planning_time_s")}, {"wall_time_s", r.at("wall_time_s")}});
    }
    pts.push_back({{"index", p.at("index")}, {"planners", runs}});
  }
  return root.dump(2) + "\n";
}


}  // namespace uavsec
