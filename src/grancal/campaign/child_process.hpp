#pragma once
// A child process of the grancal binary, its stdout and stderr going to a log file. The
// child is killed when its parent dies (Linux PR_SET_PDEATHSIG), so a killed coordinator
// leaves no orphan runs writing into folders that --resume will reuse.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace grancal::campaign {

// The running binary (/proc/self/exe), which children are started from.
std::filesystem::path self_executable();

class ChildProcess {
 public:
  // Starts exe with args, its output to log_file (appended to with append_log: a resumed
  // run's log goes on after its killed try's); throws grancal::Error if it cannot be started.
  static ChildProcess start(const std::filesystem::path& exe, const std::vector<std::string>& args,
                            const std::filesystem::path& log_file, bool append_log = false);
  // The exit status if the child has ended (exit code, or 128 + signal), else nullopt.
  std::optional<int> poll();
  // Blocks until the child ends; returns its exit status as poll() does.
  int wait();
  // Sends SIGKILL and reaps the child.
  void kill();
  // Sends SIGINT (a grancal run then writes its checkpoint and exits); does not wait.
  void interrupt();
  pid_t pid() const { return pid_; }

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
};

}  // namespace grancal::campaign
