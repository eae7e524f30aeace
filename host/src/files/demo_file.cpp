#include "files/demo_file.hpp"

#include <H5Cpp.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <unistd.h>

#include <cstring>
#include <functional>

#include <gambench/atomic_write.hpp>

#include "files/hdf5_write.hpp"
#include "process/subprocess.hpp"

namespace gambench::host {
namespace {

using Matrix = std::vector<double>;  // row-major rows x cols

void write_matrix(H5::Group& group, const std::string& name, const Matrix& values, std::size_t cols,
                  const H5::PredType& file_type = H5::PredType::IEEE_F32LE) {
  const std::vector<hsize_t> dims = {values.size() / cols, cols};
  hdf5::write_dataset(group, name, dims, values.data(), H5::PredType::NATIVE_DOUBLE, file_type);
}

// Every observation's frame of one camera as an N x H x W x 3 dataset; nothing where
// the first observation has none.
void write_frames(H5::Group& obs, const std::string& name, const std::vector<Observation>& observations,
                  Image Observation::*camera, const std::string& demo) {
  if (observations.empty() || (observations[0].*camera).empty()) return;
  const Image& first = observations[0].*camera;
  std::vector<std::uint8_t> frames;
  frames.reserve(observations.size() * first.rgb.size());
  for (const auto& o : observations) {
    const Image& image = o.*camera;
    if (image.width != first.width || image.height != first.height) throw DemoFileError(demo + " changes " + name + " size");
    frames.insert(frames.end(), image.rgb.begin(), image.rgb.end());
  }
  hdf5::write_dataset(obs, name,
                      {observations.size(), static_cast<hsize_t>(first.height), static_cast<hsize_t>(first.width), 3},
                      frames.data(), H5::PredType::NATIVE_UINT8, H5::PredType::STD_U8LE);
}

// robomimic's filter keys: mask/train and mask/valid list the demos of each split.
// Written only where a demo is held out; a file without them trains on every demo.
void write_masks(H5::H5File& file, const Dataset& dataset) {
  std::vector<std::string> train, valid;
  for (std::size_t d = 0; d < dataset.demos.size(); ++d) {
    (dataset.demos[d].held_out ? valid : train).push_back("demo_" + std::to_string(d));
  }
  if (valid.empty()) return;
  H5::Group mask = file.createGroup("/mask");
  hdf5::write_string_list(mask, "train", train);
  hdf5::write_string_list(mask, "valid", valid);
}

struct Frames {
  std::vector<hsize_t> dims;  // N x H x W x 3
  Matrix values;
};

// Frame i, top row first.
Image frame_at(const Frames& frames, std::size_t i, bool upside_down) {
  const std::size_t h = frames.dims[1], w = frames.dims[2], size = h * w * 3;
  Image image;
  image.width = static_cast<int>(w);
  image.height = static_cast<int>(h);
  image.rgb.resize(size);
  for (std::size_t y = 0; y < h; ++y) {
    const std::size_t source_row = upside_down ? h - 1 - y : y;
    for (std::size_t x = 0; x < w * 3; ++x) {
      image.rgb[y * w * 3 + x] = static_cast<std::uint8_t>(frames.values[i * size + source_row * w * 3 + x]);
    }
  }
  return image;
}

// 2^31 values (16 GiB as doubles): far above any demo's frames (300 steps of 256 x 256
// pixels are 59 M), far below what a corrupt dimension claims.
constexpr std::size_t kMaxDatasetValues = std::size_t{1} << 31;

struct Reader {
  std::filesystem::path path;
  H5::H5File file;
  // Told each dataset or attribute before it is read (the child that reads a file
  // first passes it on, so a crash inside libhdf5 can be named).
  std::function<void(const std::string&)> on_read;
  mutable std::string reading;

  [[noreturn]] void fail(const std::string& what) const { throw DemoFileError(path.string() + ": " + what); }
  void note(const std::string& item) const {
    reading = item;
    if (on_read) on_read(item);
  }

  bool exists(const std::string& name) const {
    // nameExists fails on a missing intermediate group; walk the path.
    std::string prefix;
    std::stringstream stream(name);
    std::string part;
    while (std::getline(stream, part, '/')) {
      if (part.empty()) continue;
      prefix += "/" + part;
      if (!file.nameExists(prefix)) return false;
    }
    return true;
  }

