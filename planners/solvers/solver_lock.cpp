#include "planners/solvers/solver_lock.hpp"

#include <pthread.h>

#include <stdexcept>

namespace uavsec {
namespace {

struct Locks {
  std::mutex ipopt;
  std::mutex csdp;
};

Locks& AllLocks();

// Before a fork every lock is taken (in one order, so two forks cannot
// deadlock each other); both processes release them after it.
void LockAll() {
  AllLocks().ipopt.lock();
  AllLocks().csdp.lock();
}
void UnlockAll() {
  AllLocks().csdp.unlock();
  AllLocks().ipopt.unlock();
}

Locks& AllLocks() {
  static Locks locks;
  static const int registered = pthread_atfork(&LockAll, &UnlockAll, &UnlockAll);
  if (registered != 0) throw std::runtime_error("SolverMutex: pthread_atfork failed");
  return locks;
}

}  // namespace

std::mutex& SolverMutex(SolverLibrary library) {
  Locks& locks = AllLocks();
  return library == SolverLibrary::kIpopt ? locks.ipopt : locks.csdp;
}

}  // namespace uavsec
