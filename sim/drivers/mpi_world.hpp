#pragma once
/// @file
/// The one adapter around MPI (OpenMPI from Debian; built when CMake finds
/// MPI, option UAVSEC_WITH_MPI). `uavsec montecarlo` under `mpirun -np R`
/// splits trials by index (trial i runs on rank i mod R) and sends them to
/// rank 0 in blocks as they finish; rank 0 alone writes the outputs. Without MPI (or a plain start
/// without mpirun) the world is one rank. Every MPI call's return code is
/// checked; a failure throws std::runtime_error naming the call.

#include <string>
#include <vector>

#include "sim/monte_carlo.hpp"

namespace uavsec {

class MpiWorld {
 public:
  /// Initializes MPI when it was built in and the process was started by a
  /// launcher (mpirun sets OMPI_COMM_WORLD_SIZE or PMI_SIZE); otherwise the
  /// world is this one process and MPI is never touched. Funneled threading:
  /// only the main thread calls MPI, worker threads never do.
  MpiWorld();
  ~MpiWorld();  ///< MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  static bool built_with_mpi();

  /// A rank > 0 sends a block of its trials to rank 0 (`num_planners`
  /// scores per trial); blocks arrive in the order they were sent.
  void SendTrials(const std::vector<Trial>& block, int num_planners) const;
  /// Rank 0: the next block rank `from` sent; with `wait` false, empty if
  /// none has arrived yet.
  std::vector<Trial> ReceiveTrials(int from, int num_planners, bool wait) const;

  /// A rank > 0 sends a text to rank 0 (`uavsec sweep`'s point results);
  /// texts arrive in the order they were sent.
  void SendText(const std::string& text) const;
  /// Rank 0: the next text rank `from` sent, waiting for it.
  std::string ReceiveText(int from) const;

  /// Every rank: whether `ok` is true on every rank (MPI_Allreduce).
  bool AllTrue(bool ok) const;

  /// Ends every rank (after a fatal error on one: the others would wait).
  [[noreturn]] void Abort(int code) const;

 private:
  int rank_{0};
  int size_{1};
  bool initialized_{false};
};

}  // namespace uavsec
