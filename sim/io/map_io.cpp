#include "sim/io/map_io.hpp"

#include <unistd.h>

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

double AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    double kb = 0.0;
    if (std::sscanf(line.c_str(), "MemAvailable: %lf kB", &kb) == 1) return kb * 1024.0;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 1e18;
}

World LoadWorld(Scenario scenario) {
  // Before anything is built: a map that cannot fit is said, not killed halfway.
  CheckMapFits(scenario.environment, AvailableMemoryBytes());
  if (scenario.environment.map_file.empty()) return MakeWorld(std::move(scenario));
  const std::unique_ptr<octomap::OcTree> loaded = ReadMap(scenario.environment.map_file);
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
