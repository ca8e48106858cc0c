#include "sim/spilled_sort.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

std::vector<double> ReadAll(SpilledSort& s) {
  std::vector<double> out;
  SpilledSort::Reader r = s.Sorted();
  double v;
  while (r.Next(&v)) out.push_back(v);
  return out;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Spilled runs merged back give std::sort's order exactly, for buffers that
// divide the count, do not, hold one value, or hold everything; and a second
// reader gives the same sequence.
TEST(SpilledSortTest, MergedRunsAreTheFullSort) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> values(10007);
  for (double& v : values) v = normal(rng);
  values[17] = values[18] = values[19];  // ties
  values[100] = 0.0;
  values[101] = std::numeric_limits<double>::infinity();
  values[102] = -std::numeric_limits<double>::infinity();
  std::vector<double> want = values;
  std::sort(want.begin(), want.end());
  for (std::size_t buffer : {std::size_t{1}, std::size_t{7}, std::size_t{1000}, std::size_t{10007}, std::size_t{1} << 16}) {
    SpilledSort s(buffer);
    for (double v : values) s.Add(v);
    EXPECT_EQ(s.size(), 10007);
    EXPECT_EQ(s.runs(), buffer >= values.size() ? (buffer == values.size() ? 1u : 0u) : values.size() / buffer);
    EXPECT_EQ(ReadAll(s), want) << "buffer " << buffer;
    EXPECT_EQ(ReadAll(s), want) << "second reader, buffer " << buffer;
    EXPECT_THROW(s.Add(1.0), std::logic_error);
  }
}

// The order is total: -0 before +0, so the sequence does not depend on the
// order the values came in (std::sort alone may put -0 and +0 either way).
TEST(SpilledSortTest, SignedZerosHaveOneOrder) {
  for (bool negative_first : {true, false}) {
    SpilledSort s(2);
    for (int i = 0; i < 5; ++i) {
      s.Add(negative_first ? -0.0 : 0.0);
      s.Add(negative_first ? 0.0 : -0.0);
    }
    const std::vector<double> got = ReadAll(s);
    ASSERT_EQ(got.size(), 10u);
    for (int i = 0; i < 10; ++i) EXPECT_TRUE(SameBits(got[i], i < 5 ? -0.0 : 0.0)) << i;
  }
  SpilledSort s;
  EXPECT_THROW(s.Add(std::nan("")), std::invalid_argument);
  EXPECT_TRUE(ReadAll(s).empty());
  EXPECT_THROW(SpilledSort(0), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
