// Running the facet command line as a child process, for the CLI tests: fork/exec in a given
// working folder with stdin from /dev/null and stdout/stderr captured to files, an alarm so that
// a hung facet fails instead of hanging the suite, and optional resource limits. The child's own
// processor time and peak memory come from wait4's rusage, so the measurements hold on a loaded
// machine.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace facet::test {

// The facet binary of this build tree.
const char* facet_binary();

// The whole content of a file ("" when it cannot be read).
std::string read_all(const std::string& path);

struct RunResult {
  int exit_code = -1;  // 128 + signal when the process was killed
  std::string out;
  std::string err;
  double wall_s = 0;
  double cpu_s = 0;     // user + system time of the child: what a limit check costs, load or not
  long max_rss_kb = 0;  // the child's peak resident memory
};

struct RunOptions {
  uint64_t address_space_bytes = 0;  // RLIMIT_AS for the child; 0 = none
  // RLIMIT_FSIZE for the child (0 = none), with SIGXFSZ ignored: a write past it fails with
  // EFBIG, as a write to a full disk fails with ENOSPC.
  uint64_t file_size_bytes = 0;
  unsigned alarm_s = 60;
  std::vector<std::string> environment;  // NAME=VALUE entries added to the child's environment
};

// Runs facet with `args` in `dir`; stdout and stderr go through files in `io_dir`.
RunResult run_facet(const std::vector<std::string>& args, const std::string& dir,
                    const std::string& io_dir, const RunOptions& options = {});

// The same in two halves, for a test that acts on the running child (kills it): start_facet
// returns its pid, finish_facet waits for it and collects the result.
int start_facet(const std::vector<std::string>& args, const std::string& dir,
                const std::string& io_dir, const RunOptions& options = {});
RunResult finish_facet(int pid, const std::string& io_dir);

}  // namespace facet::test
