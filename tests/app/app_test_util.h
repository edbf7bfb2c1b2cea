// app_test_util.h — helpers for tests/app: run the faceplay executable, start/stop an Xvfb server.
#pragma once
#include <sys/types.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <exception>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "core/file_io.h"

namespace fplay::test {

/// Whole file as text; "" when missing (a test then fails on its content, not on an exception).
inline std::string slurp(const std::string& p) {
  try {
    return core::readFileText(p);
  } catch (const std::exception&) {
    return "";
  }
}

inline std::string faceplayExe() { return FPLAY_FACEPLAY_EXE; }
inline std::string goldenDir() { return FPLAY_GOLDEN_DIR; }

/// Runs `faceplay <args>` through the shell with stdout+stderr captured to <logPath>; returns the exit status.
inline int runFaceplay(const std::string& args, const std::string& logPath, const std::string& env = "") {
  const std::string cmd = env + " \"" + faceplayExe() + "\" " + args + " > \"" + logPath + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// An Xvfb server on display :N for the test's lifetime (killed by pid in the destructor).
class Xvfb {
 public:
  /// Starts on the first display >= `display` that has no X lock file (another server may be running tests too).
  explicit Xvfb(int display) : display_(display) {
    while (display_ < display + 200 && std::filesystem::exists("/tmp/.X" + std::to_string(display_) + "-lock")) ++display_;
    display = display_;
    pid_ = fork();
    if (pid_ == 0) {
      const std::string d = ":" + std::to_string(display);
      execlp("Xvfb", "Xvfb", d.c_str(), "-screen", "0", "1280x800x24", "-nolisten", "tcp", static_cast<char*>(nullptr));
      _exit(127);
    }
    // wait for the X socket
    const std::string sock = "/tmp/.X11-unix/X" + std::to_string(display);
    for (int i = 0; i < 100 && !std::filesystem::exists(sock); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ready_ = std::filesystem::exists(sock);
  }
  ~Xvfb() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool ready() const { return ready_; }
  std::string env() const { return "DISPLAY=:" + std::to_string(display_); }

 private:
  int display_;
  pid_t pid_ = -1;
  bool ready_ = false;
};

}  // namespace fplay::test
