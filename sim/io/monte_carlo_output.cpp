#include "sim/io/monte_carlo_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_error.hpp"
#include "sim/io/plan_csv.hpp"

namespace uavsec {
namespace {

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ";") + s;
  return out;
}

std::string Hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

}  // namespace

std::string TrialsCsvHeader(const std::vector<std::string>& planners) {
  std::string out = "trial,eve_x_m,eve_y_m,est_x_m,est_y_m";
  for (const std::string& p : planners) {
    out += ",see_bit_per_hz_per_j." + p + ",secrecy_bit_per_hz." + p + ",outage_slots." + p;
  }
  out += '\n';
  return out;
}

void AppendTrialsCsvRow(std::string& out, const Trial& t, bool replan) {
  const double nan = std::nan("");
  out += std::to_string(t.index);
  AppendCsvCell(out, t.eve_m.x());
  AppendCsvCell(out, t.eve_m.y());
  AppendCsvCell(out, replan ? t.estimate_m.x() : nan);
  AppendCsvCell(out, replan ? t.estimate_m.y() : nan);
  for (const TrialScore& s : t.scores) {
    AppendCsvCell(out, s.ok ? s.see_bit_per_hz_per_j : nan);
    AppendCsvCell(out, s.ok ? s.secrecy_bit_per_hz : nan);
    out += ',';
    if (s.ok) out += std::to_string(s.outage_slots);
  }
  out += '\n';
}

std::string MonteCarloJson(const MonteCarloDescription& d, const std::string& source, std::int64_t samples,
                           const std::vector<PlannerStatistics>& stats, int num_slots) {
  nlohmann::json planners = nlohmann::json::array();
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  for (const PlannerStatistics& s : stats) {
    planners.push_back({{"name", s.name},
                        {"trials", s.trials},
                        {"failed_trials", s.failed_trials},
                        {"mean_see_bit_per_hz_per_j", num(s.mean_see)},
                        {"ci95_see_bit_per_hz_per_j", {num(s.ci95_low_see), num(s.ci95_high_see)}},
                        {"sd_see_bit_per_hz_per_j", num(s.sd_see)},
                        {"see_percentiles_bit_per_hz_per_j",
                         {{"p5", num(s.p5_see)}, {"p50", num(s.p50_see)}, {"p95", num(s.p95_see)}}},
                        {"secrecy_percentiles_bit_per_hz",
                         {{"p5", num(s.p5_secrecy)}, {"p50", num(s.p50_secrecy)}, {"p95", num(s.p95_secrecy)}}},
                        {"outage_probability_slot", num(s.outage_slot_probability)},
                        {"outage_probability_mission", num(s.outage_mission_probability)},
                        {"worst_trial",
                         {{"trial", s.worst_trial},
                          {"see_bit_per_hz_per_j", num(s.worst_see)},
                          {"eve_m", {s.worst_eve_m.x(), s.worst_eve_m.y(), 0.0}}}},
                        {"bound_see_bit_per_hz_per_j", num(s.bound_see)},
                        {"see_cdf", {{"see_bit_per_hz_per_j", s.cdf_see}, {"fraction", s.cdf_fraction}}}});
  }
  const nlohmann::json j = {{"scenario", source},
                            {"scenario_fingerprint", d.scenario_fingerprint},
                            {"mode", d.mode},
                            {"samples", samples},
                            {"seed", d.seed},
                            {"distribution", d.distribution},
                            {"num_slots", num_slots},
                            {"planners", planners}};
  return j.dump(2) + "\n";
}

namespace {

std::string CheckpointHeader(const MonteCarloDescription& d) {
  std::string out = "uavsec-montecarlo-checkpoint 2\n";
  out += "scenario " + d.scenario_fingerprint + "\n";
  out += "mode " + d.mode + "\n";
  out += "seed " + std::to_string(d.seed) + "\n";
  out += "distribution " + d.distribution + "\n";
  out += "planners " + Join(d.planners) + "\n";
  return out;
}

void AppendCheckpointLine(std::string& out, const Trial& t) {
  out += std::to_string(t.index) + " " + Hex(t.eve_m.x()) + " " + Hex(t.eve_m.y()) + " " + Hex(t.estimate_m.x()) +
         " " + Hex(t.estimate_m.y());
  for (const TrialScore& s : t.scores) {
    out += " " + std::to_string(s.ok ? 1 : 0) + " " + Hex(s.see_bit_per_hz_per_j) + " " + Hex(s.secrecy_bit_per_hz) +
           " " + std::to_string(s.outage_slots);
  }
  out += "\n";
}

[[noreturn]] void FailWrite(const std::string& what, const std::string& path, int err) {
  ThrowCannotWrite(path, what, err, "checkpoint ");
}

}  // namespace

std::string CheckpointText(const MonteCarloDescription& d, const std::vector<Trial>& trials) {
  std::string out = CheckpointHeader(d);
  for (const Trial& t : trials) AppendCheckpointLine(out, t);
  return out;
}

