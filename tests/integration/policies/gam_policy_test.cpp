// The GAM variant plugins as the host drives them: they load and differ only where
// they should, train on demos, keep their actions through save/load and seeds, expose
// h_intent, refuse foreign checkpoints, and observe rgb frames.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../../support/silent_progress.hpp"
#include "policy_test_support.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

namespace fs = std::filesystem;

const std::vector<std::string> kTiny = {"train.steps=8",          "train.warmup=2",         "tokenizer.steps=8",
                                        "tokenizer.codebook_size=16", "tokenizer.latent_dim=16", "tokenizer.hidden=32",
                                        "model.width=32",         "train.batch_size=16",    "execute_steps=4"};

const std::vector<std::string> kTinyRegression = {"train.steps=8", "train.warmup=2", "model.width=32",
                                                  "train.batch_size=16", "execute_steps=4"};

class GamPolicies : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_.scan({GAMBENCH_BUILD_PLUGIN_DIR});
    data_ = test::expert_demos(registry_, "stack_block", {"image_size=32"}, 2);
  }
  static Config config(const std::string& policy, const std::vector<std::string>& overrides) {
    return test::policy_config(registry_, policy, overrides);
  }
  static std::shared_ptr<Policy> trained(const std::string& policy, std::vector<std::string> extra = {},
                                         TrainSummary* summary = nullptr) {
    auto p = std::move(registry_.create_policy(policy)).value();
    // The regression baseline has no tokenizer keys.
    std::vector<std::string> overrides = policy == "regression" ? kTinyRegression : kTiny;
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    test::SilentProgress progress;
    const TrainSummary s = p->train(data_, config(policy, overrides), progress);
    if (summary != nullptr) *summary = s;
    return p;
  }
  static double metric(const TrainSummary& s, const std::string& name) {
    for (const auto& m : s.metrics) {
      if (m.name == name) return m.value;
    }
    ADD_FAILURE() << "no metric " << name;
    return -1;
  }
  // A fresh `name` plugin loaded from what `policy` saved in a temporary folder.
  static std::shared_ptr<Policy> saved_and_loaded(const Policy& policy, const std::string& name,
                                                  const std::string& folder) {
    const fs::path dir = fs::temp_directory_path() / folder;
    fs::remove_all(dir);
    policy.save(dir.string());
    auto loaded = std::move(registry_.create_policy(name)).value();
    loaded->load(dir.string());
    fs::remove_all(dir);
    return loaded;
  }
  static ActionChunk act(Policy& policy, std::uint64_t episode_seed) {
    policy.reset({"stack_block", data_.demos[0].instruction, episode_seed, data_.demos[0].control_hz, 60});
    return policy.act(data_.demos[0].observations[2]);
  }
  // Training `policy` with `settings` throws a ConfigError naming `key`, with `message`.
  static void expect_refused(const std::string& policy, const std::vector<std::string>& settings,
                             const std::string& key, const std::string& message) {
    auto p = std::move(registry_.create_policy(policy)).value();
    test::SilentProgress progress;
    GAMBENCH_EXPECT_CONFIG_ERROR(p->train(data_, config(policy, settings), progress), key, message) << policy;
  }
  // data_ and one more demo, marked held out.
  static Dataset with_a_held_out_demo() {
    auto task = make_task(registry_, "stack_block", {"image_size=32"});
    Dataset with_held_out = data_;
    Demo extra;
    run_expert_episode(*task, task->random_episode(2), 2, &extra);
    extra.held_out = true;
    with_held_out.demos.push_back(extra);
    return with_held_out;
  }
  static PluginRegistry registry_;
  static Dataset data_;
};
PluginRegistry GamPolicies::registry_;
Dataset GamPolicies::data_;

