#pragma once
// A fixture whose tests each get an empty directory of their own, removed after.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace polyshear::testing {

class ScratchDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = std::filesystem::temp_directory_path() /
                ("polyshear-io-" + std::to_string(getpid()) + "-" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "-" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(directory);
  }
  void TearDown() override { std::filesystem::remove_all(directory); }
  std::filesystem::path directory;
};

}  // namespace polyshear::testing
