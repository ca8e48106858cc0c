#pragma once
/// @file
/// Child processes that each run one function on the job numbers they are
/// sent: the way to plan in parallel with solvers that keep global state.
/// IPOPT's sequential MUMPS (Debian's IPOPT 3.11 + MUMPS 5.5, libseq) and
/// CSDP are not thread-safe, so planners/solvers serializes them per
/// process and replanning threads barely overlap (1.14 x on two threads);
/// forked children each have their own copy of that state. `fork()` copies
/// the parent as it is (the scenario, the planner factories, a plugin's
/// code), so nothing has to be described or re-loaded; results come back
/// over a socket as bytes.
///
/// Fork safety: the parent must have started no threads of its own that
/// could hold a lock at the fork (RunTrials forks before any). Libraries'
/// own threads are not copied into a child; glibc resets malloc's locks.
/// Under MPI, a child never calls MPI; with RDMA transports (openib, UCX)
/// registered memory is not usable in a child, which is why a child
/// touches nothing but its job (set RDMAV_FORK_SAFE=1 on such clusters).
/// A child never returns into the parent's code: it ends with _exit,
/// running no destructors, atexit handlers or stdio flushes of the
/// parent's state, and it is killed with its parent (PR_SET_PDEATHSIG).

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace uavsec {

class WorkerProcesses {
 public:
  /// Runs in a child: a job's result as bytes. An exception is reported to
  /// the parent as a failed job with its what().
  using Work = std::function<std::string(std::int64_t job)>;

  /// Forks `count` (>= 1) children. `job_noun` names a job in error
  /// messages ("worker process 1 ... during trial 211").
  /// @throws std::runtime_error naming the system call that failed.
  WorkerProcesses(int count, Work work, std::string job_noun = "job");
  /// Kills and reaps every child (a child may be in the middle of a job).
  ~WorkerProcesses();
  WorkerProcesses(const WorkerProcesses&) = delete;
  WorkerProcesses& operator=(const WorkerProcesses&) = delete;

  int size() const { return static_cast<int>(children_.size()); }
  bool busy(int worker) const { return children_.at(static_cast<std::size_t>(worker)).job >= 0; }

  /// Sends `job` (>= 0; the caller's number, e.g. a trial index) to an idle worker.
  /// @throws std::runtime_error if the child has died.
  void Submit(int worker, std::int64_t job);

  struct Done {
    int worker{0};
    std::int64_t job{0};
    bool ok{false};     ///< false: the work threw; `bytes` is its message
    std::string bytes;  ///< the work's result
  };
  /// Waits for a busy worker's job to finish (timeout_ms < 0: without
  /// limit); nothing on a timeout or when no worker is busy.
  /// @throws std::runtime_error if a busy child died (naming its job and
  /// how it ended: exit status or signal).
  std::optional<Done> Wait(int timeout_ms);

 private:
  struct Child {
    pid_t pid{-1};
    int fd{-1};
    std::int64_t job{-1};
  };
  [[noreturn]] void Died(std::size_t worker, const std::string& during);
  void Stop();  ///< kills and reaps every child
  std::vector<Child> children_;
  std::string job_noun_;
};

}  // namespace uavsec