TEST_F(GamPolicies, FiveVariantsLoadWithTheSameKeysAndOnlyGamVariantsHaveTokenizerKeys) {
  // The GAM variants share every key but the SAF decoding switch, which only variants
  // with SAF have.
  const auto names_without_saf_keys = [](const ConfigSchema& schema) {
    std::vector<std::string> names;
    for (const auto& key : schema.keys()) {
      if (key.name.rfind("saf.", 0) != 0) names.push_back(key.name);
    }
    return names;
  };
  const ConfigSchema& gam = registry_.find(PluginKind::policy, "gam")->schema;
  for (const char* name : {"gam", "gam_no_saf", "gam_no_alp", "gam_plain"}) {
    const PluginRecord* record = registry_.find(PluginKind::policy, name);
    ASSERT_NE(record, nullptr) << name;
    EXPECT_EQ(names_without_saf_keys(record->schema), names_without_saf_keys(gam)) << name;
    const bool saf = std::string(name) == "gam" || std::string(name) == "gam_no_alp";
    EXPECT_EQ(record->schema.find("saf.axes") != nullptr, saf) << name;
    EXPECT_NE(record->schema.find("frame.anchor"), nullptr) << name;  // a factor every policy takes
  }
  const PluginRecord* regression = registry_.find(PluginKind::policy, "regression");
  ASSERT_NE(regression, nullptr);
  EXPECT_EQ(regression->schema.find("tokenizer.codebook_size"), nullptr);
  EXPECT_NE(regression->schema.find("model.trunk_layers"), nullptr);  // the shared trunk
  EXPECT_NE(regression->schema.find("frame.observations"), nullptr);
  EXPECT_EQ(regression->schema.find("frame.anchor")->choices, (std::vector<std::string>{"pose", "none"}));
}

TEST_F(GamPolicies, OnlyVariantsWithSafPredictZPose) {
  TrainSummary with_saf, without_saf;
  trained("gam", {}, &with_saf);
  trained("gam_no_saf", {}, &without_saf);
  EXPECT_EQ(metric(with_saf, "z_pose_dims"), 10.0);
  EXPECT_EQ(metric(without_saf, "z_pose_dims"), 0.0);
  EXPECT_EQ(metric(with_saf, "compression_ratio"), 30.0 * 7.0 / 3.0);  // the default horizon, 7 dims, 3 levels
  EXPECT_GT(metric(with_saf, "perplexity_level1"), 1.0);
}

TEST_F(GamPolicies, EverySafDecodingGivesFiniteChunksOfTheSameLength) {
  // Anchored, the executor's chunk has one waypoint more (the observed pose), which is
  // not an action; decoded with the regressed frame, it has the horizon's.
  const ActionChunk reference = act(*trained("gam"), 3);
  for (const std::vector<std::string>& sets :
       std::vector<std::vector<std::string>>{{"frame.anchor=none", "frame.observations=world"},
                                             {"frame.anchor=position", "frame.observations=world"},
                                             {"saf.axes=motion"},
                                             {"saf.axes=motion", "frame.anchor=position", "frame.observations=world"},
                                             {"saf.zpose=flow", "frame.anchor=none", "frame.observations=world"},
                                             {"saf.zpose=flow"},
                                             {"saf.axes=upright"},
                                             {"saf.axes=upright", "frame.anchor=none", "frame.observations=world"},
                                             {"saf.axes=principal"},
                                             {"saf.axes=principal", "frame.anchor=none", "frame.observations=world"}}) {
    const ActionChunk chunk = act(*trained("gam", sets), 3);
    ASSERT_EQ(chunk.size(), reference.size()) << sets.back();
    for (const Action& action : chunk) {
      for (double v : action.position) EXPECT_TRUE(std::isfinite(v)) << sets.back();
    }
  }
}

TEST_F(GamPolicies, SameSeedsGiveIdenticalActionsAndSaveLoadKeepsThem) {
  auto a = trained("gam");
  auto b = trained("gam");
  const ActionChunk chunk = act(*a, 7);
  ASSERT_EQ(chunk.size(), 4u);
  test::expect_same_chunk(chunk, act(*b, 7));
  test::expect_same_chunk(chunk, act(*a, 7));  // reset() restarts the episode's noise

  test::expect_same_chunk(chunk, act(*saved_and_loaded(*a, "gam", "gambench_gam_ckpt"), 7));
}

TEST_F(GamPolicies, FlowDrawnZposeSurvivesSaveLoad) {
  // The executor has one row more (z_pose) and the loaded model must rebuild it so.
  auto a = trained("gam", {"saf.zpose=flow", "frame.anchor=none", "frame.observations=world"});
  const ActionChunk chunk = act(*a, 5);
  test::expect_same_chunk(chunk, act(*saved_and_loaded(*a, "gam", "gambench_gam_zflow_ckpt"), 5));
}

