#include "sim/io/plan_csv.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

#include "planners/direct_path.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

Plan RandomPlan(int n_slots, int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Plan p;
  for (int n = 0; n <= n_slots; ++n) {
    PlanRow r;
    r.t_s = n * 0.1 + g(rng) * 1e-3;
    r.q_m = {g(rng) * 100, g(rng) * 1e-7, 50 + g(rng)};
    r.phi_rad = {g(rng), 0.0, -g(rng) * 1e-300};
    r.w.resize(k);
    for (auto& w : r.w) w = {g(rng) / 3.0, g(rng) * 1e10};
    p.rows.push_back(r);
  }
  return p;
}

std::string ErrorOf(const std::string& csv, int k, int n_slots) {
  std::istringstream in(csv);
  try {
    ParsePlanCsv(in, "p.csv", k, n_slots);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

TEST(PlanCsvTest, HeaderFollowsTheConvention) {
  const Plan p = DirectPathPlan(PaperScenario());
  const std::string csv = FormatPlanCsv(p);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,w1_re,w1_im,w2_re,w2_im,w3_re,w3_im,w4_re,w4_im,w5_re,w5_im,"
            "w6_re,w6_im,w7_re,w7_im,w8_re,w8_im,w9_re,w9_im,w10_re,w10_im,w11_re,w11_im,w12_re,w12_im,w13_re,"
            "w13_im,w14_re,w14_im,w15_re,w15_im");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 42);  // header + rows 0..40
}

TEST(PlanCsvTest, RoundTripIsBitExact) {
  const Plan p = RandomPlan(7, 4, 3);
  std::istringstream in(FormatPlanCsv(p));
  const Plan back = ParsePlanCsv(in, "rt", 4, 7);
  ASSERT_EQ(back.rows.size(), p.rows.size());
  for (size_t n = 0; n < p.rows.size(); ++n) {
    EXPECT_EQ(back.rows[n].t_s, p.rows[n].t_s);
    EXPECT_EQ(back.rows[n].q_m, p.rows[n].q_m);
    EXPECT_EQ(back.rows[n].phi_rad, p.rows[n].phi_rad);
    EXPECT_EQ(back.rows[n].w, p.rows[n].w);
  }
}

TEST(PlanCsvTest, ColumnsAreMatchedByNameWithWhitespaceAndCrLf) {
  const std::string csv =
      "t, n ,x,y,z,phi_x,phi_y,phi_z,w0_im,w0_re\r\n"
      "0,0,1,2,3,0,0,0,0,0\r\n"
      "1.5,1,4,5,6,0.1,0,0.2,-0.5,0.25\r\n\r\n";
  std::istringstream in(csv);
  const Plan p = ParsePlanCsv(in, "p.csv", 1, 1);
  EXPECT_EQ(p.rows[1].t_s, 1.5);
  EXPECT_EQ(p.rows[1].w[0], std::complex<double>(0.25, -0.5));
}

TEST(PlanCsvTest, MalformedFilesNameRowAndColumn) {
  const std::string header = "n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im\n";
  const std::string row0 = "0,0,1,2,3,0,0,0,0,0\n";
  EXPECT_EQ(ErrorOf("", 1, 1), "p.csv: the plan file is empty (expected a header line)");
  EXPECT_EQ(ErrorOf("n,t,x,y,z,phi_x,phi_y,phi_z,w0_re\n" + row0, 1, 1).substr(0, 36),
            "p.csv:1: missing column 'w0_im' (a p");
  EXPECT_EQ(ErrorOf("n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,w1_re\n", 1, 1).substr(0, 40),
            "p.csv:1: unknown column 'w1_re' (column ");
  EXPECT_EQ(ErrorOf("n,t,x,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im\n", 1, 1),
            "p.csv:1: duplicate column 'x' (columns 3 and 4)");
  EXPECT_EQ(ErrorOf(header + row0 + "1,1,abc,2,3,0,0,0,0,0\n", 1, 1), "p.csv:3: row 1, column 'x': 'abc' is not a number");
  EXPECT_EQ(ErrorOf(header + row0 + "1,1,,2,3,0,0,0,0,0\n", 1, 1), "p.csv:3: row 1, column 'x': '' is not a number");
  EXPECT_EQ(ErrorOf(header + row0 + "1,1,1,2,3,0,nan,0,0,0\n", 1, 1),
            "p.csv:3: row 1, column 'phi_y': 'nan' is not a finite number");
  EXPECT_EQ(ErrorOf(header + row0 + "1,1,1,2,3,0,0,0,0\n", 1, 1), "p.csv:3: row 1 has 9 cells, the header has 10");
  EXPECT_EQ(ErrorOf(header + row0, 1, 1), "p.csv: 1 data rows, the scenario needs N + 1 = 2 (n = 0..1)");
  EXPECT_EQ(ErrorOf(header + row0 + "2,1,1,2,3,0,0,0,0,0\n", 1, 1).substr(0, 46),
            "p.csv:3: row 1, column 'n': expected n = 1, fo");
}

TEST(PlanCsvTest, MissingFileIsAnInputError) { EXPECT_THROW(ReadPlanCsv("/nonexistent/p.csv", 1, 1), InputError); }

TEST(PlanCsvTest, WriteIsAtomicAndReadable) {
  const std::string path = (std::filesystem::temp_directory_path() / ("uavsec_plan_csv_test.csv." + std::to_string(::getpid()))).string();
  const Plan p = DirectPathPlan(PaperScenario());
  WritePlanCsv(path, p);
  const Plan back = ReadPlanCsv(path, 16, 40);
  EXPECT_EQ(back.rows[40].q_m, p.rows[40].q_m);
  std::filesystem::remove(path);
  EXPECT_THROW(WritePlanCsv("/nonexistent/dir/p.csv", p), std::runtime_error);
}

