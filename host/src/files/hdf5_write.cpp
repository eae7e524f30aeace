#include "files/hdf5_write.hpp"

#include <algorithm>
#include <array>
#include <vector>
#include <gambench/atomic_write.hpp>

namespace gambench::host::hdf5 {

void write_file(const std::filesystem::path& path, const std::function<void(H5::H5File&)>& fill) {
  H5::FileAccPropList in_memory;
  in_memory.setCore(1 << 20, /*backing_store=*/false);
  std::string image;
  {
    H5::H5File file(path.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, in_memory);
    fill(file);
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size < 0) throw H5::FileIException("H5Fget_file_image", "cannot take the image of " + path.string());
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file.getId(), image.data(), image.size()) != size) {
      throw H5::FileIException("H5Fget_file_image", "cannot take the image of " + path.string());
    }
  }
  write_file_atomically(path, image);
}

void write_string_attribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value);
}

void write_number_attribute(H5::H5Object& object, const std::string& name, double value) {
  object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_DOUBLE, &value);
}

void write_integer_attribute(H5::H5Object& object, const std::string& name, std::int64_t value) {
  object.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT64, &value);
}

void write_string_list(H5::Group& group, const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& value : values) width = std::max(width, value.size());
  std::string packed(width * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) packed.replace(i * width, values[i].size(), values[i]);
  const H5::StrType type(H5::PredType::C_S1, width);
  type.setStrpad(H5T_STR_NULLPAD);
  const hsize_t count = values.size();
  group.createDataSet(name, type, H5::DataSpace(1, &count)).write(packed.data(), type);
}

void write_dataset(H5::Group& group, const std::string& name, const std::vector<hsize_t>& dims, const void* data,
                   const H5::PredType& memory, const H5::PredType& stored, Storage storage) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DSetCreatPropList properties;
  if (dims.size() == 4) {
    const std::array<hsize_t, 4> chunk = {1, dims[1], dims[2], dims[3]};
    properties.setChunk(4, chunk.data());
    properties.setDeflate(4);
  } else if (storage == Storage::compressed && !dims.empty() &&
             std::all_of(dims.begin(), dims.end(), [](hsize_t d) { return d > 0; })) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], 1024);  // rows per chunk
    properties.setChunk(static_cast<int>(chunk.size()), chunk.data());
    properties.setShuffle();
    properties.setDeflate(6);
  }
  group.createDataSet(name, stored, space, properties).write(data, memory);
}

}  // namespace gambench::host::hdf5
