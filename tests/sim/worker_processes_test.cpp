#include "sim/worker_processes.hpp"

#include <signal.h>
#include <unistd.h>

#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

// Jobs run in other processes (their pids differ from ours and from each
// other's), results come back whole, and a worker takes job after job.
TEST(WorkerProcessesTest, JobsRunInChildProcessesAndComeBackWhole) {
  WorkerProcesses w(2, [](std::int64_t job) {
    // Up to 5.7 MB: far more than a socket's buffer, so replies arrive in pieces.
    return std::to_string(::getpid()) + ":" + std::string(static_cast<std::size_t>(job) * 300000, 'x');
  });
  ASSERT_EQ(w.size(), 2);
  std::set<std::string> pids;
  int done = 0;
  std::int64_t next = 0;
  for (int k = 0; k < 2; ++k) w.Submit(k, next++);
  EXPECT_THROW(w.Submit(0, 99), std::logic_error);  // busy
  while (done < 20) {
    const auto d = w.Wait(-1);
    ASSERT_TRUE(d.has_value());
    ASSERT_TRUE(d->ok);
    const std::size_t colon = d->bytes.find(':');
    pids.insert(d->bytes.substr(0, colon));
    EXPECT_EQ(d->bytes.size() - colon - 1, static_cast<std::size_t>(d->job) * 300000);
    ++done;
    if (next < 20) w.Submit(d->worker, next++);
  }
  EXPECT_FALSE(w.Wait(0).has_value());  // nobody busy
  EXPECT_EQ(pids.count(std::to_string(::getpid())), 0u);  // never in this process
  EXPECT_LE(pids.size(), 2u);
}

// The work's exception is a failed job with its message; a child that dies
// is reported with its job and signal, not waited for forever.
TEST(WorkerProcessesTest, ErrorsAndDeathsAreReported) {
  WorkerProcesses w(1, [](std::int64_t job) -> std::string {
    if (job == 1) throw std::invalid_argument("job one is bad");
    if (job == 2) ::raise(SIGKILL);
    return "fine";
  });
  w.Submit(0, 0);
  auto d = w.Wait(-1);
  ASSERT_TRUE(d && d->ok);
  EXPECT_EQ(d->bytes, "fine");
  w.Submit(0, 1);
  d = w.Wait(-1);
  ASSERT_TRUE(d.has_value());
  EXPECT_FALSE(d->ok);
  EXPECT_EQ(d->bytes, "job one is bad");
  w.Submit(0, 2);
  try {
    w.Wait(-1);
    FAIL() << "a dead worker went unnoticed";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("killed by signal 9"), std::string::npos) << m;
    EXPECT_NE(m.find("during job 2"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace uavsec
