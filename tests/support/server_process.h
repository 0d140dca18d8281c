// Test support: runs a real sgplan-server process on an ephemeral loopback port, reads the port
// from its "serving" log line, and stops it with a signal, reporting how it exited.
#ifndef SGPLAN_TESTS_SUPPORT_SERVER_PROCESS_H_
#define SGPLAN_TESTS_SUPPORT_SERVER_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace sgplan::testing {

struct ProcessExit {
  bool exited = false;  // false: still running after the wait, or killed by a signal
  int exit_code = -1;
  int signal = 0;
  std::chrono::milliseconds waited{0};
};

class ServerProcess {
 public:
  // `binary` is the server executable; `args` come after it. Adds `--listen 127.0.0.1:0` unless
  // args already contain --listen.
  ServerProcess(std::string binary, std::vector<std::string> args);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Starts the process and waits (up to `timeout`) for its serving line. False if it exited first
  // or never said it was serving; `output()` then has what it printed.
  bool Start(std::chrono::milliseconds timeout = std::chrono::seconds(20));
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }

  // Sends `signal` and waits up to `timeout` for the exit.
  ProcessExit Stop(int signal, std::chrono::milliseconds timeout);
  // Everything the process wrote to stdout/stderr so far.
  const std::string& output();
  // Whether `text` appears in the output within `timeout`: the server writes its log from a queue on its own
  // thread, so a line about a call may arrive after the call's answer.
  bool WaitForOutput(const std::string& text, std::chrono::milliseconds timeout = std::chrono::seconds(10));

 private:
  void DrainOutput(std::chrono::milliseconds wait);

  std::string binary_;
  std::vector<std::string> args_;
  pid_t pid_ = -1;
  int output_fd_ = -1;
  int port_ = 0;
  std::string output_;
};

// Runs a command to completion (no shell), capturing stdout+stderr; returns the exit code.
int RunCommand(const std::vector<std::string>& argv, std::string* output,
               std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_SUPPORT_SERVER_PROCESS_H_
