// Outputs are never left half-written (SPEC §2, issue 7): a write that fails (disk full, file
// size limit) exits 1 with one error line, removes its temporary and leaves the old file as it
// was; and `facet render` killed with SIGKILL at any moment leaves the target either as it was
// (absent, or the old complete file) or the complete new one, never a part. A killed process can
// leave its temporary OUT.tmp.PID.N behind (nothing runs after SIGKILL to remove it); that never
// replaces the target.
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_process.h"
#include "io/image_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& path) {
  return facet::test::read_all(path.string());
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) names.push_back(name);
  }
  return names;
}

// The rendered PNG decodes (facet's own decoder checks every CRC and that IEND is there) to the
// expected size.
bool is_complete_png(const std::string& bytes, int width, int height) {
  try {
    const facet::Image8 image = facet::decode_png(reinterpret_cast<const uint8_t*>(bytes.data()),
                                                  bytes.size(), "out.png", facet::Limits{});
    return image.width == width && image.height == height;
  } catch (const facet::InputError&) {
    return false;
  }
}

class SafeOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = facet::test::scratch_dir("safe_output." + name);
    io_ = facet::test::scratch_dir("safe_output." + name + ".io");
  }
  facet::test::RunResult run(const std::vector<std::string>& args,
                             const facet::test::RunOptions& options = {}) const {
    return facet::test::run_facet(args, dir_.string(), io_.string(), options);
  }
  // A failed write: exit 1, one error line naming the output, the old file untouched, no
  // temporary left.
  void expect_failed_write(const fs::path& dir, const std::string& output,
                           const facet::test::RunResult& r, const std::string& old) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: " + output + ": cannot write (", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    if (fs::exists(dir / fs::path(output).filename()) || !old.empty()) {
      EXPECT_EQ(read_bytes(dir / fs::path(output).filename()), old);
    }
    EXPECT_TRUE(temporaries(dir).empty());
  }
  fs::path dir_, io_;
};

TEST_F(SafeOutput, FileSizeLimitMidWriteKeepsTheOldFile) {
  ASSERT_EQ(
      run({"render", "demo", "-o", "out.png", "--size", "64x48", "--exposure", "0.5"}).exit_code,
      0);
  const std::string old = read_bytes(dir_ / "out.png");
  ASSERT_GT(old.size(), 4000u);
  // Each output cut off after 2000 bytes, as a full disk would: the PNG, then the .npy.
  facet::test::RunOptions cut;
  cut.file_size_bytes = 2000;
  expect_failed_write(dir_, "out.png",
                      run({"render", "demo", "-o", "out.png", "--size", "64x48"}, cut), old);
  expect_failed_write(
      dir_, "out.png",
      run({"render", "demo", "-o", "out.png", "--size", "64x48", "--depth", "d.npy"}, cut), old);
  EXPECT_FALSE(fs::exists(dir_ / "d.npy"));
}

