// uavsec.Scenario: load, paper, from_dict (in uavsec/__init__.py, through
// _from_text), to_dict, to_yaml, replace; the same validation and messages
// as the CLI's scenario files and --set.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "python/bind_common.hpp"
#include "sim/io/report_json.hpp"
#include "sim/io/scenario_settings.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec::python {
namespace {

// A replace() value as --set would spell it: numbers in round-trip form
// (Python's repr), a position as "[x, y, z]".
std::string SettingText(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) {
    throw std::invalid_argument("Scenario.replace: " + key + "=" + py::repr(value).cast<std::string>() +
                                ": a scenario has no true/false keys (docs/scenario.md)");
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  if (py::hasattr(value, "dtype") && py::len(value.attr("shape")) == 0) {  // a numpy scalar
    return py::repr(value.attr("item")()).cast<std::string>();
  }
  if (py::isinstance<py::sequence>(value) || py::hasattr(value, "__array__")) {
    const py::list items = py::module_::import("builtins").attr("list")(value);
    std::string text = "[";
    for (std::size_t i = 0; i < items.size(); ++i) {
      py::object item = items[i];
      if (py::hasattr(item, "item")) item = item.attr("item")();
      text += (i ? ", " : "") + py::repr(item).cast<std::string>();
    }
    return text + "]";
  }
  throw std::invalid_argument("Scenario.replace: " + key + "=" + py::repr(value).cast<std::string>() +
                              ": a number, a string or [x, y, z] is expected");
}

PyScenario Replace(const PyScenario& self, const py::object& changes, const py::kwargs& kwargs) {
  std::vector<ScenarioSetting> settings;
  auto add = [&](const py::handle& key, const py::handle& value) {
    const std::string k = py::str(key).cast<std::string>();
    settings.push_back({k, SettingText(k, value)});
  };
  if (!changes.is_none()) {
    if (!py::isinstance<py::dict>(changes)) {
      throw std::invalid_argument("Scenario.replace: give a dict {\"jammer.power_w\": 5} or keyword arguments");
    }
    for (const auto& [k, v] : changes.cast<py::dict>()) add(k, v);
  }
  for (const auto& [k, v] : kwargs) add(k, v);
  if (settings.empty()) return self;
  Scenario changed = WithScenarioSettings(self.scenario(), settings, self.source() + ": replace");
  return PyScenario(std::move(changed), self.source() + " replace " + DescribeSettings(settings));
}

}  // namespace

void BindScenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", R"(A mission: the radio, the base station, the jammer UAV, user, eve disk,
path loss, flight, propulsion, panel rotation and environment (docs/scenario.md).

Make one with Scenario.paper(), Scenario.load(path) or Scenario.from_dict(d);
it is never changed: replace() returns a new one. Every key is validated
as a scenario file's: bad input raises ValueError with the CLI's message.)")
      .def_static("paper", [] { return PyScenario(PaperScenario(), kBuiltInScenarioName); },
                  "The built-in paper scenario (Table I of the paper; scenarios/paper.yaml).")
      .def_static("load",
                  [](const std::filesystem::path& path) { return PyScenario(LoadScenarioFile(path.string()), path.string()); },
                  py::arg("path"), "A scenario file (YAML); a relative map_file is relative to it.")
      .def_static("_from_text",
                  [](const std::string& text, const std::string& source) {
                    return PyScenario(LoadScenarioYaml(text, source), source);
                  },
                  py::arg("text"), py::arg("source"))
      .def("to_yaml", [](const PyScenario& s) { return ScenarioToYaml(s.scenario()); },
           "The scenario as a YAML file would hold it, every key commented (uavsec scenario show).")
      .def("to_dict", [](const PyScenario& s) { return LoadsJson(ScenarioToJson(s.scenario()).dump()); },
           "Every key, nested by section as in the YAML file (Scenario.from_dict inverts it).")
      .def("replace", &Replace, py::arg("changes") = py::none(),
           R"(A copy with keys changed, named as in the YAML file and --set:
  scenario.replace(**{"jammer.power_w": 5, "eve.nominal_position_m[0]": 120})
  scenario.replace({"mission.num_slots": 20})
The result is validated as a file would be (ValueError naming each problem).)")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario().name; })
      .def_property_readonly("source", &PyScenario::source, "Where it came from, with the keys replace() changed.")
      .def_property_readonly("fingerprint", [](const PyScenario& s) { return ScenarioFingerprint(s.scenario()); },
                             "What plan files record of their scenario (docs/outputs.md).")
      .def_property_readonly("num_slots", [](const PyScenario& s) { return s.scenario().mission.num_slots; })
      .def_property_readonly("num_elements", [](const PyScenario& s) { return s.scenario().num_ma_elements(); },
                             "K = nx * ny, the beam's length.")
      .def_property_readonly("dt_s", [](const PyScenario& s) { return s.scenario().dt_s(); })
      .def_static("keys", &ScenarioKeyPaths, "Every key replace() takes, in schema order.")
      .def("__eq__", [](const PyScenario& a, const PyScenario& b) {
        return ScenarioToYaml(a.scenario()) == ScenarioToYaml(b.scenario());
      })
      .def("__repr__", [](const PyScenario& s) {
        return "<uavsec.Scenario '" + s.scenario().name + "' from " + s.source() + ">";
      });
}

}  // namespace uavsec::python