// Without a scenario the shape comes from the file: K beam columns, N + 1 rows.
TEST(PlanCsvTest, AnyShapeIsReadFromTheFile) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("uavsec_plan_csv_shape.csv." + std::to_string(::getpid()))).string();
  const Plan p = RandomPlan(5, 3, 11);  // 5 slots, 3 elements
  const PlanOrigin origin{"x", "0123456789abcdef"};
  // An origin line, a note between rows and CR LF ends are not rows.
  std::string text = FormatPlanCsv(p, &origin);
  text.insert(text.find("\n2,") + 1, "# a note\n");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::ofstream(path, std::ios::binary) << crlf;
  PlanOrigin back;
  const Plan q = ReadPlanCsv(path, &back);
  ASSERT_EQ(q.num_slots(), 5);
  ASSERT_EQ(q.rows[5].w.size(), 3);
  EXPECT_EQ(q.rows[5].w, p.rows[5].w);
  EXPECT_EQ(back.fingerprint, "0123456789abcdef");
  // No beam columns, or a single row: a clear error, not a guess.
  std::ofstream(path) << "n,t,x,y,z,phi_x,phi_y,phi_z\n0,0,0,0,0,0,0,0\n1,1,0,0,0,0,0,0\n";
  EXPECT_THROW(ReadPlanCsv(path), InputError);
  std::ofstream(path) << FormatPlanCsv(RandomPlan(0, 2, 1));
  try {
    ReadPlanCsv(path);
    ADD_FAILURE() << "a plan with one row was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("found 2 beam columns and 1 rows"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(ReadPlanCsv("/nonexistent/p.csv"), InputError);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(PlanCsvTest, TheOriginLineRoundTripsAndOtherCommentsAreSkipped) {
  const Plan p = RandomPlan(3, 2, 7);  // 3 slots, 2 elements
  const PlanOrigin origin{"my city; name: tricky", "0123456789abcdef"};
  const std::string csv = FormatPlanCsv(p, &origin);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "# uavsec plan for scenario fingerprint 0123456789abcdef; name: my city; name: tricky");
  // A comment between rows (a user's note) is skipped too.
  std::string annotated = csv;
  annotated.insert(annotated.find("\n1,") + 1, "# a note\n");
  std::istringstream in(annotated);
  PlanOrigin back;
  const Plan q = ParsePlanCsv(in, "p.csv", 2, 3, &back);
  EXPECT_EQ(back.scenario_name, origin.scenario_name);
  EXPECT_EQ(back.fingerprint, origin.fingerprint);
  ASSERT_EQ(q.rows.size(), p.rows.size());
  EXPECT_EQ(q.rows[3].w, p.rows[3].w);
  // Without the line (another tool's plan) the origin stays empty.
  std::istringstream plain(FormatPlanCsv(p));
  PlanOrigin none;
  (void)ParsePlanCsv(plain, "p.csv", 2, 3, &none);
  EXPECT_TRUE(none.fingerprint.empty() && none.scenario_name.empty());
  // Blank lines before the header are skipped like comments.
  std::istringstream blank("\n  \n" + csv);
  EXPECT_EQ(ParsePlanCsv(blank, "p.csv", 2, 3).rows.size(), 4u);
  // A name with a newline or quotes stays one comment line.
  const PlanOrigin odd{"two\nlines, \"quoted\"", "0123456789abcdef"};
  std::istringstream odd_in(FormatPlanCsv(p, &odd));
  PlanOrigin odd_back;
  EXPECT_EQ(ParsePlanCsv(odd_in, "p.csv", 2, 3, &odd_back).rows.size(), 4u);
  EXPECT_EQ(odd_back.scenario_name, "two lines, \"quoted\"");
  EXPECT_EQ(PlanOriginOf(PaperScenario()).scenario_name, "paper");
  EXPECT_EQ(PlanOriginOf(PaperScenario()).fingerprint.size(), 16u);
}

TEST(PlanCsvTest, EveryProblemIsListedUpToTheCap) {
  const std::string header = "n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im\n";
  // Rows 1 and 3 broken, row 2 fine, and one row too few: three problems.
  const std::string csv = header + "0,0,1,2,3,0,0,0,0,0\n1,1,abc,2,3,0,0,0,0,0\n2,2,1,2,3,0,0,0,0,0\n3,3,1,2,3,0,0,0,0\n";
  EXPECT_EQ(ErrorOf(csv, 1, 4),
            "p.csv:3: row 1, column 'x': 'abc' is not a number\n"
            "p.csv:5: row 3 has 9 cells, the header has 10\n"
            "p.csv: 4 data rows, the scenario needs N + 1 = 5 (n = 0..4)");
  // A renamed column: unknown, with the missing one it most likely is; and
  // a column that is just missing.
  EXPECT_EQ(ErrorOf("n,t,x,y,z,phi_x,phi_y,phi_z,w0_real\n", 1, 1),
            "p.csv:1: unknown column 'w0_real' (column 9); did you mean 'w0_re'?\n"
            "p.csv:1: missing columns 'w0_re', 'w0_im' (a plan for this scenario's 1-element array has the 10 "
            "columns n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,...,w0_im)");
  // 30 bad rows: kMaxPlanProblems listed, the rest counted.
  std::string many = header;
  for (int n = 0; n < 30; ++n) many += std::to_string(n) + ",0,bad,2,3,0,0,0,0,0\n";
  const std::string e = ErrorOf(many, 1, 29);
  EXPECT_EQ(static_cast<std::size_t>(std::count(e.begin(), e.end(), '\n')), kMaxPlanProblems);
  EXPECT_NE(e.find("\np.csv: ... and 10 more problems"), std::string::npos) << e;
}

}  // namespace
}  // namespace uavsec
