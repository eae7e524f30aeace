#include "files/demo_file.hpp"

#include <H5Cpp.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

#include "../../support/synthetic_demos.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

class DemoFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gambench_h5_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string error_reading(const fs::path& path) {
    try {
      read_demo_file(path);
    } catch (const DemoFileError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(DemoFile, RoundTripKeepsEveryField) {
  const Dataset original = test::synthetic_demos(true);
  write_demo_file(dir_ / "d.hdf5", {"stack_block", original.demos[0].instruction, {}, {}}, original);
  const Dataset back = read_demo_file(dir_ / "d.hdf5");
  ASSERT_EQ(back.demos.size(), 2u);
  for (std::size_t d = 0; d < 2; ++d) {
    const Demo& a = original.demos[d];
    const Demo& b = back.demos[d];
    EXPECT_EQ(b.task, a.task);
    EXPECT_EQ(b.instruction, a.instruction);
    EXPECT_EQ(b.strategy, a.strategy);
    EXPECT_DOUBLE_EQ(b.speed_scale, a.speed_scale);
    EXPECT_EQ(b.spec.seed, a.spec.seed);
    EXPECT_EQ(b.spec.shift.kind, ShiftKind::camera);
    ASSERT_EQ(b.spec.parameters.size(), 2u);
    EXPECT_EQ(b.convention, ActionConvention::absolute);
    ASSERT_EQ(b.actions.size(), a.actions.size());
    for (std::size_t i = 0; i < a.actions.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(b.actions[i].position[k], a.actions[i].position[k], 1e-7);  // stored as float32
        EXPECT_DOUBLE_EQ(b.observations[i].proprio.end_effector.position[k], a.observations[i].proprio.end_effector.position[k]);
      }
      EXPECT_EQ(b.actions[i].gripper, a.actions[i].gripper);
      EXPECT_EQ(b.observations[i].proprio.joint_positions.size(), 8u);
      ASSERT_EQ(b.observations[i].objects.size(), 2u);
      EXPECT_EQ(b.observations[i].objects[1].name, "target");
      EXPECT_DOUBLE_EQ(b.observations[i].objects[0].pose.rotation[2], a.observations[i].objects[0].pose.rotation[2]);
      EXPECT_EQ(b.observations[i].rgb.rgb, a.observations[i].rgb.rgb);
      EXPECT_EQ(b.observations[i].rgb.width, 3);
      EXPECT_EQ(b.observations[i].wrist_rgb.rgb, a.observations[i].wrist_rgb.rgb);
      EXPECT_EQ(b.observations[i].wrist_rgb.width, 2);
      EXPECT_EQ(b.observations[i].wrist_rgb.height, 4);
    }
  }
}

TEST_F(DemoFile, HeldOutDemosRoundTripAsRobomimicsValidMask) {
  Dataset original = test::synthetic_demos(false);
  write_demo_file(dir_ / "none.hdf5", {"t", "i", {}, {}}, original);
  {
    H5::H5File file((dir_ / "none.hdf5").string(), H5F_ACC_RDONLY);
    EXPECT_FALSE(file.nameExists("/mask"));  // no split: no filter keys
  }
  original.demos[1].held_out = true;
  write_demo_file(dir_ / "split.hdf5", {"t", "i", {}, {}}, original);
  const Dataset back = read_demo_file(dir_ / "split.hdf5");
  ASSERT_EQ(back.demos.size(), 2u);
  EXPECT_FALSE(back.demos[0].held_out);
  EXPECT_TRUE(back.demos[1].held_out);
  H5::H5File file((dir_ / "split.hdf5").string(), H5F_ACC_RDONLY);
  H5::DataSet train = file.openDataSet("/mask/train");
  const H5::StrType type = train.getStrType();
  EXPECT_FALSE(type.isVariableStr());
  std::string name(type.getSize(), '\0');
  train.read(name.data(), type);
  EXPECT_EQ(name.substr(0, name.find('\0')), "demo_0");
}

TEST_F(DemoFile, AVariableLengthValidMaskIsReadAndAnUnknownDemoInItIsNamed) {
  write_demo_file(dir_ / "d.hdf5", {"t", "i", {}, {}}, test::synthetic_demos(false));
  auto write_valid = [&](std::vector<const char*> names) {
    H5::H5File file((dir_ / "d.hdf5").string(), H5F_ACC_RDWR);
    if (file.nameExists("/mask")) file.unlink("/mask");
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    const hsize_t count = names.size();
    file.createGroup("/mask").createDataSet("valid", type, H5::DataSpace(1, &count)).write(names.data(), type);
  };
  write_valid({"demo_0"});
  const Dataset back = read_demo_file(dir_ / "d.hdf5");
  EXPECT_TRUE(back.demos[0].held_out);
  EXPECT_FALSE(back.demos[1].held_out);
  write_valid({"demo_7"});
  EXPECT_EQ(error_reading(dir_ / "d.hdf5"),
            (dir_ / "d.hdf5").string() + ": /mask/valid names demo_7, which /data does not hold");
}

TEST_F(DemoFile, TruncatedFileIsRefusedNamingIt) {
  write_demo_file(dir_ / "d.hdf5", {"t", "i", {}, {}}, test::synthetic_demos(false));
  const auto size = fs::file_size(dir_ / "d.hdf5");
  fs::resize_file(dir_ / "d.hdf5", size / 2);
  const std::string error = error_reading(dir_ / "d.hdf5");
  EXPECT_THAT(error, HasSubstr((dir_ / "d.hdf5").string() + ": ")) << error;
  EXPECT_FALSE(error.empty());
}

// Bits flipped in the file's global heap (its variable-length strings), 40 ways: this
// crashed libhdf5 (H5HG_read) in about one file in four. Each file now reads, or fails
// with an error naming it; none kills the process, and a crash names what it read.
TEST_F(DemoFile, FlippedBitsInTheGlobalHeapNeverKillTheReader) {
  write_demo_file(dir_ / "d.hdf5", {"stack_block", "stack the green block", {}, {}}, test::synthetic_demos(false));
  std::string bytes;
  {
    std::ifstream in(dir_ / "d.hdf5", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t heap = bytes.find("GCOL");
  ASSERT_NE(heap, std::string::npos) << "the file has no global heap";
  int crashes = 0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    std::string corrupt = bytes;
    std::uint32_t state = 2654435761u * (seed + 1);
    for (int flip = 0; flip < 8; ++flip) {
      state = state * 1664525u + 1013904223u;
      const std::size_t at = heap + (state >> 8) % 600;
      if (at < corrupt.size()) corrupt[at] = static_cast<char>(corrupt[at] ^ (1 << (state % 8)));
    }
    const fs::path file = dir_ / ("flipped" + std::to_string(seed) + ".hdf5");
    std::ofstream(file, std::ios::binary) << corrupt;
    const std::string error = error_reading(file);
    if (error.empty()) continue;  // the flips hit nothing that is read
    EXPECT_EQ(error.rfind(file.string() + ": ", 0), 0u) << error;
    if (error.find("libhdf5 crashed") != std::string::npos) {
      ++crashes;
      EXPECT_THAT(error, HasSubstr(" reading ")) << error;
    }
  }
  RecordProperty("crashes_caught", crashes);
  EXPECT_GT(crashes, 0) << "no flip crashed libhdf5 any more: the test no longer reaches the crash path";
}

// A corrupt dimension (found by the byte-flip fuzz as std::bad_alloc, unnamed) is
// refused before anything is allocated, naming the dataset and its claimed shape.
TEST_F(DemoFile, ADatasetClaimingTooManyValuesIsRefusedNamingIt) {
  write_demo_file(dir_ / "d.hdf5", {"t", "i", {}, {}}, test::synthetic_demos(false));
  {
    H5::H5File file((dir_ / "d.hdf5").string(), H5F_ACC_RDWR);
    file.unlink("/data/demo_0/actions");
    const hsize_t dims[2] = {hsize_t{1} << 40, 7}, chunk[2] = {1, 7};
    H5::DSetCreatPropList properties;
    properties.setChunk(2, chunk);
    file.createDataSet("/data/demo_0/actions", H5::PredType::IEEE_F32LE, H5::DataSpace(2, dims), properties);
  }
  EXPECT_EQ(error_reading(dir_ / "d.hdf5"), (dir_ / "d.hdf5").string() + ": dataset /data/demo_0/actions claims " +
                                                "1099511627776 x 7 values: corrupt, or too large to read");
}

// Found by the byte-flip fuzz: a flipped byte left a string attribute invalid UTF-8,
// which reads but cannot be written back as JSON; the error named no file. Crafted
// here: the instruction with a byte that is not UTF-8.
TEST_F(DemoFile, AStringThatIsNotUtf8IsRefusedNamingTheFile) {
  const fs::path file = dir_ / "d.hdf5";
  write_demo_file(file, {"t", "i", {}, {}}, test::synthetic_demos(false));
  {
    H5::H5File h5(file.string(), H5F_ACC_RDWR);
    H5::Group data = h5.openGroup("/data");
    data.removeAttr("instruction");
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    data.createAttribute("instruction", type, H5::DataSpace(H5S_SCALAR)).write(type, std::string("pick\xa0up"));
  }
  const std::string error = error_reading(file);
  EXPECT_EQ(error.rfind(file.string() + ": cannot make a clean copy of what was read: ", 0), 0u) << error;
  EXPECT_THAT(error, HasSubstr("UTF-8")) << error;
}

TEST_F(DemoFile, TextFileIsNotAnHdf5File) {
  std::ofstream(dir_ / "notes.hdf5") << "hello";
  EXPECT_EQ(error_reading(dir_ / "notes.hdf5"), (dir_ / "notes.hdf5").string() + ": not an HDF5 file");
}

TEST_F(DemoFile, ForeignFileNamesTheMissingGroup) {
  { H5::H5File file((dir_ / "f.hdf5").string(), H5F_ACC_TRUNC); file.createGroup("/images"); }
  EXPECT_EQ(error_reading(dir_ / "f.hdf5"),
            (dir_ / "f.hdf5").string() + ": missing group /data (not a robomimic/LIBERO demonstration file)");
}

TEST_F(DemoFile, MissingDatasetIsNamed) {
  {
    H5::H5File file((dir_ / "m.hdf5").string(), H5F_ACC_TRUNC);
    H5::Group demo = file.createGroup("/data").createGroup("demo_0");
    const hsize_t dims[2] = {2, 7};
    std::vector<float> zeros(14, 0.0f);
    demo.createDataSet("actions", H5::PredType::IEEE_F32LE, H5::DataSpace(2, dims)).write(zeros.data(), H5::PredType::NATIVE_FLOAT);
    demo.createGroup("obs");
  }
  EXPECT_EQ(error_reading(dir_ / "m.hdf5"), (dir_ / "m.hdf5").string() + ": missing dataset /data/demo_0/obs/ee_pos");
}

TEST_F(DemoFile, LiberoDeltaFileBecomesAbsoluteWaypointsWithBothCamerasUpright) {
  {
    H5::H5File file((dir_ / "libero.hdf5").string(), H5F_ACC_TRUNC);
    H5::Group data = file.createGroup("/data");
    H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
    data.createAttribute("problem_info", text, H5::DataSpace(H5S_SCALAR))
        .write(text, std::string(R"({"language_instruction": "open the drawer"})"));
    data.createAttribute("macros_image_convention", text, H5::DataSpace(H5S_SCALAR)).write(text, std::string("opengl"));
    data.createAttribute("env_args", text, H5::DataSpace(H5S_SCALAR))
        .write(text, std::string(R"({"env_name": "Libero_Tabletop_Manipulation", "env_kwargs": {"control_freq": 20}})"));
    H5::Group demo = data.createGroup("demo_0");
    H5::Group obs = demo.createGroup("obs");
    auto put = [](H5::Group& g, const char* name, std::vector<hsize_t> dims, const std::vector<double>& values) {
      g.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(static_cast<int>(dims.size()), dims.data()))
          .write(values.data(), H5::PredType::NATIVE_DOUBLE);
    };
    put(demo, "actions", {3, 7}, {0.01, 0, 0, 0, 0, 0, -1, 0.01, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1});
    put(obs, "ee_pos", {3, 3}, {0.5, 0, 0.2, 0.51, 0, 0.2, 0.52, 0, 0.2});
    put(obs, "ee_ori", {3, 3}, {3.1, 0, 0, 3.1, 0, 0, 3.1, 0, 0});
    put(obs, "gripper_states", {3, 2}, {0.04, -0.04, 0.04, -0.04, 0.02, -0.02});
    // One 2x1 frame per step: top row 0, bottom row 200, stored upside down.
    std::vector<double> frames;
    for (int i = 0; i < 3; ++i) frames.insert(frames.end(), {200, 200, 200, 0, 0, 0});
    put(obs, "agentview_rgb", {3, 2, 1, 3}, frames);
    put(obs, "eye_in_hand_rgb", {3, 2, 1, 3}, frames);  // LIBERO's wrist camera, stored the same way
  }
  const Dataset dataset = read_demo_file(dir_ / "libero.hdf5");
  ASSERT_EQ(dataset.demos.size(), 1u);
  const Demo& demo = dataset.demos[0];
  EXPECT_EQ(demo.instruction, "open the drawer");
  EXPECT_DOUBLE_EQ(demo.control_hz, 20.0);
  ASSERT_EQ(demo.actions.size(), 3u);
  // Values come through our own file's float32 datasets (what every policy trains on).
  EXPECT_FLOAT_EQ(demo.actions[0].position[0], 0.51f);  // the next observed pose
  EXPECT_FLOAT_EQ(demo.actions[2].position[0], 0.52f);  // the last step holds
  EXPECT_DOUBLE_EQ(demo.actions[0].gripper, 1.0);       // robosuite -1 (open) is our +1
  EXPECT_DOUBLE_EQ(demo.actions[1].gripper, -1.0);
  EXPECT_EQ(demo.observations[0].rgb.rgb[0], 0);    // flipped upright: top row first
  EXPECT_EQ(demo.observations[0].rgb.rgb[3], 200);
  EXPECT_EQ(demo.observations[2].wrist_rgb.rgb[0], 0);
  EXPECT_EQ(demo.observations[2].wrist_rgb.rgb[3], 200);
}

// A minimal delta-action file of one demo; env_args as given (empty: no attribute).
void write_libero_like(const fs::path& path, const std::string& env_args, double first_action = 0.01) {
  H5::H5File file(path.string(), H5F_ACC_TRUNC);
  H5::Group data = file.createGroup("/data");
  H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
  if (!env_args.empty()) data.createAttribute("env_args", text, H5::DataSpace(H5S_SCALAR)).write(text, env_args);
  H5::Group demo = data.createGroup("demo_0");
  H5::Group obs = demo.createGroup("obs");
  auto put = [](H5::Group& g, const char* name, std::vector<hsize_t> dims, const std::vector<double>& values) {
    g.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(static_cast<int>(dims.size()), dims.data()))
        .write(values.data(), H5::PredType::NATIVE_DOUBLE);
  };
  put(demo, "actions", {2, 7}, {first_action, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1});
  put(obs, "ee_pos", {2, 3}, {0.5, 0, 0.2, 0.51, 0, 0.2});
  put(obs, "ee_ori", {2, 3}, {3.1, 0, 0, 3.1, 0, 0});
  put(obs, "gripper_states", {2, 2}, {0.04, -0.04, 0.04, -0.04});
}

