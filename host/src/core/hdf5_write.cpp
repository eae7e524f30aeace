#include "core/hdf5_write.hpp"

#include <algorithm>
#include <array>

namespace gambench::host::hdf5 {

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
                   const H5::PredType& memory, const H5::PredType& stored) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DSetCreatPropList properties;
  if (dims.size() == 4) {
    const std::array<hsize_t, 4> chunk = {1, dims[1], dims[2], dims[3]};
    properties.setChunk(4, chunk.data());
    properties.setDeflate(4);
  }
  group.createDataSet(name, stored, space, properties).write(data, memory);
}

}  // namespace gambench::host::hdf5
