// gzip files: the recorded episodes of a results folder are written compressed (JSON
// lines compress about tenfold) and read back through one reader.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace gambench::host {

// `contents` as gzip bytes. Deterministic: the header holds no name and no time, so
// the same contents give the same bytes on every machine with the same zlib.
std::string gzip_compress(std::string_view contents);

// `contents` gzip-compressed as the file `path`, all or nothing.
void write_gzip_file_atomically(const std::filesystem::path& path, std::string_view contents);

// The uncompressed contents of `path`: a gzip file, or a plain file as it is (zlib reads
// both, so folders written before the compression still read). Throws
// std::runtime_error naming the file when it cannot be opened or is corrupt.
std::string read_gzip_file(const std::filesystem::path& path);

}  // namespace gambench::host