TEST_F(DemoFile, ControlRateComesFromEnvArgsAndIsNeverAssumed) {
  write_libero_like(dir_ / "ten.hdf5", R"({"env_kwargs": {"control_freq": 10}})");
  EXPECT_DOUBLE_EQ(read_demo_file(dir_ / "ten.hdf5").demos.at(0).control_hz, 10.0);
  write_libero_like(dir_ / "none.hdf5", "");
  EXPECT_EQ(error_reading(dir_ / "none.hdf5"),
            (dir_ / "none.hdf5").string() + ": control rate unknown: /data/demo_0 has no control_hz attribute and "
                                            "/data's env_args has no env_kwargs.control_freq");
}

TEST_F(DemoFile, ANonFiniteValueIsRefusedNamingDatasetRowAndColumn) {
  write_libero_like(dir_ / "nan.hdf5", R"({"env_kwargs": {"control_freq": 20}})", std::nan(""));
  EXPECT_EQ(error_reading(dir_ / "nan.hdf5"),
            (dir_ / "nan.hdf5").string() + ": dataset /data/demo_0/actions row 0 column 0 is NaN; a demonstration "
                                           "must hold finite values");
}

TEST(EpisodeSpecJson, RoundTrips) {
  EpisodeSpec spec{"put_spoon", 7, 123456789012345ULL, {{"source_x", 0.25}, {"source_yaw", -1.5}}, {ShiftKind::visual, 0.3}};
  const EpisodeSpec back = episode_spec_from_json(to_json(spec));
  EXPECT_EQ(back.task, "put_spoon");
  EXPECT_EQ(back.index, 7u);
  EXPECT_EQ(back.seed, 123456789012345ULL);
  ASSERT_EQ(back.parameters.size(), 2u);
  EXPECT_EQ(back.shift.kind, ShiftKind::visual);
  EXPECT_DOUBLE_EQ(back.shift.magnitude, 0.3);
}

}  // namespace
}  // namespace gambench::host
