#include "models/environment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <octomap/OcTree.h>

namespace uavsec {
namespace {

octomap::point3d P(const Eigen::Vector3d& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

}  // namespace

void EnvironmentParams::Check(const FieldChecker& c) const {
  c.Positive("resolution_m", resolution_m);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const BoxObstacle& b = boxes[i];
    const std::string f = "boxes[" + std::to_string(i) + "]";
    c.Require(b.min_xy_m.allFinite() && b.max_xy_m.allFinite() && (b.min_xy_m.array() < b.max_xy_m.array()).all(),
              f + ".min_xy_m", FieldChecker::Format(b.min_xy_m.x()) + ", " + FieldChecker::Format(b.min_xy_m.y()),
              "must be below max_xy_m in both coordinates");
    c.Positive(f + ".height_m", b.height_m);
  }
  for (std::size_t i = 0; i < cylinders.size(); ++i) {
    const CylinderObstacle& y = cylinders[i];
    const std::string f = "cylinders[" + std::to_string(i) + "]";
    c.Require(y.center_xy_m.allFinite(), f + ".center_xy_m", "", "must be finite");
    c.Positive(f + ".radius_m", y.radius_m);
    c.Positive(f + ".height_m", y.height_m);
  }
  c.NonNegative("blocked_loss_db", blocked_loss_db);
  c.NonNegative("loss_db_per_m", loss_db_per_m);
}

void EnvironmentParams::Validate() const { ValidateByCheck("EnvironmentParams", *this); }

Environment::Environment(const EnvironmentParams& params, const octomap::OcTree* loaded)
    : params_((params.Validate(), params)), tree_(std::make_unique<octomap::OcTree>(params.resolution_m)) {
  const double res = params_.resolution_m;
  const float occupied = tree_->getClampingThresMaxLog();
  // Every voxel whose center lies inside the solid: walk the voxel centers
  // of its bounding box (centers sit at (k + 1/2) res in OctoMap's grid).
  auto fill = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, auto&& inside) {
    auto first = [&](double v) { return (std::ceil(v / res - 0.5) + 0.5) * res; };
    for (double x = first(lo.x()); x <= hi.x(); x += res) {
      for (double y = first(lo.y()); y <= hi.y(); y += res) {
        if (!inside(x, y)) continue;
        for (double z = first(lo.z()); z <= hi.z(); z += res) tree_->setNodeValue(x, y, z, occupied, true);
      }
    }
  };
  for (const BoxObstacle& b : params_.boxes) {
    fill({b.min_xy_m.x(), b.min_xy_m.y(), 0.0}, {b.max_xy_m.x(), b.max_xy_m.y(), b.height_m},
         [](double, double) { return true; });
  }
  for (const CylinderObstacle& c : params_.cylinders) {
    const Eigen::Vector2d o = c.center_xy_m;
    fill({o.x() - c.radius_m, o.y() - c.radius_m, 0.0}, {o.x() + c.radius_m, o.y() + c.radius_m, c.height_m},
         [&](double x, double y) { return std::hypot(x - o.x(), y - o.y()) <= c.radius_m; });
  }
  if (loaded) {
    for (auto it = loaded->begin_leafs(); it != loaded->end_leafs(); ++it) {
      if (!loaded->isNodeOccupied(*it)) continue;
      // A coarse leaf of the loaded map covers several voxels of ours.
      const double half = it.getSize() / 2.0;
      const octomap::point3d c = it.getCoordinate();
      const Eigen::Vector3d lo(c.x() - half, c.y() - half, c.z() - half), hi(c.x() + half, c.y() + half, c.z() + half);
      fill(lo, hi, [](double, double) { return true; });
    }
  }
  tree_->updateInnerOccupancy();
  for (auto it = tree_->begin_leafs(); it != tree_->end_leafs(); ++it) {
    if (tree_->isNodeOccupied(*it)) occupied_voxels_ += std::lround(std::pow(it.getSize() / res, 3));
  }
}

Environment::~Environment() = default;

bool Environment::Blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (empty()) return false;
  octomap::KeyRay ray;
  if (!tree_->computeRayKeys(P(a), P(b), ray)) return false;
  for (const octomap::OcTreeKey& k : ray) {
    const octomap::OcTreeNode* n = tree_->search(k);
    if (n && tree_->isNodeOccupied(n)) return true;
  }
  return false;
}

double Environment::OccupiedLength_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (empty()) return 0.0;
  octomap::KeyRay ray;
  if (!tree_->computeRayKeys(P(a), P(b), ray) || ray.size() == 0) return 0.0;
  std::size_t hit = 0;
  for (const octomap::OcTreeKey& k : ray) {
    const octomap::OcTreeNode* n = tree_->search(k);
    if (n && tree_->isNodeOccupied(n)) ++hit;
  }
  return (b - a).norm() * static_cast<double>(hit) / static_cast<double>(ray.size());
}

double Environment::LinkPowerFactor(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (empty()) return 1.0;
  if (params_.loss_db_per_m > 0.0) return std::pow(10.0, -params_.loss_db_per_m * OccupiedLength_m(a, b) / 10.0);
  return Blocked(a, b) ? std::pow(10.0, -params_.blocked_loss_db / 10.0) : 1.0;
}

bool Environment::InCollision(const Eigen::Vector3d& p, double radius_m) const {
  if (empty()) return false;
  const double reach = radius_m + params_.resolution_m * std::sqrt(3.0) / 2.0;
  const octomap::point3d lo(P(p - Eigen::Vector3d::Constant(reach))), hi(P(p + Eigen::Vector3d::Constant(reach)));
  for (auto it = tree_->begin_leafs_bbx(lo, hi); it != tree_->end_leafs_bbx(); ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const double half_diagonal = it.getSize() * std::sqrt(3.0) / 2.0;
    if ((Eigen::Vector3d(c.x(), c.y(), c.z()) - p).norm() <= radius_m + half_diagonal) return true;
  }
  return false;
}

bool Environment::SegmentCollision(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                                   Eigen::Vector3d* first) const {
  if (empty()) return false;
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * params_.resolution_m))));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / steps);
    if (InCollision(p, radius_m)) {
      if (first) *first = p;
      return true;
    }
  }
  return false;
}

}  // namespace uavsec
