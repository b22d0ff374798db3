// Real child processes (/bin/sh, sleep): exit codes, signals, captured output,
// environment, process groups, the kill-on-destruction guarantee, and the
// end of a child whose parent is killed.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/process.hpp"

namespace odamot::process {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;

std::vector<std::string> shell(const std::string& script) { return {"/bin/sh", "-c", script}; }

// Every line of `pipe` until the writer closes it.
std::vector<std::string> readAll(ChildProcess& child, OutputPipe* pipe) {
  std::vector<std::string> lines;
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (pipe->open() && std::chrono::steady_clock::now() < deadline) {
    pipe->drain([&](const std::string& line) { lines.push_back(line); });
    child.poll();
  }
  return lines;
}

// Running (not gone, not a zombie that nobody has reaped yet).
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, command, state;
  if (!(stat >> pid_field >> command >> state)) return false;
  return state != "Z";
}

TEST(ChildProcess, ReportsTheExitCode) {
  ChildProcess child(shell("exit 3"));
  EXPECT_EQ(child.waitExit(seconds(10)), 3);
  ASSERT_TRUE(child.status());
  EXPECT_FALSE(child.status()->succeeded());
  EXPECT_EQ(child.status()->describe(), "exited with code 3");
  EXPECT_FALSE(child.running());
}

TEST(ChildProcess, ReportsItsMemoryWhileRunningAndItsCpuTimeAndPeakMemoryAtTheEnd) {
  // Some CPU time (a shell loop), then time to look at it.
  ChildProcess child(shell("i=0; while [ $i -lt 50000 ]; do i=$((i+1)); done; sleep 0.5"));
  std::optional<long> resident;
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (!resident && std::chrono::steady_clock::now() < deadline) resident = child.residentKb();
  ASSERT_TRUE(resident) << "no /proc/<pid>/statm for a running child";
  EXPECT_GT(*resident, 0);
  EXPECT_FALSE(child.usage());
  ASSERT_EQ(child.waitExit(seconds(30)), 0);
  ASSERT_TRUE(child.usage());
  EXPECT_GT(child.usage()->user_s + child.usage()->system_s, 0.0);
  EXPECT_GT(child.usage()->peak_rss_kb, 0);
  EXPECT_FALSE(child.residentKb());
}

TEST(ChildProcess, AnExitedChildNotYetReapedHasNoResidentMemory) {
  ChildProcess child({"/bin/true"});
  // /bin/true exits at once; without poll() it stays a zombie, whose statm reads 0 pages.
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (child.residentKb() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(milliseconds(5));
  EXPECT_FALSE(child.residentKb());
  EXPECT_TRUE(child.running()) << "not reaped yet";
  ASSERT_EQ(child.waitExit(seconds(10)), 0);
}

TEST(ChildProcess, ReportsTheSignalThatKilledIt) {
  ChildProcess child({"/bin/sleep", "60"});
  EXPECT_FALSE(child.waitExit(milliseconds(0)).has_value());
  EXPECT_TRUE(child.running());
  child.signal(SIGKILL);
  EXPECT_EQ(child.waitExit(seconds(10)), 128 + SIGKILL);
  EXPECT_THAT(child.status()->describe(), HasSubstr("was killed by signal 9"));
}

TEST(ChildProcess, CapturesStdoutAndStderrLineByLine) {
  SpawnOptions options;
  options.capture_output = true;
  ChildProcess child(shell("echo one; echo two; printf 'no newline' >&2"), options);
  EXPECT_EQ(readAll(child, child.output()), (std::vector<std::string>{"one", "two"}));
  EXPECT_EQ(readAll(child, child.errors()), std::vector<std::string>{"no newline"});
  EXPECT_EQ(child.waitExit(seconds(10)), 0);
  EXPECT_TRUE(child.status()->succeeded());
}

TEST(ChildProcess, WithoutCaptureHasNoPipes) {
  ChildProcess child(shell("exit 0"));
  EXPECT_EQ(child.output(), nullptr);
  EXPECT_EQ(child.errors(), nullptr);
  EXPECT_EQ(child.waitExit(seconds(10)), 0);
}

TEST(ChildProcess, AddsItsEnvironmentToOurs) {
  ::setenv("ODAMOT_PROCESS_TEST_INHERITED", "inherited", 1);
  SpawnOptions options;
  options.capture_output = true;
  options.env = {"ODAMOT_PROCESS_TEST_ADDED=added"};
  ChildProcess child(shell("echo $ODAMOT_PROCESS_TEST_INHERITED $ODAMOT_PROCESS_TEST_ADDED"), options);
  EXPECT_EQ(readAll(child, child.output()), std::vector<std::string>{"inherited added"});
}

TEST(ChildProcess, StartsAtTheNiceValueAskedFor) {
  SpawnOptions options;
  options.capture_output = true;
  options.nice = 3;
  // nice(1) without arguments prints the niceness it runs at.
  ChildProcess child({"/usr/bin/nice"}, options);
  errno = 0;
  const int ours = ::getpriority(PRIO_PROCESS, 0);
  ASSERT_EQ(errno, 0);
  EXPECT_EQ(readAll(child, child.output()), std::vector<std::string>{std::to_string(std::min(ours + 3, 19))});
  EXPECT_EQ(child.waitExit(seconds(10)), 0);
}

TEST(ChildProcess, OwnGroupSignalsReachItsChildren) {
  SpawnOptions options;
  options.own_process_group = true;
  options.capture_output = true;
  // The shell waits for a grandchild; a signal to the process alone would leave that one running.
  ChildProcess child(shell("sleep 60 & echo $!; wait"), options);
  std::string grandchild;
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (grandchild.empty() && std::chrono::steady_clock::now() < deadline) {
    child.output()->drain([&](const std::string& line) { grandchild = line; });
  }
  ASSERT_FALSE(grandchild.empty());
  EXPECT_EQ(::getpgid(child.pid()), child.pid());
  child.signal(SIGTERM);
  EXPECT_EQ(child.waitExit(seconds(10)), 128 + SIGTERM);
  const pid_t sleeper = static_cast<pid_t>(std::stoi(grandchild));
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    gone = !alive(sleeper);
    if (!gone) ::usleep(10000);
  }
  EXPECT_TRUE(gone) << "the grandchild " << sleeper << " survived a signal to the group";
}

