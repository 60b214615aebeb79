// Image files in and out: reading a file under the size limit, choosing a decoder by magic
// bytes, and writing outputs (PNG, .npy, .pfm) through a temporary file that is fsync'ed and
// renamed, so that an interrupted run never leaves a half-written file behind.
#include "io/image_io.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core/diagnostics.h"

#ifdef _WIN32
#include <io.h>
#include <process.h>
#else
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>
#if __has_include(<linux/openat2.h>)
#include <linux/openat2.h>
#endif
#endif

namespace facet {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool starts_with(const std::vector<uint8_t>& bytes, const uint8_t* magic, size_t n) {
  return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

int current_pid() {
#ifdef _WIN32
  return _getpid();
#else
  return static_cast<int>(getpid());
#endif
}

// Flushes the file's data to the disk, so the rename below never publishes a file whose
// contents are still only in the page cache.
bool sync_file(std::FILE* file) {
#ifdef _WIN32
  return _commit(_fileno(file)) == 0;
#else
  return fsync(fileno(file)) == 0;
#endif
}

// After the rename, syncing the folder makes the new directory entry itself durable (POSIX
// only; a failure here does not undo a successful write, so it is not reported).
void sync_parent_folder(const std::filesystem::path& path) {
#ifndef _WIN32
  std::filesystem::path folder = path.parent_path();
  if (folder.empty()) folder = ".";
  const int fd = open(folder.c_str(), O_RDONLY);
  if (fd >= 0) {
    fsync(fd);
    close(fd);
  }
#else
  (void)path;
#endif
}

void append_f32_le(std::vector<uint8_t>& out, float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
}

void append_text(std::vector<uint8_t>& out, const std::string& text) {
  out.insert(out.end(), text.begin(), text.end());
}

// NumPy format 1.0: magic, version, little-endian header length, then a Python dict literal
// padded with spaces and a newline so that the data starts on a 64-byte boundary.
// `values`: width*height*channels 4-byte values (float or int32), `descr` their NumPy type.
std::vector<uint8_t> encode_npy(const char* descr, int width, int height, int channels,
                                const void* values) {
  std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                     std::to_string(height) + ", " + std::to_string(width) +
                     (channels > 1 ? ", " + std::to_string(channels) : "") + "), }";
  constexpr size_t kPreamble = 10;  // "\x93NUMPY", 2 version bytes, 2 length bytes
  const size_t unpadded = kPreamble + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');

  std::vector<uint8_t> out;
  const size_t count = size_t(width) * height * channels;
  out.reserve(kPreamble + dict.size() + count * 4);
  append_text(out, "\x93NUMPY");
  out.push_back(1);
  out.push_back(0);
  out.push_back(static_cast<uint8_t>(dict.size() & 0xFF));
  out.push_back(static_cast<uint8_t>(dict.size() >> 8));
  append_text(out, dict);
  const auto* bytes = static_cast<const uint8_t*>(values);
  for (size_t i = 0; i < count; ++i) {
    uint32_t bits;
    std::memcpy(&bits, bytes + i * 4, sizeof bits);
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<uint8_t>(bits >> (8 * k)));
  }
  return out;
}

// PFM: "PF" (RGB) or "Pf" (grey), the size, and a negative scale meaning little-endian floats;
// the format stores the bottom row first.
std::vector<uint8_t> encode_pfm(int width, int height, int channels, const float* pixels) {
  std::vector<uint8_t> out;
  append_text(out, std::string(channels == 3 ? "PF" : "Pf") + "\n" + std::to_string(width) + " " +
                       std::to_string(height) + "\n-1.0\n");
  const size_t row_floats = size_t(width) * channels;
  out.reserve(out.size() + row_floats * height * 4);
  for (int row = height - 1; row >= 0; --row) {
    const float* src = pixels + size_t(row) * row_floats;
    for (size_t i = 0; i < row_floats; ++i) append_f32_le(out, src[i]);
  }
  return out;
}

// What to open for a path: the path itself, or under a sandbox its canonical form, split into
// the sandbox folder and the rest (no "..", no symbolic link: sandboxed_path resolved them).
struct OpenTarget {
  std::string path;
  std::string root, relative;  // root empty: no sandbox
};

#ifndef _WIN32
// Opens `relative` beneath the folder `root` without following any symbolic link on the way, so
// that what is opened is the file sandboxed_path checked, even if a folder on the path is
// swapped for a link meanwhile (the swap makes the open fail: ELOOP or EXDEV). openat2 with
// RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS where the kernel has it (Linux 5.6), else a walk of
// openat(O_NOFOLLOW) a component at a time. Returns the descriptor, or -1 with errno.
int open_beneath(const std::string& root, const std::string& relative, int flags) {
  const int root_fd = open(root.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
  if (root_fd < 0) return -1;
  struct Closer {
    int fd;
    ~Closer() {
      if (fd >= 0) close(fd);
    }
  } root_closer{root_fd};
#if defined(SYS_openat2) && defined(RESOLVE_BENEATH)
  open_how how{};
  how.flags = uint64_t(flags);
  how.resolve = RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS | RESOLVE_NO_MAGICLINKS;
  const long fd = syscall(SYS_openat2, root_fd, relative.c_str(), &how, sizeof how);
  if (fd >= 0 || errno != ENOSYS) return int(fd);
#endif
  int dir = dup(root_fd);
  if (dir < 0) return -1;
  size_t begin = 0;
  for (;;) {
    const size_t slash = relative.find('/', begin);
    const std::string part = relative.substr(begin, slash - begin);
    const bool last = slash == std::string::npos;
    const int next =
        openat(dir, part.c_str(),
               last ? flags | O_NOFOLLOW : O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const int saved = errno;
    close(dir);
    errno = saved;
    if (next < 0 || last) return next;
    dir = next;
    begin = slash + 1;
  }
}
#endif

// A file opened for reading, known to be a regular file. POSIX opens it without blocking (a FIFO
// would otherwise wait for a writer) and asks the open descriptor what it is, so nothing can
// swap a device in between the check and the read.
class RegularFile {
 public:
  RegularFile(const OpenTarget& target, const std::string& name) : name_(name) {
    const std::string& open_path = target.path;
#ifdef _WIN32
    std::error_code ec;
    const auto status = std::filesystem::status(open_path, ec);
    if (!ec && std::filesystem::is_directory(status)) fail("cannot open (it is a folder)");
    if (!ec && !std::filesystem::is_regular_file(status)) fail("cannot open (not a regular file)");
    file_ = std::fopen(open_path.c_str(), "rb");
    if (!file_) fail(std::string("cannot open (") + std::strerror(errno) + ")");
    size_ = ec ? 0 : std::filesystem::file_size(open_path, ec);
#else
    const int flags = O_RDONLY | O_NONBLOCK | O_CLOEXEC;
    fd_ = target.root.empty() ? open(open_path.c_str(), flags)
                              : open_beneath(target.root, target.relative, flags);
    if (fd_ < 0 && !target.root.empty() && (errno == ELOOP || errno == EXDEV))
      throw LimitError(name, 0,
                       "a folder on the way was replaced by a symbolic link while it was opened "
                       "(the sandbox opens only what it checked)");
    if (fd_ < 0) fail(std::string("cannot open (") + std::strerror(errno) + ")");
    struct stat st {};
    if (fstat(fd_, &st) != 0) fail_errno("cannot open");
    if (S_ISDIR(st.st_mode)) fail("cannot open (it is a folder)");
    if (!S_ISREG(st.st_mode)) fail("cannot open (not a regular file)");
    size_ = uint64_t(st.st_size);
#endif
  }
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;
  ~RegularFile() {
#ifdef _WIN32
    if (file_) std::fclose(file_);
#else
    if (fd_ >= 0) close(fd_);
#endif
  }

  // When opened: a hint, the file may change.
  uint64_t size() const {
    return size_;
  }

  // Up to `n` bytes; fewer only at the end of the file.
  size_t read(uint8_t* out, size_t n) {
    size_t done = 0;
#ifdef _WIN32
    done = std::fread(out, 1, n, file_);
    if (done < n && std::ferror(file_)) fail_errno("cannot read");
#else
    while (done < n) {
      const ssize_t got = ::read(fd_, out + done, n - done);
      if (got == 0) break;
      if (got < 0) {
        if (errno == EINTR) continue;
        fail_errno("cannot read");
      }
      done += size_t(got);
    }
#endif
    return done;
  }

 private:
  [[noreturn]] void fail(const std::string& message) {
    throw InputError(name_, 0, message);
  }
  [[noreturn]] void fail_errno(const std::string& what) {
    throw InputError(name_, 0, what + " (" + std::strerror(errno) + ")");
  }

  std::string name_;
  uint64_t size_ = 0;
#ifdef _WIN32
  std::FILE* file_ = nullptr;
#else
  int fd_ = -1;
#endif
};

// Reads in blocks rather than trusting the size taken at open: the file may change under us;
// the limit is checked as bytes arrive.
template <typename Buffer>
Buffer read_whole_file(const OpenTarget& target, const std::string& name, uint64_t max_bytes) {
  RegularFile file(target, name);
  if (file.size() > max_bytes) {
    throw LimitError(name, 0,
                     "file too large (" + std::to_string(file.size()) +
                         " bytes, over the limit of " + std::to_string(max_bytes) + " bytes)");
  }
  Buffer bytes;
  bytes.reserve(static_cast<size_t>(file.size()) + 1);
  constexpr uint64_t kBlock = 1 << 20;
  for (;;) {
    const size_t old_size = bytes.size();
    // What the file said it holds and one byte more, to see it end there; then blocks while it
    // grows. Asking for one byte past the limit is how a file exactly at the limit is told
    // apart from one over it.
    uint64_t want = old_size < file.size() ? file.size() - old_size + 1 : kBlock;
    const uint64_t room = max_bytes - old_size;
    if (want > room) want = room + 1;
    bytes.resize(old_size + static_cast<size_t>(want));
    const size_t got = file.read(reinterpret_cast<uint8_t*>(bytes.data()) + old_size, want);
    bytes.resize(old_size + got);
    if (bytes.size() > max_bytes) {
      throw LimitError(
          name, 0, "file too large (over the limit of " + std::to_string(max_bytes) + " bytes)");
    }
    if (got < want) break;
  }
  return bytes;
}

// What to open for `path` under the sandbox: resolved once here, so that what is opened is what
// was checked (RegularFile opens it beneath the folder, following no link).
OpenTarget sandboxed_path(const std::string& path, const Limits& limits) {
  namespace fs = std::filesystem;
  if (limits.sandbox.empty()) return {path, "", ""};
  auto resolve = [](const std::string& p, std::error_code& ec) {
    fs::path resolved = fs::weakly_canonical(fs::absolute(p, ec), ec).lexically_normal();
    if (!resolved.has_filename() && resolved.has_relative_path()) resolved = resolved.parent_path();
    return resolved;
  };
  std::error_code ec;
  const fs::path root = resolve(limits.sandbox, ec);
  if (ec) {
    throw LimitError(limits.sandbox, 0, "cannot resolve the sandbox folder (" + ec.message() + ")");
  }
  const fs::path target = resolve(path, ec);
  if (ec) throw LimitError(path, 0, "cannot resolve the path (" + ec.message() + ")");
  // Component by component, so that "/a/bc" is not taken to be inside "/a/b".
  if (std::mismatch(root.begin(), root.end(), target.begin(), target.end()).first != root.end()) {
    throw LimitError(
        path, 0,
        "outside the sandbox folder " + root.string() + " (resolves to " + target.string() + ")");
  }
  const fs::path relative = target.lexically_relative(root);
  return {target.string(), root.string(), relative.empty() ? "." : relative.generic_string()};
}

}  // namespace

std::string path_beside(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).generic_string();
}

void check_sandbox(const std::string& path, const Limits& limits) {
  sandboxed_path(path, limits);
}

std::vector<uint8_t> read_file(const std::string& path, uint64_t max_bytes) {
  return read_whole_file<std::vector<uint8_t>>({path, "", ""}, path, max_bytes);
}

std::vector<uint8_t> read_file(const std::string& path, const Limits& limits) {
  return read_whole_file<std::vector<uint8_t>>(sandboxed_path(path, limits), path,
                                               limits.max_file_bytes);
}

std::string read_text_file(const std::string& path, const Limits& limits) {
  return read_whole_file<std::string>(sandboxed_path(path, limits), path, limits.max_file_bytes);
}

std::string write_temporary(const std::string& path, const std::vector<uint8_t>& bytes) {
  // pid + counter keeps concurrent writers (other processes, other threads) off each other's
  // temporary; the same folder keeps the rename on one file system, where it is atomic.
  // The name is cut to 200 bytes before the suffix, so that a target name of up to 255 (the
  // longest a file system takes) still has a temporary beside it.
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path target(path);
  const std::string name = target.filename().string().substr(0, 200);
  const std::string temp = (target.parent_path() / (name + ".tmp." + std::to_string(current_pid()) +
                                                    "." + std::to_string(counter++)))
                               .string();
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (!file) {
    throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
  }
  bool ok = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  int saved_errno = ok ? 0 : errno;
  if (ok && (std::fflush(file) != 0 || !sync_file(file))) {
    ok = false;
    saved_errno = errno;
  }
  if (std::fclose(file) != 0 && ok) {
    ok = false;
    saved_errno = errno;
  }
  if (ok) return temp;
  std::error_code ec;
  std::filesystem::remove(temp, ec);
  throw std::runtime_error(path + ": cannot write (" + std::strerror(saved_errno) + ")");
}

void commit_temporary(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() overwrites ec
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot write (" + why + ")");
  }
  sync_parent_folder(path);
}

