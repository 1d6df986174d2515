// WriteFileAtomic: the whole content or nothing under the final name, no temp file left behind.
#include "tausynth/roads/atomic_file.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

namespace tausynth::roads {
namespace {

std::string Path(const std::string& name) { return ::testing::TempDir() + "tausynth_atomic_" + name; }

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(WriteFileAtomic, WritesAndReplacesTheWholeContent) {
  const std::string path = Path("a.txt");
  std::string big(1 << 20, 'x');
  big[12345] = '\0';  // binary-safe
  WriteFileAtomic(path, big);
  EXPECT_EQ(Read(path), big);
  WriteFileAtomic(path, "short\n");
  EXPECT_EQ(Read(path), "short\n");
  WriteFileAtomic(path, "");
  EXPECT_EQ(Read(path), "");
  EXPECT_FALSE(Exists(path + ".tmp." + std::to_string(static_cast<long>(::getpid()))));
  std::remove(path.c_str());
}

TEST(WriteFileAtomic, FailureNamesThePathAndLeavesNothing) {
  const std::string path = "/nonexistent_dir_for_tausynth/x.json";
  try {
    WriteFileAtomic(path, "{}");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(Exists(path));
}

}  // namespace
}  // namespace tausynth::roads
