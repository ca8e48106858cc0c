// montecarlo and sweep: RunMonteCarloJob and RunSweep, as `uavsec
// montecarlo` and `uavsec sweep` run them (one process; the same files).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "python/bind_common.hpp"
#include "python/bind_planner.hpp"
#include "python/bind_runs.hpp"
#include "sim/drivers/monte_carlo_driver.hpp"
#include "sim/drivers/sweep.hpp"
#include "sim/drivers/planner_factory.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_folder.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "sim/io/sweep_grid.hpp"
#include "sim/io/sweep_output.hpp"

namespace uavsec::python {
namespace {

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

py::dict MonteCarlo(const PyScenario& s, const py::list& planners, const py::object& options, std::int64_t samples,
                    std::uint64_t seed, const std::string& mode, const std::string& distribution, const py::object& sigma,
                    int threads, const std::string& trials, const std::string& out_dir, bool force) {
  const World& world = s.world();
  MonteCarloJob job;
  job.world = &world;
  job.scenario_source = s.source();
  if (trials != "csv" && trials != "none") throw InputError("montecarlo: trials=" + trials + " (valid: csv, none)");
  job.write_trials_csv = trials == "csv";
  MonteCarloOptions& o = job.options;
  if (mode == "evaluate") {
    o.mode = MonteCarloOptions::Mode::kEvaluate;
  } else if (mode == "replan") {
    o.mode = MonteCarloOptions::Mode::kReplan;
  } else {
    throw InputError("montecarlo: mode=" + mode + " (valid: evaluate, replan)");
  }
  if (distribution == "uniform") {
    o.distribution.kind = EveDistribution::Kind::kUniform;
  } else if (distribution == "gaussian") {
    o.distribution.kind = EveDistribution::Kind::kGaussian;
  } else {
    throw InputError("montecarlo: distribution=" + distribution + " (valid: uniform, gaussian)");
  }
  if (!sigma.is_none() && o.distribution.kind != EveDistribution::Kind::kGaussian) {
    throw InputError("montecarlo: sigma_m applies to distribution=\"gaussian\" only");
  }
  const double sigma_m = sigma.is_none() ? EveDistribution{}.sigma_m : sigma.cast<double>();
  o.distribution.sigma_m = sigma_m;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;

  MonteCarloDescription& d = job.description;
  d.scenario_fingerprint = ScenarioFingerprint(s.scenario());
  d.mode = mode;
  d.seed = seed;
  d.distribution = distribution == "uniform" ? "uniform" : "gaussian sigma_m=" + FieldChecker::Format(sigma_m);
  bool any_python = false;
  for (const MadePlanner& made : MakePlannerList(s, planners, options, seed, "montecarlo")) {
    any_python = any_python || made.python();
    std::string id = made.name;
    for (const auto& [k, v] : made.options) id += " " + k + "=" + v;
    if (made.python()) id += " plugin=<python>";
    d.planners.push_back(id);
    // Made again for every replanned trial: a built-in planner from its name
    // and options (no Python object, so that the worker threads need no
    // GIL), a Python one through its object.
    PlannerOptions opts = made.options;
    if (made.init) opts.erase("init");
    job.planners.push_back({made.name, [name = made.name, opts, init = made.init, object = made.object, &world,
                                        seed]() -> std::unique_ptr<Planner> {
                              if (object) return MakePythonPlanner(object);
                              std::unique_ptr<Planner> p = MakePlanner(name, opts, "", world);
                              if (init) SetCheckedInitialPlan(*p, *init, world, "init plan (a uavsec.Plan)");
                              p->SetSeed(seed);
                              return p;
                            }});
  }
  // Replanned trials on several cores run in forked processes, where a
  // Python planner cannot run: its trials run here, one at a time.
  if (any_python && o.mode == MonteCarloOptions::Mode::kReplan) {
    if (threads > 1) {
      throw std::invalid_argument("montecarlo: a Python planner replans in this process: threads=" +
                                  std::to_string(threads) + " is not possible with it (use threads=1)");
    }
    o.threads = 1;
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("montecarlo: ") + e.what());
  }

