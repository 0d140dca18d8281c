#include "tests/support/server_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <thread>

namespace sgplan::testing {
namespace {

using Clock = std::chrono::steady_clock;

pid_t SpawnWithPipe(const std::vector<std::string>& argv, int* read_fd) {
  // Built before fork: the child of a multi-threaded test (mock servers, gRPC) may only make async-signal-safe
  // calls. An allocation there can wait forever on an allocator lock another thread held at the fork, and the
  // server would never start (the suspected cause of one stalled start under ASan; docs/reliability.md).
  std::vector<char*> raw;
  for (const auto& a : argv) raw.push_back(const_cast<char*>(a.c_str()));
  raw.push_back(nullptr);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    execv(raw[0], raw.data());
    _exit(127);
  }
  close(fds[1]);
  *read_fd = fds[0];
  return pid;
}

// Reads what is available on fd within `wait`; returns false at end of file.
bool ReadSome(int fd, std::string* out, std::chrono::milliseconds wait) {
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(wait.count())) <= 0) return true;
  char buffer[4096];
  const ssize_t n = read(fd, buffer, sizeof buffer);
  if (n <= 0) return false;
  out->append(buffer, static_cast<size_t>(n));
  return true;
}

ProcessExit WaitForExit(pid_t pid, std::chrono::milliseconds timeout) {
  ProcessExit result;
  const auto start = Clock::now();
  while (true) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      result.exited = WIFEXITED(status);
      result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      break;
    }
    if (Clock::now() - start > timeout) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  result.waited = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  return result;
}

// What a process that never said it was serving is doing, for the test's failure message: whether it got as
// far as exec'ing the binary (a child stuck between fork and exec still runs the test's executable) and where the
// kernel has it waiting.
std::string DescribeUnstartedProcess(pid_t pid, const std::string& binary, std::chrono::milliseconds timeout) {
  const std::string proc = "/proc/" + std::to_string(pid);
  char exe[4096];
  const ssize_t n = readlink((proc + "/exe").c_str(), exe, sizeof exe - 1);
  if (n < 0) return "\n[no serving line within " + std::to_string(timeout.count()) + " ms; the process has exited]\n";
  exe[n] = '\0';
  std::string wchan;
  std::ifstream(proc + "/wchan") >> wchan;
  char resolved[PATH_MAX];
  const bool execd = realpath(binary.c_str(), resolved) != nullptr && std::string(exe) == resolved;
  return "\n[no serving line within " + std::to_string(timeout.count()) + " ms; pid " + std::to_string(pid) +
         (execd ? " runs " : " never reached exec, still runs ") + exe + ", waiting in " +
         (wchan.empty() ? "?" : wchan) + "]\n";
}

}  // namespace

ServerProcess::ServerProcess(std::string binary, std::vector<std::string> args)
    : binary_(std::move(binary)), args_(std::move(args)) {}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (output_fd_ >= 0) close(output_fd_);
}

bool ServerProcess::Start(std::chrono::milliseconds timeout) {
  std::vector<std::string> argv = {binary_};
  bool has_listen = false;
  for (const auto& a : args_) has_listen = has_listen || a == "--listen" || a.starts_with("--listen=");
  if (!has_listen) {
    argv.push_back("--listen");
    argv.push_back("127.0.0.1:0");
  }
  argv.insert(argv.end(), args_.begin(), args_.end());
  pid_ = SpawnWithPipe(argv, &output_fd_);
  if (pid_ < 0) return false;
  const std::regex serving(R"(msg=serving .*port=(\d+))");
  const auto start = Clock::now();
  while (Clock::now() - start < timeout) {
    const bool open = ReadSome(output_fd_, &output_, std::chrono::milliseconds(50));
    std::smatch match;
    if (std::regex_search(output_, match, serving)) {
      port_ = std::stoi(match[1]);
      return true;
    }
    if (!open) break;
  }
  output_ += DescribeUnstartedProcess(pid_, binary_, timeout);
  return false;
}

void ServerProcess::DrainOutput(std::chrono::milliseconds wait) {
  if (output_fd_ < 0) return;
  const auto start = Clock::now();
  while (Clock::now() - start < wait) {
    if (!ReadSome(output_fd_, &output_, std::chrono::milliseconds(5))) break;
    pollfd p{output_fd_, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0) break;
  }
}

ProcessExit ServerProcess::Stop(int signal, std::chrono::milliseconds timeout) {
  ProcessExit result;
  if (pid_ <= 0) return result;
  kill(pid_, signal);
  result = WaitForExit(pid_, timeout);
  if (result.exited || result.signal != 0) pid_ = -1;
  DrainOutput(std::chrono::milliseconds(100));
  return result;
}

const std::string& ServerProcess::output() {
  DrainOutput(std::chrono::milliseconds(20));
  return output_;
}

bool ServerProcess::WaitForOutput(const std::string& text, std::chrono::milliseconds timeout) {
  const auto start = Clock::now();
  while (output().find(text) == std::string::npos) {
    if (Clock::now() - start >= timeout) return false;
  }
  return true;
}

int RunCommand(const std::vector<std::string>& argv, std::string* output, std::chrono::milliseconds timeout) {
  int fd = -1;
  const pid_t pid = SpawnWithPipe(argv, &fd);
  if (pid < 0) return -1;
  const auto start = Clock::now();
  while (Clock::now() - start < timeout) {
    if (!ReadSome(fd, output, std::chrono::milliseconds(50))) break;
  }
  close(fd);
  ProcessExit exit = WaitForExit(pid, std::chrono::milliseconds(2000));
  if (!exit.exited && exit.signal == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return -1;
  }
  return exit.exited ? exit.exit_code : 128 + exit.signal;
}

}  // namespace sgplan::testing
