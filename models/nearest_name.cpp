#include "models/nearest_name.hpp"

#include <algorithm>

namespace uavsec {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string NearestName(const std::string& name, const std::vector<std::string>& valid, std::size_t max_distance) {
  if (max_distance == kDefaultTypoDistance) max_distance = std::max<std::size_t>(3, name.size() / 2);
  const auto closest = std::min_element(valid.begin(), valid.end(), [&name](const auto& a, const auto& b) {
    return EditDistance(name, a) < EditDistance(name, b);
  });
  if (closest == valid.end() || EditDistance(name, *closest) > max_distance) return "";
  return *closest;
}

}  // namespace uavsec
