// Nothing lost, nothing hangs: a policy that crashes, hangs or returns garbage, a wrong
// output path or a killed run never costs the user what was already done. The
// misbehaving policy is tests/plugins' fixture_policy with its `fault` keys.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "command_runner.hpp"
#include "files/demo_file.hpp"
#include "files/gzip_file.hpp"

namespace {

namespace fs = std::filesystem;
using gambench::test::CommandRun;
using ::testing::HasSubstr;
using ::testing::Not;
using gambench::test::run;

const std::string kPlugins = std::string(" --plugin-dir ") + GAMBENCH_TEST_FIXTURE_PLUGIN_DIR;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<nlohmann::json> json_lines(const fs::path& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

class Robustness : public gambench::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    demos_ = dir_ / "demos.hdf5";
    const CommandRun collected = run("collect --task fixture_task --episodes 2 --out " + demos_.string() + kPlugins);
    ASSERT_EQ(collected.exit_code, 0) << collected.output;
    EXPECT_THAT(collected.output, HasSubstr("wrote " + demos_.string() + ": 2 demos")) << collected.output;
  }
  // A fixture_policy checkpoint with the given extra --set options.
  fs::path checkpoint(const std::string& name, const std::string& sets = "") {
    const fs::path out = dir_ / name;
    const CommandRun r = run("train --policy fixture_policy --data " + demos_.string() + " --out " + out.string() +
                             " --set horizon=4" + sets + kPlugins);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  }
  CommandRun eval(const fs::path& checkpoint, const std::string& extra) {
    return run("eval --policy fixture_policy --checkpoint " + checkpoint.string() + " --task fixture_task " + extra +
               kPlugins);
  }

  fs::path demos_;
};

TEST_F(Robustness, TrainNeverWritesOverItsInput) {
  const std::string before = read_text(demos_);
  const CommandRun r = run("train --policy fixture_policy --data " + demos_.string() + " --out " + demos_.string() +
                           " --set horizon=4 --force" + kPlugins);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--out " + demos_.string() + ": is the input " + demos_.string())) << r.output;
  EXPECT_TRUE(fs::is_regular_file(demos_));
  EXPECT_EQ(read_text(demos_), before);
}

TEST_F(Robustness, TrainReplacesACheckpointButNoOtherFileUnlessForced) {
  const fs::path notes = dir_ / "notes.txt";
  std::ofstream(notes) << "my notes\n";
  const std::string train = "train --policy fixture_policy --data " + demos_.string() + " --set horizon=4" + kPlugins;
  const CommandRun refused = run(train + " --out " + notes.string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("exists and is not a checkpoint directory; refusing to replace it (give "
                                       "--force to replace it anyway)"))
      << refused.output;
  EXPECT_THAT(refused.output, Not(HasSubstr("training fixture_policy"))) << "refused only after the work:\n"
                                                                     << refused.output;
  EXPECT_EQ(read_text(notes), "my notes\n");

  const fs::path ck = checkpoint("ck");
  EXPECT_EQ(run(train + " --out " + ck.string()).exit_code, 0);  // a checkpoint is replaced
  const CommandRun forced = run(train + " --out " + notes.string() + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_TRUE(fs::exists(notes / "host.json"));
}

TEST_F(Robustness, AnOutputThatCannotBeWrittenFailsBeforeTheWork) {
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x";
  const CommandRun train = run("train --policy fixture_policy --data " + demos_.string() + " --out " +
                               (file / "ck").string() + " --set horizon=4" + kPlugins);
  EXPECT_EQ(train.exit_code, 2) << train.output;
  EXPECT_THAT(train.output, HasSubstr("cannot create the folder " + file.string())) << train.output;
  EXPECT_THAT(train.output, Not(HasSubstr("training fixture_policy"))) << train.output;

  const fs::path ck = checkpoint("ck");
  fs::create_directories(dir_ / "folder");
  const CommandRun to_directory = eval(ck, "--out " + (dir_ / "folder").string());
  EXPECT_EQ(to_directory.exit_code, 2) << to_directory.output;
  EXPECT_THAT(to_directory.output, HasSubstr("--out " + (dir_ / "folder").string() + ": is a directory"))
      << to_directory.output;
  EXPECT_THAT(to_directory.output, Not(HasSubstr("evaluate "))) << to_directory.output;

  const CommandRun collect = run("collect --task fixture_task --episodes 1 --out " + (file / "d.hdf5").string() + kPlugins);
  EXPECT_EQ(collect.exit_code, 2) << collect.output;
  EXPECT_THAT(collect.output, HasSubstr("cannot create the folder " + file.string())) << collect.output;
  EXPECT_THAT(collect.output, Not(HasSubstr("collect fixture_task:"))) << collect.output;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp"))) << entry.path();
  }
}

