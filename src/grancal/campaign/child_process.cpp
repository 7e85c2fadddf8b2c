#include "grancal/campaign/child_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "grancal/core/error.hpp"

namespace grancal::campaign {

std::filesystem::path self_executable() { return std::filesystem::read_symlink("/proc/self/exe"); }

namespace {

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

// Runs in the forked child: only async-signal-safe calls until exec.
[[noreturn]] void exec_child(const char* exe, char* const* argv, const char* log, int log_flags, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
  const int fd = ::open(log, O_WRONLY | O_CREAT | O_CLOEXEC | log_flags, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
  }
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  ::execv(exe, argv);
  ::_exit(127);
}

}  // namespace

ChildProcess ChildProcess::start(const std::filesystem::path& exe, const std::vector<std::string>& args,
                                 const std::filesystem::path& log_file, bool append_log) {
  // Everything the child needs is built before fork, so the child allocates nothing.
  const std::string exe_str = exe.string();
  const std::string log_str = log_file.string();
  std::vector<std::string> all{exe_str};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("cannot start a run: fork failed: ") + std::strerror(errno));
  if (pid == 0) exec_child(exe_str.c_str(), argv.data(), log_str.c_str(), append_log ? O_APPEND : O_TRUNC, parent);
  return ChildProcess(pid);
}

std::optional<int> ChildProcess::poll() {
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0) return std::nullopt;
  if (r < 0) throw Error(std::string("waitpid failed: ") + std::strerror(errno));
  return decode_status(status);
}

int ChildProcess::wait() {
  int status = 0;
  pid_t r;
  do r = ::waitpid(pid_, &status, 0);
  while (r < 0 && errno == EINTR);
  if (r < 0) throw Error(std::string("waitpid failed: ") + std::strerror(errno));
  return decode_status(status);
}

void ChildProcess::kill() {
  ::kill(pid_, SIGKILL);
  wait();
}

void ChildProcess::interrupt() { ::kill(pid_, SIGINT); }

}  // namespace grancal::campaign
