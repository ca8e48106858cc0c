#include "sim/drivers/mpi_world.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef UAVSEC_WITH_MPI
#include <mpi.h>
#endif

namespace uavsec {
namespace {

#ifdef UAVSEC_WITH_MPI
void Check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed (MPI error " + std::to_string(code) + ")");
}
#endif

// A trial as doubles: index, eve (2), estimate (2), then per planner ok,
// SEE, secrecy, outage slots. Doubles carry every field exactly (indices and
// counts are far below 2^53).
constexpr int kHeader = 5, kPerPlanner = 4;

}  // namespace

bool MpiWorld::built_with_mpi() {
#ifdef UAVSEC_WITH_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() {
#ifdef UAVSEC_WITH_MPI
  // Launched by mpirun (OpenMPI), a PMI launcher, or Slurm's PMIx srun.
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE") && !std::getenv("PMIX_RANK")) return;
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  initialized_ = true;
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    initialized_ = false;
    throw std::runtime_error("MPI_Init_thread: the MPI library gives no thread support");
  }
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
#endif
}

MpiWorld::~MpiWorld() {
#ifdef UAVSEC_WITH_MPI
  if (initialized_) MPI_Finalize();
#endif
}

std::vector<Trial> MpiWorld::GatherTrials(const std::vector<Trial>& mine, int num_planners) const {
  if (size_ == 1) return mine;
#ifdef UAVSEC_WITH_MPI
  const int width = kHeader + kPerPlanner * num_planners;
  std::vector<double> send;
  send.reserve(mine.size() * width);
  for (const Trial& t : mine) {
    send.insert(send.end(), {static_cast<double>(t.index), t.eve_m.x(), t.eve_m.y(), t.estimate_m.x(), t.estimate_m.y()});
    for (const TrialScore& s : t.scores) {
      send.insert(send.end(), {s.ok ? 1.0 : 0.0, s.see_bit_per_hz_per_j, s.secrecy_bit_per_hz,
                               static_cast<double>(s.outage_slots)});
    }
  }
  // MPI counts are ints: a share beyond 2^31 doubles (about 100 M trials
  // of four planners on one rank) must be split across more ranks.
  if (send.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("MPI_Gatherv: this rank's trials exceed 2^31 values; use more ranks");
  }
  int count = static_cast<int>(send.size());
  std::vector<int> counts(size_), offsets(size_);
  Check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<double> all;
  if (rank_ == 0) {
    long long total = 0;
    for (int r = 0; r < size_; ++r) {
      if (total > std::numeric_limits<int>::max()) throw std::runtime_error("MPI_Gatherv: more than 2^31 values in all");
      offsets[r] = static_cast<int>(total);
      total += counts[r];
    }
    all.resize(total);
  }
  Check(MPI_Gatherv(send.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::vector<Trial> out;
  for (std::size_t i = 0; i + width <= all.size(); i += width) {
    Trial t;
    t.index = static_cast<std::int64_t>(all[i]);
    t.eve_m = {all[i + 1], all[i + 2]};
    t.estimate_m = {all[i + 3], all[i + 4]};
    for (int k = 0; k < num_planners; ++k) {
      const double* p = &all[i + kHeader + kPerPlanner * k];
      t.scores.push_back({p[0] == 1.0, p[1], p[2], static_cast<int>(p[3])});
    }
    out.push_back(std::move(t));
  }
  return out;
#else
  (void)num_planners;
  return mine;
#endif
}

void MpiWorld::Abort(int code) const {
#ifdef UAVSEC_WITH_MPI
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace uavsec