TEST_F(GamPolicies, EpisodeSeedDrivesTheFlowNoise) {
  auto policy = trained("gam_plain");
  const ActionChunk one = act(*policy, 1), two = act(*policy, 2);
  bool differ = false;
  for (std::size_t i = 0; i < one.size(); ++i) differ = differ || one[i].position != two[i].position;
  EXPECT_TRUE(differ);
}

TEST_F(GamPolicies, ZeroNoiseScaleMakesActionsIndependentOfTheEpisodeSeed) {
  // The flow's start is then the origin for every episode: only the observation decides.
  auto policy = trained("gam_plain", {"inference.noise_scale=0"});
  test::expect_same_chunk(act(*policy, 1), act(*policy, 2));
}

TEST_F(GamPolicies, EmbeddingIsHIntentOfTheLastAct) {
  auto policy = trained("gam_no_alp");
  policy->reset({"stack_block", "", 0, data_.demos[0].control_hz, 60});
  EXPECT_TRUE(policy->embedding().empty());
  policy->act(data_.demos[0].observations[0]);
  const auto first = policy->embedding();
  EXPECT_EQ(first.size(), 32u);  // model.width
  policy->act(data_.demos[0].observations[10]);
  EXPECT_NE(first, policy->embedding());
}

TEST_F(GamPolicies, CheckpointOfAnotherVariantIsRefusedNamingBoth) {
  const fs::path dir = fs::temp_directory_path() / "gambench_gam_foreign";
  fs::remove_all(dir);
  trained("gam_no_saf")->save(dir.string());
  auto policy = std::move(registry_.create_policy("gam")).value();
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      policy->load(dir.string()), std::exception,
      ::testing::StrEq(dir.string() + ": checkpoint of policy 'gam_no_saf', cannot be loaded by 'gam'"));
  fs::remove_all(dir);
}

TEST_F(GamPolicies, CheckpointMissingAConfigKeyIsRefusedNamingIt) {
  const fs::path dir = fs::temp_directory_path() / "gambench_gam_oldconfig";
  fs::remove_all(dir);
  trained("gam")->save(dir.string());
  nlohmann::json manifest;
  std::ifstream(dir / "manifest.json") >> manifest;
  manifest["config"].erase("tokenizer.levels");
  std::ofstream(dir / "manifest.json") << manifest.dump();
  auto policy = std::move(registry_.create_policy("gam")).value();
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      policy->load(dir.string()), std::exception,
      ::testing::StrEq(dir.string() + ": checkpoint config key 'tokenizer.levels' is missing; it was "
                                      "written by another policy or build"));
  fs::remove_all(dir);
}

TEST_F(GamPolicies, EpisodeAtAnotherControlRateIsRefusedNamingBothRates) {
  // The rate travels with the checkpoint: a loaded policy refuses as the trained one does.
  const double rate = data_.demos[0].control_hz;
  auto policy = saved_and_loaded(*trained("gam"), "gam", "gambench_gam_rate_ckpt");
  EXPECT_NO_THROW(policy->reset({"stack_block", "", 0, rate, 60}));
  std::ostringstream expected;
  expected << "gam was trained on demonstrations at " << rate << " Hz, task 'stack_block' runs at " << 2 * rate
           << " Hz (set the task's control_hz, or retrain)";
  GAMBENCH_EXPECT_THROWS_MESSAGE(policy->reset({"stack_block", "", 0, 2 * rate, 60}), std::invalid_argument,
                                 ::testing::StrEq(expected.str()));
}

TEST_F(GamPolicies, DemonstrationsAtDifferentControlRatesAreRefused) {
  Dataset mixed = data_;
  mixed.demos[1].control_hz = 3 * mixed.demos[0].control_hz;
  auto policy = std::move(registry_.create_policy("gam_plain")).value();
  test::SilentProgress progress;
  std::ostringstream expected;
  expected << "demonstrations at different control rates: demo 0 (stack_block) at " << mixed.demos[0].control_hz
           << " Hz, demo 1 (stack_block) at " << mixed.demos[1].control_hz << " Hz";
  GAMBENCH_EXPECT_THROWS_MESSAGE(policy->train(mixed, config("gam_plain", kTiny), progress), std::invalid_argument,
                                 ::testing::StrEq(expected.str()));
}

