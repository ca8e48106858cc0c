#include "planners/solvers/solver_lock.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(SolverLockTest, EachLibraryHasOneLock) {
  EXPECT_EQ(&SolverMutex(SolverLibrary::kIpopt), &SolverMutex(SolverLibrary::kIpopt));
  EXPECT_NE(&SolverMutex(SolverLibrary::kIpopt), &SolverMutex(SolverLibrary::kCsdp));
}

// A fork while another thread holds a solver's lock waits for it to be
// released: the child can then take every lock (without the fork handlers
// its copy would stay locked for good, and try_lock would fail).
TEST(SolverLockTest, AForkWaitsForAThreadHoldingALock) {
  for (SolverLibrary library : {SolverLibrary::kIpopt, SolverLibrary::kCsdp}) {
    std::atomic<bool> held{false};
    std::thread holder([&] {
      const std::lock_guard<std::mutex> lock(SolverMutex(library));
      held = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    });
    while (!held) std::this_thread::yield();
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const bool ipopt = SolverMutex(SolverLibrary::kIpopt).try_lock();
      const bool csdp = SolverMutex(SolverLibrary::kCsdp).try_lock();
      ::_exit(ipopt && csdp ? 0 : 1);
    }
    holder.join();
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child found a lock held";
  }
}

}  // namespace
}  // namespace uavsec
