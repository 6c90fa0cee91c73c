// A fixture for the config tests that write files: a fresh folder per test under the
// temporary directory, named after the test and this process, removed afterwards.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace blast::config::test {

/// The smallest valid scene, which the file tests write and edit.
inline constexpr const char* kScene = R"({
  "scene":    { "name": "t", "end_time": 1e-3 },
  "grid":     { "cell_size": 0.1, "cells": [10, 10] },
  "coupling": { "window": 1e-6 },
  "solid":    { "model": "linear-ode", "executable": "blast_test_linear_solid" }
}
)";

class ScratchFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = std::filesystem::temp_directory_path() /
           ("blast_test_config_" + std::to_string(::getpid()) + "_" + test);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Writes `text` to the file `name` in the folder; its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = dir_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  std::filesystem::path dir_;
};

}  // namespace blast::config::test