CheckpointWriter::CheckpointWriter(std::string path, const MonteCarloDescription& d, std::uint64_t keep_bytes)
    : path_(std::move(path)), header_(CheckpointHeader(d)) {
  if (keep_bytes == 0) return;
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) FailWrite("open", path_, errno);
  // A torn last line (a kill in the middle of a write) is cut off.
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    FailWrite("truncate", path_, err);
  }
  // Continued by this run: an output folder that holds it keeps it
  // (sim/io/output_folder.hpp removes what a run did not write).
  RecordFileWritten(path_);
}

CheckpointWriter::~CheckpointWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointWriter::Append(const Trial& t) { AppendCheckpointLine(buffer_, t); }

void CheckpointWriter::Flush() {
  if (buffer_.empty()) return;
  if (fd_ < 0) {
    // A new file appears whole, header and first trials together.
    WriteFileAtomically(path_, header_ + buffer_);
    buffer_.clear();
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) FailWrite("open", path_, errno);
    return;
  }
  const char* p = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t put = ::write(fd_, p, left);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) FailWrite("write", path_, put == 0 ? ENOSPC : errno);
    p += put;
    left -= static_cast<std::size_t>(put);
  }
  if (::fdatasync(fd_) != 0) FailWrite("sync", path_, errno);
  buffer_.clear();
}

CheckpointContents ReadCheckpoint(const std::string& path, const MonteCarloDescription& d,
                                  const std::function<void(Trial&&)>& sink) {
  CheckpointContents got;
  if (!std::filesystem::exists(path)) return got;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("checkpoint " + path + ": cannot be read");
  std::string line;
  // One line; false at the end or at an unterminated (torn) last line.
  auto next = [&] {
    if (!std::getline(in, line)) return false;
    if (in.eof()) {  // no newline after it: a write the kill cut short
      got.torn_tail = true;
      return false;
    }
    got.valid_bytes += line.size() + 1;
    return true;
  };
  auto expect = [&](const std::string& key, const std::string& want, const std::string& what) {
    if (!next() || line.rfind(key + " ", 0) != 0) {
      throw InputError("checkpoint " + path + ": not a uavsec Monte Carlo checkpoint (no '" + key + "' line)");
    }
    const std::string value = line.substr(key.size() + 1);
    if (value != want) {
      throw InputError("checkpoint " + path + " was written for another " + what + " (" + value + ", now " + want +
                       "); remove it or use another --checkpoint file");
    }
  };
  // Format 1 (rewritten whole, sorted) has the same lines; the driver
  // refuses one with gaps in its share.
  if (!next() || (line != "uavsec-montecarlo-checkpoint 2" && line != "uavsec-montecarlo-checkpoint 1")) {
    throw InputError("checkpoint " + path + ": not a uavsec Monte Carlo checkpoint");
  }
  expect("scenario", d.scenario_fingerprint, "scenario (fingerprint)");
  expect("mode", d.mode, "mode");
  expect("seed", std::to_string(d.seed), "seed");
  expect("distribution", d.distribution, "distribution");
  expect("planners", Join(d.planners), "planner list or options");
  int row = 6;
  auto bad = [&](const std::string& why) {
    return InputError("checkpoint " + path + ": line " + std::to_string(row) + " " + why +
                      " (a damaged file: remove it to start over)");
  };
  // Every token must be a whole number of its kind: strtod stopping early
  // (or at an empty token) means damage, not a zero.
  auto real = [&](const std::string& token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0') throw bad("has '" + token + "' where a number belongs");
    return v;
  };
  std::int64_t previous = -1;
  while (next()) {
    ++row;
    std::istringstream ss(line);
    Trial t;
    std::string ex, ey, sx, sy;
    if (!(ss >> t.index >> ex >> ey >> sx >> sy)) throw bad("is malformed");
    if (t.index <= previous) throw bad("repeats or reorders trial " + std::to_string(t.index));
    previous = t.index;
    t.eve_m = {real(ex), real(ey)};
    t.estimate_m = {real(sx), real(sy)};
    for (std::size_t k = 0; k < d.planners.size(); ++k) {
      int ok = 0;
      std::string see, secrecy;
      TrialScore s;
      if (!(ss >> ok >> see >> secrecy >> s.outage_slots) || (ok != 0 && ok != 1)) throw bad("is malformed");
      s.ok = ok == 1;
      s.see_bit_per_hz_per_j = real(see);
      s.secrecy_bit_per_hz = real(secrecy);
      t.scores.push_back(s);
    }
    std::string extra;
    if (ss >> extra) throw bad("has more fields than the planners need");
    ++got.trials;
    if (sink) sink(std::move(t));
  }
  if (in.bad()) throw InputError("checkpoint " + path + ": read error");
  return got;
}

}  // namespace uavsec
