#pragma once
/// @file
/// The plan file of the conventions, for exchange with any other tool:
/// header `n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,...,w{K-1}_re,w{K-1}_im`,
/// rows n = 0..N. Columns are matched by name (any order is read; the
/// canonical order is written); numbers are written with 17 significant
/// digits so every double round-trips.

#include <istream>
#include <string>
#include <vector>

#include "models/plan.hpp"

namespace uavsec {

/// The canonical header columns for a K-element beam.
std::vector<std::string> PlanCsvColumns(int num_elements);

/// Parses a plan with `num_elements` beam entries and `num_slots` + 1 rows.
/// @param source file name used in messages.
/// @throws InputError naming the source, line, row and column: missing,
/// unknown or duplicate column, wrong cell count, non-numeric or non-finite
/// cell, n not equal to the row index, wrong row count.
Plan ParsePlanCsv(std::istream& in, const std::string& source, int num_elements, int num_slots);

/// Reads a plan file; @throws InputError if unreadable or malformed.
Plan ReadPlanCsv(const std::string& path, int num_elements, int num_slots);

/// The plan as CSV text. Every row must have the same beam size.
std::string FormatPlanCsv(const Plan& plan);

/// Appends ",<v>" in round-trip form (%.17g), or only "," for NaN (a value
/// that was not computed): the number format of every CSV uavsec writes.
void AppendCsvCell(std::string& out, double v);

/// Writes atomically (sim/io/atomic_file.hpp).
void WritePlanCsv(const std::string& path, const Plan& plan);

}  // namespace uavsec