  // A dataset as doubles, with its dimensions; a missing one is named.
  Matrix read(const std::string& name, std::vector<hsize_t>& dims) const {
    if (!exists(name)) fail("missing dataset " + name);
    note("dataset " + name);
    H5::DataSet set = file.openDataSet(name);
    H5::DataSpace space = set.getSpace();
    dims.assign(static_cast<std::size_t>(space.getSimpleExtentNdims()), 0);
    space.getSimpleExtentDims(dims.data());
    std::size_t count = 1;
    std::string shape;
    for (hsize_t d : dims) {
      shape += (shape.empty() ? "" : " x ") + std::to_string(d);
      if (__builtin_mul_overflow(count, static_cast<std::size_t>(d), &count)) count = SIZE_MAX;
    }
    // A corrupt dimension would otherwise ask for terabytes, or overflow the count.
    if (count > kMaxDatasetValues) fail("dataset " + name + " claims " + shape + " values: corrupt, or too large to read");
    Matrix values(count);
    set.read(values.data(), H5::PredType::NATIVE_DOUBLE);
    // Training on a NaN turns every weight into NaN and still writes a checkpoint.
    if (dims.size() <= 2) {
      const std::size_t cols = dims.size() == 2 ? static_cast<std::size_t>(dims[1]) : 1;
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i])) {
          fail("dataset " + name + " row " + std::to_string(i / cols) + " column " + std::to_string(i % cols) +
               " is " + (std::isnan(values[i]) ? "NaN" : "infinite") + "; a demonstration must hold finite values");
        }
      }
    }
    return values;
  }

  // An N x H x W x 3 frame dataset, or no frames where the file has none.
  Frames frames(const std::string& name, std::size_t n) const {
    Frames out;
    if (!exists(name)) return out;
    out.values = read(name, out.dims);
    if (out.dims.size() != 4 || out.dims[0] != n || out.dims[3] != 3) fail("dataset " + name + " must be N x H x W x 3");
    return out;
  }

  Matrix read_columns(const std::string& name, std::size_t rows, std::size_t cols) const {
    std::vector<hsize_t> dims;
    Matrix values = read(name, dims);
    if (dims.size() != 2 || dims[0] != rows || dims[1] != cols) {
      std::string shape;
      for (hsize_t d : dims) shape += (shape.empty() ? "" : "x") + std::to_string(d);
      fail("dataset " + name + " has shape " + shape + ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
    }
    return values;
  }

  std::optional<std::string> string_attribute(const H5::H5Object& object, const std::string& name) const {
    if (!object.attrExists(name)) return std::nullopt;
    note("attribute '" + name + "' of " + object.getObjName());
    H5::Attribute attribute = object.openAttribute(name);
    std::string value;
    attribute.read(attribute.getStrType(), value);
    return value;
  }

  // A 1-D dataset of strings, fixed-length (numpy's "S") or variable-length.
  std::vector<std::string> string_list(const std::string& name) const {
    note("dataset " + name);
    H5::DataSet set = file.openDataSet(name);
    H5::DataSpace space = set.getSpace();
    if (set.getTypeClass() != H5T_STRING || space.getSimpleExtentNdims() != 1) {
      fail("dataset " + name + " must be a list of strings (demo names)");
    }
    hsize_t count = 0;
    space.getSimpleExtentDims(&count);
    const H5::StrType type = set.getStrType();
    std::vector<std::string> values;
    if (type.isVariableStr()) {
      std::vector<char*> pointers(count, nullptr);
      set.read(pointers.data(), type);
      for (char* p : pointers) values.emplace_back(p != nullptr ? p : "");
      H5::DataSet::vlenReclaim(pointers.data(), type, space);
    } else {
      const std::size_t width = type.getSize();
      std::string packed(width * count, '\0');
      set.read(packed.data(), type);
      for (hsize_t i = 0; i < count; ++i) {
        const std::string item = packed.substr(i * width, width);
        values.push_back(item.substr(0, item.find('\0')));
      }
    }
    return values;
  }

  std::optional<double> number_attribute(const H5::H5Object& object, const std::string& name) const {
    if (!object.attrExists(name)) return std::nullopt;
    note("attribute '" + name + "' of " + object.getObjName());
    double value = 0;
    object.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &value);
    return value;
  }
};

}  // namespace

