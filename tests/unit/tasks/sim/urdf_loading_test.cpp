#include "sim/urdf_model.hpp"

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/widowx.hpp"

namespace gambench::sim {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

TEST(UrdfLoading, WidowXMatchesTheFile) {
  const UrdfModel model = load_urdf(asset_path("robots/widowx250/widowx250.urdf"));
  EXPECT_EQ(model.name, "widowx250");
  EXPECT_EQ(model.links.size(), 10u);
  EXPECT_EQ(model.joints.size(), 9u);
  EXPECT_EQ(model.links.front().name, "base_link");
  const Joint& shoulder = model.joint("shoulder");
  EXPECT_EQ(shoulder.type, JointType::revolute);
  EXPECT_DOUBLE_EQ(shoulder.lower, -1.8850);
  EXPECT_DOUBLE_EQ(shoulder.upper, 1.9897);
  EXPECT_DOUBLE_EQ(shoulder.effort, 20);
  EXPECT_TRUE(shoulder.axis.isApprox(Vec3d(0, 1, 0)));
  EXPECT_TRUE(model.joint("elbow").origin.translation().isApprox(Vec3d(0.04975, 0, 0.25)));
  EXPECT_EQ(model.joint("left_finger").type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(model.joint("left_finger").upper, 0.037);
  EXPECT_DOUBLE_EQ(model.link("upper_arm_link").inertial.mass, 0.43);
  EXPECT_EQ(model.joint("ee_gripper").type, JointType::fixed);
  EXPECT_EQ(model.link("gripper_link").visuals.size(), 1u);
  EXPECT_TRUE(model.link("lower_forearm_link").visuals[0].rgba.isApprox(Vec4d(0.85, 0.35, 0.1, 1), 1e-6));  // urdfdom stores float
  for (std::size_t i = 0; i < model.joints.size(); ++i) EXPECT_EQ(model.joints[i].child, model.links[i + 1].name);
}

class TempAssets : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("gambench_urdf_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "my_robot" / "meshes");
    fs::create_directories(root_ / "my_robot" / "urdf");
    // A unit tetrahedron as ASCII STL and a unit square pyramid as OBJ.
    std::ofstream(root_ / "my_robot" / "meshes" / "tetra.stl")
        << "solid t\n"
           "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
           "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
           "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
           "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
           "endsolid t\n";
    std::ofstream(root_ / "my_robot" / "meshes" / "pyramid.obj")
        << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
           "f 1 3 2\nf 1 4 3\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path write_urdf(const std::string& body) {
    const fs::path path = root_ / "my_robot" / "urdf" / "robot.urdf";
    std::ofstream(path) << "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" << body << "</robot>\n";
    return path;
  }
  std::string load_error(const std::string& body) {
    try {
      load_urdf(write_urdf(body));
    } catch (const UrdfError& e) {
      return e.what();
    }
    return "";
  }
  fs::path root_;
};

const char* kMeshRobot = R"(
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://my_robot/meshes/tetra.stl" scale="0.1 0.2 0.3"/></geometry></visual>
    <collision><geometry><mesh filename="../meshes/pyramid.obj"/></geometry></collision></link>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 2"/></joint>
  <link name="arm"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0.002" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <collision><geometry><mesh filename="package://my_robot/meshes/pyramid.obj" scale="2 2 2"/></geometry></collision></link>
)";

