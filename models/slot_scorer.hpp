#pragma once
/// @file
/// Scores one slot: user rate, the eve rate at any ground point (the cheap
/// entry point Monte Carlo calls millions of times), and the paper's bound.
/// What does not depend on the eve (UAV position, panel axes, beam, the BS's
/// MRT beam) is prepared once per slot in a SlotState.

#include <complex>
#include <memory>

#include <Eigen/Core>

#include "models/array_response.hpp"
#include "models/link_factor_map.hpp"
#include "models/scenario.hpp"
#include "models/world.hpp"

namespace uavsec {

/// Eve-independent state of one slot. Cheap to copy apart from the beam.
struct SlotState {
  Eigen::Vector3d q_J_m{Eigen::Vector3d::Zero()};  ///< UAV (jammer) position, world
  Eigen::Vector3d x_axis_W{Eigen::Vector3d::UnitX()};  ///< panel X' in world (row 0 of R_WA^T)
  Eigen::Vector3d y_axis_W{Eigen::Vector3d::UnitY()};  ///< panel Y' in world (row 1 of R_WA^T)
  Eigen::VectorXcd w_J;                             ///< jamming beam
  double beam_norm_sq{0.0};                         ///< |w_J|^2
  double user_link_factor{1.0};         ///< UAV -> user power factor of the map (1: line of sight)
  double eve_nominal_link_factor{1.0};  ///< UAV -> nominal eve qe~, for the bound
};

/// Per-slot link budget at one eve position.
struct EveLink {
  double sinr{0.0};
  std::complex<double> jammer_array_gain;  ///< g_Je^H w_J (no path gain)
};

/// The jamming an eve at one ground point receives in one slot.
struct Jamming {
  double power_w{0.0};                     ///< P_J beta_Je |g_Je^H w_J|^2
  std::complex<double> array_gain;         ///< g_Je^H w_J (no path gain)
};

/// The parts of the bound's two SINRs in one slot, for a planner block that
/// varies one variable with the others fixed:
///   gamma_u  = bs_signal_user_w / (jam_user_w_per_gain |g_user^H w|^2 + noise_user_w)
///   gamma_e~ = bs_signal_eve_w / (jam_eve_w_per_gain |g_eve^H w|^2 + noise_eve_w)
/// with the bound's worst-case distances in the eve terms. With a map, every
/// power includes its link's blockage factor (Environment::LinkPowerFactor;
/// the eve terms toward the nominal eve, like the array responses).
struct BoundLinkBudget {
  Eigen::VectorXcd g_user;          ///< MA response toward the user (array frame)
  Eigen::VectorXcd g_eve;           ///< MA response toward the nominal eve qe~
  double bs_signal_user_w{0.0};     ///< P_B beta_Bu |g_Bu^H w_B|^2
  double bs_signal_eve_w{0.0};      ///< P_B beta_Be(dBe~) |g_Be~^H w_B|^2
  double jam_user_w_per_gain{0.0};  ///< P_J beta_Ju(|q_J - q_u|)
  double jam_eve_w_per_gain{0.0};   ///< P_J beta_Je(dJe~)
  double jam_user_link_factor{1.0};  ///< the blockage factor inside jam_user_w_per_gain
  double jam_eve_link_factor{1.0};   ///< the blockage factor inside jam_eve_w_per_gain
  double noise_user_w{0.0};
  double noise_eve_w{0.0};
};

/// gamma_e at one ground point with the gradient and Hessian of
/// log(gamma_e) in the ground coordinates (x, y): what the worst-case
/// search's Newton refinement climbs (models/worst_case.hpp).
struct EveSinrJet {
  double sinr{0.0};
  double log_sinr{0.0};  ///< log(sinr + 1e-300): finite where the BS's beam has a null
  double grad_x{0.0}, grad_y{0.0};                  ///< [1/m]
  double hess_xx{0.0}, hess_xy{0.0}, hess_yy{0.0};  ///< [1/m^2]
};

/// Immutable after construction; every method is const, allocates nothing
/// (except PrepareSlot, which copies the beam) and is safe to call from many
/// threads at once.
class SlotScorer {
 public:
  /// Shares the world's scenario and map (a world is valid by construction).
  explicit SlotScorer(const World& world);

  const World& world() const { return world_; }
  const Scenario& scenario() const { return *scenario_; }
  /// The map every link is checked against; null over open ground.
  const Environment* environment() const { return env_; }
  const UniformPlanarArray& ma_array() const { return ma_; }
  const UniformPlanarArray& bs_array() const { return bs_; }
  /// The BS's MRT beam toward the user; the same in every slot (fixed BS and user).
  const Eigen::VectorXcd& bs_beam() const { return w_B_; }

  /// @param w_J beam of nx * ny entries (checked).
  SlotState PrepareSlot(const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad,
                        const Eigen::VectorXcd& w_J) const;

