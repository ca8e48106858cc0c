#include "sim/io/map_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

std::unique_ptr<octomap::OcTree> ReadMap(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError("map file " + path + ": no such file");
  if (std::filesystem::is_directory(path)) throw InputError("map file " + path + ": is a directory");
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".bt") {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("map file " + path + ": cannot be read");
    auto tree = std::make_unique<octomap::OcTree>(0.1);
    // readBinary checks the "# Octomap OcTree binary file" header and the
    // data size; it returns false (and logs) on anything else.
    if (!tree->readBinary(in)) throw InputError("map file " + path + ": not a valid OctoMap binary tree (.bt)");
    return tree;
  }
  if (ext == ".ot") {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("map file " + path + ": cannot be read");
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    if (!any) throw InputError("map file " + path + ": not a valid OctoMap tree (.ot)");
    auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
    if (!tree) {
      throw InputError("map file " + path + ": holds a " + any->getTreeType() +
                       ", not an occupancy OcTree (write it as an OcTree)");
    }
    any.release();
    return std::unique_ptr<octomap::OcTree>(tree);
  }
  throw InputError("map file " + path + ": unknown extension '" + ext + "' (an OctoMap .bt or .ot file)");
}

// The voxels of ours that a loaded map's occupied leaves fill: Environment's
// constructor (models/environment.cpp) marks every voxel center within
// half a leaf plus half a voxel (less eps) of the leaf's center. Counted
// leaf by leaf, so voxels that two leaves share count twice: an upper
// bound, in O(leaves) before anything is filled.
double LoadedMapVoxels(const octomap::OcTree& loaded, double res) {
  const double eps = 1e-9 * res;
  auto centers = [res](double lo, double hi) {
    const double first = std::ceil(lo / res - 0.5), last = std::floor(hi / res - 0.5);
    return std::max(0.0, last - first + 1.0);
  };
  double voxels = 0.0;
  for (auto it = loaded.begin_leafs(); it != loaded.end_leafs(); ++it) {
    if (!loaded.isNodeOccupied(*it)) continue;
    const double reach = it.getSize() / 2.0 + res / 2.0 - eps;
    const octomap::point3d c = it.getCoordinate();
    voxels += centers(c.x() - reach, c.x() + reach) * centers(c.y() - reach, c.y() + reach) *
              centers(c.z() - reach, c.z() + reach);
  }
  return voxels;
}

}  // namespace

void CheckMapFits(const EnvironmentParams& environment, double budget_bytes) {
  const double voxels = environment.EstimatedVoxels();
  const double bytes = voxels * kMapBytesPerVoxel;
  if (bytes <= budget_bytes) return;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "environment: the boxes and cylinders fill up to %.3g voxels at resolution_m = %g m, about %.3g GB "
                "of map (and %.0f s to build); %.3g GB are available: raise environment.resolution_m (the voxel "
                "count falls with its cube) or make the solids smaller",
                voxels, environment.resolution_m, bytes / 1e9, voxels * 1e-6, budget_bytes / 1e9);
  throw InputError(msg);
}

namespace {

// The room left under this process's cgroup (v2) memory limit, if it has
// one: in a container or a batch job's slice that limit, not the machine's
// memory, is where the kernel kills.
double CgroupRoomBytes() {
  std::ifstream self("/proc/self/cgroup");
  std::string dir;
  for (std::string line; std::getline(self, line);) {
    if (line.rfind("0::", 0) == 0) dir = line.substr(3);
  }
  double room = 1e300;
  // The limits of the process's own group and of each group above it.
  for (std::filesystem::path p = "/sys/fs/cgroup" + dir;; p = p.parent_path()) {
    std::ifstream max_file(p / "memory.max"), current_file(p / "memory.current");
    double max = 0.0, current = 0.0;
    if (max_file >> max && current_file >> current) room = std::min(room, std::max(0.0, max - current));
    if (p == "/sys/fs/cgroup" || !p.has_parent_path() || p.parent_path() == p) break;
  }
  return room;
}

}  // namespace

double AvailableMemoryBytes() {
  double available = 0.0;
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    double kb = 0.0;
    if (std::sscanf(line.c_str(), "MemAvailable: %lf kB", &kb) == 1) available = kb * 1024.0;
  }
  if (available == 0.0) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    available = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 1e18;
  }
  return std::min(available, CgroupRoomBytes());
}

World LoadWorld(Scenario scenario) { return LoadWorld(std::move(scenario), AvailableMemoryBytes()); }

World LoadWorld(Scenario scenario, double budget_bytes) {
  // Before anything is built: a map that cannot fit is said, not killed halfway.
  const EnvironmentParams& e = scenario.environment;
  CheckMapFits(e, budget_bytes);
  if (e.map_file.empty()) return MakeWorld(std::move(scenario));
  const std::unique_ptr<octomap::OcTree> loaded = ReadMap(e.map_file);
  // A coarse map expands into many of our voxels (a 10 m leaf at 1 m is
  // 1 000 of them, filled at about a microsecond each): estimated too.
  const double file_voxels = LoadedMapVoxels(*loaded, e.resolution_m);
  const double voxels = e.EstimatedVoxels() + file_voxels;
  if (voxels * kMapBytesPerVoxel > budget_bytes) {
    char msg[640];
    std::snprintf(msg, sizeof msg,
                  "map file %s: its occupied leaves (resolution %g m) fill up to %.3g voxels at "
                  "environment.resolution_m = %g m (%.3g with the boxes and cylinders), about %.3g GB of map (and "
                  "%.0f s to build); %.3g GB are available: raise environment.resolution_m (the voxel count falls "
                  "with its cube) or use a smaller map",
                  e.map_file.c_str(), loaded->getResolution(), file_voxels, e.resolution_m, voxels,
                  voxels * kMapBytesPerVoxel / 1e9, voxels * 1e-6, budget_bytes / 1e9);
    throw InputError(msg);
  }
  return MakeWorld(std::move(scenario), loaded.get());
}

void WriteMapFile(const std::string& path, const Environment& environment) {
  std::ostringstream out(std::ios::binary);
  // writeBinaryConst: the tree is not pruned first (writeBinary would modify it).
  if (!environment.tree().writeBinaryConst(out)) {
    throw std::runtime_error("cannot serialize the map for " + path);
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace uavsec
