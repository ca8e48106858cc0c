// evaluate, plan, fly and compare: what `uavsec eval`, `plan`, `run` and
// `compare` compute, with the GIL released while they do.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "models/validation.hpp"
#include "planners/registry.hpp"
#include "python/bind_common.hpp"
#include "python/bind_planner.hpp"
#include "python/bind_runs.hpp"
#include "sim/drivers/compare.hpp"
#include "sim/drivers/planner_factory.hpp"
#include "sim/engine.hpp"
#include "sim/evaluator.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_folder.hpp"
#include "sim/io/run_output.hpp"

namespace uavsec::python {
namespace {

// A planner option's value as --option would spell it.
std::string OptionText(const std::string& planner, const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  if (py::hasattr(value, "__fspath__")) return py::str(value.attr("__fspath__")()).cast<std::string>();
  throw std::invalid_argument("planner '" + planner + "': option " + key + "=" + py::repr(value).cast<std::string>() +
                              ": a string, a number" + (key == "init" ? ", a path or a uavsec.Plan" : " or a path") +
                              " is expected");
}

struct OptionsAndInit {
  PlannerOptions options;
  std::optional<Plan> init;  // init=uavsec.Plan
};

OptionsAndInit ReadOptions(const std::string& planner, const py::handle& options) {
  OptionsAndInit out;
  if (options.is_none()) return out;
  if (!py::isinstance<py::dict>(options)) {
    throw std::invalid_argument("planner '" + planner + "': options must be a dict {\"max_iterations\": 5, ...}, got " +
                                py::repr(options).cast<std::string>());
  }
  for (const auto& [k, v] : options.cast<py::dict>()) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "init" && py::isinstance<Plan>(v)) {
      out.init = v.cast<Plan>();
    } else {
      out.options[key] = OptionText(planner, key, v);
    }
  }
  return out;
}

}  // namespace

MadePlanner MakeAnyPlanner(const PyScenario& s, const py::handle& spec, const py::handle& options, std::uint64_t seed) {
  MadePlanner made;
  if (IsPythonPlanner(spec)) {
    const std::string name = PythonPlannerName(spec);
    if (!options.is_none() && py::len(options) > 0) {
      throw std::invalid_argument("planner '" + name + "' is a Python planner: give it its options yourself, not options=");
    }
    made.planner = MakePythonPlanner(spec);
    made.name = name;
    made.object = spec;
    return made;
  }
  if (!py::isinstance<py::str>(spec)) {
    throw std::invalid_argument("a planner is a registered planner's name (uavsec.planners()) or an object with start() "
                                "and command() (a uavsec.Planner), got " + py::repr(spec).cast<std::string>());
  }
  made.name = spec.cast<std::string>();
  OptionsAndInit o = ReadOptions(made.name, options);
  made.options = o.options;
  made.planner = MakePlanner(made.name, o.options, "", s.world());
  if (o.init) {
    made.init = WithTimes(*o.init, s.scenario());
    SetCheckedInitialPlan(*made.planner, *made.init, s.world(), "init plan (a uavsec.Plan)");
    made.options["init"] = "<uavsec.Plan>";
  }
  made.planner->SetSeed(seed);
  return made;
}

std::vector<MadePlanner> MakePlannerList(const PyScenario& s, const py::list& planners, const py::object& options,
                                         std::uint64_t seed, const std::string& call) {
  if (planners.empty()) throw std::invalid_argument(call + ": planners= is empty: give at least one");
  if (!options.is_none() && !py::isinstance<py::dict>(options)) {
    throw std::invalid_argument(call + ": options must be a dict {planner name: {key: value}}");
  }
  const py::dict per_planner = options.is_none() ? py::dict() : options.cast<py::dict>();
  std::vector<MadePlanner> made;
  for (const py::handle spec : planners) {
    const std::string name = IsPythonPlanner(spec) ? PythonPlannerName(spec) : py::str(spec).cast<std::string>();
    const py::object opts = per_planner.contains(name) ? py::object(per_planner[py::str(name)]) : py::object(py::none());
    MadePlanner m = MakeAnyPlanner(s, spec, opts, seed);
    for (const MadePlanner& other : made) {
      if (other.name == m.name) {
        throw InputError(call + ": planner '" + m.name + "' listed twice in planners= (a Python planner's name is "
                         "its `name`, else its class's: give each one its own)");
      }
    }
    made.push_back(std::move(m));
  }
  for (const auto& [k, v] : per_planner) {
    const std::string name = py::str(k).cast<std::string>();
    const bool listed = std::any_of(made.begin(), made.end(), [&](const MadePlanner& m) { return m.name == name; });
    if (!listed) throw std::invalid_argument(call + ": options for '" + name + "', which is not in planners=");
  }
  return made;
}

py::dict RunToPython(const RunResult& r, const PyScenario& s, const MadePlanner& made, const EngineOptions& engine) {
  RunDescription d{s.source(), made.name, made.options, made.python() ? "<python>" : "", engine};
  py::dict out;
  out["name"] = made.name;
  out["status"] = ToString(r.status);
  out["error"] = r.error;
  out["failed_slot"] = r.failed_slot;
  out["commanded"] = r.commanded;
  out["flown"] = r.flown;
  out["slots"] = SlotsCsv(r, s.scenario().dt_s());
  out["iterations"] = IterationsCsv(r);
  out["summary"] = LoadsJson(RunSummaryJson(r, s.scenario(), d).dump());
  out["planning_time_s"] = r.planning_time_s;
  return out;
}

namespace {

// A float of the totals as the JSON file has it: null (None) where not computed.
py::object Number(double v) { return std::isnan(v) ? py::object(py::none()) : py::object(py::float_(v)); }

// What EvaluationToJson writes (sim/io/report_json.cpp), the same keys, built
// directly: the per-slot values as numpy columns, no JSON text in between
// (it cost 20 x the evaluation itself). tests/python/test_evaluate.py holds
// the two to the last digit.
py::dict EvaluationToPython(const Evaluation& ev) {
  py::dict out;
  out["valid"] = ev.valid;
  py::list violations;
  for (const PlanViolation& v : ev.violations) {
    py::dict d;
    d["row"] = v.row;
    d["constraint"] = v.constraint;
    d["detail"] = v.detail;
    violations.append(d);
  }
  out["violations"] = violations;
  if (!ev.valid) return out;
  const auto n = static_cast<py::ssize_t>(ev.slots.size());
  py::dict slots;
  auto real = [&](const char* key, auto field) {
    py::array_t<double> a(n);
    auto m = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) m(i) = field(ev.slots[i]);
    slots[key] = a;
  };
  auto integer = [&](const char* key, auto field) {
    py::array_t<std::int64_t> a(n);
    auto m = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) m(i) = field(ev.slots[i]);
    slots[key] = a;
  };
  using M = const SlotMetrics&;
  integer("n", [](M m) { return m.n; });
  real("t_s", [](M m) { return m.t_s; });
  real("speed_mps", [](M m) { return m.speed_mps; });
  real("propulsion_power_w", [](M m) { return m.propulsion_power_w; });
  real("propulsion_energy_j", [](M m) { return m.propulsion_energy_j; });
  real("rate_user_bps_per_hz", [](M m) { return m.rate_user_bps_per_hz; });
  real("rate_eve_bound_bps_per_hz", [](M m) { return m.rate_eve_bound_bps_per_hz; });
  real("rate_eve_worst_bps_per_hz", [](M m) { return m.rate_eve_worst_bps_per_hz; });
  {
    py::array_t<double> a({n, py::ssize_t{3}});
    auto m = a.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      m(i, 0) = ev.slots[i].worst_eve_position_m.x();
      m(i, 1) = ev.slots[i].worst_eve_position_m.y();
      m(i, 2) = 0.0;
    }
    slots["worst_eve_position_m"] = a;
  }
  real("secrecy_rate_bound_bps_per_hz", [](M m) { return m.secrecy_rate_bound_bps_per_hz; });
  real("secrecy_rate_worst_bps_per_hz", [](M m) { return m.secrecy_rate_worst_bps_per_hz; });
  real("dphi_x_rad", [](M m) { return m.rotation.dphi_x_rad; });
  real("dphi_z_rad", [](M m) { return m.rotation.dphi_z_rad; });
  real("ma_rotation_time_s", [](M m) { return m.rotation.time_s; });
  real("ma_power_w", [](M m) { return m.rotation.power_w; });
  real("ma_energy_j", [](M m) { return m.rotation.energy_j; });
  real("transmit_energy_j", [](M m) { return m.transmit_energy_j; });
  integer("worst_case_evaluations", [](M m) { return m.worst_case_evaluations; });
  integer("jamming_zeros", [](M m) { return m.jamming_zeros; });
  if (n > 0 && !std::isnan(ev.slots[0].rate_eve_certified_bps_per_hz)) {  // with certify only, as in the file
    real("rate_eve_certified_bps_per_hz", [](M m) { return m.rate_eve_certified_bps_per_hz; });
    real("secrecy_rate_certified_bps_per_hz", [](M m) { return m.secrecy_rate_certified_bps_per_hz; });
    py::array_t<bool> a(n);
    auto c = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) c(i) = ev.slots[i].certified;
    slots["certified"] = a;
    integer("certificate_cells", [](M m) { return m.certificate_cells; });
  }
  out["slots"] = slots;
  const EvaluationTotals& t = ev.totals;
  py::dict totals;
  totals["propulsion_energy_j"] = Number(t.propulsion_energy_j);
  totals["ma_energy_j"] = Number(t.ma_energy_j);
  totals["transmit_energy_j"] = Number(t.transmit_energy_j);
  totals["total_energy_j"] = Number(t.total_energy_j);
  totals["secrecy_bound_bit_per_hz"] = Number(t.secrecy_bound_bit_per_hz);
  totals["secrecy_worst_bit_per_hz"] = Number(t.secrecy_worst_bit_per_hz);
  totals["see_bound_bit_per_hz_per_j"] = Number(t.see_bound_bit_per_hz_per_j);
  totals["see_worst_bit_per_hz_per_j"] = Number(t.see_worst_bit_per_hz_per_j);
  totals["max_worst_minus_bound_bps_per_hz"] = Number(t.max_worst_minus_bound_bps_per_hz);
  totals["max_worst_minus_bound_slot"] = t.max_worst_minus_bound_slot;
  if (!std::isnan(t.see_certified_bit_per_hz_per_j)) {
    totals["secrecy_certified_bit_per_hz"] = Number(t.secrecy_certified_bit_per_hz);
    totals["see_certified_bit_per_hz_per_j"] = Number(t.see_certified_bit_per_hz_per_j);
    totals["uncertified_slots"] = t.uncertified_slots;
  }
  out["totals"] = totals;
  return out;
}

