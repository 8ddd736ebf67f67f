#include "util/child_process.h"

#include <hfembree/hfembree.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <thread>

extern char** environ;

namespace hfe::util {
namespace {

using Clock = std::chrono::steady_clock;

// Closes its descriptor when it goes, so that no early return or throw leaks a pipe end.
struct Descriptor {
  int fd = -1;
  Descriptor() = default;
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// Frees the spawn file actions however runChild leaves.
struct FileActions {
  posix_spawn_file_actions_t actions;
  FileActions() { posix_spawn_file_actions_init(&actions); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
};

// The child's end of one output stream: a file it opens itself, or the write end of a pipe whose read end
// (*read) this process drains.
void routeOutput(FileActions& fa, int stream, const std::filesystem::path& file, Descriptor* read, Descriptor* write) {
  if (!file.empty()) {
    posix_spawn_file_actions_addopen(&fa.actions, stream, file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    return;
  }
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  read->fd = ends[0], write->fd = ends[1];
  posix_spawn_file_actions_adddup2(&fa.actions, write->fd, stream);
}

}  // namespace

bool ChildResult::exited() const { return WIFEXITED(status); }
int ChildResult::exitCode() const { return exited() ? WEXITSTATUS(status) : -1; }
int ChildResult::signal() const { return WIFSIGNALED(status) ? WTERMSIG(status) : 0; }

std::string ChildResult::describe() const {
  if (timedOut) return "killed at its timeout";
  if (exited()) return "exit status " + std::to_string(exitCode());
  if (signal()) return "killed by signal " + std::to_string(signal()) + " (" + strsignal(signal()) + ")";
  return "wait status " + std::to_string(status);
}

std::string commandLine(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + a;
  return s;
}

ChildResult runChild(const std::vector<std::string>& args, const ChildOptions& options) {
  if (args.empty()) throw Error("runChild: no program to run");
  FileActions fa;
  posix_spawn_file_actions_addopen(&fa.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  Descriptor outRead, outWrite, errRead, errWrite;
  routeOutput(fa, STDOUT_FILENO, options.stdoutFile, &outRead, &outWrite);
  routeOutput(fa, STDERR_FILENO, options.stderrFile, &errRead, &errWrite);
  // After the opens, so that the files are named relative to this process's folder.
  if (!options.workDir.empty()) posix_spawn_file_actions_addchdir_np(&fa.actions, options.workDir.c_str());
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  ChildResult child;
  const auto start = Clock::now();
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0].c_str(), &fa.actions, nullptr, argv.data(), environ);
  // The child has its own copies; with ours closed, the pipes end when the child exits.
  outWrite.reset();
  errWrite.reset();
  if (spawned != 0) throw Error(commandLine(args) + ": could not be started: " + std::strerror(spawned));

  std::optional<Clock::time_point> deadline;
  if (options.timeoutSeconds > 0)
    deadline =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeoutSeconds));
  const auto pastDeadline = [&] { return deadline && Clock::now() >= *deadline; };
  while ((outRead.fd >= 0 || errRead.fd >= 0) && !child.timedOut) {
    long long waitMs = 1000;
    if (deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - Clock::now()).count();
      child.timedOut = left <= 0;
      waitMs = std::min<long long>(left, waitMs);
    }
    if (child.timedOut) break;
    pollfd fds[2] = {{outRead.fd, POLLIN, 0}, {errRead.fd, POLLIN, 0}};  // poll skips negative descriptors
    const int ready = ::poll(fds, 2, int(waitMs));
    if (ready < 0 && errno != EINTR) {
      const int error = errno;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      throw Error(commandLine(args) + ": poll: " + std::strerror(error));
    }
    for (int k = 0; k < 2 && ready > 0; ++k) {
      if (!fds[k].revents) continue;
      Descriptor& d = k == 0 ? outRead : errRead;
      char buf[4096];
      const ssize_t n = ::read(d.fd, buf, sizeof buf);
      if (n > 0)
        (k == 0 ? child.out : child.err).append(buf, size_t(n));
      else if (n == 0 || errno != EINTR)
        d.reset();
    }
  }
  // A child may close its output and run on, so its exit is awaited within the same deadline; the short
  // sleep keeps the wall clock's error far below a millisecond.
  for (;;) {
    if (child.timedOut) ::kill(pid, SIGKILL);
    const bool block = child.timedOut || !deadline;
    const pid_t exited = ::waitpid(pid, &child.status, block ? 0 : WNOHANG);
    if (exited == pid) break;
    if (exited < 0 && errno != EINTR) throw Error(commandLine(args) + ": waitpid: " + std::strerror(errno));
    child.timedOut = pastDeadline();
    if (!child.timedOut && !block) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  child.wall = std::chrono::duration<double>(Clock::now() - start).count();
  return child;
}

}  // namespace hfe::util
