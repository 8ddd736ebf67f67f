// util::runChild, on /bin/sh scripts whose behaviour the test states: the output captured or in files,
// the exit status and signal, the working folder, the timeout, and a program that cannot be started.
#include <hfembree/hfembree.h>

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include "util/child_process.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace hfe::util {
namespace {

namespace fs = std::filesystem;

ChildResult sh(const std::string& script, const ChildOptions& options = {}) {
  return runChild({"sh", "-c", script}, options);
}

std::string contents(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ChildProcess, CapturesBothStreamsAndTheExitStatus) {
  const ChildResult r = sh("printf 'to out'; printf 'to err' >&2; exit 3");
  EXPECT_EQ(r.out, "to out");
  EXPECT_EQ(r.err, "to err");
  EXPECT_TRUE(r.exited());
  EXPECT_EQ(r.exitCode(), 3);
  EXPECT_EQ(r.signal(), 0);
  EXPECT_FALSE(r.succeeded());
  EXPECT_EQ(r.describe(), "exit status 3");
  EXPECT_TRUE(sh("exit 0").succeeded());
}

TEST(ChildProcess, OutputLargerThanAPipeIsNotLost) {
  // 1 MiB on each stream, more than a pipe holds: both are drained while the child writes.
  const ChildResult r = sh("head -c 1048576 /dev/zero; head -c 1048576 /dev/zero >&2");
  EXPECT_TRUE(r.succeeded()) << r.describe();
  EXPECT_EQ(r.out.size(), 1048576u);
  EXPECT_EQ(r.err.size(), 1048576u);
}

TEST(ChildProcess, StandardInputIsEmpty) {
  // This process's own stdin holds text for the time of the run: a child that inherited it would print it.
  const fs::path dir = hfe::test::testTempDir("child_process", true);
  std::ofstream(dir / "in.txt") << "not for the child\n";
  const int saved = ::dup(STDIN_FILENO), text = ::open((dir / "in.txt").c_str(), O_RDONLY);
  ASSERT_GE(saved, 0);
  ASSERT_GE(text, 0);
  ::dup2(text, STDIN_FILENO);
  const ChildResult r = sh("cat");
  ::dup2(saved, STDIN_FILENO);
  ::close(saved);
  ::close(text);
  EXPECT_TRUE(r.succeeded()) << r.describe();
  EXPECT_EQ(r.out, "");
  fs::remove_all(dir);
}

TEST(ChildProcess, StreamsGoToFilesWhenGiven) {
  const fs::path dir = hfe::test::testTempDir("child_process", true);
  ChildOptions o;
  o.stdoutFile = dir / "out.txt";
  o.stderrFile = dir / "err.txt";
  std::ofstream(o.stdoutFile) << "old text, longer than the new";
  const ChildResult r = sh("echo new; echo problem >&2", o);
  EXPECT_TRUE(r.succeeded());
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(contents(o.stdoutFile), "new\n");  // emptied first
  EXPECT_EQ(contents(o.stderrFile), "problem\n");
  fs::remove_all(dir);
}

TEST(ChildProcess, StartsInTheWorkingFolderGiven) {
  const fs::path dir = hfe::test::testTempDir("child_process", true);
  ChildOptions o;
  o.workDir = dir;
  const ChildResult r = sh("pwd -P", o);
  EXPECT_EQ(r.out, fs::canonical(dir).string() + "\n");
  fs::remove_all(dir);
}

TEST(ChildProcess, ASignalIsReported) {
  const ChildResult r = sh("kill -9 $$");
  EXPECT_FALSE(r.exited());
  EXPECT_EQ(r.exitCode(), -1);
  EXPECT_EQ(r.signal(), 9);
  EXPECT_FALSE(r.succeeded());
  EXPECT_EQ(r.describe().rfind("killed by signal 9 (", 0), 0u) << r.describe();
}

TEST(ChildProcess, AChildPastItsTimeoutIsKilled) {
  ChildOptions o;
  o.timeoutSeconds = 0.3;
  // Also one that has closed its output, so that only waiting for its exit can see it still runs.
  for (const char* script : {"echo started; exec sleep 60", "exec >&- 2>&-; exec sleep 60"}) {
    const ChildResult r = sh(script, o);
    EXPECT_TRUE(r.timedOut) << script;
    EXPECT_EQ(r.signal(), 9) << script;
    EXPECT_FALSE(r.succeeded()) << script;
    EXPECT_EQ(r.describe(), "killed at its timeout") << script;
  }
  const ChildResult quick = sh("echo done", o);
  EXPECT_FALSE(quick.timedOut);
  EXPECT_EQ(quick.out, "done\n");
}

TEST(ChildProcess, AProgramThatCannotStartThrows) {
  try {
    runChild({"/nonexistent/program", "--flag"});
    ADD_FAILURE() << "no error";
  } catch (const hfe::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/program --flag: could not be started"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(runChild({}), hfe::Error);
}

}  // namespace
}  // namespace hfe::util