std::string to_json(const EpisodeSpec& spec) {
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& p : spec.parameters) parameters[p.name] = p.value;
  return nlohmann::json{{"task", spec.task},
                        {"index", spec.index},
                        {"seed", spec.seed},
                        {"parameters", parameters},
                        {"shift", {{"kind", static_cast<int>(spec.shift.kind)}, {"magnitude", spec.shift.magnitude}}}}
      .dump();
}

EpisodeSpec episode_spec_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  EpisodeSpec spec;
  spec.task = j.at("task").get<std::string>();
  spec.index = j.at("index").get<std::uint32_t>();
  spec.seed = j.at("seed").get<std::uint64_t>();
  for (const auto& [name, value] : j.at("parameters").items()) spec.parameters.push_back({name, value.get<double>()});
  spec.shift.kind = static_cast<ShiftKind>(j.at("shift").at("kind").get<int>());
  spec.shift.magnitude = j.at("shift").at("magnitude").get<double>();
  return spec;
}

namespace {

// Demo `d` as the group data/demo_<d>, robomimic's layout.
void write_demo(H5::Group& data, std::size_t d, const Demo& demo, const std::filesystem::path& path) {
  const std::size_t n = demo.actions.size();
  if (demo.observations.size() != n) {
    throw DemoFileError(path.string() + ": demo " + std::to_string(d) + " has " +
                        std::to_string(demo.observations.size()) + " observations for " + std::to_string(n) +
                        " actions");
  }
  H5::Group group = data.createGroup("demo_" + std::to_string(d));
  hdf5::write_integer_attribute(group, "num_samples", static_cast<std::int64_t>(n));
  hdf5::write_string_attribute(group, "episode_spec", to_json(demo.spec));
  hdf5::write_integer_attribute(group, "seed", static_cast<std::int64_t>(demo.spec.seed));
  hdf5::write_string_attribute(group, "strategy", demo.strategy);
  hdf5::write_number_attribute(group, "speed_scale", demo.speed_scale);
  hdf5::write_number_attribute(group, "control_hz", demo.control_hz);
  Matrix actions, ee_pos, ee_ori, gripper, joints, objects;
  std::vector<std::string> object_names;
  for (std::size_t i = 0; i < n; ++i) {
    const Action& a = demo.actions[i];
    actions.insert(actions.end(), {a.position[0], a.position[1], a.position[2], a.rotation[0], a.rotation[1],
                                   a.rotation[2], a.gripper});
    const Observation& o = demo.observations[i];
    ee_pos.insert(ee_pos.end(), o.proprio.end_effector.position.begin(), o.proprio.end_effector.position.end());
    ee_ori.insert(ee_ori.end(), o.proprio.end_effector.rotation.begin(), o.proprio.end_effector.rotation.end());
    gripper.push_back(o.proprio.gripper);
    joints.insert(joints.end(), o.proprio.joint_positions.begin(), o.proprio.joint_positions.end());
    for (const auto& object : o.objects) {
      objects.insert(objects.end(), object.pose.position.begin(), object.pose.position.end());
      objects.insert(objects.end(), object.pose.rotation.begin(), object.pose.rotation.end());
      if (i == 0) object_names.push_back(object.name);
    }
  }
  write_matrix(group, "actions", actions, 7);
  H5::Group obs = group.createGroup("obs");
  write_matrix(obs, "ee_pos", ee_pos, 3, H5::PredType::IEEE_F64LE);
  write_matrix(obs, "ee_ori", ee_ori, 3, H5::PredType::IEEE_F64LE);
  write_matrix(obs, "gripper_states", gripper, 1);
  const std::size_t joint_count = n > 0 ? demo.observations[0].proprio.joint_positions.size() : 0;
  if (joint_count > 0) write_matrix(obs, "joint_states", joints, joint_count);
  if (!object_names.empty()) {
    write_matrix(obs, "object_state", objects, 6 * object_names.size(), H5::PredType::IEEE_F64LE);
    std::string names;
    for (const auto& name : object_names) names += (names.empty() ? "" : ",") + name;
    hdf5::write_string_attribute(obs, "object_names", names);
  }
  write_frames(obs, "agentview_rgb", demo.observations, &Observation::rgb, path.string() + ": demo " + std::to_string(d));
  write_frames(obs, "eye_in_hand_rgb", demo.observations, &Observation::wrist_rgb,
               path.string() + ": demo " + std::to_string(d));
}

// The whole file: data/ with its attributes and demos, then the masks.
void write_demo_contents(H5::H5File& file, const std::filesystem::path& path, const DemoFileInfo& info,
                         const Dataset& dataset) {
  H5::Group data = file.createGroup("/data");
  std::int64_t total = 0;
  for (const auto& demo : dataset.demos) total += static_cast<std::int64_t>(demo.actions.size());
  hdf5::write_string_attribute(data, "task", info.task);
  hdf5::write_string_attribute(data, "instruction", info.instruction);
  hdf5::write_string_attribute(data, "action_convention", "absolute");
  hdf5::write_string_attribute(data, "macros_image_convention", "top_row_first");
  hdf5::write_string_attribute(data, "problem_info", nlohmann::json{{"language_instruction", info.instruction}}.dump());
  hdf5::write_string_attribute(data, "env_args", info.env_args.dump());
  hdf5::write_string_attribute(data, "gambench", info.metadata.dump());
  hdf5::write_integer_attribute(data, "num_demos", static_cast<std::int64_t>(dataset.demos.size()));
  hdf5::write_integer_attribute(data, "total", total);
  for (std::size_t d = 0; d < dataset.demos.size(); ++d) write_demo(data, d, dataset.demos[d], path);
  write_masks(file, dataset);
}

}  // namespace

