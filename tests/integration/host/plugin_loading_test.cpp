#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

const LoadError* refusal_of(const PluginRegistry& registry, const std::string& file_stem) {
  for (const auto& error : registry.refused()) {
    if (fs::path(error.path).stem() == "gambench_plugin_" + file_stem) return &error;
  }
  return nullptr;
}

class BrokenPlugins : public ::testing::Test {
 protected:
  void SetUp() override { registry_.scan({GAMBENCH_TEST_BROKEN_PLUGIN_DIR}); }
  const LoadError& refused(const std::string& stem) {
    const LoadError* error = refusal_of(registry_, stem);
    if (error == nullptr) throw std::runtime_error(stem + " was not refused");
    return *error;
  }
  PluginRegistry registry_;
};

TEST_F(BrokenPlugins, MissingManifestIsRefusedAtMissingSymbol) {
  const LoadError& e = refused("broken_missing_manifest");
  EXPECT_EQ(e.stage, LoadStage::missing_symbol);
  EXPECT_THAT(e.details, HasSubstr("no 'gambench_manifest' symbol")) << e.details;
}

TEST_F(BrokenPlugins, WrongAbiVersionIsRefusedWithBothVersions) {
  const LoadError& e = refused("broken_wrong_abi_version");
  EXPECT_EQ(e.stage, LoadStage::abi_mismatch);
  EXPECT_THAT(e.details, HasSubstr("plugin ABI version 1000, host supports " + std::to_string(kAbiVersion)))
      << e.details;
}

TEST_F(BrokenPlugins, WrongStructSizeIsRefusedAsAbiMismatch) {
  const LoadError& e = refused("broken_wrong_struct_size");
  EXPECT_EQ(e.stage, LoadStage::abi_mismatch);
  EXPECT_THAT(e.details, HasSubstr("bytes, host expects " + std::to_string(sizeof(PluginManifest))))
      << e.details;
}

TEST_F(BrokenPlugins, FingerprintMismatchShowsTheDifferingFieldAndBothFingerprints) {
  const LoadError& e = refused("broken_fingerprint_mismatch");
  EXPECT_EQ(e.stage, LoadStage::fingerprint_mismatch);
  EXPECT_THAT(e.details, HasSubstr("cxx11_abi: host=1 plugin=0")) << e.details;
  EXPECT_THAT(e.details, HasSubstr("host:   " + PluginRegistry::host_fingerprint())) << e.details;
  EXPECT_THAT(e.details, HasSubstr("plugin: ")) << e.details;
}

TEST_F(BrokenPlugins, ThrowingCreateCarriesThePluginsOwnMessage) {
  const LoadError& e = refused("broken_throwing_create");
  EXPECT_EQ(e.stage, LoadStage::create_failed);
  EXPECT_THAT(e.details, HasSubstr("policy 'throwing_policy' create() failed: cannot open weights file 'missing.pt'"))
      << e.details;
}

TEST_F(BrokenPlugins, SecondPluginWithTheSameNameIsRefusedNamingTheFirst) {
  EXPECT_EQ(refusal_of(registry_, "broken_duplicate_a"), nullptr);
  const LoadError& e = refused("broken_duplicate_b");
  EXPECT_EQ(e.stage, LoadStage::duplicate_name);
  EXPECT_THAT(e.details, HasSubstr("policy 'duplicate_policy' is already provided by")) << e.details;
  EXPECT_THAT(e.details, HasSubstr("gambench_plugin_broken_duplicate_a.so")) << e.details;
}

TEST_F(BrokenPlugins, UnresolvedSymbolIsRefusedAtDlopenWithTheLinkerMessage) {
  const LoadError& e = refused("broken_unresolved_symbol");
  EXPECT_EQ(e.stage, LoadStage::dlopen);
  EXPECT_THAT(e.details, HasSubstr("gambench_fixture_function_nobody_defines")) << e.details;
}

TEST_F(BrokenPlugins, NonLibraryFileIsRefusedAtDlopen) {
  const LoadError& e = refused("not_a_library");
  EXPECT_EQ(e.stage, LoadStage::dlopen);
  EXPECT_FALSE(e.details.empty());
}

TEST_F(BrokenPlugins, OnlyTheFirstDuplicateLoads) {
  ASSERT_EQ(registry_.plugins().size(), 1u);
  EXPECT_EQ(registry_.plugins()[0].name, "duplicate_policy");
  EXPECT_EQ(registry_.refused().size(), 8u);
}

TEST(PluginSearch, AMissingFolderIsNotFound) {
  PluginRegistry registry;
  registry.scan({"/nonexistent/gambench-plugins"});
  ASSERT_EQ(registry.refused().size(), 1u);
  EXPECT_EQ(registry.refused()[0].message(), "not_found: /nonexistent/gambench-plugins: plugin folder does not exist");
}

TEST(PluginSearch, EnvironmentPathComesBeforeCommandLineFolders) {
  ::setenv("GAMBENCH_PLUGIN_PATH", "/env/a:/env/b", 1);
  const auto path = PluginRegistry::search_path({"/cli/c"});
  ::unsetenv("GAMBENCH_PLUGIN_PATH");
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path[path.size() - 3], "/env/a");
  EXPECT_EQ(path[path.size() - 2], "/env/b");
  EXPECT_EQ(path[path.size() - 1], "/cli/c");
}

class FixturePlugins : public ::testing::Test {
 protected:
  void SetUp() override { registry_.scan({GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}); }
  PluginRegistry registry_;
};

TEST_F(FixturePlugins, LoadWithKindDescriptionAndSchema) {
  EXPECT_TRUE(registry_.refused().empty()) << registry_.refused().front().message();
  const PluginRecord* policy = registry_.find(PluginKind::policy, "fixture_policy");
  ASSERT_NE(policy, nullptr);
  EXPECT_EQ(policy->description, "test fixture: replays the mean demonstrated action");
  EXPECT_NE(policy->schema.find("model.width"), nullptr);
  const PluginRecord* task = registry_.find(PluginKind::task, "fixture_task");
  ASSERT_NE(task, nullptr);
  EXPECT_EQ(task->kind, PluginKind::task);
  EXPECT_EQ(registry_.find(PluginKind::task, "fixture_policy"), nullptr);  // kinds are separate
}

TEST_F(FixturePlugins, CreatedObjectsWorkAndOutliveTheRegistry) {
  std::shared_ptr<Task> task;
  {
    PluginRegistry scoped;
    scoped.scan({GAMBENCH_TEST_FIXTURE_PLUGIN_DIR});
    auto created = scoped.create_task("fixture_task");
    ASSERT_TRUE(created.ok()) << created.error().message();
    task = std::move(created).value();
  }
  const auto grid = task->episodes();
  ASSERT_EQ(grid.size(), 4u);
  task->reset(grid[1]);
  auto expert = task->expert();
  expert->reset(grid[1], 0);
  StepResult result;
  Observation observation = task->reset(grid[1]);
  for (int i = 0; i < 20 && !result.success; ++i) result = task->step(expert->act(observation));
  EXPECT_TRUE(result.success);
}

TEST_F(FixturePlugins, UnknownNameListsWhatIsLoaded) {
  auto created = registry_.create_policy("gam");
  ASSERT_FALSE(created.ok());
  EXPECT_EQ(created.error().stage, LoadStage::not_found);
  EXPECT_EQ(created.error().message(), "not_found: gam: no policy plugin named 'gam'; loaded: fixture_policy");
}

}  // namespace
}  // namespace gambench::host
