// The gambench executable run as a user runs it, for the CLI tests: its exit status
// and everything it printed.
#pragma once

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <sys/wait.h>

// gambench-saf (SAF's canonical shapes) is built with the torch policies; a build
// without them (the sanitize preset) skips the tests that run it.
#define GAMBENCH_SKIP_WITHOUT_SAF_TOOL() \
  if (!GAMBENCH_TEST_HAVE_SAF_TOOL) GTEST_SKIP() << "gambench-saf is built with the policies, not in this build"

namespace gambench::test {

struct CommandRun {
  int exit_code;       // the exit status; 128 + N when a signal N ended the command
  std::string output;  // stdout and stderr
};

// `arguments` go to gambench through the shell, stderr merged into stdout.
inline CommandRun run(const std::string& arguments) {
  const std::string command = std::string(GAMBENCH_EXECUTABLE) + " " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1, output};
}


// A temporary path of the running test's own: ctest runs tests as parallel processes.
inline std::filesystem::path test_temp_path(const std::string& stem) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::filesystem::temp_directory_path() / (stem + "_" + test->test_suite_name() + "_" + test->name());
}

// A fresh folder of the running test's own, removed afterwards.
class ScratchDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_temp_path("gambench");
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace gambench::test