  // Without out=, the files go to a folder of our own, read back, removed.
  std::optional<std::filesystem::path> temporary;
  if (out_dir.empty()) {
    char name[] = "/tmp/uavsec-montecarlo-XXXXXX";
    if (!::mkdtemp(name)) throw std::runtime_error("montecarlo: cannot make a temporary folder in /tmp");
    temporary = name;
  }
  job.out_dir = temporary ? temporary->string() : out_dir;
  std::optional<OutputFolder> folder;
  py::dict result;
  try {
    RunInterruptible([&] {
      py::gil_scoped_release release;
      return RunMonteCarloJob(
          job, MonteCarloRanks{}, [&] { folder.emplace(OutputFolder::Claim("montecarlo", job.out_dir, force)); }, {});
    });
    folder->Finish();
    const std::filesystem::path dir(job.out_dir);
    result["summary"] = LoadsJson(ReadText(dir / "montecarlo.json"));
    result["trials"] = job.write_trials_csv ? py::object(py::str(ReadText(dir / "trials.csv"))) : py::object(py::none());
  } catch (...) {
    if (temporary) std::filesystem::remove_all(*temporary);
    throw;
  }
  if (temporary) std::filesystem::remove_all(*temporary);
  return result;
}

py::dict Sweep(const PyScenario& s, const std::vector<std::string>& vary, const py::list& planners,
              const py::object& options, std::uint64_t seed, std::int64_t mc_samples, int threads, bool worst_case,
              bool certify) {
  if (vary.empty()) throw std::invalid_argument("sweep: vary= is empty: give at least one KEY=FROM:TO:STEPS axis");
  std::vector<SweepAxis> axes;
  for (const std::string& v : vary) axes.push_back(ParseSweepAxis(v));
  const std::vector<SweepPoint> points = BuildSweepPoints(s.scenario(), axes);
  std::vector<SweepPlanner> list;
  bool any_python = false;
  for (const MadePlanner& made : MakePlannerList(s, planners, options, seed, "sweep")) {  // bad input before any point
    if (made.options.count("init")) throw std::invalid_argument("sweep: init= differs per point's scenario: not in a sweep");
    any_python = any_python || made.python();
    list.push_back({made.name, made.options, made.python() ? "<python>" : "",
                    [object = made.object, name = made.name, o = made.options, seed](const World& w) -> std::unique_ptr<Planner> {
                      if (object) return MakePythonPlanner(object);
                      std::unique_ptr<Planner> p = MakePlanner(name, o, "", w);
                      p->SetSeed(seed);
                      return p;
                    }});
  }
  SweepOptions o;
  if (certify && !worst_case) throw std::invalid_argument("sweep: certify=True needs worst_case=True");
  o.engine.evaluator.worst_case = worst_case;
  o.engine.evaluator.certify = certify;
  o.mc_samples = mc_samples;
  o.seed = seed;
  o.threads = threads;
  // Points on several cores run in forked processes, where a Python planner cannot run.
  if (any_python) {
    if (threads > 1) {
      throw std::invalid_argument("sweep: a Python planner runs in this process: threads=" + std::to_string(threads) +
                                  " is not possible with it (use threads=1)");
    }
    o.threads = 1;
  }
  o.Validate();
  const SweepResults results = RunInterruptible([&] {
    py::gil_scoped_release release;
    const std::vector<World> worlds = BuildSweepWorlds(points, list);
    const std::string description = SweepDescription(s.scenario(), axes, list, o);
    return RunSweep(points, worlds, list, o, description, s.source(), SweepRanks{}, {}, {});
  });
  py::dict out;
  out["table"] = SweepCsv(axes, results.points);
  out["json"] = LoadsJson(SweepJson(axes, results.points, s.source(), SweepRunJson(o)));
  out["failed_runs"] = results.failed_runs;
  return out;
}

}  // namespace

void BindBatch(py::module_& m) {
  m.def("_montecarlo", &MonteCarlo, py::arg("scenario"), py::arg("planners"), py::arg("options") = py::none(),
        py::arg("samples") = 1000, py::arg("seed") = 1, py::arg("mode") = "evaluate",
        py::arg("distribution") = "uniform", py::arg("sigma_m") = py::none(), py::arg("threads") = 0,
        py::arg("trials") = "csv", py::arg("out") = "", py::arg("force") = false);
  m.def("_sweep", &Sweep, py::arg("scenario"), py::arg("vary"), py::arg("planners"), py::arg("options") = py::none(),
        py::arg("seed") = 1, py::arg("mc_samples") = 0, py::arg("threads") = 0, py::arg("worst_case") = true,
        py::arg("certify") = false);
}

}  // namespace uavsec::python
