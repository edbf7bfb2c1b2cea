// killed_run.h — a program SIGKILLed at spread moments of its run, its output checked after each kill: either the
// old file or the complete new one, byte for byte (core/file_io.h's atomic write), and no temporary left once a
// complete run follows. Shared by tests/cli/killed_writes_test.cpp (facepack import / compress) and
// tests/app/killed_export_test.cpp (the player's clip and rig export).
#pragma once
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/file_io.h"

namespace fplay::test {

/// argv for execv, built before fork() so the child only calls async-signal-safe functions before exec.
struct Argv {
  std::vector<std::string> args;
  std::vector<char*> ptrs;
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    for (auto& s : args) ptrs.push_back(s.data());
    ptrs.push_back(nullptr);
  }
};

/// Runs `argv` and SIGKILLs it after `delay` (if still running); true when it was killed.
inline bool runAndKill(const Argv& argv, std::chrono::microseconds delay, const std::string& log) {
  const pid_t child = ::fork();
  if (child == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execv(argv.ptrs[0], argv.ptrs.data());
    ::_exit(127);
  }
  const auto until = std::chrono::steady_clock::now() + delay;
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {  // poll, so a run that finishes early is not waited for
    if (::waitpid(child, &status, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

/// Kills `cmd` (whose output is `out`) at 10 moments spread over `full` (a complete run's duration), each time with
/// `old` restored at `out` first; every time `out` must be `old` or `fresh` byte for byte.
inline void killAtSpreadMoments(const std::vector<std::string>& cmd, const std::string& out,
                         const std::vector<std::uint8_t>& old, const std::vector<std::uint8_t>& fresh,
                         std::chrono::microseconds full, const std::string& dir) {
  const Argv argv(cmd);
  int killed = 0;
  for (int i = 0; i < 10; ++i) {
    core::writeFileAtomic(out, old);
    const auto delay = full * (i + 1) / 11;
    killed += runAndKill(argv, delay, dir + "/kill.log");
    const auto now = core::readFileBytes(out);
    CAPTURE(i, delay.count(), now.size(), old.size(), fresh.size());
    REQUIRE((now == old || now == fresh));
  }
  WARN(cmd[1] << ": " << killed << " of 10 runs killed before they finished");
  // the next complete run removes what the killed ones left
  core::writeFileAtomic(out, old);
  const Argv again(cmd);
  REQUIRE_FALSE(runAndKill(again, full * 4 + std::chrono::seconds(20), dir + "/last.log"));
  REQUIRE(core::readFileBytes(out) == fresh);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path()))
    REQUIRE(e.path().filename().string().find(".tmp-") == std::string::npos);
}

}  // namespace fplay::test
