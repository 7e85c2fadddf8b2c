#pragma once
// The binary layout of VTK XML files that ParaView and VTK read natively: arrays written as
// format="appended" into one <AppendedData encoding="raw"> block at the end of the file,
// each compressed with zlib as vtkZLibDataCompressor does (header_type UInt64):
//   [number of blocks][uncompressed block size][uncompressed size of the last block, 0 if
//   full][compressed size of each block]...  then the compressed blocks,
// every header word a little-endian UInt64 (VTK file format, "Compressed data").
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace grancal::io::vtk_appended {

inline constexpr std::size_t block_size = 1 << 15;  // 32 KiB, VTK's default

// Compresses `bytes` bytes into one appended array (header + blocks).
std::string compress(const void* data, std::size_t bytes);

// The uncompressed bytes of the array at `offset` of the appended block; throws
// grancal::Error naming `where` for a truncated or corrupt array.
std::vector<unsigned char> decompress(std::string_view appended, std::uint64_t offset, const std::string& where);

// A file's XML (the AppendedData element removed, so an XML parser can read it) and the raw
// bytes after the '_' that starts the appended block. Without AppendedData, xml is the whole
// content and appended is empty.
struct Split {
  std::string xml;
  std::string appended;
};
Split split(const std::string& content);

// Little-endian host check: grancal writes byte_order="LittleEndian" and refuses other hosts.
bool host_is_little_endian();

}  // namespace grancal::io::vtk_appended