void write_demo_file(const std::filesystem::path& path, const DemoFileInfo& info, const Dataset& dataset) {
  H5::Exception::dontPrint();
  try {
    hdf5::write_file(path, [&](H5::H5File& file) { write_demo_contents(file, path, info, dataset); });
  } catch (const H5::Exception& e) {
    throw DemoFileError(path.string() + ": HDF5 error while writing: " + e.getDetailMsg());
  }
}

namespace {

// What /data says about every demo of the file.
struct FileAttributes {
  bool delta = true;         // robomimic's delta actions, converted to absolute waypoints
  bool upside_down = false;  // frames stored bottom row first (OpenGL)
  std::string instruction, task;
  std::optional<double> control_hz;
};

// LIBERO and robosuite keep the control rate in env_args.env_kwargs.control_freq; our
// files also write it per demo. A rate that is only assumed would let a policy run at
// the wrong speed in closed loop.
std::optional<double> control_rate_of_env_args(const std::string& text) {
  const nlohmann::json args = nlohmann::json::parse(text, nullptr, false);
  if (!args.is_object()) return std::nullopt;
  const nlohmann::json kwargs = args.value("env_kwargs", nlohmann::json::object());
  if (kwargs.is_object() && kwargs.contains("control_freq") && kwargs.at("control_freq").is_number()) {
    return kwargs.at("control_freq").get<double>();
  }
  if (args.contains("control_hz") && args.at("control_hz").is_number()) return args.at("control_hz").get<double>();
  return std::nullopt;
}

FileAttributes file_attributes(Reader& reader, const H5::Group& data) {
  FileAttributes file;
  file.delta = reader.string_attribute(data, "action_convention").value_or("delta") == "delta";
  file.upside_down = reader.string_attribute(data, "macros_image_convention").value_or("") == "opengl";
  file.instruction = reader.string_attribute(data, "instruction").value_or("");
  if (file.instruction.empty()) {
    if (auto info = reader.string_attribute(data, "problem_info")) {
      file.instruction = nlohmann::json::parse(*info).value("language_instruction", "");
    }
  }
  file.task = reader.string_attribute(data, "task").value_or("");
  if (auto env_args = reader.string_attribute(data, "env_args")) file.control_hz = control_rate_of_env_args(*env_args);
  return file;
}

// The demo_<i> groups in index order.
std::vector<std::string> demo_names_of(Reader& reader, const H5::Group& data) {
  std::vector<std::string> names;
  for (hsize_t i = 0; i < data.getNumObjs(); ++i) {
    const std::string name = data.getObjnameByIdx(i);
    if (name.rfind("demo_", 0) == 0) names.push_back(name);
  }
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    return std::stol(a.substr(5)) < std::stol(b.substr(5));
  });
  if (names.empty()) reader.fail("/data holds no demo_<i> groups");
  return names;
}

