#include "renderer/scene/text_file.hpp"

#include "renderer/core/errors.hpp"

#include <fmt/format.h>
#include <lzma.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace oqbench {
namespace {

bool ends_with_xz(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".xz";
}

const char* lzma_message(lzma_ret r) {
  switch (r) {
    case LZMA_MEM_ERROR: return "out of memory";
    case LZMA_FORMAT_ERROR: return "not in xz format";
    case LZMA_OPTIONS_ERROR: return "unsupported xz options";
    case LZMA_DATA_ERROR: return "corrupt xz data";
    case LZMA_BUF_ERROR: return "truncated xz data";
    case LZMA_UNSUPPORTED_CHECK: return "unsupported xz integrity check";
    default: return "xz decoder error";
  }
}

}  // namespace

std::string decompress_xz(std::string_view compressed, const std::string& what) {
  lzma_stream strm = LZMA_STREAM_INIT;
  if (lzma_ret r = lzma_stream_decoder(&strm, UINT64_MAX, LZMA_CONCATENATED); r != LZMA_OK)
    throw InputError(fmt::format("{}: {}", what, lzma_message(r)));
  struct Guard {
    lzma_stream* s;
    ~Guard() { lzma_end(s); }
  } guard{&strm};

  std::string out;
  out.resize(std::max<std::size_t>(compressed.size() * 8, 1 << 16));
  strm.next_in = reinterpret_cast<const std::uint8_t*>(compressed.data());
  strm.avail_in = compressed.size();
  std::size_t produced = 0;
  for (;;) {
    if (produced == out.size()) out.resize(out.size() * 2);
    strm.next_out = reinterpret_cast<std::uint8_t*>(out.data() + produced);
    strm.avail_out = out.size() - produced;
    // All input is there at once, so LZMA_FINISH from the start.
    const lzma_ret r = lzma_code(&strm, LZMA_FINISH);
    produced = out.size() - strm.avail_out;
    if (r == LZMA_STREAM_END) break;
    if (r != LZMA_OK) throw InputError(fmt::format("{}: {}", what, lzma_message(r)));
  }
  out.resize(produced);
  return out;
}

std::string read_text_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  // A path the file system cannot resolve (a symlink loop, a file used as a folder, no permission).
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError(fmt::format("{}: cannot be read: {}", name, ec.message()));
  if (!std::filesystem::exists(status)) throw InputError(fmt::format("{}: file not found", name));
  if (std::filesystem::is_directory(status)) throw InputError(fmt::format("{}: is a directory, not a file", name));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0 && in) {
    bytes.resize(std::size_t(size));
    in.read(bytes.data(), size);
  } else {
    in.clear();  // not seekable (a pipe): read it as a stream
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (in.bad() || (size > 0 && in.gcount() != size))
    throw InputError(fmt::format("{}: read error: {}", name, std::strerror(errno)));
  return ends_with_xz(path) ? decompress_xz(bytes, name) : bytes;
}

}  // namespace oqbench
