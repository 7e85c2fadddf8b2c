#include "grancal/io/vtk_appended.hpp"

#include <bit>
#include <cstring>
#include <fmt/format.h>
#include <zlib.h>

#include "grancal/core/error.hpp"

namespace grancal::io::vtk_appended {

bool host_is_little_endian() { return std::endian::native == std::endian::little; }

namespace {

void put_u64(std::string& out, std::uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  out.append(b, 8);
}

std::uint64_t get_u64(std::string_view data, std::uint64_t at, const std::string& where) {
  if (at + 8 > data.size()) throw Error(where + ": the appended data ends inside an array header");
  std::uint64_t v = 0;
  std::memcpy(&v, data.data() + at, 8);
  return v;
}

}  // namespace

std::string compress(const void* data, std::size_t bytes) {
  if (!host_is_little_endian()) throw Error("VTK binary output: only little-endian hosts are supported (write ASCII)");
  const auto* in = static_cast<const unsigned char*>(data);
  const std::size_t full = bytes / block_size, last = bytes % block_size;
  const std::size_t blocks = full + (last > 0 ? 1 : 0);
  std::vector<std::string> packed(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t size = (b + 1 == blocks && last > 0) ? last : block_size;
    uLongf out_size = compressBound(static_cast<uLong>(size));
    packed[b].resize(out_size);
    if (compress2(reinterpret_cast<Bytef*>(packed[b].data()), &out_size, in + b * block_size, static_cast<uLong>(size),
                  Z_DEFAULT_COMPRESSION) != Z_OK)
      throw Error("VTK binary output: zlib compression failed");
    packed[b].resize(out_size);
  }
  std::string out;
  put_u64(out, blocks);
  put_u64(out, block_size);
  put_u64(out, last);
  for (const std::string& p : packed) put_u64(out, p.size());
  for (const std::string& p : packed) out += p;
  return out;
}

std::vector<unsigned char> decompress(std::string_view data, std::uint64_t offset, const std::string& where) {
  if (offset > data.size()) throw Error(fmt::format("{}: array offset {} is past the appended data ({} bytes)", where, offset, data.size()));
  const std::uint64_t blocks = get_u64(data, offset, where);
  const std::uint64_t size = get_u64(data, offset + 8, where);
  const std::uint64_t last = get_u64(data, offset + 16, where);
  if (blocks > (data.size() - offset) / 8 || (blocks > 0 && (size == 0 || size > (1u << 30)) ) || last > size)
    throw Error(fmt::format("{}: corrupt compressed array header ({} blocks of {} bytes, last {})", where, blocks, size, last));
  std::uint64_t at = offset + 24 + 8 * blocks;
  std::vector<unsigned char> out;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t packed = get_u64(data, offset + 24 + 8 * b, where);
    const std::uint64_t expected = (b + 1 == blocks && last > 0) ? last : size;
    if (at > data.size() || packed > data.size() - at)
      throw Error(fmt::format("{}: compressed block {} runs past the end of the file", where, b));
    const std::size_t start = out.size();
    out.resize(start + expected);
    uLongf got = static_cast<uLongf>(expected);
    if (uncompress(out.data() + start, &got, reinterpret_cast<const Bytef*>(data.data() + at), static_cast<uLong>(packed)) != Z_OK ||
        got != expected)
      throw Error(fmt::format("{}: compressed block {} does not inflate to {} bytes (corrupt data)", where, b, expected));
    at += packed;
  }
  return out;
}

Split split(const std::string& content) {
  Split s;
  const std::size_t tag = content.find("<AppendedData");
  if (tag == std::string::npos) {
    s.xml = content;
    return s;
  }
  const std::size_t close = content.find('>', tag);
  const std::size_t underscore = close == std::string::npos ? std::string::npos : content.find('_', close);
  if (underscore == std::string::npos) throw Error("VTK file: <AppendedData> without the '_' that starts its data");
  const std::size_t end = content.rfind("</AppendedData>");
  s.appended = content.substr(underscore + 1, end == std::string::npos || end < underscore ? std::string::npos : end - underscore - 1);
  s.xml = content.substr(0, tag) + "</VTKFile>\n";
  return s;
}

}  // namespace grancal::io::vtk_appended