  /// The bound's link budget with the UAV at q_J_m and the panel at phi_rad
  /// (no beam needed: the beam enters only through g^H w).
  BoundLinkBudget BoundBudget(const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad) const;

  /// The MA responses toward the user and the nominal eve (array frame),
  /// BoundBudget's g_user and g_eve alone: what a beam's basis needs.
  void ResponsesToUserAndEve(const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad, Eigen::VectorXcd& g_user,
                             Eigen::VectorXcd& g_eve) const;

  /// r_u = log2(1 + gamma_u) (position known exactly).
  double UserRate_bps_per_hz(const SlotState& slot) const;

  /// The paper's tractable eve-rate bound (eq. 8 with array terms): distances
  /// replaced by the disk's worst case, array responses toward qe~.
  double EveRateBound_bps_per_hz(const SlotState& slot) const;

  /// gamma_e for an eve at ground point (x, y, 0), true distances and array
  /// responses. The hot path of the worst-case search and Monte Carlo.
  EveLink EveAt(const SlotState& slot, double x_m, double y_m) const;
  /// The BS signal an eve at (x, y, 0) receives, P_B beta_Be |g_Be^H w_B|^2
  /// [W] (times the map's factor of the BS -> eve link). The same in every
  /// slot, so searches may cache it. In a city, `bs_links` (a map from the
  /// BS, optional) gives the factor where it proves it, without the ray: the
  /// same number.
  double EveSignal_w(double x_m, double y_m, const LinkFactorMap* bs_links = nullptr) const;
  /// EveSignal_w without the map's factor (line of sight), which the caller
  /// multiplies in: EveSignal_w is exactly this times the factor.
  double EveSignalLineOfSight_w(double x_m, double y_m) const;
  /// g_Je^H w_J toward (x, y, 0) alone: no path gain, no ray cast (what a
  /// search for the jamming beam's zeros needs).
  std::complex<double> JammingArrayGain(const SlotState& slot, double x_m, double y_m) const;
  /// The jamming at (x, y, 0) in `slot` (with the UAV -> eve link's factor;
  /// `uav_links`, a map from this slot's UAV, optional, as in EveSignal_w).
  Jamming JammingAt(const SlotState& slot, double x_m, double y_m, const LinkFactorMap* uav_links = nullptr) const;
  /// JammingAt without the map's factor (line of sight): JammingAt's power
  /// is exactly this one's times the factor.
  Jamming JammingLineOfSight(const SlotState& slot, double x_m, double y_m) const;
  /// EveAt's SINR with analytic first and second derivatives of its log
  /// (chain rule through the distances, directions and array gains). In a
  /// city the point's link factors multiply the powers and count as
  /// constant: they are piecewise constant, so the derivatives are those
  /// of the face the point is on (a search still compares values across
  /// faces). The maps are optional, as in EveSignal_w and JammingAt.
  EveSinrJet EveSinrWithDerivatives(const SlotState& slot, double x_m, double y_m,
                                    const LinkFactorMap* bs_links = nullptr,
                                    const LinkFactorMap* uav_links = nullptr) const;
  /// gamma_e from its two parts: signal / (jamming + sigma_e^2).
  double EveSinrFrom(double signal_w, double jamming_w) const { return signal_w / (jamming_w + noise_eve_w_); }
  double noise_eve_w() const { return noise_eve_w_; }
  double EveSinr(const SlotState& slot, double x_m, double y_m) const { return EveAt(slot, x_m, y_m).sinr; }
  double EveRate_bps_per_hz(const SlotState& slot, double x_m, double y_m) const;

 private:
  /// gamma at receiver p_WR, with the two path distances given explicitly (the
  /// bound substitutes its own) and array responses toward p_WR.
  /// bs_factor and jam_factor: the two links' blockage factors.
  EveLink Link(const SlotState& slot, const Eigen::Vector3d& p_WR, double d_bs_m, double d_jammer_m,
               double alpha_bs, double alpha_jammer, double noise_w, double bs_factor, double jam_factor) const;
  /// The map's power factor of the link a -> b (1 without a map).
  double Factor(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return env_ ? env_->LinkPowerFactor(a, b) : 1.0;
  }

  World world_;
  // world_'s scenario and map, read on every call. Both live on the heap that
  // world_ shares, so copies of the scorer stay valid.
  const Scenario* scenario_;
  const Environment* env_;  // null over open ground: no factor is ever applied
  double bs_user_factor_{1.0};              // BS -> user, fixed nodes: computed once
  double bs_eve_nominal_factor_{1.0};       // BS -> qe~
  double bs_signal_user_w_{0.0};            // BoundBudget's, the same in every slot
  double bs_signal_eve_bound_w_{0.0};
  UniformPlanarArray ma_;
  UniformPlanarArray bs_;
  Eigen::VectorXcd w_B_;
  double beta0_;
  double noise_user_w_;
  double noise_eve_w_;
};

}  // namespace uavsec
