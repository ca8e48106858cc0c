#include "models/ray_memo.hpp"

#include <bit>

namespace uavsec {

double RayMemo::Factor(const Environment& environment, const LinkFactorMap* map, const Eigen::Vector3d& node,
                       double x_m, double y_m) {
  const bool mapped = LinkFactorMap::Serves(map, node);
  double f;
  if (mapped && map->Lookup(x_m, y_m, f)) return f;
  auto ray = [&] {
    ++rays_;
    return mapped ? map->Factor(environment, x_m, y_m)
                  : environment.LinkPowerFactor(node, Eigen::Vector3d(x_m, y_m, 0.0));
  };
  if (environment.params().loss_db_per_m > 0.0) return ray();
  // The floats of the walk's ends (Environment's: a cast of each coordinate).
  auto bits = [](double v) { return std::bit_cast<std::uint32_t>(static_cast<float>(v)); };
  const std::array<std::uint32_t, 5> key = {bits(node.x()), bits(node.y()), bits(node.z()), bits(x_m), bits(y_m)};
  const std::uint64_t end = static_cast<std::uint64_t>(key[3]) << 32 | key[4];
  static_assert(kSize == 64, "the slot is the top 6 bits of the hash");
  Entry& e = entries_[static_cast<std::size_t>((end * 0x9E3779B97F4A7C15ULL) >> 58)];
  if (e.used && e.key == key) {
    ++hits_;
    return e.factor;
  }
  f = ray();
  e = {key, f, true};
  return f;
}

}  // namespace uavsec
