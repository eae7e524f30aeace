// The gambench executable as a user runs it: exit codes and what it prints.
#include <array>
#include <cmath>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "command_runner.hpp"

namespace {

namespace fs = std::filesystem;

using gambench::test::CommandRun;
using ::testing::HasSubstr;
using gambench::test::run;
using gambench::test::test_temp_path;

TEST(Cli, NoSubcommandIsAUsageError) {
  const CommandRun r = run("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("A subcommand is required")) << r.output;
}

TEST(Cli, HelpExitsZero) {
  const CommandRun r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("plugins")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("check")) << r.output;
}

TEST(Cli, PluginsShowsEachBrokenPluginRefusedAtItsStage) {
  const CommandRun r = run(std::string("plugins --plugin-dir ") + GAMBENCH_TEST_BROKEN_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* stage : {"missing_symbol", "abi_mismatch", "fingerprint_mismatch", "create_failed",
                            "duplicate_name", "dlopen"}) {
    EXPECT_THAT(r.output, HasSubstr(stage)) << stage << " not shown:\n" << r.output;
  }
  EXPECT_THAT(r.output, HasSubstr("Refused (8)")) << r.output;
}

TEST(Cli, PluginsJsonListsLoadedPlugins) {
  const CommandRun r = run(std::string("plugins --json --plugin-dir ") + GAMBENCH_TEST_FIXTURE_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"name\": \"fixture_policy\"")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"kind\": \"task\"")) << r.output;
}

class CliCheck : public ::testing::Test {
 protected:
  fs::path write(const std::string& text) {
    const fs::path path = test_temp_path("gambench_cli_check").replace_extension(".toml");
    std::ofstream(path) << text;
    return path;
  }
  std::string fixture_dir() { return std::string(" --plugin-dir ") + GAMBENCH_TEST_FIXTURE_PLUGIN_DIR; }
};

const char* kExperiment = R"([experiment]
name = "cli"
tasks = ["fixture_task"]
reference = "a"

[[variant]]
id = "a"
policy = "fixture_policy"
config = { horizon = 4 }
)";

TEST_F(CliCheck, ValidFileIsSummarised) {
  const CommandRun r = run("check " + write(kExperiment).string() + fixture_dir());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 variant(s) x 3 training seed(s) = 3 cell(s)")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("horizon (")) << r.output;
}

TEST_F(CliCheck, EachRowsDifferenceFromTheReferenceIsShown) {
  const std::string text = std::string(kExperiment) + R"(
[[variant]]
id = "wide"
policy = "fixture_policy"
config = { horizon = 4, model.width = 32 }

[[variant]]
id = "same"
policy = "fixture_policy"
config = { horizon = 4 }
)";
  const CommandRun r = run("check " + write(text).string() + fixture_dir());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("Each row against its reference (default 'a'):\n  wide against a: one factor\n"
                                 "    model.width: 64 -> 32\n"
                                 "  same against a: no difference (note: this row repeats its reference)\n"))
      << r.output;
}

TEST_F(CliCheck, CellListPrintsEveryCellOnALineAndACellNeedsItsVariant) {
  const std::string file = write(kExperiment).string();
  const std::string cache = (test_temp_path("gambench_cli_cells") / "cache").string();
  const CommandRun listed = run("cell " + file + " --list --cache " + cache + fixture_dir());
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_EQ(listed.output, "a 0 missing\na 1 missing\na 2 missing\n");
  const CommandRun bare = run("cell " + file + " --cache " + cache + fixture_dir());
  EXPECT_EQ(bare.exit_code, 2) << bare.output;
  EXPECT_THAT(bare.output, HasSubstr("give --variant ID and --training-seed S (or --list)")) << bare.output;
}

TEST_F(CliCheck, MisspelledKeyExitsTwoWithLocationAndSuggestion) {
  std::string text = kExperiment;
  text.replace(text.find("reference"), 9, "refrence");
  const fs::path path = write(text);
  const CommandRun r = run("check " + path.string() + fixture_dir());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path.string() + ":4:1: unknown key 'refrence' for [experiment] (did you mean "
                                                 "'reference'?)"))
      << r.output;
}

TEST_F(CliCheck, MalformedTomlExitsTwoWithLocation) {
  const fs::path path = write("[experiment\nname = 1\n");
  const CommandRun r = run("check " + path.string() + fixture_dir());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path.string() + ":1:")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("TOML syntax error")) << r.output;
}

TEST_F(CliCheck, BadSetExitsTwo) {
  const CommandRun r = run("check " + write(kExperiment).string() + fixture_dir() + " --set model.width=-3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--set model.width=-3: key 'model.width' must be >= 1")) << r.output;
}

}  // namespace