// A real full disk: a 64 KiB tmpfs, where the system lets this process mount one (root).
TEST_F(SafeOutput, FullDiskKeepsTheOldFile) {
  const fs::path mount_point = dir_ / "tiny";
  fs::create_directories(mount_point);
  if (mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  struct Unmount {
    fs::path path;
    ~Unmount() { umount(path.c_str()); }
  } unmount{mount_point};
  std::ofstream(mount_point / "out.png") << "old";
  const facet::test::RunResult r =
      run({"render", "demo", "-o", "tiny/out.png", "--size", "400x300"});
  expect_failed_write(mount_point, "tiny/out.png", r, "old");
  // The PNG of 96×64 fits, its linear colour (73 KiB) does not: neither is committed.
  const facet::test::RunResult linear =
      run({"render", "demo", "-o", "tiny/out.png", "--size", "96x64", "--linear", "tiny/l.npy"});
  expect_failed_write(mount_point, "tiny/l.npy", linear, "");
  EXPECT_EQ(read_bytes(mount_point / "out.png"), "old");
}

// Issue 21: a command's outputs are all written or none is. A depth file into a folder that does
// not exist fails before the PNG is renamed into place.
TEST_F(SafeOutput, OutputsAreCommittedTogether) {
  std::ofstream(dir_ / "good.png") << "old";
  const facet::test::RunResult r =
      run({"render", "demo", "-o", "good.png", "--size", "32x24", "--depth", "nope/d.npy"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: nope/d.npy: cannot write (No such file or directory)", 0), 0u)
      << r.err;
  EXPECT_EQ(read_bytes(dir_ / "good.png"), "old");
  EXPECT_TRUE(temporaries(dir_).empty());
  EXPECT_FALSE(fs::exists(dir_ / "nope"));
}

// Three outputs (PNG, depth, linear colour) killed at any moment: each target is absent (if it
// was), its old self or its complete new self, never a part; all three are renamed only once all
// three are written, so a kill between two renames is the one way to see old and new together.
TEST_F(SafeOutput, SigkillNeverLeavesAPartialTarget) {
  const std::vector<std::string> targets = {"out.png", "d.npy", "l.npy"};
  const std::vector<std::string> render = {"render", "demo",    "-o",    "out.png",  "--size",
                                           "96x64",  "--depth", "d.npy", "--linear", "l.npy"};
  // The complete new files, and old ones that differ from them.
  ASSERT_EQ(run(render).exit_code, 0);
  std::vector<std::string> fresh, old;
  for (const std::string& t : targets) fresh.push_back(read_bytes(dir_ / t));
  std::vector<std::string> old_args = render;
  old_args.insert(old_args.end(), {"--exposure", "0.25", "--camera-pos", "0,2.5,7"});
  ASSERT_EQ(run(old_args).exit_code, 0);
  for (const std::string& t : targets) old.push_back(read_bytes(dir_ / t));
  for (size_t k = 0; k < targets.size(); ++k) ASSERT_NE(old[k], fresh[k]) << targets[k];
  ASSERT_TRUE(is_complete_png(fresh[0], 96, 64));

  // Kill moments from the measured length of a run, not from a guess at the machine's speed:
  // the longest of five runs started as the killed ones are (a sanitizer build or a loaded
  // machine lengthens them all alike), then delays stratified over [0, 1.5 x that], a stratum per
  // pair of iterations (one with no targets, one with the old files) with a random point in it.
  // So the kills sweep the whole run, scene building, the encodes, the writes and the renames,
  // and the upper third of the strata lands after a run of the longest measured length has
  // ended: both outcomes are hit on any machine, with no timing assumption.
  double longest_s = 0;
  for (int i = 0; i < 5; ++i) longest_s = std::max(longest_s, run(render).wall_s);
  const int iterations = facet::test::kSanitizerBuild ? 20 : 200;
  const int strata = iterations / 2;
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> within_stratum(0.0, 1.0);
  int absent = 0, kept_old = 0, complete_new = 0, mixed = 0, finished = 0, temporaries_left = 0;
  for (int i = 0; i < iterations; ++i) {
    SCOPED_TRACE("iteration " + std::to_string(i));
    // Even iterations start with no targets, odd ones with the old files.
    for (size_t k = 0; k < targets.size(); ++k) {
      fs::remove(dir_ / targets[k]);
      if (i % 2) std::ofstream(dir_ / targets[k], std::ios::binary) << old[k];
    }
    const int pid = facet::test::start_facet(render, dir_.string(), io_.string());
    const double stratum = (i / 2 + within_stratum(random)) / strata;
    std::this_thread::sleep_for(std::chrono::duration<double>(stratum * 1.5 * longest_s));
    kill(pid, SIGKILL);
    const facet::test::RunResult r = facet::test::finish_facet(pid, io_.string());
    finished += r.exit_code == 0;
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 128 + SIGKILL) << r.exit_code << " " << r.err;

    int is_new = 0;  // targets now new; the others must be as they were before the run
    for (size_t k = 0; k < targets.size(); ++k) {
      if (!fs::exists(dir_ / targets[k])) {
        EXPECT_EQ(i % 2, 0) << "the old " << targets[k] << " disappeared";
        continue;
      }
      const std::string now = read_bytes(dir_ / targets[k]);
      if (now == fresh[k]) {
        ++is_new;
      } else {
        EXPECT_EQ(now, old[k]) << targets[k] << " is neither the old file nor the complete new one";
        EXPECT_EQ(i % 2, 1);
      }
    }
    if (is_new == 3) {
      ++complete_new;
    } else if (is_new == 0) {
      ++(i % 2 ? kept_old : absent);
    } else {
      ++mixed;  // killed between two renames
    }
    for (const std::string& name : temporaries(dir_)) {
      ++temporaries_left;
      fs::remove(dir_ / name);
    }
  }
  RecordProperty("absent", absent);
  RecordProperty("old", kept_old);
  RecordProperty("new", complete_new);
  std::printf(
      "%d kills over 0-%.3f s: targets absent %d, old %d, all complete new %d, new and old side "
      "by side %d (%d runs finished first); %d temporaries left behind by a kill\n",
      iterations, 1.5 * longest_s, absent, kept_old, complete_new, mixed, finished,
      temporaries_left);
  // The delays must have hit the run itself, not only before or after it.
  EXPECT_GT(absent + kept_old, iterations / 10);
  EXPECT_GT(complete_new, 0);
}

}  // namespace
