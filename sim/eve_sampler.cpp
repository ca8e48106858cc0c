#include "sim/eve_sampler.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include "models/validation.hpp"

namespace uavsec {
namespace {

// 53-bit uniform in (0, 1]: never 0, so log() below is finite.
double Uniform(std::uint64_t bits) { return r123::u01<double>(bits); }

}  // namespace

void EveDistribution::Check(const FieldChecker& c) const { c.Positive("sigma_m", sigma_m); }

void EveDistribution::Validate() const { ValidateByCheck("EveDistribution", *this); }

EveSampler::EveSampler(const Scenario& s, EveDistribution distribution, std::uint64_t seed)
    : nominal_xy_(s.eve.nominal_position_m.head<2>()),
      radius_m_(s.eve.radius_m),
      distribution_((distribution.Validate(), distribution)),
      seed_(seed) {}

Eigen::Vector2d EveSampler::Draw(std::uint64_t trial, std::uint64_t stream, const Eigen::Vector2d& center) const {
  r123::Philox4x64 rng;
  const r123::Philox4x64::key_type key = {{seed_, stream}};
  // Counter (trial, attempt): a truncated Gaussian may need more than one
  // attempt; attempts are part of the counter, so still deterministic.
  for (std::uint64_t attempt = 0;; ++attempt) {
    const r123::Philox4x64::ctr_type u = rng({{trial, attempt, 0, 0}}, key);
    if (distribution_.kind == EveDistribution::Kind::kUniform || radius_m_ == 0.0) {
      // Uniform over the disk's area: r = eps sqrt(U).
      const double r = radius_m_ * std::sqrt(Uniform(u[0]));
      const double a = 2.0 * std::numbers::pi * Uniform(u[1]);
      return center + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    // Box-Muller, both coordinates from one draw.
    const double rho = distribution_.sigma_m * std::sqrt(-2.0 * std::log(Uniform(u[0])));
    const double a = 2.0 * std::numbers::pi * Uniform(u[1]);
    const Eigen::Vector2d d(rho * std::cos(a), rho * std::sin(a));
    if (d.norm() <= radius_m_) return center + d;
    if (attempt > 100000) throw std::logic_error("EveSampler: truncated Gaussian rejected 100000 times");
  }
}

Eigen::Vector2d EveSampler::TruePosition(std::uint64_t trial) const { return Draw(trial, 0, nominal_xy_); }

Eigen::Vector2d EveSampler::Estimate(std::uint64_t trial, const Eigen::Vector2d& truth) const {
  // Uniform within eps of the truth, whatever the truth's distribution.
  r123::Philox4x64 rng;
  const r123::Philox4x64::ctr_type u = rng({{trial, 0, 0, 0}}, {{seed_, 1}});
  const double r = radius_m_ * std::sqrt(Uniform(u[0]));
  const double a = 2.0 * std::numbers::pi * Uniform(u[1]);
  return truth + r * Eigen::Vector2d(std::cos(a), std::sin(a));
}

}  // namespace uavsec
