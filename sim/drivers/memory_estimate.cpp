#include "sim/drivers/memory_estimate.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "models/environment.hpp"
#include "models/worst_case.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
std::string FormatBytes(double b) {
  char s[32];
  if (b >= 1e12) {
    std::snprintf(s, sizeof s, "%.3g TB", b / 1e12);
  } else if (b >= 1e9) {
    std::snprintf(s, sizeof s, "%.3g GB", b / 1e9);
  } else {
    std::snprintf(s, sizeof s, "%.3g MB", b / 1e6);
  }
  return s;
}

void MemoryUse::Validate() const {
  const std::pair<const char*, int> fields[] = {{"runs_at_once", runs_at_once},
                                                {"plans_kept", plans_kept},
                                                {"worst_case_searches", worst_case_searches},
                                                {"trial_planners", trial_planners}};
  for (const auto& [name, value] : fields) {
    if (value < 0) throw std::invalid_argument(std::string("MemoryUse::") + name + " = " + std::to_string(value) + ": must be >= 0");
  }
}

double MemoryEstimate::total_bytes() const {
  return base_bytes + runs_bytes + kept_bytes + worst_case_bytes + trials_bytes + map_bytes;
}

std::string MemoryEstimate::Describe() const {
  const double total = total_bytes();
  std::string s = FormatBytes(total);
  const std::pair<const char*, double> parts[] = {{"planning, flying and evaluating", runs_bytes},
                                                  {"finished plans", kept_bytes},
                                                  {"worst-case grid", worst_case_bytes},
                                                  {"Monte Carlo trials", trials_bytes},
                                                  {"map", map_bytes},
                                                  {"program", base_bytes}};
  std::string list;
  for (const auto& [name, bytes] : parts) {
    if (bytes < 0.01 * total) continue;
    list += (list.empty() ? "" : ", ") + std::string(name) + " " + FormatBytes(bytes);
  }
  return list.empty() ? s : s + " (" + list + ")";
}

MemoryEstimate EstimateMemory(const World& world, const MemoryUse& use) {
  MemoryEstimate e = EstimateMemory(world.scenario(), use);
  const Environment* map = world.environment();
  e.map_bytes = map ? static_cast<double>(map->occupied_voxels()) * kMapBytesPerVoxel : 0.0;
  return e;
}

double ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  double size = 0.0, resident = 0.0;
  if (!(in >> size >> resident)) return 0.0;
  const long page = ::sysconf(_SC_PAGE_SIZE);
  return resident * static_cast<double>(page > 0 ? page : 4096);
}

MemoryEstimate EstimateMemory(const Scenario& scenario, const MemoryUse& use) {
  use.Validate();
  const double slots = scenario.mission.num_slots;
  const double elements = static_cast<double>(scenario.jammer.nx) * scenario.jammer.ny;
  MemoryEstimate e;
  e.base_bytes = kBaseBytes;
  e.runs_bytes = use.runs_at_once * slots * (kRunBytesPerSlot + kRunBytesPerSlotElement * elements);
  e.kept_bytes = use.plans_kept * slots * (kKeptBytesPerSlot + kKeptBytesPerSlotElement * elements);
  if (use.worst_case_searches > 0) {
    const double cells = WorstCaseSearch::GridCells(scenario);
    e.worst_case_bytes = cells * (WorstCaseSearch::kCacheBytesPerCell +
                                  use.worst_case_searches * WorstCaseSearch::kWorkspaceBytesPerCell);
  }
  e.trials_bytes = use.trial_planners * slots * kTrialBytesPerSlotElement * elements;
  e.map_bytes = scenario.environment.EstimatedVoxels() * kMapBytesPerVoxel;
  return e;
}

void CheckMemoryFits(const MemoryEstimate& e, const MemoryUse& use, const std::string& what,
                     double available_bytes) {
  if (e.total_bytes() <= available_bytes) return;
  std::string change = "fewer slots (mission.num_slots), a smaller array (jammer.nx, jammer.ny)";
  if (use.runs_at_once > 1) change += ", fewer --threads";
  if (use.plans_kept > 0) change += ", fewer --planners";
  if (e.map_bytes > 0.1 * e.total_bytes()) change += ", a coarser map (environment.resolution_m)";
  throw InputError(what + ": this run needs about " + e.Describe() + " of memory; " + FormatBytes(available_bytes) +
                   " are available: " + change + ", or a machine with more memory");
}

}  // namespace uavsec
