// The context block before every result's data names the machine it ran on.
#include "files/run_metadata.hpp"

#include <cstdlib>
#include <gtest/gtest.h>

namespace gambench::host {
namespace {

TEST(RunMetadata, TheContextBlockNamesTheMachine) {
  const nlohmann::json machine = context_block(RunContext{}).at("machine");
  EXPECT_FALSE(machine.at("cpu_model").get<std::string>().empty());
  const auto logical = machine.at("logical_cpus").get<long>();
  const auto usable = machine.at("usable_cpus").get<long>();
  EXPECT_GE(logical, 1);
  EXPECT_GE(usable, 1);
  EXPECT_LE(usable, logical);
  EXPECT_GE(machine.at("load_average_1m").get<double>(), 0.0);
}

TEST(RunMetadata, OmpThreadsIsNullUnlessSet) {
  const char* before = std::getenv("OMP_NUM_THREADS");
  const std::string kept = before != nullptr ? before : "";
  ::setenv("OMP_NUM_THREADS", "3", 1);
  EXPECT_EQ(machine_block().at("omp_num_threads"), "3");
  ::unsetenv("OMP_NUM_THREADS");
  EXPECT_TRUE(machine_block().at("omp_num_threads").is_null());
  if (before != nullptr) ::setenv("OMP_NUM_THREADS", kept.c_str(), 1);
}

}  // namespace
}  // namespace gambench::host
