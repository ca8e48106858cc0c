#include "planners/ao/beam_transport.hpp"

#include <stdexcept>

namespace uavsec {
namespace {

// Orthonormal basis of span{g_user, g_eve}; false if the two are parallel.
bool Basis(const SlotScorer& scorer, const Eigen::Vector3d& q_m, const Eigen::Vector3d& phi_rad, Eigen::VectorXcd& e_u,
           Eigen::VectorXcd& e_e) {
  Eigen::VectorXcd g_user, g_eve;
  scorer.ResponsesToUserAndEve(q_m, phi_rad, g_user, g_eve);
  e_u = g_user / g_user.norm();
  e_e = g_eve - e_u.dot(g_eve) * e_u;  // dot() conjugates e_u
  const double r = e_e.norm();
  if (r < 1e-9 * g_eve.norm()) return false;
  e_e /= r;
  return true;
}

}  // namespace

BeamCoordinates::BeamCoordinates(const SlotScorer& scorer, const PlanRow& from) : w_(from.w) {
  if (from.w.squaredNorm() == 0.0) return;
  Eigen::VectorXcd u0, e0;
  if (!Basis(scorer, from.q_m, from.phi_rad, u0, e0)) return;
  movable_ = true;
  c_u_ = u0.dot(from.w), c_e_ = e0.dot(from.w);
  perp_ = from.w - c_u_ * u0 - c_e_ * e0;
}

Eigen::VectorXcd BeamCoordinates::At(const SlotScorer& scorer, const Eigen::Vector3d& q_to_m,
                                     const Eigen::Vector3d& phi_to_rad) const {
  if (!movable_) return w_;
  Eigen::VectorXcd u1, e1;
  if (!Basis(scorer, q_to_m, phi_to_rad, u1, e1)) return w_;
  Eigen::VectorXcd w = c_u_ * u1 + c_e_ * e1 + perp_;
  const double limit = w_.norm();
  if (w.norm() > limit) w *= limit / w.norm();
  return w;
}

Eigen::VectorXcd TransportBeam(const SlotScorer& scorer, const PlanRow& from, const Eigen::Vector3d& q_to_m,
                               const Eigen::Vector3d& phi_to_rad) {
  return BeamCoordinates(scorer, from).At(scorer, q_to_m, phi_to_rad);
}

void TransportBeams(const SlotScorer& scorer, const Plan& from, Plan& to) {
  if (from.rows.size() != to.rows.size()) throw std::logic_error("TransportBeams: plans differ in length");  // a bug, not input
  for (std::size_t n = 1; n < to.rows.size(); ++n) {
    to.rows[n].w = TransportBeam(scorer, from.rows[n], to.rows[n].q_m, to.rows[n].phi_rad);
  }
}

std::vector<BeamCoordinates> BeamCoordinatesOf(const SlotScorer& scorer, const Plan& plan) {
  std::vector<BeamCoordinates> c;
  c.reserve(plan.rows.size());
  for (const PlanRow& r : plan.rows) c.emplace_back(scorer, r);
  return c;
}

void TransportBeams(const SlotScorer& scorer, const std::vector<BeamCoordinates>& from, Plan& to) {
  if (from.size() != to.rows.size()) throw std::logic_error("TransportBeams: plans differ in length");  // a bug, not input
  for (std::size_t n = 1; n < to.rows.size(); ++n) to.rows[n].w = from[n].At(scorer, to.rows[n].q_m, to.rows[n].phi_rad);
}

}  // namespace uavsec
