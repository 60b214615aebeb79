#include "cli/cli_process.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace facet::test {
std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const char* facet_binary() {
  return FACET_BINARY_DIR "/facet";
}

int start_facet(const std::vector<std::string>& args, const std::string& dir,
                const std::string& io_dir, const RunOptions& options) {
  std::vector<std::string> strings = {facet_binary()};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> environment = options.environment;
  std::vector<char*> envp;
  for (std::string& entry : environment) envp.push_back(entry.data());
  for (char** entry = environ; *entry; ++entry) envp.push_back(*entry);
  envp.push_back(nullptr);
  const std::string out_path = io_dir + "/stdout", err_path = io_dir + "/stderr";

  pid_t pid = fork();
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    int in = open("/dev/null", O_RDONLY);
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0 || chdir(dir.c_str()) != 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    struct rlimit limit {};
    if (options.address_space_bytes) {
      limit.rlim_cur = limit.rlim_max = options.address_space_bytes;
      if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(125);
    }
    if (options.file_size_bytes) {
      signal(SIGXFSZ, SIG_IGN);  // stays ignored across exec
      limit.rlim_cur = limit.rlim_max = options.file_size_bytes;
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(125);
    }
    alarm(options.alarm_s);  // a hung facet fails the test instead of hanging the suite
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  return int(pid);
}

RunResult finish_facet(int pid, const std::string& io_dir) {
  RunResult result;
  int status = 0;
  struct rusage usage {};
  while (wait4(pid_t(pid), &status, 0, &usage) < 0 && errno == EINTR) {
  }
  result.cpu_s = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                 double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
  result.max_rss_kb = usage.ru_maxrss;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_all(io_dir + "/stdout");
  result.err = read_all(io_dir + "/stderr");
  return result;
}

RunResult run_facet(const std::vector<std::string>& args, const std::string& dir,
                    const std::string& io_dir, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result = finish_facet(start_facet(args, dir, io_dir, options), io_dir);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace facet::test
