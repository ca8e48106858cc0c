#include "tests/fuzz/fuzz_targets.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "planners/registry.hpp"
#include "sim/drivers/sweep.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/map_io.hpp"
#include "sim/io/monte_carlo_output.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/scenario_settings.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "sim/io/sweep_output.hpp"

namespace uavsec::fuzz {
namespace {

// A property broken: a bug, not bad input. libFuzzer keeps the input.
[[noreturn]] void Broken(const std::string& what) {
  std::fprintf(stderr, "fuzz: property broken: %s\n", what.c_str());
  std::abort();
}

std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The readers that take a path get one: a file of this process, rewritten
// for every input (in /dev/shm when there is one: no disk).
std::string TempFile(const std::string& ext, const std::uint8_t* data, std::size_t size) {
  static const std::string dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/uavsec_fuzz." + std::to_string(::getpid()) + ext;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) Broken("cannot write " + path);
  return path;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

void ScenarioYaml(const std::uint8_t* data, std::size_t size) {
  Scenario s;
  try {
    s = LoadScenarioYaml(Text(data, size), "fuzz.yaml");
  } catch (const InputError&) {
    return;
  }
  const std::string text = ScenarioToYaml(s);
  Scenario again;
  try {
    again = LoadScenarioYaml(text, "printed.yaml");
  } catch (const InputError& e) {
    Broken(std::string("a loaded scenario's own YAML does not load: ") + e.what() + "\n" + text);
  }
  if (ScenarioFingerprint(again) != ScenarioFingerprint(s) || ScenarioToYaml(again) != text) {
    Broken("a loaded scenario's YAML reloads to another scenario:\n" + text);
  }
  // The world, as every command builds it (the map file left out: it names
  // another file; the map readers have their own target).
  s.environment.map_file.clear();
  try {
    // As LoadWorld refuses a map beyond the memory available, with a budget
    // that keeps one input within the fuzzer's time limit (~1e6 voxels).
    CheckMapFits(s.environment, 64e6);
    (void)MakeWorld(std::move(s));
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  }
}

void PlanCsv(const std::uint8_t* data, std::size_t size) {
  static const Scenario paper = PaperScenario();
  const int k = paper.num_ma_elements(), n = paper.mission.num_slots;
  std::istringstream in(Text(data, size));
  PlanOrigin origin;
  Plan plan;
  try {
    plan = ParsePlanCsv(in, "fuzz.csv", k, n, &origin);
  } catch (const InputError&) {
    return;
  }
  const std::string text = FormatPlanCsv(plan, origin.fingerprint.empty() ? nullptr : &origin);
  std::istringstream again_in(text);
  Plan again;
  try {
    again = ParsePlanCsv(again_in, "printed.csv", k, n, nullptr);
  } catch (const InputError& e) {
    Broken(std::string("a parsed plan's own CSV does not parse: ") + e.what());
  }
  if (FormatPlanCsv(again, origin.fingerprint.empty() ? nullptr : &origin) != text) {
    Broken("a parsed plan's CSV parses to another plan");
  }
}

void MonteCarloCheckpoint(const std::uint8_t* data, std::size_t size) {
  // The description of tests/fuzz/corpus/monte_carlo_checkpoint's files (a run of
  // `uavsec montecarlo --planners straight,direct --samples 20 --checkpoint`).
  MonteCarloDescription d;
  d.scenario_fingerprint = ScenarioFingerprint(PaperScenario());
  d.mode = "evaluate";
  d.seed = 1;
  d.distribution = "uniform";
  d.planners = {"straight", "direct"};
  const std::string path = TempFile(".ckpt", data, size);
  try {
    std::int64_t n = 0;
    const CheckpointContents c = ReadCheckpoint(path, d, [&](Trial&& t) {
      if (t.scores.size() != d.planners.size()) Broken("a checkpoint trial with the wrong number of scores");
      ++n;
    });
    if (c.trials != n) Broken("ReadCheckpoint counted other trials than it handed on");
    if (c.valid_bytes > size) Broken("ReadCheckpoint's valid_bytes beyond the file");
  } catch (const InputError&) {
  }
}

void SweepCheckpoint(const std::uint8_t* data, std::size_t size) {
  // The description of tests/fuzz/corpus/sweep_checkpoint's files (`uavsec
  // sweep --vary jammer.power_w=1,2,4 --planners straight --bound-only --checkpoint`).
  static const std::string description = [] {
    const std::vector<SweepAxis> axes = {ParseSweepAxis("jammer.power_w=1,2,4")};
    SweepOptions o;
    o.engine.evaluator.worst_case = false;
    return SweepDescription(PaperScenario(), axes, {{"straight", {}, "", {}}}, o);
  }();
  const std::string path = TempFile(".ckpt", data, size);
  try {
    const SweepCheckpointContents c = ReadSweepCheckpoint(path, description, 0, 1, 3);
    if (c.valid_bytes > size) Broken("ReadSweepCheckpoint's valid_bytes beyond the file");
    std::vector<std::string> points;
    for (const auto& [index, line] : c.done) {
      if (index < 0 || index >= 3) Broken("a sweep checkpoint point out of range");
      points.push_back(line);
    }
    // What the outputs make of the points the reader accepted: they must
    // not fail on a record it let through.
    static const std::vector<SweepAxis> axes = {ParseSweepAxis("jammer.power_w=1,2,4")};
    try {
      (void)SweepCsv(axes, points);
      (void)SweepJson(axes, points, "fuzz", nlohmann::json::object());
    } catch (const std::exception& e) {
      Broken(std::string("sweep outputs failed on an accepted checkpoint: ") + e.what());
    }
  } catch (const InputError&) {
  }
}

void MapFile(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  Scenario s = PaperScenario();
  s.environment.map_file = TempFile(data[0] % 2 == 0 ? ".bt" : ".ot", data + 1, size - 1);
  try {
    // A fixed budget, as scenario_yaml's (64 MB: ~1.1 M voxels, ~1 s under
    // ASan): the same verdict on every machine, and no input may take
    // longer than the map it is allowed to build.
    (void)LoadWorld(std::move(s), 64e6);
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  }
}

void PlannerOptions(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> lines = Lines(Text(data, size));
  if (lines.empty()) return;
  uavsec::PlannerOptions options;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t eq = lines[i].find('=');
    if (eq == std::string::npos || eq == 0) continue;
    options.emplace(lines[i].substr(0, eq), lines[i].substr(eq + 1));
  }
  try {
    (void)MakeBuiltInPlanner(lines[0], options);
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  }
}

void VaryAndSet(const std::uint8_t* data, std::size_t size) {
  std::vector<SweepAxis> axes;
  std::vector<ScenarioSetting> settings;
  try {
    for (const std::string& line : Lines(Text(data, size))) {
      if (line.rfind("vary ", 0) == 0) axes.push_back(ParseSweepAxis(line.substr(5)));
      if (line.rfind("set ", 0) == 0) settings.push_back(ParseScenarioSetting(line.substr(4)));
    }
  } catch (const InputError&) {
    return;
  }
  try {
    const Scenario base = WithScenarioSettings(PaperScenario(), settings);
    if (!axes.empty()) {
      for (const SweepPoint& p : BuildSweepPoints(base, axes)) {
        if (!p.scenario.Check().empty()) Broken("a sweep point that passed its checks breaks a rule");
      }
    }
  } catch (const InputError&) {
  }
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {
      {"scenario_yaml", ScenarioYaml},         {"plan_csv", PlanCsv},   {"monte_carlo_checkpoint", MonteCarloCheckpoint},
      {"sweep_checkpoint", SweepCheckpoint},   {"map_file", MapFile},   {"planner_options", PlannerOptions},
      {"vary_and_set", VaryAndSet}};
  return targets;
}

}  // namespace uavsec::fuzz