TEST_F(TempAssets, MeshesLoadThroughPackageAndRelativeUris) {
  const UrdfModel model = load_urdf(write_urdf(kMeshRobot));
  ASSERT_EQ(model.links.size(), 2u);
  const auto& visual = model.link("base").visuals.at(0).geometry;
  EXPECT_EQ(visual.type, GeometryType::mesh);
  ASSERT_TRUE(visual.mesh);
  EXPECT_EQ(visual.mesh->triangles.size(), 4u);
  double max_z = 0;
  for (const auto& v : visual.mesh->vertices) max_z = std::max(max_z, v.z());
  EXPECT_DOUBLE_EQ(max_z, 0.3);  // scale applied
  EXPECT_EQ(model.link("base").collisions.at(0).geometry.mesh->triangles.size(), 6u);
  double max_x = 0;
  for (const auto& v : model.link("arm").collisions.at(0).geometry.mesh->vertices) max_x = std::max(max_x, v.x());
  EXPECT_DOUBLE_EQ(max_x, 2.0);
  EXPECT_EQ(model.joint("j").type, JointType::continuous);
  EXPECT_TRUE(model.joint("j").axis.isApprox(Vec3d(0, 0, 1)));  // normalised
  // A non-diagonal inertia becomes principal moments; their sum (the trace) is kept.
  EXPECT_NEAR(model.link("arm").inertial.diagonal.sum(), 0.06, 1e-12);
}

TEST_F(TempAssets, MissingMeshNamesTheUriAndTheElement) {
  const std::string error = load_error(R"(<link name="base"><visual><geometry><mesh filename="package://my_robot/meshes/nope.stl"/></geometry></visual></link>)");
  EXPECT_THAT(error, HasSubstr("robot.urdf: link 'base' <visual> 0: mesh 'package://my_robot/meshes/nope.stl' not found"))
      << error;
}

TEST_F(TempAssets, MalformedXmlCarriesUrdfdomsReason) {
  const std::string error = load_error(R"(<link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="missing"/></joint>)");
  EXPECT_THAT(error, HasSubstr("robot.urdf: not a valid URDF: ")) << error;
  EXPECT_THAT(error, HasSubstr("Joint [j] is of type REVOLUTE but it does not specify limits")) << error;
}

TEST_F(TempAssets, FloatingJointIsRefusedByName) {
  const std::string error = load_error(R"(<link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>)");
  EXPECT_THAT(error, HasSubstr("robot.urdf: joint 'free': floating joints are not supported")) << error;
}

TEST_F(TempAssets, TextureIsRefusedNamingTheMaterial) {
  const std::string error = load_error(R"(<link name="a"><visual><geometry><box size="1 1 1"/></geometry>
    <material name="wood"><texture filename="wood.png"/></material></visual></link>)");
  EXPECT_THAT(error, HasSubstr("link 'a' <visual> 0: material 'wood' uses a texture")) << error;
}

TEST_F(TempAssets, MovingLinkWithoutMassIsRefused) {
  const std::string error = load_error(R"(<link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)");
  EXPECT_THAT(error, HasSubstr("joint 'j': moves link 'b', which has no <inertial> mass")) << error;
}

TEST_F(TempAssets, JointDampingIsReportedAsNotSimulated) {
  const UrdfModel model = load_urdf(write_urdf(R"(<link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><dynamics damping="0.5"/></joint>)"));
  ASSERT_EQ(model.warnings.size(), 1u);
  EXPECT_THAT(model.warnings[0], HasSubstr("joint 'j': <dynamics> damping is not simulated"))
      << model.warnings[0];
}

TEST_F(TempAssets, JointFrictionIsReadAndSimulated) {
  const UrdfModel model = load_urdf(write_urdf(R"(<link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/><dynamics friction="2.5"/></joint>)"));
  EXPECT_TRUE(model.warnings.empty()) << model.warnings.front();
  EXPECT_DOUBLE_EQ(model.joint("j").friction, 2.5);
}

TEST_F(TempAssets, ElementsForOtherSimulatorsAreReportedNotSilentlyDropped) {
  const UrdfModel model = load_urdf(write_urdf(R"(<link name="a"/><gazebo reference="a"><material>Gazebo/Red</material></gazebo>)"));
  ASSERT_EQ(model.warnings.size(), 1u);
  EXPECT_THAT(model.warnings[0], HasSubstr("gazebo elements are not simulated")) << model.warnings[0];
}

}  // namespace
}  // namespace gambench::sim