namespace {

std::vector<std::vector<double>> read_rows(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    std::vector<double> row;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

class CliSaf : public gambench::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    gambench::test::ScratchDirectoryTest::SetUp();
    GAMBENCH_SKIP_WITHOUT_SAF_TOOL();
  }
};

TEST_F(CliSaf, CanonicaliseThenInvertReproducesTheInput) {
  {
    std::ofstream out(dir_ / "chunk.csv");
    out << "x,y,z,rx,ry,rz,gripper\n";
    for (int t = 0; t < 30; ++t) {
      const double s = t / 29.0;
      out << 0.3 + 0.2 * s << "," << 0.1 * std::sin(3 * s) << "," << 0.1 + 0.05 * s * s * s << "," << 0.1 * s << ","
          << 3.0 - 0.2 * s << "," << 0.5 << "," << (s < 0.5 ? 1 : -1) << "\n";
    }
  }
  const CommandRun forward =
      run("saf --in " + (dir_ / "chunk.csv").string() + " --out " + (dir_ / "canonical.csv").string());
  ASSERT_EQ(forward.exit_code, 0) << forward.output;
  EXPECT_THAT(forward.output, HasSubstr("mu:")) << forward.output;
  EXPECT_THAT(forward.output, HasSubstr("sigma:")) << forward.output;
  const CommandRun inverse = run("saf --inverse --in " + (dir_ / "canonical.csv").string() + " --out " +
                                 (dir_ / "restored.csv").string());
  ASSERT_EQ(inverse.exit_code, 0) << inverse.output;
  const auto original = read_rows(dir_ / "chunk.csv");
  const auto restored = read_rows(dir_ / "restored.csv");
  ASSERT_EQ(original.size(), restored.size());
  for (std::size_t t = 0; t < original.size(); ++t) {
    for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(original[t][i], restored[t][i], 1e-6) << "row " << t << " col " << i;
  }
}

