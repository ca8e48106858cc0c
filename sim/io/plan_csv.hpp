#pragma once
/// @file
/// The plan file of the conventions, for exchange with any other tool:
/// header `n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,...,w{K-1}_re,w{K-1}_im`,
/// rows n = 0..N. Columns are matched by name (any order is read; the
/// canonical order is written); numbers are written with 17 significant
/// digits so every double round-trips.

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "models/plan.hpp"
#include "models/scenario.hpp"

namespace uavsec {

/// Which scenario a plan was made for: uavsec writes it as the file's first
/// line, a comment ("# uavsec plan for scenario fingerprint F; name: N");
/// readers skip every line that starts with '#', so plans from other tools
/// (without it) load too.
struct PlanOrigin {
  std::string scenario_name;
  std::string fingerprint;  ///< ScenarioFingerprint (sim/io/scenario_yaml.hpp)
};
PlanOrigin PlanOriginOf(const Scenario& scenario);

/// At most this many problems are listed when a plan file is malformed.
inline constexpr std::size_t kMaxPlanProblems = 20;

/// The canonical header columns for a K-element beam.
std::vector<std::string> PlanCsvColumns(int num_elements);

/// Parses a plan with `num_elements` beam entries and `num_slots` + 1 rows;
/// `origin`, if given, gets the origin line's contents (left as it is when
/// the file has none).
/// @param source file name used in messages.
/// @throws InputError listing every problem (up to kMaxPlanProblems), each
/// naming the source, line, row and column: unknown (with the column it
/// most likely is), missing or duplicate column, wrong cell count,
/// non-numeric or non-finite cell, n not equal to the row index, wrong row
/// count.
Plan ParsePlanCsv(std::istream& in, const std::string& source, int num_elements, int num_slots,
                  PlanOrigin* origin = nullptr);

/// Reads a plan file; @throws InputError if unreadable or malformed.
Plan ReadPlanCsv(const std::string& path, int num_elements, int num_slots, PlanOrigin* origin = nullptr);

/// Reads a plan file of any shape: K from its beam columns, N from its rows
/// (for a reader without a scenario, such as Plan.from_csv in Python).
/// @throws InputError if unreadable or malformed.
Plan ReadPlanCsv(const std::string& path, PlanOrigin* origin = nullptr);
/// The plan as CSV text, with the origin line first if `origin` is given.
/// Every row must have the same beam size.
std::string FormatPlanCsv(const Plan& plan, const PlanOrigin* origin = nullptr);

/// Appends ",<v>" in round-trip form (%.17g), or only "," for NaN (a value
/// that was not computed): the number format of every CSV uavsec writes.
void AppendCsvCell(std::string& out, double v);

/// Writes atomically (sim/io/atomic_file.hpp).
void WritePlanCsv(const std::string& path, const Plan& plan, const PlanOrigin* origin = nullptr);

}  // namespace uavsec
