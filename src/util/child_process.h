// Running another program: argv as given (no shell), stdin from /dev/null, stdout and stderr captured or
// sent to files, its exit status or signal, and a timeout past which it is killed. hf_bench times
// viewer_offline with it; the tests run the tools with it.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace hfe::util {

struct ChildOptions {
  // Where the child starts; empty: this process's working folder.
  std::filesystem::path workDir;
  // Given: the stream goes to that file, created or emptied ("/dev/null" drops it). Empty: it is captured
  // into ChildResult::out or err.
  std::filesystem::path stdoutFile, stderrFile;
  // Past it the child is killed (SIGKILL) and ChildResult::timedOut is set; 0: no limit.
  double timeoutSeconds = 0;
};

struct ChildResult {
  int status = 0;         // as waitpid gives it
  bool timedOut = false;  // killed at the timeout
  double wall = 0;        // seconds from just before the spawn to the exit
  std::string out, err;   // what it wrote, where captured

  bool exited() const;   // by exit or return from main, not by a signal
  int exitCode() const;  // -1 unless exited()
  int signal() const;    // the signal that ended it, 0 if none
  bool succeeded() const { return !timedOut && exitCode() == 0; }
  // "exit status 3", "killed by signal 9 (Killed)", or "killed at its timeout".
  std::string describe() const;
};

// Runs args[0] (looked for on PATH when it has no '/') with args[1...] as its arguments, and waits for it.
// Throws hfe::Error when it cannot be started; whatever the child does is in the result.
ChildResult runChild(const std::vector<std::string>& args, const ChildOptions& options = {});

// The arguments joined by spaces, for messages.
std::string commandLine(const std::vector<std::string>& args);

}  // namespace hfe::util