TEST(ChildProcess, DestructionKillsAndReapsARunningChild) {
  pid_t pid = -1;
  {
    ChildProcess child({"/bin/sleep", "60"});
    pid = child.pid();
    ASSERT_EQ(::kill(pid, 0), 0);
  }
  EXPECT_EQ(::kill(pid, 0), -1);
  EXPECT_EQ(errno, ESRCH);
}

// Forks a parent that starts `sleep 60` with `options` and reports its pid,
// then kills that parent with SIGKILL (no destructor, no clean-up) and reaps
// it. Returns the sleeper's pid, or -1 if the parent could not report it.
pid_t sleeperOfAKilledParent(const SpawnOptions& options) {
  int pids[2];
  if (::pipe(pids) != 0) return -1;
  const pid_t parent = ::fork();
  if (parent < 0) return -1;
  if (parent == 0) {
    ::close(pids[0]);
    ChildProcess child({"/bin/sleep", "60"}, options);
    const pid_t pid = child.pid();
    if (::write(pids[1], &pid, sizeof pid) != static_cast<ssize_t>(sizeof pid)) ::_exit(1);
    ::pause();
    ::_exit(0);
  }
  ::close(pids[1]);
  pid_t sleeper = -1;
  if (::read(pids[0], &sleeper, sizeof sleeper) != static_cast<ssize_t>(sizeof sleeper)) sleeper = -1;
  ::close(pids[0]);
  ::kill(parent, SIGKILL);
  int status = 0;
  ::waitpid(parent, &status, 0);
  return sleeper;
}

TEST(ChildProcess, EndsWhenItsParentIsKilled) {
  const pid_t sleeper = sleeperOfAKilledParent(SpawnOptions{});
  ASSERT_GT(sleeper, 0);
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    gone = !alive(sleeper);
    if (!gone) ::usleep(10000);
  }
  EXPECT_TRUE(gone) << "the child " << sleeper << " outlived its killed parent";
  if (!gone) ::kill(sleeper, SIGKILL);
}

TEST(ChildProcess, WithoutAParentDeathSignalItOutlivesItsParent) {
  SpawnOptions options;
  options.parent_death_signal = 0;
  const pid_t sleeper = sleeperOfAKilledParent(options);
  ASSERT_GT(sleeper, 0);
  ::usleep(200000);
  EXPECT_TRUE(alive(sleeper)) << "the test of the parent death signal would pass without it";
  ::kill(sleeper, SIGKILL);
}

TEST(ChildProcess, AMissingExecutableIsNamed) {
  EXPECT_THAT([] { ChildProcess child({"/nonexistent/odamot-nothing"}); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("cannot start /nonexistent/odamot-nothing")));
}

TEST(ChildProcess, CommandLineJoinsTheArguments) {
  ChildProcess child(shell("exit 0"));
  EXPECT_EQ(child.commandLine(), "/bin/sh -c exit 0");
  EXPECT_EQ(child.waitExit(seconds(10)), 0);
}

}  // namespace
}  // namespace odamot::process
