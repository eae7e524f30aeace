#include "config/config_loader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

ConfigSchema test_schema() {
  ConfigSchema schema;
  schema.integer("model.width", 64, 1.0, 4096.0, "hidden width");
  schema.integer("model.depth", 2, 1.0, 12.0, "layers");
  schema.real("train.learning_rate", 1e-3, 0.0, 1.0, "learning rate");
  schema.boolean("train.vel_loss", true, "velocity loss");
  schema.choice("observation", "state", {"rgb", "state"}, "observation mode");
  schema.add({"horizon", ValueKind::integer, std::nullopt, 1.0, 100.0, {}, "chunk length"});
  schema.add({"seeds", ValueKind::integer_list, ConfigValue{std::vector<std::int64_t>{0}}, 0.0, {}, {}, "seeds"});
  return schema;
}

// Validates text as file "c.toml" and returns the diagnostics' texts.
std::vector<std::string> problems(const std::string& text, Config* out = nullptr) {
  const toml::table table = parse_toml_text(text, "c.toml");
  std::vector<ConfigDiagnostic> diagnostics;
  Config config = validate_table(table, test_schema(), "c.toml:1:1", "policy 'p'", diagnostics);
  if (out != nullptr) *out = config;
  std::vector<std::string> texts;
  for (const auto& d : diagnostics) texts.push_back(d.text());
  return texts;
}

TEST(ConfigLoader, AcceptsAValidTableAndFillsDefaults) {
  Config config;
  const auto errors = problems("horizon = 30\n[model]\nwidth = 128\n", &config);
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(config.integer("horizon"), 30);
  EXPECT_EQ(config.integer("model.width"), 128);
  EXPECT_EQ(config.integer("model.depth"), 2);
  EXPECT_EQ(config.origin("model.width"), "c.toml:3:9");
  EXPECT_EQ(config.origin("model.depth"), "default");
}

TEST(ConfigLoader, DottedKeysAndTablesAreTheSame) {
  Config a, b;
  EXPECT_TRUE(problems("horizon = 5\nmodel.width = 7\n", &a).empty());
  EXPECT_TRUE(problems("horizon = 5\n[model]\nwidth = 7\n", &b).empty());
  EXPECT_EQ(a.integer("model.width"), b.integer("model.width"));
}

TEST(ConfigLoader, UnknownKeyCitesLineColumnAndSuggestsTheNearestKey) {
  const auto errors = problems("horizon = 30\n[model]\nwidht = 128\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "c.toml:3:1: unknown key 'model.widht' for policy 'p' (did you mean 'model.width'?)");
}

TEST(ConfigLoader, UnknownSectionIsReportedOnce) {
  const auto errors = problems("horizon = 30\n[modle]\nwidth = 1\ndepth = 2\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("c.toml:2:2: unknown key 'modle'")) << errors[0];
}

TEST(ConfigLoader, WrongTypeNamesExpectedAndActual) {
  const auto errors = problems("horizon = \"thirty\"\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "c.toml:1:11: key 'horizon' for policy 'p' must be an integer, got the string \"thirty\"");
}

TEST(ConfigLoader, IntegerIsAcceptedWhereANumberIsExpected) {
  Config config;
  EXPECT_TRUE(problems("horizon = 1\ntrain.learning_rate = 0\n", &config).empty());
  EXPECT_EQ(config.real("train.learning_rate"), 0.0);
}

TEST(ConfigLoader, OutOfRangeValueCitesTheBound) {
  const auto errors = problems("horizon = 101\ntrain.learning_rate = -0.5\n");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "c.toml:1:11: key 'horizon' for policy 'p' must be <= 100");
  EXPECT_EQ(errors[1], "c.toml:2:23: key 'train.learning_rate' for policy 'p' must be >= 0");
}

TEST(ConfigLoader, BadChoiceListsChoicesAndSuggests) {
  const auto errors = problems("horizon = 1\nobservation = \"stat\"\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "c.toml:2:15: key 'observation' for policy 'p' must be one of \"rgb\", \"state\" (did you mean \"state\"?)");
}

TEST(ConfigLoader, ListElementsAreCheckedOneByOne) {
  const auto errors = problems("horizon = 1\nseeds = [0, -1]\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "c.toml:2:9: key 'seeds' for policy 'p' element 1 must be >= 0");
}

TEST(ConfigLoader, MissingRequiredKeyIsReported) {
  const auto errors = problems("model.width = 3\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "c.toml:1:1: missing required key 'horizon' for policy 'p' (chunk length)");
}

TEST(ConfigLoader, ReportsEveryProblemAtOnce) {
  EXPECT_EQ(problems("horizon = 0\nmodel.widht = 1\ntrain.vel_loss = 1\n").size(), 3u);
}

TEST(ConfigLoader, SyntaxErrorCitesLineAndColumn) {
  try {
    parse_toml_text("horizon = 30\nmodel = [1, 2\n", "c.toml");
    FAIL() << "expected ConfigErrors";
  } catch (const ConfigErrors& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].location.rfind("c.toml:", 0), 0u) << e.what();
    EXPECT_THAT(std::string(e.what()), HasSubstr("TOML syntax error")) << e.what();
  }
}

TEST(ConfigLoader, MissingFileIsNamed) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(parse_toml_file("/nonexistent/gambench.toml"), ConfigErrors,
                                 ::testing::StrEq("/nonexistent/gambench.toml: no such file"));
}