// The demos /mask/valid holds out of training, each one /data holds.
std::set<std::string> held_out_names(Reader& reader, const std::vector<std::string>& demo_names) {
  std::set<std::string> held_out;
  if (!reader.exists("/mask/valid")) return held_out;
  for (const auto& name : reader.string_list("/mask/valid")) {
    if (std::find(demo_names.begin(), demo_names.end(), name) == demo_names.end()) {
      reader.fail("/mask/valid names " + name + ", which /data does not hold");
    }
    held_out.insert(name);
  }
  return held_out;
}

// One demo's datasets, row-major, as stored.
struct DemoArrays {
  std::size_t n = 0;
  Matrix actions, ee_pos, ee_ori, gripper, joints, objects;
  std::vector<hsize_t> gripper_dims, joint_dims, object_dims;
  std::vector<std::string> object_names;
  Frames agentview, eye_in_hand;
};

DemoArrays read_demo_arrays(Reader& reader, const std::string& base) {
  DemoArrays arrays;
  std::vector<hsize_t> dims;
  arrays.actions = reader.read(base + "/actions", dims);
  if (dims.size() != 2 || dims[1] != 7) reader.fail("dataset " + base + "/actions must be N x 7");
  const std::size_t n = arrays.n = dims[0];
  arrays.ee_pos = reader.read_columns(base + "/obs/ee_pos", n, 3);
  arrays.ee_ori = reader.read_columns(base + "/obs/ee_ori", n, 3);
  arrays.gripper = reader.read(base + "/obs/gripper_states", arrays.gripper_dims);
  if (arrays.gripper_dims.size() != 2 || arrays.gripper_dims[0] != n) {
    reader.fail("dataset " + base + "/obs/gripper_states must have N rows");
  }
  if (reader.exists(base + "/obs/joint_states")) arrays.joints = reader.read(base + "/obs/joint_states", arrays.joint_dims);
  if (reader.exists(base + "/obs/object_state")) {
    arrays.objects = reader.read(base + "/obs/object_state", arrays.object_dims);
    H5::Group obs = reader.file.openGroup(base + "/obs");
    std::stringstream names(reader.string_attribute(obs, "object_names").value_or(""));
    for (std::string item; std::getline(names, item, ',');) arrays.object_names.push_back(item);
  }
  arrays.agentview = reader.frames(base + "/obs/agentview_rgb", n);
  arrays.eye_in_hand = reader.frames(base + "/obs/eye_in_hand_rgb", n);
  return arrays;
}

Observation observation_at(const DemoArrays& arrays, std::size_t i, const FileAttributes& file) {
  Observation o;
  o.instruction = file.instruction;
  for (std::size_t k = 0; k < 3; ++k) {
    o.proprio.end_effector.position[k] = arrays.ee_pos[3 * i + k];
    o.proprio.end_effector.rotation[k] = arrays.ee_ori[3 * i + k];
  }
  o.proprio.gripper = arrays.gripper[arrays.gripper_dims[1] * i];
  if (!arrays.joints.empty()) {
    const auto row = static_cast<std::ptrdiff_t>(arrays.joint_dims[1] * i);
    o.proprio.joint_positions.assign(arrays.joints.begin() + row,
                                     arrays.joints.begin() + row + static_cast<std::ptrdiff_t>(arrays.joint_dims[1]));
  }
  for (std::size_t k = 0; k < arrays.object_names.size() && 6 * (k + 1) <= arrays.object_dims[1]; ++k) {
    ObjectState object;
    object.name = arrays.object_names[k];
    const std::size_t at = arrays.object_dims[1] * i + 6 * k;
    for (std::size_t c = 0; c < 3; ++c) {
      object.pose.position[c] = arrays.objects[at + c];
      object.pose.rotation[c] = arrays.objects[at + 3 + c];
    }
    o.objects.push_back(object);
  }
  if (!arrays.agentview.values.empty()) o.rgb = frame_at(arrays.agentview, i, file.upside_down);
  if (!arrays.eye_in_hand.values.empty()) o.wrist_rgb = frame_at(arrays.eye_in_hand, i, file.upside_down);
  return o;
}