// A rotation vector turned by `yaw` about the vertical: Rz(yaw) R, through quaternions.
Vec3 turned_rotation(const Vec3& rotvec, double yaw) {
  const double angle = std::sqrt(rotvec[0] * rotvec[0] + rotvec[1] * rotvec[1] + rotvec[2] * rotvec[2]);
  const double s = angle > 1e-12 ? std::sin(angle / 2) / angle : 0.5;
  const double w = std::cos(angle / 2), x = s * rotvec[0], y = s * rotvec[1], z = s * rotvec[2];
  const double cw = std::cos(yaw / 2), cz = std::sin(yaw / 2);  // (cw, 0, 0, cz) times (w, x, y, z)
  double qw = cw * w - cz * z, qx = cw * x - cz * y, qy = cw * y + cz * x, qz = cw * z + cz * w;
  if (qw < 0) qw = -qw, qx = -qx, qy = -qy, qz = -qz;
  const double half = std::atan2(std::sqrt(qx * qx + qy * qy + qz * qz), qw);
  const double norm = std::sqrt(qx * qx + qy * qy + qz * qz);
  const double scale = norm > 1e-12 ? 2 * half / norm : 2.0;
  return {scale * qx, scale * qy, scale * qz};
}

// The largest change of any action when the whole scene is turned by `yaw` about the
// vertical through the end effector and then shifted by (dx, dy) in the table plane,
// once that motion itself is taken off the first chunk's actions.
double largest_change_beyond_the_scene_motion(Policy& policy, const Observation& observation, double dx, double dy,
                                              double yaw, double rate) {
  const Vec3 pivot = observation.proprio.end_effector.position;
  const auto moved = [&](const Vec3& p) {
    const double x = p[0] - pivot[0], y = p[1] - pivot[1];
    return Vec3{pivot[0] + std::cos(yaw) * x - std::sin(yaw) * y + dx,
                pivot[1] + std::sin(yaw) * x + std::cos(yaw) * y + dy, p[2]};
  };
  Observation turned = observation;
  turned.proprio.end_effector.position = moved(pivot);
  turned.proprio.end_effector.rotation = turned_rotation(observation.proprio.end_effector.rotation, yaw);
  for (auto& object : turned.objects) {
    object.pose.position = moved(object.pose.position);
    object.pose.rotation = turned_rotation(object.pose.rotation, yaw);
  }
  policy.reset({"stack_block", "", 3, rate, 60});
  const ActionChunk before = policy.act(observation);
  policy.reset({"stack_block", "", 3, rate, 60});
  const ActionChunk after = policy.act(turned);
  double largest = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const Vec3 expected = moved(before[i].position), rotation = turned_rotation(before[i].rotation, yaw);
    for (int k = 0; k < 3; ++k) largest = std::max(largest, std::abs(after[i].position[k] - expected[k]));
    // Rotation vectors of a top-down gripper sit near angle pi, where +v and -v are one
    // rotation: compare the smaller of the two differences.
    double same = 0, flipped = 0;
    for (int k = 0; k < 3; ++k) {
      same = std::max(same, std::abs(after[i].rotation[k] - rotation[k]));
      flipped = std::max(flipped, std::abs(after[i].rotation[k] + rotation[k]));
    }
    largest = std::max({largest, std::min(same, flipped), std::abs(after[i].gripper - before[i].gripper)});
  }
  return largest;
}

TEST_F(GamPolicies, GripperFrameObservationsMakeEveryPolicyMoveAndTurnWithTheScene) {
  const Observation& observation = data_.demos[0].observations[2];
  const double rate = data_.demos[0].control_hz;
  // Without SAF the pose anchor turns the chunk with the gripper's heading, so the same
  // factor applies to every row of an ablation.
  for (const char* name : {"gam", "gam_no_saf", "gam_no_alp", "gam_plain", "regression"}) {
    auto policy = trained(name);
    EXPECT_LT(largest_change_beyond_the_scene_motion(*policy, observation, 0.05, -0.03, 0.0, rate), 1e-5) << name;
    EXPECT_LT(largest_change_beyond_the_scene_motion(*policy, observation, 0.05, -0.03, 0.7, rate), 1e-4) << name;
  }
  // The world-frame policies see the positions themselves, so their chunks change shape.
  for (const char* name : {"gam", "gam_plain"}) {
    auto world = trained(name, {"frame.observations=world", "frame.anchor=none"});
    EXPECT_GT(largest_change_beyond_the_scene_motion(*world, observation, 0.05, -0.03, 0.0, rate), 1e-6) << name;
  }
}

