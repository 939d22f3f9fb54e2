// The one atomic file writer (core/atomic_file.h): whole files or nothing, and OutputError, never InputError.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

/// A fresh empty folder under the system's temporary folder, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("penumbra_atomic_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t entries(const fs::path& dir) { return std::distance(fs::directory_iterator(dir), fs::directory_iterator()); }

TEST(AtomicFile, WritesAndReplacesWholeFiles) {
  TempDir d;
  const std::string f = (d.path / "a.txt").string();
  writeFileAtomically(f, std::string_view("first"));
  EXPECT_EQ(read(f), "first");
  writeFileAtomically(f, std::string_view("second, longer"));
  EXPECT_EQ(read(f), "second, longer");
  EXPECT_EQ(entries(d.path), 1u);  // no temporary left beside it
}

TEST(AtomicFile, AFailingWriterLeavesTheOldFileAndNoTemporary) {
  TempDir d;
  const std::string f = (d.path / "b.bin").string();
  writeFileAtomically(f, std::string_view("old"));
  try {
    writeFileAtomically(f, [](const std::string& tmp) {
      std::ofstream(tmp) << "half a fi";
      throw std::runtime_error("disk full");
    });
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), f);  // named by the target, not the temporary
    EXPECT_NE(e.message().find("disk full"), std::string::npos) << e.message();
  }
  EXPECT_EQ(read(f), "old");
  EXPECT_EQ(entries(d.path), 1u);
}

TEST(AtomicFile, AnUnwritableFolderIsAnOutputErrorAndCreatesNothing) {
  TempDir d;
  // A regular file where the folder should be: no user, not even root, can create files under it
  writeFileAtomically((d.path / "plain").string(), std::string_view("x"));
  const std::string f = (d.path / "plain" / "c.txt").string();
  EXPECT_THROW(writeFileAtomically(f, std::string_view("data")), OutputError);
  EXPECT_FALSE(fs::exists(f));
  EXPECT_EQ(entries(d.path), 1u);
  // The error is not bad input: the CLI tells the two apart (exit code 3, not 2)
  try {
    writeFileAtomically(f, std::string_view("data"));
  } catch (const InputError&) {
    FAIL() << "an output failure reported as bad input";
  } catch (const OutputError&) {
  }
}

}  // namespace
