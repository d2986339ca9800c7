#include "corridor/core/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <vector>

#include "corridor/core/text.h"

namespace corridor {
namespace {

std::string errno_text(int error) { return std::strerror(error); }

// What kind of file `mode` is, for "is a FIFO (named pipe), not a regular file".
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

// Closes a descriptor on every path out of a function.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Hands the descriptor over: the destructor no longer closes it.
  void release() { fd_ = -1; }
  // Closes now and reports the error close() gives (a delayed write error on some systems).
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result;
  }

 private:
  int fd_;
};

// The process's umask, without changing it (umask(2) can only be read by setting it, which races
// with threads creating files): Linux reports it in /proc/self/status since 4.7.
mode_t process_umask() {
  static mode_t mask = 022;
  static std::once_flag once;
  std::call_once(once, [] {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("Umask:", 0) == 0) {
        mask = mode_t(std::strtoul(line.c_str() + 6, nullptr, 8) & 0777);
        return;
      }
    }
  });
  return mask;
}

bool write_all(int fd, std::string_view bytes, int& error) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      error = errno;
      return false;
    }
    bytes.remove_prefix(std::size_t(written));
  }
  return true;
}

}  // namespace

std::string format_bytes(double bytes) {
  constexpr std::array<const char*, 5> kUnits = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  std::size_t unit = 0;
  while (bytes >= 1024.0 && unit + 1 < kUnits.size()) {
    bytes /= 1024.0;
    ++unit;
  }
  char text[48];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, kUnits[unit]);
  return text;
}

namespace {

// Opens `path` and refuses it unless it is a regular file of at most `max_bytes`; `info` gets its
// status.
Result<int> open_regular_file(const std::string& path, std::size_t max_bytes, std::string_view what,
                              struct stat& info) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer, forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    return make_error(ErrorCode::kIo, path + ": cannot open: " + errno_text(error));
  }
  Descriptor file(fd);
  if (::fstat(fd, &info) != 0) {
    const int error = errno;
    return make_error(ErrorCode::kIo, path + ": cannot read: " + errno_text(error));
  }
  if (S_ISDIR(info.st_mode)) {
    return make_error(ErrorCode::kIo, path + ": cannot read: it is a directory");
  }
  if (!S_ISREG(info.st_mode)) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": is " + file_kind(info.st_mode) +
                          ", not a regular file: " + std::string(what) +
                          " must be a regular file (a pipe or device may block or never end)");
  }
  const auto too_large = [&](const std::string& size) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": the file is " + size + ", more than the " +
                          format_bytes(double(max_bytes)) + " " + std::string(what) + " may have");
  };
  if (info.st_size > 0 && std::uint64_t(info.st_size) > max_bytes) {
    return too_large(format_bytes(double(info.st_size)));
  }
  file.release();
  return fd;
}

}  // namespace

Status check_regular_file(const std::string& path, std::size_t max_bytes, std::string_view what) {
  struct stat info {};
  const Result<int> fd = open_regular_file(path, max_bytes, what, info);
  if (!fd) return fd.error();
  ::close(*fd);
  return Ok{};
}

Result<std::string> read_regular_file(const std::string& path, std::size_t max_bytes,
                                      std::string_view what) {
  struct stat info {};
  const Result<int> opened = open_regular_file(path, max_bytes, what, info);
  if (!opened) return opened.error();
  const int fd = *opened;
  Descriptor file(fd);
  const auto too_large = [&](const std::string& size) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": the file is " + size + ", more than the " +
                          format_bytes(double(max_bytes)) + " " + std::string(what) + " may have");
  };
  // Read at most one byte past the cap: a file that grows while it is read is still bounded.
  std::string text;
  text.reserve(std::size_t(info.st_size));
  std::array<char, 1 << 16> buffer{};
  while (text.size() <= max_bytes) {
    const ssize_t got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      return make_error(ErrorCode::kIo, path + ": read error: " + errno_text(error));
    }
    if (got == 0) break;
    text.append(buffer.data(), std::size_t(got));
  }
  if (text.size() > max_bytes) return too_large("more than that");
  return text;
}