void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  commit_temporary(write_temporary(path, bytes), path);
}

void check_image_size(const std::string& name, uint64_t width, uint64_t height, int channels,
                      const Limits& limits, uint64_t max_texels) {
  const std::string size = "image is " + std::to_string(width) + "x" + std::to_string(height);
  if (width == 0 || height == 0) throw InputError(name, 0, size + " (a side is 0)");
  const auto max_side = uint64_t(limits.max_texture_dimension);
  if (width > max_side || height > max_side)
    throw LimitError(name, 0,
                     size + ", over the texture size limit of " + std::to_string(max_side));
  // Every header gives each side in at most 32 bits, so the pixel count fits; the byte count
  // might not, and is compared by division.
  const uint64_t pixels = width * height;
  if (pixels > limits.max_texture_bytes_total / uint64_t(channels))
    throw LimitError(name, 0,
                     size + " at " + std::to_string(channels) +
                         " bytes a pixel, over the texture memory limit of " +
                         std::to_string(limits.max_texture_bytes_total) + " bytes");
  if (pixels > max_texels)
    throw LimitError(name, 0,
                     size + ": more pixels than the texture memory limit leaves room for (" +
                         std::to_string(max_texels) + ")");
}

Image8 load_image(const std::string& path, const Limits& limits, uint64_t max_texels) {
  const std::vector<uint8_t> bytes = read_file(path, limits);
  static constexpr uint8_t kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static constexpr uint8_t kJpeg[] = {0xFF, 0xD8, 0xFF};
  static constexpr uint8_t kBmp[] = {'B', 'M'};
  if (starts_with(bytes, kPng, sizeof kPng)) {
    return decode_png(bytes.data(), bytes.size(), path, limits, max_texels);
  }
  if (starts_with(bytes, kJpeg, sizeof kJpeg) || starts_with(bytes, kBmp, sizeof kBmp)) {
    return decode_stb(bytes.data(), bytes.size(), path, limits, max_texels);
  }
  // TGA has no signature at the start (the TGA 2.0 footer is optional), so it goes by name.
  if (lower_extension(path) == ".tga")
    return decode_tga(bytes.data(), bytes.size(), path, limits, max_texels);
  throw InputError(path, 0, "unrecognised image format (not PNG, JPEG, BMP or .tga)");
}

