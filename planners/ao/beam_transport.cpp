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

Eigen::VectorXcd TransportBeam(const SlotScorer& scorer, const PlanRow& from, const Eigen::Vector3d& q_to_m,
                               const Eigen::Vector3d& phi_to_rad) {
  if (from.w.squaredNorm() == 0.0) return from.w;
  Eigen::VectorXcd u0, e0, u1, e1;
  if (!Basis(scorer, from.q_m, from.phi_rad, u0, e0) || !Basis(scorer, q_to_m, phi_to_rad, u1, e1)) {
    return from.w;
  }
  const std::complex<double> c_u = u0.dot(from.w), c_e = e0.dot(from.w);
  const Eigen::VectorXcd perp = from.w - c_u * u0 - c_e * e0;
  Eigen::VectorXcd w = c_u * u1 + c_e * e1 + perp;
  const double limit = from.w.norm();
  if (w.norm() > limit) w *= limit / w.norm();
  return w;
}

void TransportBeams(const SlotScorer& scorer, const Plan& from, Plan& to) {
  if (from.rows.size() != to.rows.size()) throw std::logic_error("TransportBeams: plans differ in length");  // a bug, not input
  for (std::size_t n = 1; n < to.rows.size(); ++n) {
    to.rows[n].w = TransportBeam(scorer, from.rows[n], to.rows[n].q_m, to.rows[n].phi_rad);
  }
}

}  // namespace uavsec