TEST_F(Robustness, EvalChecksTheCheckpointBeforeThePluginLoadsIt) {
  const CommandRun missing = eval(dir_ / "nowhere", "");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("--checkpoint " + (dir_ / "nowhere").string() + ": no such directory"))
      << missing.output;
  fs::create_directories(dir_ / "empty");
  const CommandRun empty = eval(dir_ / "empty", "");
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_THAT(empty.output, HasSubstr("is not a gambench checkpoint: it has no host.json")) << empty.output;

  const fs::path ck = checkpoint("ck");
  nlohmann::json record = nlohmann::json::parse(std::ifstream(ck / "host.json"));
  EXPECT_EQ(record.at("policy"), "fixture_policy");
  record["policy"] = "gam";
  std::ofstream(ck / "host.json") << record.dump();
  const CommandRun foreign = eval(ck, "");
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_THAT(foreign.output, HasSubstr("is a checkpoint of policy 'gam', not of 'fixture_policy'")) << foreign.output;
}

TEST_F(Robustness, EvalOfASegfaultingPolicyKeepsItsEpisodesNamesTheCulpritAndResumes) {
  const fs::path ck = checkpoint("ck", " --set fault=segfault --set fault_episode=2");
  const fs::path out = dir_ / "result.json", trace = dir_ / "trace.jsonl";
  const std::string options = "--out " + out.string() + " --trace " + trace.string();
  const CommandRun crashed = eval(ck, options);
  EXPECT_EQ(crashed.exit_code, 128 + SIGSEGV) << crashed.output;
  EXPECT_THAT(crashed.output, HasSubstr("episode 2 (fixture_task grid 2, noise seed 0, shift none) crashed with "
                                       "SIGSEGV in policy.act()"))
      << crashed.output;
  EXPECT_FALSE(fs::exists(out));
  const auto journal = json_lines(out.string() + ".partial");
  ASSERT_EQ(journal.size(), 4u);  // header, episodes 0 and 1, the crash
  EXPECT_TRUE(journal[0].contains("header"));
  EXPECT_EQ(journal[1].at("episode").at("index"), 0);
  EXPECT_EQ(journal[2].at("episode").at("index"), 1);
  EXPECT_EQ(journal[3].at("crashed").at("signal"), "SIGSEGV");
  EXPECT_EQ(journal[3].at("crashed").at("call"), "policy.act()");
  EXPECT_GT(fs::file_size(trace.string() + ".partial"), 0u);  // the steps before the crash

  const CommandRun again = eval(ck, options);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_THAT(again.output, HasSubstr("holds 3 finished episode(s) of an evaluation that did not finish; give "
                                     "--resume to continue it"))
      << again.output;

  const CommandRun resumed = eval(ck, "--out " + out.string() + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  const auto episodes = nlohmann::json::parse(std::ifstream(out)).at("data").at("episodes");
  ASSERT_EQ(episodes.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(episodes[static_cast<std::size_t>(i)].at("index"), i);
  EXPECT_EQ(episodes[2].at("error"), "crashed with SIGSEGV in policy.act()");
  EXPECT_EQ(episodes[3].at("error"), "");
}

TEST_F(Robustness, EvalOfAHangingPolicyStopsAtItsTimeLimitWithTheEpisodeNamed) {
  const fs::path ck = checkpoint("ck", " --set fault=hang --set fault_episode=1");
  const fs::path out = dir_ / "result.json";
  const auto start = std::chrono::steady_clock::now();
  const CommandRun call = eval(ck, "--out " + out.string() + " --call-timeout 1");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  EXPECT_EQ(call.exit_code, 124) << call.output;
  EXPECT_THAT(call.output, HasSubstr("episode 1 (fixture_task grid 1, noise seed 0, shift none) timed out: "
                                    "policy.act() ran longer than its limit of 1 s"))
      << call.output;
  const auto journal = json_lines(out.string() + ".partial");
  ASSERT_EQ(journal.size(), 3u);  // header, episode 0, the timed-out episode 1
  EXPECT_EQ(journal[2].at("episode").at("index"), 1);
  EXPECT_THAT(journal[2].at("episode").at("error").get<std::string>(), HasSubstr("timed out")) << journal[2];

  const CommandRun episode = eval(ck, "--episode-timeout 1");
  EXPECT_EQ(episode.exit_code, 124) << episode.output;
  EXPECT_THAT(episode.output, HasSubstr("episode 1 (fixture_task grid 1, noise seed 0, shift none) timed out: the "
                                       "episode ran longer than its limit of 1 s (in policy.act())"))
      << episode.output;
}

TEST_F(Robustness, EvalFailsWhenEveryEpisodeOfATaskFailed) {
  const fs::path ck = checkpoint("ck", " --set fault=throw");
  const CommandRun r = eval(ck, "");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("every episode of task 'fixture_task' failed with a plugin error, so it measured "
                                 "nothing (first: policy.act(): fixture_policy: the requested fault)"))
      << r.output;
  const fs::path nan = checkpoint("nan", " --set fault=nan --set fault_episode=0");
  EXPECT_EQ(eval(nan, "").exit_code, 0);  // one failed episode of four is a result
}

// With temporal ensembling the policy is asked at every step and one action of each
// answer is executed; a NaN anywhere in a chunk still fails only its episode.
TEST_F(Robustness, TemporalEnsemblingAsksThePolicyAtEveryStep) {
  const fs::path trace = dir_ / "trace.jsonl";
  const CommandRun r = eval(checkpoint("ck"), "--temporal-ensemble 0.01 --trace " + trace.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = json_lines(trace);
  ASSERT_GT(lines.size(), 8u);
  for (const auto& line : lines) {
    EXPECT_EQ(line.at("chunk_index"), 0);
    EXPECT_EQ(line.at("replan"), line.at("step"));
  }
  const CommandRun nan = eval(checkpoint("nan", " --set fault=nan --set fault_episode=0"), "--temporal-ensemble 0.01");
  EXPECT_EQ(nan.exit_code, 0) << nan.output;
  EXPECT_THAT(nan.output, HasSubstr("non-finite action at chunk step")) << nan.output;
  EXPECT_THAT(eval(checkpoint("ck2"), "--temporal-ensemble -1").output, HasSubstr("--temporal-ensemble"));
}

TEST_F(Robustness, TrainRefusesNonFiniteDemonstrations) {
  using namespace gambench;
  Dataset data = host::read_demo_file(demos_);
  data.demos[1].actions[3].position[2] = std::nan("");
  host::DemoFileInfo info;
  info.task = "fixture_task";
  const fs::path bad = dir_ / "bad.hdf5";
  host::write_demo_file(bad, info, data);
  const CommandRun r = run("train --policy fixture_policy --data " + bad.string() + " --out " +
                           (dir_ / "ck").string() + " --set horizon=4" + kPlugins);
  EXPECT_EQ(r.exit_code, 2) << r.output;  // bad input, as a bad option is
  EXPECT_THAT(r.output, HasSubstr(bad.string() + ": dataset /data/demo_1/actions row 3 column 2 is NaN")) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "ck"));
}