std::vector<uint8_t> encode_float_image(const std::string& path, int width, int height,
                                        int channels, const float* pixels) {
  if (channels < 1 || channels > 3 || width <= 0 || height <= 0 || !pixels) {
    throw std::invalid_argument("encode_float_image: bad image for " + path);
  }
  const std::string ext = lower_extension(path);
  if (ext == ".npy") return encode_npy("<f4", width, height, channels, pixels);
  if (ext == ".pfm" && channels != 2) return encode_pfm(width, height, channels, pixels);
  throw InputError(path, 0,
                   "unknown float image format \"" + ext + "\" (use .npy" +
                       (channels != 2 ? " or .pfm)" : "; PFM has no two-channel form)"));
}

std::vector<uint8_t> encode_id_image(const std::string& path, int width, int height,
                                     const int32_t* ids, int png_level) {
  const std::string ext = lower_extension(path);
  if (ext == ".npy") return encode_npy("<i4", width, height, 1, ids);
  if (ext != ".png")
    throw InputError(path, 0, "unknown id image format \"" + ext + "\" (use .npy or .png)");
  std::vector<uint16_t> values(size_t(width) * height);
  for (size_t i = 0; i < values.size(); ++i) {
    if (ids[i] + 1 > 65535)
      throw InputError(path, 0,
                       "id " + std::to_string(ids[i]) +
                           " does not fit a 16-bit PNG (which holds ids up to 65534): use .npy");
    values[i] = uint16_t(ids[i] + 1);
  }
  return encode_png16(path, width, height, values.data(), png_level);
}

void write_png(const std::string& path, const Image8& image) {
  write_file_atomically(path, encode_png(path, image));
}

void write_float_image(const std::string& path, int width, int height, int channels,
                       const float* pixels) {
  write_file_atomically(path, encode_float_image(path, width, height, channels, pixels));
}

}  // namespace facet