TEST_F(GamPolicies, GripperFrameObservationsNeedThePoseAnchor) {
  auto policy = std::move(registry_.create_policy("gam")).value();
  test::SilentProgress progress;
  std::vector<std::string> overrides = kTiny;
  overrides.insert(overrides.end(), {"frame.observations=gripper", "frame.anchor=position"});
  GAMBENCH_EXPECT_CONFIG_ERROR(policy->train(data_, config("gam", overrides), progress), "frame.observations",
                               "frame.observations=gripper needs frame.anchor=pose (it is 'position'); set "
                               "frame.observations=world to use another anchor");
}

TEST_F(GamPolicies, RgbPoliciesTrainOnFramesAndAskForThem) {
  for (const char* name : {"gam", "regression"}) {
    std::vector<std::string> overrides{"observation=rgb"};
    if (std::string(name) == "regression") {
      auto p = std::move(registry_.create_policy(name)).value();
      test::SilentProgress progress;
      p->train(data_, config(name, {"observation=rgb", "train.steps=4", "model.width=32", "execute_steps=4"}), progress);
      EXPECT_EQ(p->observed_image_size(), 32);
      EXPECT_EQ(p->act(data_.demos[0].observations[1]).size(), 4u);
      continue;
    }
    auto policy = trained(name, overrides);
    EXPECT_EQ(policy->observed_image_size(), 32) << name;
    Observation without_frame = data_.demos[0].observations[1];
    without_frame.rgb = {};
    policy->reset({"stack_block", "", 0, data_.demos[0].control_hz, 60});
    EXPECT_THROW(policy->act(without_frame), std::invalid_argument);
    EXPECT_EQ(policy->act(data_.demos[0].observations[1]).size(), 4u);
  }
}

TEST_F(GamPolicies, FramesOfAnotherSizeThanTheTrainingFramesAreRefusedNamingBothSizes) {
  for (const std::string name : {"gam", "regression"}) {
    const auto policy = trained(name, {"observation=rgb"});
    Observation smaller = data_.demos[0].observations[1];
    smaller.rgb = {16, 16, std::vector<std::uint8_t>(16 * 16 * 3, 0)};
    policy->reset({"stack_block", "", 0, data_.demos[0].control_hz, 60});
    GAMBENCH_EXPECT_THROWS_MESSAGE(
        policy->act(smaller), std::invalid_argument,
        ::testing::StrEq(name + " was trained on 32x32 scene camera frames, the observation has 16x16"));
  }
}

TEST_F(GamPolicies, ImageShiftChangesWhatRgbPoliciesLearnAndIsRefusedWithoutFrames) {
  const auto plain = trained("gam", {"observation=rgb"});
  const auto shifted = trained("gam", {"observation=rgb", "train.image_shift=3"});
  EXPECT_NE(act(*plain, 0)[0].position, act(*shifted, 0)[0].position);
  for (const char* name : {"gam", "regression"}) {
    expect_refused(name, {"train.steps=2", "train.image_shift=2"}, "train.image_shift",
                   "train.image_shift (2) concerns frames, and observation=state has none; set observation=rgb or "
                   "leave train.image_shift at its default");
  }
}

TEST_F(GamPolicies, KeypointGroupNormAndNarrowEncodersTrainSaveAndLoadForEveryRgbPolicy) {
  for (const std::string name : {"gam", "regression"}) {
    const auto grid = trained(name, {"observation=rgb"});
    for (const std::string encoder :
         {"encoder.image_pooling=keypoints", "encoder.image_norm=group", "encoder.image_channels=16"}) {
      const auto policy = trained(name, {"observation=rgb", encoder, "encoder.keypoints=8"});
      EXPECT_NE(act(*grid, 0)[0].position, act(*policy, 0)[0].position) << name << " " << encoder;
      test::expect_same_chunk(act(*policy, 0), act(*saved_and_loaded(*policy, name, "encoder-" + name), 0));
    }
    expect_refused(name, {"train.steps=2", "encoder.image_pooling=keypoints"}, "encoder.image_pooling",
                   "encoder.image_pooling (keypoints) concerns frames, and observation=state has none; set "
                   "observation=rgb or leave encoder.image_pooling at its default");
  }
}

TEST_F(GamPolicies, CnnWidthIsRefusedWithoutFramesAndWhenGroupNormCannotSplitIt) {
  for (const std::string name : {"gam", "regression"}) {
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{"encoder.image_channels=16"},
         "encoder.image_channels (16) concerns frames, and observation=state has none; set observation=rgb or leave "
         "encoder.image_channels at its default"},
        {{"observation=rgb", "encoder.image_norm=group", "encoder.image_channels=12"},
         "encoder.image_channels (12) must be a multiple of 8 with encoder.image_norm=group (8 groups)"}};
    for (const auto& [overrides, message] : cases) {
      std::vector<std::string> settings{"train.steps=2"};
      settings.insert(settings.end(), overrides.begin(), overrides.end());
      expect_refused(name, settings, "encoder.image_channels", message);
    }
  }
}

TEST_F(GamPolicies, WristCameraPoliciesTrainOnBothFramesAndAskForTheWristOne) {
  Dataset with_wrist;
  auto task = make_task(registry_, "stack_block", {"image_size=32", "wrist_camera=true"});
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    Demo demo;
    run_expert_episode(*task, task->random_episode(seed), seed, &demo);
    with_wrist.demos.push_back(demo);
  }
  with_wrist.key = "wrist";
  for (const std::string name : {"gam", "regression"}) {
    std::vector<std::string> overrides = name == "regression" ? kTinyRegression : kTiny;
    overrides.insert(overrides.end(), {"observation=rgb", "encoder.wrist_camera=true"});
    auto policy = std::move(registry_.create_policy(name)).value();
    test::SilentProgress progress;
    policy->train(with_wrist, config(name, overrides), progress);
    EXPECT_TRUE(policy->observes_wrist_camera()) << name;
    policy->reset({"stack_block", "", 0, with_wrist.demos[0].control_hz, 60});
    const Observation& seen = with_wrist.demos[0].observations[1];
    EXPECT_EQ(policy->act(seen).size(), 4u) << name;
    Observation without_wrist = seen;
    without_wrist.wrist_rgb = {};
    EXPECT_THROW(policy->act(without_wrist), std::invalid_argument) << name;
    // Demos without the wrist camera's frames are refused naming the key.
    auto other = std::move(registry_.create_policy(name)).value();
    GAMBENCH_EXPECT_CONFIG_ERROR(other->train(data_, config(name, overrides), progress), "encoder.wrist_camera",
                                 ::testing::_)
        << name;
    EXPECT_FALSE(trained(name, {"observation=rgb"})->observes_wrist_camera()) << name;
  }
}

TEST_F(GamPolicies, TwoFrameHistoryReadsThePreviousCallsFramesAndIsRefusedWithoutFrames) {
  const Observation& earlier = data_.demos[0].observations[4];
  const Observation& now = data_.demos[0].observations[8];
  // Zero flow noise: an act() then depends on what it sees, not on the draws before it.
  auto after = [&](Policy& policy, const Observation* first) {
    policy.reset({"stack_block", "", 0, data_.demos[0].control_hz, 60});
    if (first != nullptr) policy.act(*first);
    return policy.act(now);
  };
  for (const std::string name : {"gam", "regression"}) {
    std::vector<std::string> overrides{"observation=rgb", "encoder.image_pooling=keypoints", "encoder.keypoints=8"};
    if (name == "gam") overrides.push_back("inference.noise_scale=0");
    const auto one_frame = trained(name, overrides);
    test::expect_same_chunk(after(*one_frame, &earlier), after(*one_frame, nullptr));
    overrides.push_back("encoder.frame_history=2");
    const auto two_frames = trained(name, overrides);
    const ActionChunk seen_after_earlier = after(*two_frames, &earlier);
    // At an episode's first call the current frame stands in for the previous one.
    EXPECT_NE(seen_after_earlier[0].position, after(*two_frames, nullptr)[0].position) << name;
    test::expect_same_chunk(seen_after_earlier, after(*two_frames, &earlier));
    const auto loaded = saved_and_loaded(*two_frames, name, "history-" + name);
    test::expect_same_chunk(seen_after_earlier, after(*loaded, &earlier));
    expect_refused(name, {"train.steps=2", "encoder.frame_history=2"}, "encoder.frame_history",
                   "encoder.frame_history (2) concerns frames, and observation=state has none; set observation=rgb or "
                   "leave encoder.frame_history at its default");
  }
}