// --- gambench run: cells as child processes -------------------------------------

std::string experiment(const std::vector<std::pair<std::string, std::string>>& variants,
                       const std::string& extra = "") {
  std::string text = R"([experiment]
name = "robust"
tasks = ["fixture_task"]
reference = ")" + variants.front().first + R"("
training_seeds = [0]
noise_seeds = [0]

[data]
demos_per_task = 2
)" + extra;
  for (const auto& [id, config] : variants) {
    text += "\n[[variant]]\nid = \"" + id + "\"\npolicy = \"fixture_policy\"\nconfig = { horizon = 4" + config + " }\n";
  }
  return text;
}

class RunRobustness : public gambench::test::ScratchDirectoryTest {
 protected:
  std::string run_arguments(const std::string& text, const std::string& extra = "") {
    std::ofstream(dir_ / "experiment.toml") << text;
    return "run " + (dir_ / "experiment.toml").string() + " --cache " + (dir_ / "cache").string() + " --results " +
           (dir_ / "results").string() + " " + extra + kPlugins;
  }
  // Processes whose command line names this test's cache (and `part`): the run and
  // its children.
  std::vector<pid_t> children_alive(const std::string& part = "") const {
    std::vector<pid_t> pids;
    const std::string cache = (dir_ / "cache").string();
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::string cmdline = read_text(entry.path() / "cmdline");
      std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
      if (cmdline.find(cache) != std::string::npos && cmdline.find(part) != std::string::npos) pids.push_back(std::stoi(name));
    }
    return pids;
  }
};

// A row with its own count trains on the first demos of the one set both rows share.
TEST_F(RunRobustness, ARowWithItsOwnDemoCountTrainsOnTheFirstDemosOfTheSharedSet) {
  std::string text = experiment({{"all", ""}, {"first", ""}});
  text.replace(text.rfind("config = "), 0, "data = { demos_per_task = 1 }\n");
  const CommandRun r = run(run_arguments(text, "--jobs 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("collecting 1 demo set(s) of 2 demos and 5 held out")) << r.output;
  std::vector<nlohmann::json> records;
  for (const auto& entry : fs::directory_iterator(dir_ / "cache" / "checkpoints")) {
    if (!entry.is_directory()) continue;  // the checkpoints' lock files
    records.push_back(nlohmann::json::parse(read_text(entry.path() / "host.json")).at("data"));
  }
  ASSERT_EQ(records.size(), 2u);
  std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) { return a.at("demos") < b.at("demos"); });
  EXPECT_EQ(records[0].at("demos"), 6);  // 1 + the 5 held out
  EXPECT_THAT(records[0].at("key").get<std::string>(), HasSubstr("/first-1+5"));
  EXPECT_EQ(records[1].at("demos"), 7);
}

