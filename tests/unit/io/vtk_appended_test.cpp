// The appended, zlib-compressed array layout: round trips, the header VTK expects, errors.
#include "grancal/io/vtk_appended.hpp"

#include <cstring>
#include <gtest/gtest.h>
#include <vector>

#include "grancal/core/error.hpp"

namespace grancal::io::vtk_appended {
namespace {

std::uint64_t word(const std::string& s, std::size_t k) {
  std::uint64_t v = 0;
  std::memcpy(&v, s.data() + 8 * k, 8);
  return v;
}

TEST(VtkAppended, RoundTripAcrossBlocksWithVtkHeader) {
  std::vector<double> x(10000);  // 80000 bytes: two full 32 KiB blocks and a partial one
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.001 * static_cast<double>(i * i % 977);
  const std::string packed = compress(x.data(), x.size() * sizeof(double));
  EXPECT_EQ(word(packed, 0), 3u);            // blocks
  EXPECT_EQ(word(packed, 1), block_size);    // uncompressed block size
  EXPECT_EQ(word(packed, 2), 80000u - 2 * block_size);  // the last, partial block
  std::uint64_t sum = 0;
  for (std::size_t b = 0; b < 3; ++b) sum += word(packed, 3 + b);
  EXPECT_EQ(packed.size(), 8 * 6 + sum);     // header then exactly the blocks
  const std::string block = "junk" + packed;  // at an offset, as in a file
  const std::vector<unsigned char> back = decompress(block, 4, "test");
  ASSERT_EQ(back.size(), x.size() * sizeof(double));
  EXPECT_EQ(std::memcmp(back.data(), x.data(), back.size()), 0);
}

TEST(VtkAppended, EmptyArrayAndExactBlocks) {
  const std::string empty = compress(nullptr, 0);
  EXPECT_EQ(word(empty, 0), 0u);
  EXPECT_TRUE(decompress(empty, 0, "empty").empty());
  std::vector<unsigned char> full(block_size, 7);
  const std::string one = compress(full.data(), full.size());
  EXPECT_EQ(word(one, 0), 1u);
  EXPECT_EQ(word(one, 2), 0u);  // no partial block
  EXPECT_EQ(decompress(one, 0, "full"), full);
}

TEST(VtkAppended, CorruptOrTruncatedDataIsAnError) {
  std::vector<double> x(100, 1.5);
  std::string packed = compress(x.data(), x.size() * sizeof(double));
  EXPECT_THROW(decompress(packed.substr(0, 20), 0, "short header"), Error);
  EXPECT_THROW(decompress(packed.substr(0, packed.size() - 3), 0, "short block"), Error);
  EXPECT_THROW(decompress(packed, packed.size() + 1, "offset"), Error);
  packed[packed.size() - 2] = static_cast<char>(packed[packed.size() - 2] ^ 0x33);  // the adler32 checksum
  EXPECT_THROW(decompress(packed, 0, "checksum"), Error);
}

TEST(VtkAppended, SplitSeparatesTheXmlFromTheRawBytes) {
  const std::string raw("\x00<\x01>_", 5);
  const std::string file = "<VTKFile>\n<PolyData/>\n  <AppendedData encoding=\"raw\">\n   _" + raw + "\n  </AppendedData>\n</VTKFile>\n";
  const Split s = split(file);
  EXPECT_EQ(s.xml, "<VTKFile>\n<PolyData/>\n  </VTKFile>\n");
  EXPECT_EQ(s.appended, raw + "\n  ");
  const Split none = split("<VTKFile/>");
  EXPECT_EQ(none.xml, "<VTKFile/>");
  EXPECT_TRUE(none.appended.empty());
}

}  // namespace
}  // namespace grancal::io::vtk_appended