py::object Evaluate(const PyScenario& s, const Plan& plan, bool worst_case, bool certify, double gap, long budget) {
  EvaluatorOptions o;
  o.worst_case = worst_case;
  if (certify && !worst_case) throw std::invalid_argument("evaluate: certify=True needs worst_case=True");
  // Named as the caller wrote them (the CLI's --certify-gap and --certify-budget check the same).
  if (!(gap > 0.0) || !std::isfinite(gap)) {
    throw std::invalid_argument("evaluate: certify_gap = " + FieldChecker::Format(gap) + ": must be a number > 0 [bit/s/Hz]");
  }
  if (budget < 1) throw std::invalid_argument("evaluate: certify_budget = " + std::to_string(budget) + ": must be >= 1 cells");
  o.certify = certify;
  o.certificate.gap_bps_per_hz = gap;
  o.certificate.max_cells = budget;
  o.Validate();
  const World& world = s.world();
  const Plan p = WithTimes(plan, s.scenario());
  Evaluation ev;
  {
    py::gil_scoped_release release;
    const Evaluator evaluator(world, o);
    ev = evaluator.Evaluate(p);
  }
  if (!ev.valid) {
    ThrowInvalidPlan("evaluate: the plan is not a valid plan for " + s.source() + " (" +
                         std::to_string(ev.violations.size()) + " violated constraint" +
                         (ev.violations.size() == 1 ? "" : "s") + "); it is not scored:",
                     ev.violations);
  }
  return EvaluationToPython(ev);
}

RunResult Fly(const World& world, Planner& planner, const EngineOptions& o) {
  return RunInterruptible([&] {
    py::gil_scoped_release release;
    const Engine engine(world, o);
    return engine.Run(planner);
  });
}

EngineOptions Options(bool worst_case, bool certify, bool from_hover) {
  if (certify && !worst_case) throw std::invalid_argument("certify=True needs worst_case=True");
  EngineOptions o;
  o.evaluator.worst_case = worst_case;
  o.evaluator.certify = certify;
  o.start_at_first_slot_velocity = !from_hover;
  o.Validate();
  return o;
}

