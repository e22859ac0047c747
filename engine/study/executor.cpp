#include "engine/study/executor.hpp"

#include "engine/core/run_control.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace camber {
namespace {

class SerialExecutor : public Executor {
 public:
  void map(size_t n, const Work& work, const std::function<void(const nlohmann::json&)>& on_record,
           const std::function<void(size_t, const nlohmann::json&)>& on_done) override {
    for (size_t i = 0; i < n; ++i) {
      nlohmann::json r;
      try {
        r = work(i, on_record);
      } catch (const Cancelled&) {
        throw;  // the user stopped the run: not a task's failure
      } catch (const std::exception& e) {
        r = {{"error", e.what()}};
      }
      on_done(i, r);
    }
  }
  int jobs() const override { return 1; }
};

bool writeAll(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<size_t>(w);
  }
  return true;
}

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;  // task pipe (write end), result pipe (read end)
  long task = -1;          // task in flight, -1 when idle
  std::string buffer;      // partial line from the worker
};

// The worker process: tasks in, records and results out, until the task pipe closes.
[[noreturn]] void workerMain(int in, int out, const Executor::Work& work) {
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  FILE* f = ::fdopen(in, "r");
  char line[64];
  while (f && std::fgets(line, sizeof line, f)) {
    const size_t task = std::strtoul(line, nullptr, 10);
    nlohmann::json r;
    const Executor::Emit emit = [&](const nlohmann::json& rec) {
      if (!writeAll(out, nlohmann::json{{"record", rec}}.dump() + "\n")) ::_exit(1);
    };
    try {
      r = work(task, emit);
    } catch (const std::exception& e) {
      r = {{"error", e.what()}};
    }
    if (!writeAll(out, nlohmann::json{{"done", task}, {"result", r}}.dump() + "\n")) ::_exit(1);
  }
  ::_exit(0);  // no destructors, no atexit handlers: they belong to the parent
}

class ProcessExecutor : public Executor {
 public:
  explicit ProcessExecutor(int jobs) : jobs_(jobs) {}
  int jobs() const override { return jobs_; }

  void map(size_t n, const Work& work, const std::function<void(const nlohmann::json&)>& on_record,
           const std::function<void(size_t, const nlohmann::json&)>& on_done) override {
    if (n == 0) return;
    std::signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe must not kill the caller
    std::deque<size_t> pending;
    for (size_t i = 0; i < n; ++i) pending.push_back(i);
    std::vector<Worker> workers;
    const size_t nw = std::min<size_t>(static_cast<size_t>(jobs_), n);
    for (size_t k = 0; k < nw; ++k) workers.push_back(spawn(work));
    size_t finished = 0;
    auto assign = [&](Worker& w) {
      if (pending.empty() || w.task >= 0) return;
      w.task = static_cast<long>(pending.front());
      pending.pop_front();
      if (!writeAll(w.to, std::to_string(w.task) + "\n")) {
        // The worker is gone; its death is noticed when its result pipe closes.
      }
    };
    for (Worker& w : workers) assign(w);
    while (finished < n) {
      std::vector<pollfd> fds;
      for (const Worker& w : workers) fds.push_back({w.from, POLLIN, 0});
      if (::poll(fds.data(), fds.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
      }
      for (size_t k = 0; k < workers.size(); ++k) {
        if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Worker& w = workers[k];
        char buf[65536];
        const ssize_t r = ::read(w.from, buf, sizeof buf);
        if (r > 0) {
          w.buffer.append(buf, static_cast<size_t>(r));
          size_t nl;
          while ((nl = w.buffer.find('\n')) != std::string::npos) {
            const nlohmann::json msg = nlohmann::json::parse(w.buffer.substr(0, nl));
            w.buffer.erase(0, nl + 1);
            if (msg.contains("record")) {
              on_record(msg["record"]);
            } else {
              on_done(msg["done"].get<size_t>(), msg["result"]);
              ++finished;
              w.task = -1;
              assign(w);
            }
          }
          continue;
        }
        if (r < 0 && errno == EINTR) continue;
        // The worker died: its task fails with the cause; a new worker takes its place.
        int status = 0;
        ::close(w.from);
        ::close(w.to);
        ::waitpid(w.pid, &status, 0);
        if (w.task >= 0) {
          const std::string why = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                      : "exited with status " + std::to_string(WEXITSTATUS(status));
          on_done(static_cast<size_t>(w.task), {{"error", "the worker process died (" + why + ")"}});
          ++finished;
        }
        w = spawn(work);
        assign(w);
      }
    }
    for (Worker& w : workers) {
      ::close(w.to);
      ::close(w.from);
    }
    for (Worker& w : workers) ::waitpid(w.pid, nullptr, 0);
  }

 private:
  Worker spawn(const Work& work) {
    int a[2], b[2];
    if (::pipe2(a, O_CLOEXEC) != 0 || ::pipe2(b, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("cannot create a pipe for a worker: ") + std::strerror(errno));
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(a[1]);
      ::close(b[0]);
      workerMain(a[0], b[1], work);
    }
    ::close(a[0]);
    ::close(b[1]);
    Worker w;
    w.pid = pid;
    w.to = a[1];
    w.from = b[0];
    return w;
  }
  int jobs_;
};

}  // namespace

std::unique_ptr<Executor> makeExecutor(int jobs) {
  if (jobs <= 1) return std::make_unique<SerialExecutor>();
  return std::make_unique<ProcessExecutor>(jobs);
}

}  // namespace camber
