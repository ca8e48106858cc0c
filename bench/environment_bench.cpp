// Cost of the line-of-sight and collision queries of models/environment.hpp
// on the worst-case search's and Monte Carlo's hot path: one ray per (UAV
// position, eve ground position) pair, one collision check per planned path.
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "models/environment.hpp"

namespace uavsec {
namespace {

// Six buildings of 15-70 m over 400 m x 300 m at 1 m voxels, the typical
// mission city.
EnvironmentParams City() {
  EnvironmentParams p;
  p.resolution_m = 1.0;
  p.boxes.push_back({{40.0, 40.0}, {70.0, 80.0}, 30.0});
  p.boxes.push_back({{150.0, 200.0}, {190.0, 240.0}, 70.0});
  p.boxes.push_back({{250.0, 60.0}, {290.0, 90.0}, 45.0});
  p.boxes.push_back({{320.0, 200.0}, {360.0, 260.0}, 15.0});
  p.cylinders.push_back({{120.0, 120.0}, 10.0, 55.0});
  p.cylinders.push_back({{300.0, 150.0}, 8.0, 25.0});
  return p;
}

struct Ray {
  Eigen::Vector3d a, b;
};

// Rays from a UAV at 50 m over the middle of the city to ground points
// (z = 0) uniform in a 100 m disk around it.
std::vector<Ray> GroundRays(int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d uav(200.0, 150.0, 50.0);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    const double r = 100.0 * std::sqrt(u(rng)), phi = 2.0 * M_PI * u(rng);
    rays.push_back({uav, {uav.x() + r * std::cos(phi), uav.y() + r * std::sin(phi), 0.0}});
  }
  return rays;
}

enum Subset { kAll = 0, kClear = 1, kBlocked = 2 };

// The rays of GroundRays(4096) that are `subset` in `env`; so that there are
// enough blocked ones, the UAV also flies below the tall building's roof.
std::vector<Ray> Rays(const Environment& env, Subset subset) {
  std::vector<Ray> all = GroundRays(4096);
  if (subset == kBlocked) {
    for (Ray r : GroundRays(4096)) {
      r.a = {170.0, 180.0, 50.0};
      r.b.y() += 70.0;
      all.push_back(r);
    }
  }
  std::vector<Ray> out;
  for (const Ray& r : all) {
    const bool blocked = env.Blocked(r.a, r.b);
    if (subset == kAll || (subset == kBlocked) == blocked) out.push_back(r);
  }
  return out;
}

void BM_BlockedEmpty(benchmark::State& state) {
  const Environment env(EnvironmentParams{});
  const std::vector<Ray> rays = GroundRays(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env.Blocked(rays[i].a, rays[i].b));
    i = (i + 1) % rays.size();
  }
}
BENCHMARK(BM_BlockedEmpty)->Unit(benchmark::kNanosecond);

// Arg: the Subset of rays.
void BM_BlockedCity(benchmark::State& state) {
  const Environment env(City());
  const std::vector<Ray> rays = Rays(env, static_cast<Subset>(state.range(0)));
  std::size_t blocked = 0;
  for (const Ray& r : rays) blocked += env.Blocked(r.a, r.b);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env.Blocked(rays[i].a, rays[i].b));
    i = (i + 1) % rays.size();
  }
  state.counters["rays"] = static_cast<double>(rays.size());
  state.counters["blocked_share"] = static_cast<double>(blocked) / static_cast<double>(rays.size());
}
BENCHMARK(BM_BlockedCity)->Arg(kAll)->Arg(kClear)->Arg(kBlocked)->Unit(benchmark::kNanosecond);

void BM_OccupiedLengthCity(benchmark::State& state) {
  const Environment env(City());
  const std::vector<Ray> rays = Rays(env, static_cast<Subset>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env.OccupiedLength_m(rays[i].a, rays[i].b));
    i = (i + 1) % rays.size();
  }
}
BENCHMARK(BM_OccupiedLengthCity)->Arg(kAll)->Arg(kBlocked)->Unit(benchmark::kNanosecond);

// A 400 m path at 50 m altitude that passes 10 m beside the 70 m building
// (and over the 15 m one): no collision at the 5 m safety radius.
const Eigen::Vector3d kPathA(0.0, 190.0, 50.0), kPathB(400.0, 190.0, 50.0);

void BM_InCollisionAlongPath(benchmark::State& state) {
  const Environment env(City());
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k <= 800; ++k) points.push_back(kPathA + (kPathB - kPathA) * (k / 800.0));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env.InCollision(points[i], 5.0));
    i = (i + 1) % points.size();
  }
}
BENCHMARK(BM_InCollisionAlongPath)->Unit(benchmark::kNanosecond);

// Arg 0: the clear path above (every half-voxel sample is checked); arg 1:
// the same path 15 m further north, through the tall building.
void BM_SegmentCollisionPath(benchmark::State& state) {
  const Environment env(City());
  const Eigen::Vector3d shift(0.0, state.range(0) ? 15.0 : 0.0, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(env.SegmentCollision(kPathA + shift, kPathB + shift, 5.0));
}
BENCHMARK(BM_SegmentCollisionPath)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavsec
