// The task file reader: a valid file's grid and random episodes, and broken files, each
// refused with the place it went wrong (file:line:column) and what is wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "broken_file.hpp"
#include "state_config.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace gambench::tabletop {
namespace {

using ::testing::HasSubstr;

// One block to put in a basket; each test breaks one line of it.
const std::string kValid = R"toml([task]
name = "block_in_basket"
instruction = "put the red block in the basket"

[[object]]
name = "block"
shape = "box"
size = [0.03, 0.03, 0.03]
colour = [0.8, 0.1, 0.1]
mass = 0.05
yaw_noise = 0.05

[[object]]
name = "basket"
asset = "objects/yellow_basket.urdf"
movable = false

[layout.grid.corner_pairs]
objects = ["block", "basket"]
centre = [0.30, 0.0]
half_edges = [0.09]
yaws = [0.0, 0.5]

[goal]
all = ["in(block, basket)"]

[expert]
strategies = [{ name = "left", side = 1, lift = 0.1 }, { name = "right", side = -1, lift = 0.1 }]
[[expert.step]]
pick = "block"
[[expert.step]]
place = "block"
in = "basket"
)toml";

// kValid with one line swapped.
std::string replaced(const std::string& from, const std::string& to) { return test::replaced(kValid, from, to); }

using test::expect_problem;
using test::problems_of;

TEST(TaskFile, AValidFileGivesItsGridAndRandomEpisodes) {
  const TaskDefinition d = parse_task_text(kValid, "valid.toml");
  EXPECT_EQ(d.name, "block_in_basket");
  ASSERT_EQ(d.layout.grid.size(), 24u);
  EXPECT_EQ(d.layout.grid[0].parameters[0].name, "block_x");
  EXPECT_DOUBLE_EQ(d.object("block").rest_z, 0.015);  // a primitive stands on its bottom face
  ASSERT_EQ(d.layout.random.size(), 2u);
  TabletopTask task(d);
  const EpisodeSpec a = task.random_episode(3), b = task.random_episode(3), c = task.random_episode(4);
  EXPECT_EQ(a.parameters[0].value, b.parameters[0].value);
  EXPECT_NE(a.parameters[0].value, c.parameters[0].value);
  const double dx = a.parameters[0].value - a.parameters[3].value, dy = a.parameters[1].value - a.parameters[4].value;
  EXPECT_GE(std::hypot(dx, dy), d.layout.min_separation);
}

// A bowl that starts on a box fixture (LIBERO's "the bowl on the cookie box").
const std::string kBowlOnBox = R"toml([task]
name = "bowl_on_box"
instruction = "pick up the black bowl on the cookie box and place it on the plate"

[[object]]
name = "bowl"
asset = "objects/black_bowl.urdf"
stands_on = "cookie_box"

[[object]]
name = "cookie_box"
shape = "box"
size = [0.08, 0.12, 0.03]
movable = false
position = [0.32, 0.0]

[[object]]
name = "plate"
shape = "cylinder"
size = [0.06, 0.012]
movable = false
position = [0.22, -0.16]

[layout.grid.product]
object = "bowl"
centre = [0.32, 0.0]
x_offsets = [-0.01, 0.01]
y_offsets = [-0.015, -0.005, 0.005, 0.015]
yaws = [0.0, 0.26, 0.52]

[goal]
all = ["on(bowl, plate)"]

[expert]
strategies = [{ name = "left", side = 1, lift = 0.1 }]
[[expert.step]]
pick = "bowl"
[[expert.step]]
place = "bowl"
on = "plate"
)toml";

TEST(TaskFile, AnObjectStandingOnAFixtureStartsOnItsTop) {
  TabletopTask task(parse_task_text(kBowlOnBox, "bowl_on_box.toml"));
  task.configure(test::state_config());
  const Observation start = task.reset(task.episodes()[5]);
  EXPECT_NEAR(start.objects[0].pose.position[2], 0.03, 0.002);  // on the 3 cm box, not in it
}

TEST(TaskFile, TwoFixturesOverlappingInEveryConfigurationAreReportedOnce) {
  const auto problems = problems_of(test::replaced(kBowlOnBox, "position = [0.22, -0.16]", "position = [0.32, 0.105]"));
  ASSERT_EQ(problems.size(), 1u) << problems.back().message;
  EXPECT_THAT(problems[0].message, HasSubstr("grid configuration 0: objects 'cookie_box' at (0.32, 0) and 'plate' at (0.32, 0.105)")) << problems[0].message;
  EXPECT_THAT(problems[0].message, HasSubstr("(and in 23 more configurations)")) << problems[0].message;
}

TEST(TaskFile, StandingOnAnUnknownOrMovableObjectIsRefused) {
  const auto problems = problems_of(test::replaced(kBowlOnBox, "stands_on = \"cookie_box\"", "stands_on = \"cookie_bx\""));
  ASSERT_FALSE(problems.empty());
  EXPECT_THAT(problems[0].message, HasSubstr("unknown object 'cookie_bx'")) << problems[0].message;
  EXPECT_THAT(problems[0].message, HasSubstr("did you mean 'cookie_box'")) << problems[0].message;
  const auto refused = problems_of(test::replaced(kBowlOnBox, "movable = false\nposition = [0.32", "movable = true\nposition = [0.32"));
  ASSERT_FALSE(refused.empty());
  EXPECT_THAT(refused[0].message, HasSubstr("stands_on 'cookie_box', which is not a fixture"))
      << refused[0].message;
}

TEST(TaskFile, ATypoedKeyIsRefusedWithTheNearestKey) {
  expect_problem(replaced("yaw_noise = 0.05", "yaw_nosie = 0.05"), 11,
                     {"object 'block'", "unknown key 'yaw_nosie'", "did you mean 'yaw_noise'"});
}

TEST(TaskFile, AWrongTypeIsRefused) {
  expect_problem(replaced("mass = 0.05", "mass = \"heavy\""), 10, {"'mass' must be a number"});
}

TEST(TaskFile, AnUnknownAssetIsRefusedNamingWhereItWasLookedFor) {
  expect_problem(replaced("objects/yellow_basket.urdf", "objects/no_such_basket.urdf"), 15,
                     {"unknown asset 'objects/no_such_basket.urdf'", "beside the task file"});
}

TEST(TaskFile, AnUnknownObjectInTheGoalIsRefused) {
  expect_problem(replaced("in(block, basket)", "in(blok, basket)"), 25,
                     {"unknown object 'blok'", "did you mean 'block'"});
}

TEST(TaskFile, APlacementOutOfReachIsRefusedNamingTheObjectAndPosition) {
  expect_problem(replaced("centre = [0.30, 0.0]", "centre = [0.60, 0.0]"), 18,
                 {"grid configuration 0: object 'block' at (0.51, -0.09)", "outside its reach"}, false);
}

TEST(TaskFile, ObjectsOverlappingAtResetAreRefused) {
  expect_problem(replaced("half_edges = [0.09]", "half_edges = [0.03]"), 18,
                 {"grid configuration 0: objects 'block' at (0.27, -0.03) and 'basket'", "overlap at reset"}, false);
}

TEST(TaskFile, AGridOfOtherThan24ConfigurationsIsRefused) {
  expect_problem(replaced("yaws = [0.0, 0.5]", "yaws = [0.0]"), 18, {"makes 12 configurations", "has 24"});
}

TEST(TaskFile, PlacingAnObjectThatIsNotHeldIsRefused) {
  expect_problem(replaced("[[expert.step]]\npick = \"block\"\n", ""), 30, {"not held"});
}

TEST(TaskFile, EveryProblemOfAFileIsReportedAtOnce) {
  const std::string text = replaced("mass = 0.05", "mass = \"heavy\"");
  const auto problems = problems_of(text.substr(0, text.find("[goal]")) + "[goal]\nall = [\"on(x, basket)\"]\n[expert]\n");
  EXPECT_GE(problems.size(), 3u);  // the mass, the unknown object, the missing strategies
}

TEST(TaskFile, ATomlSyntaxErrorIsLocated) {
  expect_problem(replaced("movable = false", "movable = fals"), 16, {"TOML syntax error"});
}

// The behaviour-mode keys: [modes], a goal's avoid list and a strategy's step order.
constexpr int kLineAfterValid = 34;

TEST(TaskFile, AnUnknownModeKindIsRefused) {
  expect_problem(kValid + "[modes]\nkind = \"sideways\"\n", kLineAfterValid + 1, {"kind is \"side\", \"grasp\" or \"order\""});
}

TEST(TaskFile, AModeKeyOfAnotherKindIsRefused) {
  expect_problem(kValid + "[modes]\nkind = \"side\"\nobstacle = \"basket\"\ncarried = \"block\"\nyaws = [0.0]\n",
                 kLineAfterValid + 4, {"'yaws' does not apply to kind = \"side\""});
}

TEST(TaskFile, GraspModesNeedAYawPerName) {
  expect_problem(kValid + "[modes]\nkind = \"grasp\"\nobject = \"block\"\nnames = [\"a\", \"b\"]\nyaws = [0.0]\n",
                 kLineAfterValid + 3, {"one yaw per name"});
}

TEST(TaskFile, AMovableObjectCannotBeAnObstacleToAvoid) {
  expect_problem(replaced("all = [\"in(block, basket)\"]", "all = [\"in(block, basket)\"]\navoid = [\"block\"]"), 26,
                 {"'block' must be a rigid fixture"});
}

TEST(TaskFile, AStrategysOrderMustRunEachStepOnceAndPlaceOnlyWhatIsHeld) {
  const std::string strategies = "strategies = [{ name = \"left\", side = 1, lift = 0.1 }, { name = \"right\", side = -1, lift = 0.1 }]";
  expect_problem(replaced(strategies, "strategies = [{ name = \"back\", order = [2, 1] }]"), 28,
                 {"strategy 'back'", "step 2 places what is not held"});
  expect_problem(replaced(strategies, "strategies = [{ name = \"half\", order = [1] }]"), 28,
                 {"strategy 'half'", "each of the 2 steps once"});
}

TEST(TaskFile, ADetourIsADistance) {
  expect_problem(replaced("in = \"basket\"", "in = \"basket\"\ndetour = 0.5"), 34, {"'detour'"});
}

}  // namespace
}  // namespace gambench::tabletop