class Overrides : public ::testing::Test {
 protected:
  std::vector<std::string> apply(const std::string& assignment) {
    std::vector<ConfigDiagnostic> diagnostics;
    apply_override(config_, test_schema(), assignment, "policy 'p'", diagnostics);
    std::vector<std::string> texts;
    for (const auto& d : diagnostics) texts.push_back(d.text());
    return texts;
  }
  Config config_;
};

TEST_F(Overrides, SetsTypedValuesAndRecordsTheirOrigin) {
  EXPECT_TRUE(apply("model.width=256").empty());
  EXPECT_TRUE(apply("train.vel_loss = false").empty());
  EXPECT_TRUE(apply("seeds=[1, 2, 3]").empty());
  EXPECT_TRUE(apply("observation=rgb").empty());  // a bare word is a string
  EXPECT_EQ(config_.integer("model.width"), 256);
  EXPECT_FALSE(config_.boolean("train.vel_loss"));
  EXPECT_EQ(config_.integer_list("seeds"), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(config_.string("observation"), "rgb");
  EXPECT_EQ(config_.origin("model.width"), "--set model.width=256");
}

TEST_F(Overrides, GoThroughTheSameChecksAsFiles) {
  EXPECT_EQ(apply("model.widht=3"),
            std::vector<std::string>{"--set model.widht=3: unknown key 'model.widht' for policy 'p' (did you mean "
                                     "'model.width'?)"});
  EXPECT_EQ(apply("model.width=0"), std::vector<std::string>{"--set model.width=0: key 'model.width' must be >= 1"});
  EXPECT_EQ(apply("model.width=abc"),
            std::vector<std::string>{"--set model.width=abc: key 'model.width' must be an integer, got 'abc', which "
                                     "is not a TOML value"});
  EXPECT_EQ(apply("observation=rbg"),
            std::vector<std::string>{"--set observation=rbg: key 'observation' must be one of \"rgb\", \"state\" "
                                     "(did you mean \"rgb\"?)"});
  EXPECT_EQ(apply("width"), std::vector<std::string>{"--set width: expected key=value"});
}

// "nan", "inf" and "true" are TOML values of other types; a string key takes the word.
TEST(OverridesOfStrings, TakeABareWordEvenWhenItReadsAsAnotherTomlValue) {
  ConfigSchema schema;
  schema.string("mode", "plain", "a free-text key");
  schema.choice("observation", "state", {"rgb", "state"}, "observation mode");
  for (const std::string word : {"nan", "inf", "true", "12"}) {
    Config config;
    std::vector<ConfigDiagnostic> diagnostics;
    apply_override(config, schema, "mode=" + word, "policy 'p'", diagnostics);
    ASSERT_TRUE(diagnostics.empty()) << diagnostics.front().text();
    EXPECT_EQ(config.string("mode"), word);
  }
  Config config;
  std::vector<ConfigDiagnostic> diagnostics;
  apply_override(config, schema, "observation=nan", "policy 'p'", diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].text(),
            "--set observation=nan: key 'observation' must be one of \"rgb\", \"state\"");
}

TEST(BuildConfig, ARequiredKeyMayComeFromSetAloneAndKeepsTheSchemaOrder) {
  const Config config = build_config(test_schema(), {}, {"seeds=[4]", " horizon = 12"}, "--policy p", "policy 'p'");
  EXPECT_EQ(config.integer("horizon"), 12);
  std::vector<std::string> names;
  for (const auto& entry : config.entries()) names.push_back(entry.name);
  EXPECT_EQ(names, (std::vector<std::string>{"model.width", "model.depth", "train.learning_rate", "train.vel_loss",
                                             "observation", "horizon", "seeds"}));
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      build_config(test_schema(), {}, {"model.width=8"}, "--policy p", "policy 'p'"), ConfigErrors,
      ::testing::StrEq("--policy p: missing required key 'horizon' for policy 'p' (chunk length)"));
}

TEST(ConfigErrorsType, JoinsDiagnosticsOnePerLine) {
  const ConfigErrors errors({{"a.toml:1:2", "first"}, {"a.toml:3:4", "second"}});
  EXPECT_EQ(std::string(errors.what()), "a.toml:1:2: first\na.toml:3:4: second");
}

}  // namespace
}  // namespace gambench::host
