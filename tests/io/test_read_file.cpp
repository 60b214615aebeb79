// read_file's refusals (anything but a regular file, before reading) and the sandbox of
// facet::Limits: resolved component by component, following ".." and symlinks.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/image_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using facet::InputError;
using facet::LimitError;
using facet::Limits;

namespace {

void touch(const fs::path& path, const std::string& text = "x") {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

template <typename Error, typename Body>
std::string error_of(Body body) {
  try {
    body();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ReadFile, RefusesDevicesAndFifosWithoutReading) {
  const fs::path dir = facet::test::scratch_dir("read_file_special");
  ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0644), 0);
  // A FIFO with no writer would block a plain open; /dev/zero would never end.
  EXPECT_EQ(error_of<InputError>([&] { facet::read_file((dir / "fifo").string(), Limits{}); }),
            (dir / "fifo").string() + ": cannot open (not a regular file)");
  EXPECT_EQ(error_of<InputError>([] { facet::read_file("/dev/zero", Limits{}); }),
            "/dev/zero: cannot open (not a regular file)");
}

TEST(ReadFile, OverTheSizeLimitIsALimitError) {
  const fs::path dir = facet::test::scratch_dir("read_file_limit");
  touch(dir / "f", "0123456789");
  Limits limits;
  limits.max_file_bytes = 9;
  EXPECT_NE(error_of<LimitError>([&] { facet::read_file((dir / "f").string(), limits); }),
            "(no error)");
  limits.max_file_bytes = 10;
  EXPECT_EQ(facet::read_text_file((dir / "f").string(), limits), "0123456789");
}

TEST(Sandbox, InsideIsReadOutsideIsALimitErrorNamingThePath) {
  const fs::path root = facet::test::scratch_dir("sandbox_paths");
  touch(root / "box/sub/a.txt", "a");
  touch(root / "boxer/b.txt", "b");  // shares the prefix "box" as a string, not as a folder
  touch(root / "outside.txt", "o");
  fs::create_directory_symlink(root / "box/sub", root / "box/alias");
  fs::create_symlink(root / "outside.txt", root / "box/escape.txt");
  Limits limits;
  limits.sandbox = (root / "box").string();

  EXPECT_EQ(facet::read_text_file((root / "box/sub/a.txt").string(), limits), "a");
  EXPECT_EQ(facet::read_text_file((root / "box/sub/../sub/a.txt").string(), limits), "a");
  EXPECT_EQ(facet::read_text_file((root / "box/alias/a.txt").string(), limits), "a");
  for (const fs::path& outside :
       {root / "boxer/b.txt", root / "box/../outside.txt", root / "box/escape.txt",
        root / "box/sub/../../outside.txt", fs::path("/etc/hostname")}) {
    SCOPED_TRACE(outside.string());
    const std::string error =
        error_of<LimitError>([&] { facet::read_file(outside.string(), limits); });
    EXPECT_EQ(error.rfind(outside.string() + ": outside the sandbox folder ", 0), 0u) << error;
  }
  // A sandbox given with a trailing slash, or relative to the working folder, is the same.
  limits.sandbox = (root / "box").string() + "/";
  EXPECT_EQ(facet::read_text_file((root / "box/sub/a.txt").string(), limits), "a");
  EXPECT_THROW(facet::check_sandbox((root / "boxer/b.txt").string(), limits), LimitError);
}

}  // namespace