Status write_file_atomically(const std::string& path, std::string_view contents,
                             const AtomicWriteOptions& options) {
  namespace fs = std::filesystem;
  if (path.empty()) return make_error(ErrorCode::kIo, "cannot write a file with an empty name");
  std::string target = path;
  mode_t mode = 0666 & ~process_umask();
  struct stat link_info {};
  if (::lstat(path.c_str(), &link_info) == 0) {
    if (S_ISLNK(link_info.st_mode)) {
      if (!options.follow_symlinks) {
        return make_error(ErrorCode::kIo,
                          path +
                              ": is a symbolic link; corridor does not write through links "
                              "(remove it, or give the path it points to)");
      }
      std::error_code ec;
      const fs::path resolved = fs::weakly_canonical(fs::path(path), ec);
      if (ec)
        return make_error(ErrorCode::kIo, path + ": cannot resolve the link: " + ec.message());
      target = resolved.string();
    }
    struct stat info {};
    if (::stat(target.c_str(), &info) == 0) {
      if (S_ISDIR(info.st_mode)) {
        return make_error(ErrorCode::kIo, path + ": cannot write: it is a directory");
      }
      if (S_ISCHR(info.st_mode)) {
        // /dev/null, /dev/stdout: nothing to replace; write straight through.
        const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
        if (fd < 0) {
          const int error = errno;
          return make_error(ErrorCode::kIo,
                            path + ": cannot open for writing: " + errno_text(error));
        }
        Descriptor device(fd);
        int error = 0;
        if (!write_all(fd, contents, error)) {
          return make_error(ErrorCode::kIo, path + ": write failed: " + errno_text(error));
        }
        return Ok{};
      }
      if (!S_ISREG(info.st_mode)) {
        return make_error(ErrorCode::kIo, path + ": cannot write: it is " +
                                              file_kind(info.st_mode) + ", not a regular file");
      }
      mode = info.st_mode & 07777;  // replacing a file keeps its permissions
    }
  }
  const fs::path destination(target);
  const fs::path folder = destination.has_parent_path() ? destination.parent_path() : fs::path(".");
  std::string pattern = (folder / ("." + destination.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    return make_error(ErrorCode::kIo, path + ": cannot create a temporary file in " +
                                          folder.string() + ": " + errno_text(error));
  }
  const std::string temporary(name.data());
  Descriptor file(fd);
  const auto abandon = [&](const std::string& what, int error) {
    ::unlink(temporary.c_str());
    return make_error(ErrorCode::kIo, path + ": " + what + ": " + errno_text(error) +
                                          " (the previous file, if any, is unchanged)");
  };
  int error = 0;
  if (::fchmod(fd, mode) != 0) return abandon("cannot set permissions", errno);
  if (!write_all(fd, contents, error)) return abandon("write failed", error);
  if (::fsync(fd) != 0) return abandon("write failed", errno);
  if (file.close() != 0) return abandon("write failed", errno);
  if (::rename(temporary.c_str(), target.c_str()) != 0) return abandon("cannot replace", errno);
  return Ok{};
}

Status refuse_overwriting_inputs(const std::string& output,
                                 std::initializer_list<std::string_view> inputs,
                                 std::string_view flag) {
  if (output.empty()) return Ok{};
  struct stat out {};
  const bool exists = ::stat(output.c_str(), &out) == 0;
  std::error_code ec;
  const std::filesystem::path out_absolute =
      std::filesystem::absolute(output, ec).lexically_normal();
  for (std::string_view input_view : inputs) {
    if (input_view.empty()) continue;
    const std::string input(input_view);
    struct stat in {};
    bool same = false;
    if (exists && ::stat(input.c_str(), &in) == 0) {
      same = in.st_dev == out.st_dev && in.st_ino == out.st_ino;
    } else if (!exists) {
      same = std::filesystem::absolute(input, ec).lexically_normal() == out_absolute;
    }
    if (same) {
      return make_error(ErrorCode::kInvalidInput, escaped_excerpt(output, 200) +
                                                      ": refusing to write the output (" +
                                                      std::string(flag) + ") over the input file " +
                                                      escaped_excerpt(input, 200));
    }
  }
  return Ok{};
}

std::string safe_file_name(std::string_view name) {
  constexpr std::size_t kMaxBytes = 100;
  std::string out;
  out.reserve(std::min(name.size(), kMaxBytes));
  for (const char c : name.substr(0, kMaxBytes)) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '+' || c == '-';
    out += safe ? c : '_';
  }
  if (out.empty()) return "unnamed";
  if (out.front() == '.') out.front() = '_';
  return out;
}

}  // namespace corridor
