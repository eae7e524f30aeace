#pragma once

// Small writers for HDF5 attributes and datasets, shared by every file the host writes
// (demonstrations, chunk records). An H5File is a Group, so both take either.

#include <H5Cpp.h>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gambench::host::hdf5 {

// Builds an HDF5 file in memory (`fill` writes its contents), then writes it to `path`
// all or nothing. libhdf5 writing to disk itself loses the reason of a failed write (a
// full disk shows only as "H5Dclose failed" from a destructor, and a half-written file
// was renamed into place); one checked write names it and keeps what was there.
// H5::Exception from `fill` passes through; a failed write throws std::runtime_error.
void write_file(const std::filesystem::path& path, const std::function<void(H5::H5File&)>& fill);

void write_string_attribute(H5::H5Object& object, const std::string& name, const std::string& value);
void write_number_attribute(H5::H5Object& object, const std::string& name, double value);
void write_integer_attribute(H5::H5Object& object, const std::string& name, std::int64_t value);

// A 1-D dataset of fixed-length strings, as numpy writes an array of dtype "S"
// (robomimic's mask/<filter> lists of demo names).
void write_string_list(H5::Group& group, const std::string& name, const std::vector<std::string>& values);

// How a dataset is laid out on disk. Four-dimensional datasets (frames) are always
// chunked one frame at a time and compressed; `compressed` also shuffles and deflates
// any other (a file kept in a results folder).
enum class Storage { plain, compressed };

// `stored` is the type on disk, `memory` the type of `data`.
void write_dataset(H5::Group& group, const std::string& name, const std::vector<hsize_t>& dims, const void* data,
                   const H5::PredType& memory, const H5::PredType& stored, Storage storage = Storage::plain);

}  // namespace gambench::host::hdf5