TEST_F(RunRobustness, ACellThatSegfaultsFailsAloneAndIsNamedWithItsSignal) {
  const CommandRun r = run(run_arguments(experiment({{"good", ""}, {"bad", ", fault = \"segfault\""}}), "--jobs 1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cell bad/seed0 failed: died of SIGSEGV (Segmentation fault)")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1/2 cells")) << r.output;
}

TEST_F(RunRobustness, ACellOverItsTimeLimitIsKilledAndTheOthersFinish) {
  // The good cell takes about a second, several under the sanitizers on a loaded machine.
  const CommandRun r = run(run_arguments(
      experiment({{"good", ""}, {"stuck", ", fault = \"hang\", fault_in = \"train\""}}), "--jobs 2 --cell-timeout 20"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cell stuck/seed0 failed: exceeded its time limit of 20 s and was killed")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1/2 cells")) << r.output;
}

TEST_F(RunRobustness, KillingRunKillsItsChildren) {
  const std::string command = std::string(GAMBENCH_EXECUTABLE) + " " +
                              run_arguments(experiment({{"stuck", ", fault = \"hang\", fault_in = \"train\""}})) +
                              " > " + (dir_ / "run.log").string() + " 2>&1";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until the run's cell child is up (its training hangs), then kill the run as
  // the OOM killer would.
  for (int i = 0; i < 300 && children_alive(" cell ").empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_FALSE(children_alive(" cell ").empty()) << read_text(dir_ / "run.log");
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  for (int i = 0; i < 50 && !children_alive().empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto survivors = children_alive();
  EXPECT_TRUE(survivors.empty()) << survivors.size() << " process(es) of the killed run still alive";
  for (pid_t survivor : survivors) ::kill(survivor, SIGKILL);
}

// A cell file cut short in the cache (a full disk, a killed copy) is not a finished
// cell: the next run names it, moves it aside, computes the cell again and writes the
// same episodes.
TEST_F(RunRobustness, ATruncatedCachedCellIsNamedMovedAsideAndComputedAgain) {
  const std::string arguments = run_arguments(experiment({{"a", ""}, {"b", ", train.steps = 3"}}), "--jobs 1");
  const CommandRun first = run(arguments);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string episodes = gambench::host::read_gzip_file(dir_ / "results" / "robust" / "episodes.jsonl.gz");
  fs::path truncated;
  for (const auto& entry : fs::directory_iterator(dir_ / "cache" / "cells")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("b-s0-", 0) == 0 && entry.path().extension() == ".json") truncated = entry.path();
  }
  ASSERT_FALSE(truncated.empty());
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  fs::remove_all(dir_ / "results");  // else the recorded copy there would be restored

  const CommandRun second = run(arguments);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr("cell b/seed0: cached result " + truncated.string() +
                                          " is unusable (not valid JSON); moved aside to " + truncated.string() +
                                          ".corrupt; the cell is computed again"))
      << second.output;
  EXPECT_THAT(second.output, HasSubstr("1/2 cells already finished (cache)")) << second.output;
  EXPECT_TRUE(fs::exists(truncated.string() + ".corrupt"));
  EXPECT_EQ(gambench::host::read_gzip_file(dir_ / "results" / "robust" / "episodes.jsonl.gz"), episodes);
}

TEST_F(RunRobustness, TwoRunsOverOneCacheComputeNothingTwice) {
  // Two variants with the same config share one checkpoint, and slow training makes
  // the runs overlap.
  const std::string arguments =
      run_arguments(experiment({{"a", ", train_seconds = 2.0"}, {"b", ", train_seconds = 2.0"}}), "--jobs 2");
  CommandRun first, second;
  std::thread other([&] { second = run(arguments); });
  first = run(arguments);
  other.join();
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_EQ(second.exit_code, 0) << second.output;
  std::size_t trainings = 0, collections = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "cache" / "logs")) {
    const std::string log = read_text(entry.path());
    for (auto at = log.find("training fixture_policy on"); at != std::string::npos;
         at = log.find("training fixture_policy on", at + 1)) {
      ++trainings;
    }
    if (entry.path().filename().string().rfind("fixture_task-", 0) == 0) {
      for (auto at = log.find("== collect"); at != std::string::npos; at = log.find("== collect", at + 1)) {
        ++collections;
      }
    }
  }
  EXPECT_EQ(trainings, 1u) << first.output << second.output;
  EXPECT_EQ(collections, 1u) << first.output << second.output;
  EXPECT_EQ(read_text(dir_ / "results" / "robust" / "table.csv").empty(), false);
}

}  // namespace