[[noreturn]] void ThrowRunFailed(const RunResult& r, py::dict result) {
  py::module_ core = py::module_::import("uavsec._core");
  // The planner threw or commanded a row that breaks the rules: its failure.
  // The integrator's failure is not the planner's: RuntimeError.
  const bool planner = r.status == RunStatus::kPlannerFailed || r.status == RunStatus::kInfeasibleCommand;
  py::object type = planner ? core.attr("PlannerError") : py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
  py::object error = type(r.error);
  error.attr("result") = result;
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

py::dict PlanWithPlanner(const PyScenario& s, const py::object& planner, const py::object& options, std::uint64_t seed,
                         bool worst_case) {
  MadePlanner made = MakeAnyPlanner(s, planner, options, seed);
  const EngineOptions o = Options(worst_case, false, false);
  const RunResult r = Fly(s.world(), *made.planner, o);
  if (!r.ok()) ThrowRunFailed(r, RunToPython(r, s, made, o));
  py::dict result;
  result["name"] = made.name;
  result["plan"] = r.commanded;
  result["iterations"] = IterationsCsv(r);
  result["planning_time_s"] = r.planning_time_s;
  result["totals"] = EvaluationToPython(r.planned)["totals"];  // summary.json's "planned"
  return result;
}

py::dict FlyAny(const PyScenario& s, const py::object& what, const py::object& options, std::uint64_t seed,
                bool worst_case, bool certify, bool from_hover) {
  MadePlanner made;
  if (py::isinstance<Plan>(what)) {
    if (!options.is_none() && py::len(options) > 0) throw std::invalid_argument("fly: options= is for a planner, not a plan");
    const Plan plan = WithTimes(what.cast<Plan>(), s.scenario());
    const std::vector<PlanViolation> bad = FindPlanViolations(s.world(), plan);
    if (!bad.empty()) {
      ThrowInvalidPlan("fly: the plan is not a valid plan for " + s.source() + " (" + std::to_string(bad.size()) +
                           " violated constraint" + (bad.size() == 1 ? "" : "s") + "); it is not flown:",
                       bad);
    }
    made.planner = MakeReplayPlanner(plan);
    made.name = "plan";
  } else {
    made = MakeAnyPlanner(s, what, options, seed);
  }
  const EngineOptions o = Options(worst_case, certify, from_hover);
  const RunResult r = Fly(s.world(), *made.planner, o);
  py::dict out = RunToPython(r, s, made, o);
  if (!r.ok()) ThrowRunFailed(r, out);
  return out;
}

py::dict Compare(const PyScenario& s, const py::list& planners, const py::object& options, std::uint64_t seed,
                 bool worst_case, bool certify, const std::string& out_dir, bool force) {
  std::vector<MadePlanner> made = MakePlannerList(s, planners, options, seed, "compare");
  const EngineOptions o = Options(worst_case, certify, false);
  std::optional<OutputFolder> folder;
  if (!out_dir.empty()) folder.emplace(OutputFolder::Claim("compare", out_dir, force));
  std::vector<CompareEntry> entries;
  for (MadePlanner& m : made) entries.push_back({std::move(m.planner), m.options, m.python() ? "<python>" : ""});
  const World& world = s.world();  // built (a map file read) with the GIL held
  const Comparison c = RunInterruptible([&] {
    py::gil_scoped_release release;
    return RunComparison(world, entries, o);
  });
  if (folder) {
    WriteComparison(out_dir, c, s.scenario(), s.source(), o);
    folder->Finish();
  }
  py::dict runs;
  for (std::size_t i = 0; i < c.planners.size(); ++i) {
    // made[i]'s planner went to the comparison; its name and options are what is recorded.
    runs[py::str(made[i].name)] = RunToPython(c.planners[i].run, s, made[i], o);
  }
  py::dict result;
  result["table"] = ComparisonCsv(c);
  result["runs"] = runs;
  result["ceiling_see_bit_per_hz_per_j"] = c.ceiling.see_bit_per_hz_per_j;
  result["all_ok"] = c.all_ok();
  return result;
}

}  // namespace

void BindRuns(py::module_& m) {
  m.def("planners", [] {
    py::dict out;
    for (const PlannerEntry& e : BuiltInPlanners()) out[py::str(std::string(e.name))] = std::string(e.description);
    return out;
  }, "The registered planners, {name: description}, sorted by name (uavsec run --list).");
  m.def("_evaluate", &Evaluate, py::arg("scenario"), py::arg("plan"), py::arg("worst_case") = true,
        py::arg("certify") = false, py::arg("certify_gap") = CertificateOptions{}.gap_bps_per_hz,
        py::arg("certify_budget") = CertificateOptions{}.max_cells);
  m.def("_plan", &PlanWithPlanner, py::arg("scenario"), py::arg("planner"), py::arg("options") = py::none(),
        py::arg("seed") = 1, py::arg("worst_case") = false);
  m.def("_fly", &FlyAny, py::arg("scenario"), py::arg("what"), py::arg("options") = py::none(), py::arg("seed") = 1,
        py::arg("worst_case") = true, py::arg("certify") = false, py::arg("from_hover") = false);
  m.def("_compare", &Compare, py::arg("scenario"), py::arg("planners"), py::arg("options") = py::none(),
        py::arg("seed") = 1, py::arg("worst_case") = true, py::arg("certify") = false, py::arg("out") = "",
        py::arg("force") = false);
}

}  // namespace uavsec::python
