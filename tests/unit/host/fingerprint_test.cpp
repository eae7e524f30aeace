#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

TEST(Fingerprint, HostFingerprintNamesEveryField) {
  const std::string fingerprint = PluginRegistry::host_fingerprint();
  for (const char* field : {"compiler=", "cxx=", "cxx11_abi=", "bullet=", "torch=", "build="}) {
    EXPECT_THAT(fingerprint, HasSubstr(field)) << field << " missing from " << fingerprint;
  }
}

TEST(Fingerprint, DifferencesListOnlyTheFieldsThatDiffer) {
  const auto differences =
      fingerprint_differences("compiler=gcc-12;cxx11_abi=1;build=Release", "compiler=gcc-12;cxx11_abi=0;build=Debug");
  ASSERT_EQ(differences.size(), 2u);
  EXPECT_EQ(differences[0], "build: host=Release plugin=Debug");
  EXPECT_EQ(differences[1], "cxx11_abi: host=1 plugin=0");
}

TEST(Fingerprint, AMissingFieldIsADifference) {
  const auto differences = fingerprint_differences("a=1;b=2", "a=1");
  ASSERT_EQ(differences.size(), 1u);
  EXPECT_EQ(differences[0], "b: host=2 plugin=(absent)");
}

}  // namespace
}  // namespace gambench::host
