#include "files/gzip_file.hpp"

#include <climits>
#include <memory>
#include <stdexcept>

#include <zlib.h>

#include <gambench/atomic_write.hpp>

namespace gambench::host {
namespace {

constexpr int kGzipWindowBits = 15 + 16;  // zlib's "gzip wrapper" flag on the largest window
constexpr int kMemoryLevel = 8;           // zlib's default

struct GzFileCloser {
  void operator()(gzFile file) const noexcept { gzclose(file); }
};

}  // namespace

std::string gzip_compress(std::string_view contents) {
  z_stream stream{};
  if (deflateInit2(&stream, Z_BEST_COMPRESSION, Z_DEFLATED, kGzipWindowBits, kMemoryLevel, Z_DEFAULT_STRATEGY) !=
      Z_OK) {
    throw std::runtime_error("gzip: cannot start the compressor");
  }
  std::string out(deflateBound(&stream, contents.size()), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(contents.data()));
  stream.avail_in = static_cast<uInt>(contents.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&stream, Z_FINISH);
  const std::size_t written = stream.total_out;
  deflateEnd(&stream);
  if (status != Z_STREAM_END) throw std::runtime_error("gzip: compression did not finish");
  out.resize(written);
  return out;
}

void write_gzip_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  if (contents.size() > UINT_MAX) throw std::runtime_error(path.string() + ": over 4 GiB, too large to compress");
  write_file_atomically(path, gzip_compress(contents));
}

std::string read_gzip_file(const std::filesystem::path& path) {
  const std::unique_ptr<gzFile_s, GzFileCloser> file(gzopen(path.c_str(), "rb"));
  if (!file) throw std::runtime_error(path.string() + ": cannot be read");
  std::string contents;
  char buffer[1 << 16];
  for (;;) {
    const int read = gzread(file.get(), buffer, sizeof buffer);
    if (read < 0) {
      int code = 0;
      throw std::runtime_error(path.string() + ": corrupt gzip file (" + gzerror(file.get(), &code) + ")");
    }
    if (read == 0) break;
    contents.append(buffer, static_cast<std::size_t>(read));
  }
  // gzread stops quietly at a truncated stream; gzerror still reports it.
  int code = Z_OK;
  const char* message = gzerror(file.get(), &code);
  if (code != Z_OK && code != Z_STREAM_END) {
    throw std::runtime_error(path.string() + ": corrupt gzip file (" + message + ")");
  }
  return contents;
}

}  // namespace gambench::host
