// corridor/core/files.h: regular files only, size caps, atomic writes that leave the previous file
// on failure, no writing through links or over inputs, safe names (issue 12).
#include "corridor/core/files.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

namespace corridor {
namespace {

namespace fs = std::filesystem;

fs::path test_dir(const std::string& name) {
  const fs::path d =
      fs::path(CORRIDOR_BINARY_DIR) / "files_test" / std::to_string(::getpid()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Files, ReadsARegularFileWholly) {
  const fs::path d = test_dir("read");
  put(d / "a.txt", "hello\nworld");
  const auto text = read_regular_file((d / "a.txt").string(), 100, "a test file");
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_EQ(*text, "hello\nworld");
  const auto empty_ok = read_regular_file((d / "a.txt").string(), 11, "a test file");
  EXPECT_TRUE(empty_ok.ok());  // exactly at the cap
}

TEST(Files, RefusesFilesAboveTheCapUnread) {
  const fs::path d = test_dir("cap");
  put(d / "big.txt", std::string(1000, 'x'));
  const auto text = read_regular_file((d / "big.txt").string(), 999, "a test file");
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(text.error().message.rfind((d / "big.txt").string() + ": the file is 1000 bytes", 0),
            0u)
      << text.error().message;
  EXPECT_TRUE(contains(text.error().message, "more than the 999 bytes a test file may have"));
}

TEST(Files, RefusesFifosDevicesAndDirectoriesWithoutBlocking) {
  const fs::path d = test_dir("special");
  const std::string fifo = (d / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Without O_NONBLOCK this open would wait for a writer forever (the test would time out).
  const auto from_fifo = read_regular_file(fifo, 100, "a scenario");
  ASSERT_FALSE(from_fifo.ok());
  EXPECT_EQ(from_fifo.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(from_fifo.error().message,
            fifo +
                ": is a FIFO (named pipe), not a regular file: a scenario must be a regular "
                "file (a pipe or device may block or never end)");
  const auto from_zero = read_regular_file("/dev/zero", 100, "a map");
  ASSERT_FALSE(from_zero.ok());
  EXPECT_TRUE(contains(from_zero.error().message, "/dev/zero: is a character device"));
  const auto from_dir = read_regular_file(d.string(), 100, "a map");
  ASSERT_FALSE(from_dir.ok());
  EXPECT_EQ(from_dir.error().code, ErrorCode::kIo);
  EXPECT_TRUE(contains(from_dir.error().message, "it is a directory"));
  const auto missing = read_regular_file((d / "none").string(), 100, "a map");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_TRUE(contains(missing.error().message, "No such file or directory"));
}

TEST(Files, AtomicWriteReplacesAndLeavesNoTemporaryFile) {
  const fs::path d = test_dir("atomic");
  const fs::path out = d / "plan.json";
  ASSERT_TRUE(write_file_atomically(out.string(), "first").ok());
  EXPECT_EQ(contents(out), "first");
  ::chmod(out.c_str(), 0640);
  ASSERT_TRUE(write_file_atomically(out.string(), "second").ok());
  EXPECT_EQ(contents(out), "second");
  struct stat info {};
  ASSERT_EQ(::stat(out.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0640u) << "replacing a file keeps its permissions";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(d)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "plan.json");
  }
  EXPECT_EQ(files, 1);
  // A relative name without a folder writes into the working directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(d);
  EXPECT_TRUE(write_file_atomically("bare.txt", "x").ok());
  fs::current_path(cwd);
  EXPECT_EQ(contents(d / "bare.txt"), "x");
}

TEST(Files, AFailedWriteLeavesThePreviousFileIntact) {
  const fs::path d = test_dir("full");
  const fs::path out = d / "plan.json";
  put(out, "the good plan");
  // `ulimit -f` of 4 KiB: the write of 64 KiB fails with EFBIG (SIGXFSZ ignored, as the app does).
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const Status written = write_file_atomically(out.string(), std::string(65536, 'y'));
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous_handler);
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(written.error().code, ErrorCode::kIo);
  EXPECT_TRUE(contains(written.error().message, "write failed"));
  EXPECT_TRUE(contains(written.error().message, "the previous file, if any, is unchanged"));
  EXPECT_EQ(contents(out), "the good plan");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1) << "the temporary file is removed";
}

TEST(Files, AMissingFolderIsAnIoErrorNamingThePath) {
  const fs::path d = test_dir("nofolder");
  const Status written = write_file_atomically((d / "no" / "such" / "x.json").string(), "x");
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(written.error().code, ErrorCode::kIo);
  EXPECT_EQ(written.error().message.rfind((d / "no" / "such" / "x.json").string() + ":", 0), 0u);
}

TEST(Files, DoesNotWriteThroughASymbolicLinkUnlessAsked) {
  const fs::path d = test_dir("link");
  put(d / "precious", "keep me");
  fs::create_symlink(d / "precious", d / "out.json");
  const Status refused = write_file_atomically((d / "out.json").string(), "overwritten");
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(contains(refused.error().message, "is a symbolic link"));
  EXPECT_EQ(contents(d / "precious"), "keep me");
  EXPECT_TRUE(fs::is_symlink(d / "out.json"));
  ASSERT_TRUE(
      write_file_atomically((d / "out.json").string(), "asked for", {.follow_symlinks = true})
          .ok());
  EXPECT_EQ(contents(d / "precious"), "asked for");
  EXPECT_TRUE(fs::is_symlink(d / "out.json"));
}

TEST(Files, WritesStraightToCharacterDevices) {
  EXPECT_TRUE(write_file_atomically("/dev/null", "discarded").ok());
}

TEST(Files, RefusesAnOutputThatIsAnInput) {
  const fs::path d = test_dir("inputs");
  put(d / "x.yaml", "name: t\n");
  const std::string in = (d / "x.yaml").string();
  const Status same = refuse_overwriting_inputs(in, {in}, "-o");
  ASSERT_FALSE(same.ok());
  EXPECT_EQ(same.error().message,
            in + ": refusing to write the output (-o) over the input file " + in);
  // The same file by another name: a relative path, a hard link, a symbolic link.
  fs::create_hard_link(d / "x.yaml", d / "hard.yaml");
  fs::create_symlink(d / "x.yaml", d / "soft.yaml");
  EXPECT_FALSE(refuse_overwriting_inputs((d / "hard.yaml").string(), {in}, "-o").ok());
  EXPECT_FALSE(refuse_overwriting_inputs((d / "soft.yaml").string(), {in}, "-o").ok());
  EXPECT_FALSE(
      refuse_overwriting_inputs((d / "sub" / ".." / "x.yaml").string(), {"", in}, "-o").ok());
  EXPECT_TRUE(refuse_overwriting_inputs((d / "other.json").string(), {in}, "-o").ok());
  EXPECT_TRUE(refuse_overwriting_inputs("", {in}, "-o").ok());
  // Neither exists yet but they are the same path.
  EXPECT_FALSE(
      refuse_overwriting_inputs((d / "new.json").string(), {(d / "." / "new.json").string()}, "-o")
          .ok());
}

TEST(Files, SafeFileNamesStayOneComponentInsideTheFolder) {
  EXPECT_EQ(safe_file_name("downtown-TEST1-joint"), "downtown-TEST1-joint");
  EXPECT_EQ(safe_file_name("../../../escaped"), "_._.._.._escaped");
  EXPECT_EQ(safe_file_name("/tmp/x"), "_tmp_x");
  EXPECT_EQ(safe_file_name(".."), "_.");
  EXPECT_EQ(safe_file_name(".hidden"), "_hidden");
  EXPECT_EQ(safe_file_name(std::string("a\0b", 3)), "a_b");
  EXPECT_EQ(safe_file_name("\x1b[31mred"), "__31mred");
  EXPECT_EQ(safe_file_name("nav=ins,gps;guid=waypoint"), "nav_ins_gps_guid_waypoint");
  EXPECT_EQ(safe_file_name(""), "unnamed");
  EXPECT_EQ(safe_file_name(std::string(300, 'a')).size(), 100u);
  for (const std::string hostile : {"../x", "/x", "a/../../b", "..", "."}) {
    const std::string name = safe_file_name(hostile);
    EXPECT_EQ(name.find('/'), std::string::npos);
    EXPECT_NE(name.front(), '.');
    EXPECT_EQ((fs::path("out") / name).lexically_normal().parent_path(), fs::path("out"));
  }
}

}  // namespace
}  // namespace corridor
