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

#ifdef UAVSEC_WITH_MPI
namespace {
constexpr int kTrialsTag = 15;
constexpr int kTextTag = 16;
}  // namespace
#endif

void MpiWorld::SendTrials(const std::vector<Trial>& block, int num_planners) const {
#ifdef UAVSEC_WITH_MPI
  if (rank_ == 0) throw std::logic_error("MpiWorld::SendTrials on rank 0");
  std::vector<double> send;
  send.reserve(block.size() * TrialDoubles(static_cast<std::size_t>(num_planners)));
  for (const Trial& t : block) {
    if (static_cast<int>(t.scores.size()) != num_planners) throw std::logic_error("MpiWorld::SendTrials: scores");
    AppendTrialDoubles(t, &send);
  }
  // MPI counts are ints; the driver's blocks are far smaller.
  if (send.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::logic_error("MpiWorld::SendTrials: a block beyond 2^31 values");
  }
  Check(MPI_Send(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, 0, kTrialsTag, MPI_COMM_WORLD), "MPI_Send");
#else
  (void)block;
  (void)num_planners;
  throw std::logic_error("MpiWorld::SendTrials without MPI");
#endif
}

std::vector<Trial> MpiWorld::ReceiveTrials(int from, int num_planners, bool wait) const {
  std::vector<Trial> out;
#ifdef UAVSEC_WITH_MPI
  MPI_Status status;
  if (wait) {
    Check(MPI_Probe(from, kTrialsTag, MPI_COMM_WORLD, &status), "MPI_Probe");
  } else {
    int arrived = 0;
    Check(MPI_Iprobe(from, kTrialsTag, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
    if (!arrived) return out;
  }
  int count = 0;
  Check(MPI_Get_count(&status, MPI_DOUBLE, &count), "MPI_Get_count");
  std::vector<double> all(static_cast<std::size_t>(count));
  Check(MPI_Recv(all.data(), count, MPI_DOUBLE, from, kTrialsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  const std::size_t width = TrialDoubles(static_cast<std::size_t>(num_planners));
  if (all.size() % width != 0) {
    throw std::runtime_error("MPI_Recv: rank " + std::to_string(from) + " sent a block of " +
                             std::to_string(all.size()) + " values, not whole trials of " + std::to_string(width));
  }
  for (std::size_t i = 0; i + width <= all.size(); i += width) {
    out.push_back(TrialFromDoubles(&all[i], static_cast<std::size_t>(num_planners)));
  }
#else
  (void)from;
  (void)num_planners;
  (void)wait;
  throw std::logic_error("MpiWorld::ReceiveTrials without MPI");
#endif
  return out;
}

void MpiWorld::SendText(const std::string& text) const {
#ifdef UAVSEC_WITH_MPI
  if (rank_ == 0) throw std::logic_error("MpiWorld::SendText on rank 0");
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::logic_error("MpiWorld::SendText: a text beyond 2^31 bytes");
  }
  Check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTextTag, MPI_COMM_WORLD), "MPI_Send");
#else
  (void)text;
  throw std::logic_error("MpiWorld::SendText without MPI");
#endif
}

std::string MpiWorld::ReceiveText(int from) const {
  std::string out;
#ifdef UAVSEC_WITH_MPI
  MPI_Status status;
  Check(MPI_Probe(from, kTextTag, MPI_COMM_WORLD, &status), "MPI_Probe");
  int count = 0;
  Check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
  out.resize(static_cast<std::size_t>(count));
  Check(MPI_Recv(out.data(), count, MPI_CHAR, from, kTextTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
#else
  (void)from;
  throw std::logic_error("MpiWorld::ReceiveText without MPI");
#endif
  return out;
}

bool MpiWorld::AllTrue(bool ok) const {
  if (size_ == 1) return ok;
#ifdef UAVSEC_WITH_MPI
  int mine = ok ? 1 : 0, all = 0;
  Check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD), "MPI_Allreduce");
  return all != 0;
#else
  return ok;
#endif
}

void MpiWorld::Abort(int code) const {
#ifdef UAVSEC_WITH_MPI
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace uavsec
