#pragma once
// A temporary folder of the running test alone, so that tests run in parallel (ctest -j, one
// process per test) never share a file: <system temp>/tausynth_<Suite>.<Test>_<pid>, created on
// construction and removed with everything in it on destruction.

#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace tausynth::test_support {

class TestTempDir {
 public:
  TestTempDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
    path_ = std::filesystem::temp_directory_path() /
            ("tausynth_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);  // a leftover of an earlier process with this pid
    std::filesystem::create_directories(path_);
  }
  ~TestTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TestTempDir(const TestTempDir&) = delete;
  TestTempDir& operator=(const TestTempDir&) = delete;

  /// The folder, without a trailing separator.
  std::string path() const { return path_.string(); }
  /// A file name inside the folder.
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace tausynth::test_support