TEST_F(GamPolicies, HeldOutDemosAreMeasuredOpenLoopAndLeaveTrainingAsItWas) {
  const Dataset with_held_out = with_a_held_out_demo();
  for (const std::string name : {"gam", "regression"}) {
    const std::vector<std::string> overrides = name == "regression" ? kTinyRegression : kTiny;
    test::SilentProgress progress;
    auto plain = std::move(registry_.create_policy(name)).value();
    const TrainSummary without = plain->train(data_, config(name, overrides), progress);
    for (const auto& m : without.metrics) EXPECT_EQ(m.name.rfind("heldout_", 0), std::string::npos) << name << " " << m.name;
    auto measured = std::move(registry_.create_policy(name)).value();
    const TrainSummary with = measured->train(with_held_out, config(name, overrides), progress);
    EXPECT_EQ(metric(with, "heldout_demos"), 1.0) << name;
    EXPECT_GT(metric(with, "heldout_position_error"), 0.0) << name;
    EXPECT_TRUE(std::isfinite(metric(with, "heldout_rotation_error"))) << name;
    EXPECT_GE(metric(with, "heldout_gripper_agreement"), 0.0) << name;
    EXPECT_LE(metric(with, "heldout_gripper_agreement"), 1.0) << name;
    EXPECT_EQ(metric(with, "samples"), metric(without, "samples")) << name;
    if (name == "gam") {
      EXPECT_GE(metric(with, "heldout_token_accuracy"), 0.0);
      EXPECT_LE(metric(with, "heldout_token_accuracy"), 1.0);
    }
    // The held-out demo reaches neither the samples nor the weights.
    test::expect_same_chunk(act(*plain, 5), act(*measured, 5));
  }
}

TEST_F(GamPolicies, TheObjectProbeTrainsFromFramesReportsItsHeldOutErrorAndItsCheckpointActsAsTrained) {
  const Dataset with_held_out = with_a_held_out_demo();
  for (const std::string name : {"gam", "regression"}) {
    std::vector<std::string> overrides = name == "regression" ? kTinyRegression : kTiny;
    overrides.insert(overrides.end(), {"observation=rgb", "encoder.image_pooling=keypoints", "encoder.keypoints=8"});
    if (name == "gam") overrides.push_back("inference.noise_scale=0");
    test::SilentProgress progress;
    auto plain = std::move(registry_.create_policy(name)).value();
    const TrainSummary without = plain->train(with_held_out, config(name, overrides), progress);
    for (const auto& m : without.metrics) EXPECT_THAT(m.name, Not(HasSubstr("object"))) << name << " " << m.name;
    overrides.push_back("loss.object_probe=1");
    auto probed = std::move(registry_.create_policy(name)).value();
    const TrainSummary with = probed->train(with_held_out, config(name, overrides), progress);
    EXPECT_GT(metric(with, "object_probe_mse"), 0.0) << name;
    const double error = metric(with, "heldout_object_position_error");
    EXPECT_GT(error, 0.0) << name;
    EXPECT_LT(error, 1.0) << name << ": metres on a table";
    // The probe shapes the encoder's weights, and is left out of the checkpoint.
    EXPECT_NE(act(*plain, 0)[0].position, act(*probed, 0)[0].position) << name;
    test::expect_same_chunk(act(*probed, 0), act(*saved_and_loaded(*probed, name, "probe-" + name), 0));
    expect_refused(name, {"train.steps=2", "loss.object_probe=1"}, "loss.object_probe",
                   "loss.object_probe (1) concerns frames, and observation=state has none; set observation=rgb or "
                   "leave loss.object_probe at its default");
  }
}

TEST_F(GamPolicies, ADatasetWhoseDemosAreAllHeldOutIsRefused) {
  Dataset all_held_out = data_;
  for (auto& demo : all_held_out.demos) demo.held_out = true;
  test::SilentProgress progress;
  auto policy = std::move(registry_.create_policy("regression")).value();
  GAMBENCH_EXPECT_THROWS_MESSAGE(policy->train(all_held_out, config("regression", kTinyRegression), progress),
                                 std::invalid_argument, HasSubstr("all 2 demos are marked held out"));
}

TEST_F(GamPolicies, PolicyEpisodeRunsToTheEndWithFiniteActions) {
  test::expect_episode_runs_to_the_end(registry_, *trained("gam"));
}

}  // namespace
}  // namespace gambench::host
