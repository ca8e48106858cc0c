#pragma once
/// @file
/// Where the eve really is, trial by trial: counter-based draws (Random123's
/// Philox4x64, keyed by the seed, counted by the trial index), so trial i's
/// draw is the same whatever the thread count, the MPI rank count or the
/// order in which trials run.

#include <cstdint>

#include <Eigen/Core>

#include "models/validation.hpp"
#include "models/scenario.hpp"

namespace uavsec {

struct EveDistribution {
  enum class Kind { kUniform, kGaussian };
  Kind kind{Kind::kUniform};
  /// kGaussian: standard deviation of each horizontal coordinate around the
  /// nominal eve [m], truncated to the disk (redrawn until inside).
  double sigma_m{25.0};
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

/// Draws of one trial. `stream` separates independent draws of the same
/// trial (0: the true position, 1: the estimate in replan mode).
class EveSampler {
 public:
  EveSampler(const Scenario& scenario, EveDistribution distribution, std::uint64_t seed);

  /// A ground point (z = 0) in the disk of radius eps around `center_xy`
  /// (the nominal eve for stream 0), by the configured distribution.
  Eigen::Vector2d Draw(std::uint64_t trial, std::uint64_t stream, const Eigen::Vector2d& center_xy) const;

  /// The true eve position of `trial` (stream 0, around the nominal eve).
  Eigen::Vector2d TruePosition(std::uint64_t trial) const;
  /// Replan mode's estimate: uniform within eps of the truth (stream 1).
  Eigen::Vector2d Estimate(std::uint64_t trial, const Eigen::Vector2d& truth_xy) const;

 private:
  Eigen::Vector2d nominal_xy_;
  double radius_m_;
  EveDistribution distribution_;
  std::uint64_t seed_;
};

}  // namespace uavsec
