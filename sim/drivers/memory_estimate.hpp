#pragma once
/// @file
/// How much memory a command will need, estimated from the scenario before
/// anything is planned, so that a run that cannot fit is refused up front
/// with the estimate instead of being killed by the kernel halfway (issue
/// 17). The model and its calibration (peak RSS measured from 300 to 5 000
/// slots and 4 x 4 to 32 x 32 arrays) are in docs/reliability.md.

#include <string>

#include "models/scenario.hpp"
#include "models/world.hpp"

namespace uavsec {

/// What a command holds at once.
struct MemoryUse {
  int runs_at_once{1};          ///< plans being made, flown and evaluated at the same time (threads or processes)
  int plans_kept{0};            ///< finished plans (path, beams, flown states, per-slot results) held while another runs
  int worst_case_searches{1};   ///< worst-case searches at once (0: the bound only)
  int trial_planners{0};        ///< planners whose plans Monte Carlo trials evaluate (0: no trials)
  void Validate() const;        ///< @throws std::invalid_argument naming the field
};

/// The estimate, by part, in bytes.
struct MemoryEstimate {
  double base_bytes{0.0};        ///< the process, its libraries and fixed tables
  double runs_bytes{0.0};        ///< runs_at_once x the peak of one plan + flight + evaluation
  double kept_bytes{0.0};        ///< plans_kept x a finished plan's results
  double worst_case_bytes{0.0};  ///< the worst-case grid's shared cache + one workspace per search
  double trials_bytes{0.0};      ///< each planner's plan prepared for the trials (shared by the threads)
  double map_bytes{0.0};         ///< the city map's voxels (environment)
  double total_bytes() const;
  /// "3.09 GB (planning, flying and evaluating 3.08 GB)": the total and
  /// each part above 1 %.
  std::string Describe() const;
};

// Calibration (docs/reliability.md, "Resource limits"): one run's peak RSS
// grows by ~420 - 520 B per slot and array element (measured at 4 x 4 to
// 32 x 32, 1 000 - 5 000 slots), and each plan a compare has finished
// holds ~200 B more (its results, and what the allocator keeps); these are
// at or above every measurement.
inline constexpr double kBaseBytes = 24e6;
inline constexpr double kRunBytesPerSlot = 2e3;
inline constexpr double kRunBytesPerSlotElement = 600.0;
inline constexpr double kKeptBytesPerSlot = 1e3;
inline constexpr double kKeptBytesPerSlotElement = 300.0;
inline constexpr double kTrialBytesPerSlotElement = 16.0;

/// "33.5 MB", "3.1 GB", "616 TB" (decimal units, three digits).
std::string FormatBytes(double bytes);

/// The map part from the scenario's boxes and cylinders (before a world is
/// built; a map file is not read).
MemoryEstimate EstimateMemory(const Scenario& scenario, const MemoryUse& use);
/// The map part from the built world's voxels (a map file's included).
MemoryEstimate EstimateMemory(const World& world, const MemoryUse& use);

/// Refuses a command that would not fit: the estimate against
/// `available_bytes`.
/// @throws InputError naming `what` (e.g. "compare"), the estimate by part,
/// the memory available and what to change.
void CheckMemoryFits(const MemoryEstimate& estimate, const MemoryUse& use, const std::string& what,
                     double available_bytes);

/// What this process holds now (/proc/self/statm's resident pages), in
/// bytes: part of its own estimate (the program, a built map), so the
/// CLI compares the estimate with MemAvailable plus this.
double ResidentBytes();

}  // namespace uavsec
