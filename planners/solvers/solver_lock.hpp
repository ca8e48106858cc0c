#pragma once
/// @file
/// The process-wide locks of the solver libraries that allow one call at a
/// time per process (IPOPT's MUMPS, CSDP), made safe across fork(): a fork
/// waits until no other thread holds one, so the child never starts with a
/// lock held by a thread it does not have (its first solve would wait
/// forever). sim/worker_processes forks for replan and sweep workers, and
/// the Python module lets other threads plan meanwhile.

#include <mutex>

namespace uavsec {

enum class SolverLibrary { kIpopt, kCsdp };

/// The one lock of `library` in this process.
std::mutex& SolverMutex(SolverLibrary library);

}  // namespace uavsec
