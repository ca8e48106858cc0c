#include "sim/worker_processes.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <utility>

namespace uavsec {
namespace {

[[noreturn]] void SystemError(const char* call) {
  throw std::runtime_error(std::string("worker processes: ") + call + ": " + std::strerror(errno));
}

// Whole buffers over a stream socket; false when the peer is gone.
bool SendAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t put = ::send(fd, p, n, MSG_NOSIGNAL);  // no SIGPIPE if the peer died
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) return false;
    p += put;
    n -= static_cast<std::size_t>(put);
  }
  return true;
}

bool ReceiveAll(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t got = ::recv(fd, p, n, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got;
    n -= static_cast<std::size_t>(got);
  }
  return true;
}

struct ResultHeader {
  std::int64_t job;
  std::uint64_t length;
  std::uint8_t ok;
};

[[noreturn]] void ChildLoop(int fd, const WorkerProcesses::Work& work) {
  for (;;) {
    std::int64_t job = -1;
    if (!ReceiveAll(fd, &job, sizeof job)) ::_exit(0);  // the parent closed: done
    ResultHeader h{job, 0, 1};
    std::string bytes;
    try {
      bytes = work(job);
    } catch (const std::exception& e) {
      h.ok = 0;
      bytes = e.what();
    } catch (...) {
      h.ok = 0;
      bytes = "an exception that is not a std::exception";
    }
    h.length = bytes.size();
    if (!SendAll(fd, &h, sizeof h) || !SendAll(fd, bytes.data(), bytes.size())) ::_exit(1);
  }
}

}  // namespace

WorkerProcesses::WorkerProcesses(int count, Work work, std::string job_noun) : job_noun_(std::move(job_noun)) {
  if (count < 1) throw std::invalid_argument("WorkerProcesses: count must be >= 1");
  // Whatever the parent buffered would otherwise be written by every child too.
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  try {
    for (int i = 0; i < count; ++i) {
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) SystemError("socketpair");
      const pid_t pid = ::fork();
      if (pid < 0) {
        const int err = errno;
        ::close(sv[0]);
        ::close(sv[1]);
        errno = err;
        SystemError("fork");
      }
      if (pid == 0) {
        // A child ends with its parent (killed or crashed mid-trial), and
        // keeps only its own end of the sockets.
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) ::_exit(0);
        ::close(sv[0]);
        for (const Child& c : children_) ::close(c.fd);
        ChildLoop(sv[1], work);
      }
      ::close(sv[1]);
      children_.push_back({pid, sv[0], -1});
    }
  } catch (...) {
    Stop();  // the children started so far: no destructor runs for a constructor that throws
    throw;
  }
}

WorkerProcesses::~WorkerProcesses() { Stop(); }

void WorkerProcesses::Stop() {
  for (Child& c : children_) {
    ::close(c.fd);
    if (c.pid > 0) ::kill(c.pid, SIGKILL);
  }
  for (Child& c : children_) {
    if (c.pid <= 0) continue;
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    c.pid = -1;
  }
  children_.clear();
}

void WorkerProcesses::Died(std::size_t worker, const std::string& during) {
  Child& c = children_[worker];
  int status = 0;
  std::string how = "ended";
  // Its socket closed, so it is ending: give it a second to be reaped as
  // it ended, then make sure (a child that broke the protocol but lives
  // must not hang the parent).
  pid_t reaped = 0;
  for (int i = 0; i < 100 && (reaped = ::waitpid(c.pid, &status, WNOHANG)) == 0; ++i) ::usleep(10000);
  if (reaped == 0) {
    ::kill(c.pid, SIGKILL);
    reaped = ::waitpid(c.pid, &status, 0);
    how = "broke off its reply and was killed";
    status = 0;
  } else if (reaped == c.pid) {
    if (WIFSIGNALED(status)) {
      how = "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
    } else if (WIFEXITED(status)) {
      how = "exited with status " + std::to_string(WEXITSTATUS(status));
    }
  }
  const pid_t pid = c.pid;
  c.pid = -1;  // reaped: never signalled again (the number may be reused)
  throw std::runtime_error("worker process " + std::to_string(worker) + " (pid " + std::to_string(pid) + ") " + how +
                           " " + during);
}

void WorkerProcesses::Submit(int worker, std::int64_t job) {
  Child& c = children_.at(static_cast<std::size_t>(worker));
  if (c.job >= 0) throw std::logic_error("WorkerProcesses::Submit to a busy worker");
  if (job < 0) throw std::invalid_argument("WorkerProcesses::Submit: job must be >= 0");
  if (!SendAll(c.fd, &job, sizeof job)) Died(static_cast<std::size_t>(worker), "before " + job_noun_ + " " + std::to_string(job));
  c.job = job;
}

std::optional<WorkerProcesses::Done> WorkerProcesses::Wait(int timeout_ms) {
  std::vector<pollfd> fds;
  std::vector<std::size_t> who;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].job < 0) continue;
    fds.push_back({children_[i].fd, POLLIN, 0});
    who.push_back(i);
  }
  if (fds.empty()) return std::nullopt;
  int ready;
  do {
    ready = ::poll(fds.data(), fds.size(), timeout_ms);
  } while (ready < 0 && errno == EINTR);
  if (ready < 0) SystemError("poll");
  for (std::size_t k = 0; k < fds.size(); ++k) {
    if (fds[k].revents == 0) continue;
    Child& c = children_[who[k]];
    const std::string during = "during " + job_noun_ + " " + std::to_string(c.job);
    ResultHeader h{};
    if (!ReceiveAll(c.fd, &h, sizeof h) || h.job != c.job) Died(who[k], during);
    Done d;
    d.worker = static_cast<int>(who[k]);
    d.job = h.job;
    d.ok = h.ok == 1;
    d.bytes.resize(h.length);
    if (!ReceiveAll(c.fd, d.bytes.data(), d.bytes.size())) Died(who[k], during);
    c.job = -1;
    return d;
  }
  return std::nullopt;
}

}  // namespace uavsec