Action action_at(const DemoArrays& arrays, std::size_t i, bool delta) {
  Action a;
  if (delta) {
    // Delta files: the absolute waypoint of step i is the pose observed at i + 1 (the
    // last step holds); robosuite's gripper is -1 open, +1 closed.
    const std::size_t next = std::min(i + 1, arrays.n - 1);
    for (std::size_t k = 0; k < 3; ++k) {
      a.position[k] = arrays.ee_pos[3 * next + k];
      a.rotation[k] = arrays.ee_ori[3 * next + k];
    }
    a.gripper = -arrays.actions[7 * i + 6];
  } else {
    for (std::size_t k = 0; k < 3; ++k) {
      a.position[k] = arrays.actions[7 * i + k];
      a.rotation[k] = arrays.actions[7 * i + 3 + k];
    }
    a.gripper = arrays.actions[7 * i + 6];
  }
  return a;
}

Demo read_demo(Reader& reader, const std::string& name, const FileAttributes& file, bool held_out) {
  const std::string base = "/data/" + name;
  const DemoArrays arrays = read_demo_arrays(reader, base);
  Demo demo;
  demo.task = file.task;
  demo.instruction = file.instruction;
  H5::Group group = reader.file.openGroup(base);
  if (auto spec = reader.string_attribute(group, "episode_spec")) demo.spec = episode_spec_from_json(*spec);
  demo.strategy = reader.string_attribute(group, "strategy").value_or("");
  demo.speed_scale = reader.number_attribute(group, "speed_scale").value_or(1.0);
  demo.held_out = held_out;
  const std::optional<double> control_hz = reader.number_attribute(group, "control_hz");
  if (!control_hz && !file.control_hz) {
    reader.fail("control rate unknown: " + base + " has no control_hz attribute and /data's env_args has no "
                "env_kwargs.control_freq");
  }
  demo.control_hz = control_hz ? *control_hz : *file.control_hz;
  if (!(demo.control_hz > 0) || !std::isfinite(demo.control_hz)) {
    reader.fail(base + ": control rate " + std::to_string(demo.control_hz) + " Hz is not a positive number");
  }
  for (std::size_t i = 0; i < arrays.n; ++i) {
    demo.observations.push_back(observation_at(arrays, i, file));
    demo.actions.push_back(action_at(arrays, i, file.delta));
  }
  demo.convention = ActionConvention::absolute;  // delta files are converted above
  return demo;
}

