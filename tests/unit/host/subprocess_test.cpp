#include "process/subprocess.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include <gambench/atomic_write.hpp>

namespace gambench::host {
namespace {

TEST(RunInChild, GivesBackWhatTheChildWroteAndItsExitCode) {
  const auto child = run_in_child([](int fd) {
    (void)write_fully(fd, "hello", 5);
    return 3;
  });
  ASSERT_TRUE(child.has_value());
  EXPECT_EQ(child->out, "hello");
  EXPECT_EQ(child->exit_code, 3);
  EXPECT_EQ(child->signal, 0);
  EXPECT_FALSE(child->timed_out);
}

// A reader stuck in a loop inside a library (libhdf5 on a broken heap) must not hang the
// command: past its time limit the child is killed.
TEST(RunInChild, AChildPastItsTimeLimitIsKilled) {
  const auto start = std::chrono::steady_clock::now();
  const auto child = run_in_child(
      [](int fd) {
        (void)write_fully(fd, "r dataset /data\n", 16);
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return 0;
      },
      0.3);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(child.has_value());
  EXPECT_TRUE(child->timed_out);
  EXPECT_EQ(child->signal, SIGKILL);
  EXPECT_EQ(child->out, "r dataset /data\n");  // what it said before is kept
  EXPECT_LT(seconds, 10.0);
}

}  // namespace
}  // namespace gambench::host