TEST_F(CliSaf, HeadingAxesKeepTheTableNormalAndAnUnknownBasisIsRefused) {
  {
    std::ofstream out(dir_ / "chunk.csv");
    for (int t = 0; t < 10; ++t) out << 0.3 + 0.01 * t << ",0.1," << 0.2 - 0.01 * t << ",0,3.14,0.3,1\n";
  }
  const CommandRun r = run("saf --axes heading --in " + (dir_ / "chunk.csv").string() + " --out " +
                           (dir_ / "canonical.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // U's rows end in its third column: the table normal (0, 0, 1).
  std::istringstream lines(r.output.substr(r.output.find("U:")));
  std::vector<double> third;
  for (std::string line; third.size() < 3 && std::getline(lines, line);) {
    third.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  }
  ASSERT_EQ(third.size(), 3u) << r.output;
  EXPECT_NEAR(third[0], 0.0, 1e-9) << r.output;
  EXPECT_NEAR(third[1], 0.0, 1e-9) << r.output;
  EXPECT_NEAR(third[2], 1.0, 1e-9) << r.output;

  const CommandRun bad = run("saf --axes sideways --in " + (dir_ / "chunk.csv").string() + " --out " +
                             (dir_ / "o.csv").string());
  EXPECT_NE(bad.exit_code, 0) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("--axes")) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

TEST_F(CliSaf, MalformedRowIsRefusedWithFileAndLine) {
  std::ofstream(dir_ / "bad.csv") << "x,y,z,rx,ry,rz,gripper\n0,0,0,0,0,0,1\n0,0,0,0,0\n";
  const CommandRun r = run("saf --in " + (dir_ / "bad.csv").string() + " --out " + (dir_ / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr((dir_ / "bad.csv").string() + ":3: expected 7 columns")) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

TEST_F(CliSaf, NonFiniteValuesAndASingleWaypointAreRefused) {
  std::ofstream(dir_ / "nan.csv") << "0,0,0,0,0,0,1\n0.1,nan,0,0,0,0,1\n0.2,0,0,0,0,0,1\n";
  const CommandRun nan = run("saf --in " + (dir_ / "nan.csv").string() + " --out " + (dir_ / "o.csv").string());
  EXPECT_EQ(nan.exit_code, 2) << nan.output;
  EXPECT_THAT(nan.output, HasSubstr((dir_ / "nan.csv").string() + ":2: column 2 (y) is not a finite number: 'nan'"))
      << nan.output;
  std::ofstream(dir_ / "one.csv") << "0.3,0.1,0.2,0,3.1,0,1\n";
  const CommandRun one = run("saf --in " + (dir_ / "one.csv").string() + " --out " + (dir_ / "o.csv").string());
  EXPECT_EQ(one.exit_code, 2) << one.output;
  EXPECT_THAT(one.output, HasSubstr("a chunk needs at least 2 waypoints to define its frame, got 1")) << one.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

TEST_F(CliSaf, InvertingAFileWithoutAFrameIsRefused) {
  std::ofstream(dir_ / "plain.csv") << "0,0,0,0,0,0,1\n1,0,0,0,0,0,1\n";
  const CommandRun r =
      run("saf --inverse --in " + (dir_ / "plain.csv").string() + " --out " + (dir_ / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no '# saf' frame lines")) << r.output;
}

}  // namespace

namespace {

TEST(CliCollect, WritesTheDemoFileLayoutAndRefusesAnUnknownTask) {
  const fs::path out = fs::temp_directory_path() / "gambench_cli_collect.hdf5";
  fs::remove(out);
  const CommandRun r = run("collect --task stack_block --episodes 2 --seed 5 --image-size 16 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("2 demos")) << r.output;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp." + std::to_string(0)));
  const CommandRun bad = run("collect --task stack_blok --episodes 1 --out " + out.string() + "x");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("no task plugin named 'stack_blok'")) << bad.output;
  EXPECT_FALSE(fs::exists(out.string() + "x"));
  fs::remove(out);
}

TEST(CliRender, WritesAPngOfTheScene) {
  const fs::path out = fs::temp_directory_path() / "gambench_cli_render.png";
  const CommandRun r = run("render --task put_carrot --episode 3 --width 64 --height 48 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(fs::file_size(out), 100u);
  const CommandRun bad = run("render --task put_carrot --episode 24 --out " + out.string());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("--episode 24 is outside task 'put_carrot''s grid of 24 episodes")) << bad.output;
  fs::remove(out);
}

// Two rows of a fabricated table: a solves every configuration, b the first of 4.
TEST(CliCompare, PrintsThePairedCountsAndRefusesARowTheTableLacks) {
  const fs::path dir = test_temp_path("gambench_cli_compare");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "experiment.json") << R"({"name": "t", "rows": [{"id": "a"}, {"id": "b"}]})";
  std::ofstream episodes(dir / "episodes.jsonl");
  for (int i = 0; i < 4; ++i) {
    for (const char* row : {"a", "b"}) {
      episodes << nlohmann::json{{"variant", row}, {"training_seed", 0}, {"task", "x"}, {"seed", 0}, {"index", i},
                                 {"success", row[0] == 'a' || i == 0}}
                      .dump()
               << "\n";
    }
  }
  episodes.close();
  const CommandRun r = run("compare " + dir.string() + " a b");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("| x | 4 | 4 (100.0%) | 1 (25.0%) | 3 | 0 | 0.250 |")) << r.output;
  const CommandRun unknown = run("compare " + dir.string() + " a gam");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_THAT(unknown.output, HasSubstr("no row 'gam'; its rows are a, b")) << unknown.output;
  const CommandRun no_folder = run("compare " + (dir / "none").string() + " a b");
  EXPECT_EQ(no_folder.exit_code, 2) << no_folder.output;
  EXPECT_THAT(no_folder.output, HasSubstr("not a results directory")) << no_folder.output;
  fs::remove_all(dir);
}

}  // namespace

namespace {

// A trace has one line per executed action, in episode order, with the state the
// action was chosen from.
TEST(CliEvalTrace, WritesOneLinePerExecutedAction) {
  const fs::path dir = fs::temp_directory_path() / "gambench_cli_trace";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string plugins = std::string(" --plugin-dir ") + GAMBENCH_TEST_FIXTURE_PLUGIN_DIR;
  const std::string demos = (dir / "demos.hdf5").string();
  ASSERT_EQ(run("collect --task put_carrot --episodes 1 --seed 3 --image-size 16 --out " + demos).exit_code, 0);
  const CommandRun trained = run("train --policy fixture_policy --data " + demos + " --out " + (dir / "ck").string() +
                                 " --set horizon=4" + plugins);
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  const fs::path trace = dir / "trace.jsonl", out = dir / "episodes.json";
  const CommandRun r = run("eval --policy fixture_policy --checkpoint " + (dir / "ck").string() +
                           " --task put_carrot --trace " + trace.string() + " --out " + out.string() + plugins);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(trace.string() + ".partial"));

  const auto episodes = nlohmann::json::parse(std::ifstream(out)).at("data").at("episodes");
  std::vector<nlohmann::json> lines;
  std::ifstream in(trace);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  std::size_t expected = 0;
  for (const auto& episode : episodes) expected += episode.at("steps").get<std::size_t>();
  ASSERT_EQ(lines.size(), expected);
  ASSERT_EQ(episodes.size(), 24u);
  const auto& first = lines.front();
  EXPECT_EQ(first.at("episode"), 0);
  EXPECT_EQ(first.at("task"), "put_carrot");
  EXPECT_EQ(first.at("step"), 0);
  EXPECT_EQ(first.at("replan"), 0);
  EXPECT_EQ(first.at("chunk_index"), 0);
  EXPECT_EQ(first.at("objects").size(), 2u);
  EXPECT_EQ(first.at("end_effector").at("position").size(), 3u);
  // The task's evaluation of each observation after the first: a tabletop task's
  // furthest phase never falls within an episode, and its last value is the outcome's.
  EXPECT_FALSE(first.contains("state"));
  double phase = 0;
  for (std::size_t i = 1; i < lines.size() && lines[i].at("episode") == 0; ++i) {
    const double now = lines[i].at("state").at("diagnostics").at("phase_reached").get<double>();
    EXPECT_GE(now, phase) << "step " << i;
    phase = now;
  }
  EXPECT_LE(phase, episodes.at(0).at("diagnostics").at("phase_reached").get<double>());
  // Chunks of 4: the fifth action of an episode comes from the second act().
  EXPECT_EQ(lines.at(4).at("replan"), 1);
  EXPECT_EQ(lines.at(4).at("chunk_index"), 0);
  EXPECT_EQ(lines.back().at("episode"), 23);
  fs::remove_all(dir);
}

}  // namespace

namespace {

// Open loop splits the errors by the chunk's replan number: the rows add up to the
// demo's actions, one row per chunk of execute-steps, then the total; --trace writes
// each compared pair.
TEST(CliEvalOffline, SplitsTheErrorsByChunkAndTheRowsAddUpToTheTotal) {
  const fs::path dir = test_temp_path("gambench_cli_offline");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string plugins = std::string(" --plugin-dir ") + GAMBENCH_TEST_FIXTURE_PLUGIN_DIR;
  const std::string demos = (dir / "demos.hdf5").string();
  ASSERT_EQ(run("collect --task put_carrot --episodes 1 --seed 3 --image-size 16 --out " + demos).exit_code, 0);
  ASSERT_EQ(run("train --policy fixture_policy --data " + demos + " --out " + (dir / "ck").string() +
                " --set horizon=4" + plugins)
                .exit_code,
            0);
  const fs::path trace = dir / "offline.jsonl";
  const CommandRun r = run("eval --policy fixture_policy --checkpoint " + (dir / "ck").string() + " --offline " +
                           demos + " --trace " + trace.string() + plugins);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto count_at = r.output.find(" actions)");
  ASSERT_NE(count_at, std::string::npos) << r.output;
  const auto count_begin = r.output.rfind('(', count_at);
  const int total = std::stoi(r.output.substr(count_begin + 1, count_at - count_begin - 1));
  ASSERT_GT(total, 4);

  std::istringstream lines(r.output.substr(r.output.find("CHUNK")));
  std::string line;
  std::getline(lines, line);  // header
  int rows = 0, summed = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string label;
    int actions = 0;
    double position = -1;
    fields >> label >> actions >> position;
    EXPECT_GT(position, 0.0) << line;  // a constant action cannot follow a demo exactly
    if (label == "all") {
      EXPECT_EQ(actions, total) << line;
      break;
    }
    EXPECT_EQ(label, std::to_string(rows)) << line;
    EXPECT_LE(actions, 4) << line;
    summed += actions;
    ++rows;
  }
  EXPECT_EQ(summed, total);
  EXPECT_EQ(rows, (total + 3) / 4);

  // With --trace, one line per compared action: the demo's step, the policy's action
  // (the fixture's constant mean) and the demo's own.
  std::vector<nlohmann::json> traced;
  std::ifstream in(trace);
  for (std::string text; std::getline(in, text);) traced.push_back(nlohmann::json::parse(text));
  ASSERT_EQ(static_cast<int>(traced.size()), total);
  for (std::size_t i = 0; i < traced.size(); ++i) {
    EXPECT_EQ(traced[i].at("episode"), 0);
    EXPECT_EQ(traced[i].at("step"), static_cast<int>(i));
    EXPECT_EQ(traced[i].at("replan"), static_cast<int>(i / 4));
    EXPECT_EQ(traced[i].at("chunk_index"), static_cast<int>(i % 4));
    EXPECT_EQ(traced[i].at("action"), traced[0].at("action"));
  }
  EXPECT_NE(traced.front().at("demonstrated"), traced.back().at("demonstrated"));
  fs::remove_all(dir);
}

}  // namespace