Dataset read_demo_file_here(const std::filesystem::path& path, const std::function<void(const std::string&)>& on_read) {
  H5::Exception::dontPrint();
  if (!std::filesystem::is_regular_file(path)) throw DemoFileError(path.string() + ": no such file");
  Reader reader{path, {}, on_read, {}};
  try {
    if (!H5::H5File::isHdf5(path.string())) throw DemoFileError(path.string() + ": not an HDF5 file");
    reader.file.openFile(path.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw DemoFileError(path.string() + ": cannot open (truncated or corrupt?): " + e.getDetailMsg());
  }
  try {
    if (!reader.exists("/data")) reader.fail("missing group /data (not a robomimic/LIBERO demonstration file)");
    H5::Group data = reader.file.openGroup("/data");
    const FileAttributes file = file_attributes(reader, data);
    const std::vector<std::string> demo_names = demo_names_of(reader, data);
    const std::set<std::string> held_out = held_out_names(reader, demo_names);
    Dataset dataset;
    for (const auto& name : demo_names) dataset.demos.push_back(read_demo(reader, name, file, held_out.contains(name)));
    return dataset;
  } catch (const H5::Exception& e) {
    reader.fail("HDF5 error while reading " + reader.reading + " (truncated?): " + e.getDetailMsg());
  } catch (const nlohmann::json::exception& e) {
    reader.fail(reader.reading + " is not valid JSON (" + e.what() + ")");
  }
}

// What a child that reads a file says on its pipe: "r <item>" lines as it reads, then
// "e <message>" if the read failed.
struct ChildReport {
  std::string last_item, error;
};

ChildReport parse_report(const std::string& said) {
  ChildReport report;
  std::size_t at = 0;
  while (at < said.size()) {
    if (said.compare(at, 2, "e ") == 0) {
      report.error = said.substr(at + 2);
      break;
    }
    const std::size_t end = said.find('\n', at);
    if (said.compare(at, 2, "r ") == 0) report.last_item = said.substr(at + 2, end == std::string::npos ? end : end - at - 2);
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return report;
}

void say(int fd, const std::string& text) { (void)write_fully(fd, text.data(), text.size()); }

// read_demo_file_here, where any other failure than a DemoFileError (a corrupt
// dimension asking for more memory than there is: std::bad_alloc) is named too, with
// the file and what was being read.
Dataset read_naming_failures(const std::filesystem::path& path, const std::function<void(const std::string&)>& on_read) {
  std::string reading;
  try {
    return read_demo_file_here(path, [&](const std::string& item) {
      reading = item;
      if (on_read) on_read(item);
    });
  } catch (const DemoFileError&) {
    throw;
  } catch (const std::exception& e) {
    throw DemoFileError(path.string() + ": corrupt: " + e.what() + " reading " +
                        (reading.empty() ? "the file's header" : reading));
  }
}

// How long the reading child may take: reading a demo set and writing its copy takes a
// few seconds per 100 MB; libhdf5 in a loop on a broken heap never ends.
double child_read_seconds(const std::filesystem::path& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  return 5.0 + (ec ? 0.0 : 0.5 * static_cast<double>(bytes) / 1e6);
}

// A forked child reads the file and writes what it read as a file of our own writer,
// which this process then reads: a corrupt global heap (a variable-length string)
// makes libhdf5 crash or corrupt memory instead of failing, and a file from outside
// must fail as a named error, not kill the command. The child names on its pipe what
// it reads, so a crash is located. Empty when no child could be made.
std::optional<Dataset> read_through_child(const std::filesystem::path& path) {
  static int reads = 0;
  const double time_limit = child_read_seconds(path);
  const std::filesystem::path copy = std::filesystem::temp_directory_path() /
                                     ("gambench-demo-read-" + std::to_string(::getpid()) + "-" + std::to_string(++reads) + ".hdf5");
  const std::optional<ProcessOutput> child = run_in_child([&](int fd) {
    Dataset dataset;
    try {
      dataset = read_naming_failures(path, [fd](const std::string& item) { say(fd, "r " + item + "\n"); });
    } catch (const std::exception& e) {
      say(fd, std::string("e ") + e.what());
      return 3;
    }
    // What was read may still not be writable: a flipped byte in a string leaves it
    // invalid UTF-8, which JSON refuses.
    try {
      const Demo* first = dataset.demos.empty() ? nullptr : &dataset.demos.front();
      write_demo_file(copy, {first ? first->task : "", first ? first->instruction : "", {}, {}}, dataset);
    } catch (const std::exception& e) {
      say(fd, "e " + path.string() + ": cannot make a clean copy of what was read: " + e.what());
      return 3;
    }
    return 0;
  }, time_limit);
  if (!child) return std::nullopt;
  struct RemoveCopy {
    const std::filesystem::path& file;
    ~RemoveCopy() {
      std::error_code ec;
      std::filesystem::remove(file, ec);
    }
  } remove_copy{copy};
  const ChildReport report = parse_report(child->out);
  const std::string item = report.last_item.empty() ? "the file's header" : report.last_item;
  if (child->timed_out) {
    throw DemoFileError(path.string() + ": corrupt: libhdf5 did not finish reading " + item + " in " +
                        std::to_string(static_cast<int>(time_limit)) + " s (a loop in a broken heap?); the reader was killed");
  }
  if (child->signal != 0) {
    throw DemoFileError(path.string() + ": corrupt: libhdf5 crashed (" + ::strsignal(child->signal) + ") reading " + item);
  }
  if (!report.error.empty()) throw DemoFileError(report.error);
  if (child->exit_code != 0) {
    throw DemoFileError(path.string() + ": the child reading it ended with exit code " + std::to_string(child->exit_code));
  }
  // The copy holds the same demos, renumbered, with values through float32 as every
  // file of ours stores them.
  return read_demo_file_here(copy, {});
}

}  // namespace

Dataset read_demo_file(const std::filesystem::path& path) {
  if (auto dataset = read_through_child(path)) return std::move(*dataset);
  return read_naming_failures(path, {});
}

}  // namespace gambench::host
