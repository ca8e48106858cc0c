#pragma once
/// @file
/// The last link factors from nodes to ground points, keyed by the floats a
/// ray walk sees (issue 15: the city's worst-case refinement).
///
/// Environment::LinkPowerFactor with a fixed loss per blocked link depends
/// on its ends only through their float coordinates: OctoMap's walk starts
/// and ends at those, and the voxel tests before it decide only where the
/// walk's answer is certain (environment.hpp). A refinement converging onto
/// a shadow's edge to 1e-6 m steps within one float's spacing (~8e-6 m at
/// 100 m) for its last iterations and asks for the same rays again and
/// again. A RayMemo keeps the last answers, direct-mapped by the ground end,
/// and gives back the factor only for the same five floats (node x, y, z,
/// end x, y): the ray's value, always.
///
/// Not for the per-metre loss (its factor uses the ends' distance in
/// double): Factor then always casts the ray. Not thread safe (one per
/// search instance).

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "models/environment.hpp"
#include "models/link_factor_map.hpp"

namespace uavsec {

class RayMemo {
 public:
  static constexpr std::size_t kSize = 64;

  /// The factor of the link from `node` to (x, y, 0): the map's where it
  /// decides (when `map` serves this node), else the memo's or the ray's
  /// (LinkFactorMap::Factor, or Environment::LinkPowerFactor without a map).
  /// Always exactly Environment::LinkPowerFactor(node, (x, y, 0)).
  double Factor(const Environment& environment, const LinkFactorMap* map, const Eigen::Vector3d& node, double x_m,
                double y_m);
  /// Rays cast and answers given from memory, since construction.
  long rays() const { return rays_; }
  long hits() const { return hits_; }

 private:
  struct Entry {
    std::array<std::uint32_t, 5> key{};
    double factor{0.0};
    bool used{false};
  };
  std::array<Entry, kSize> entries_{};
  long rays_{0}, hits_{0};
};

}  // namespace uavsec
