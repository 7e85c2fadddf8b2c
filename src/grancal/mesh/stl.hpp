#pragma once
// STL files, ASCII and binary. The format is detected from the content, never from the
// extension:
//   - binary when the file is at least 84 bytes and its size is exactly 84 + 50 n, n being
//     the little-endian triangle count at byte 80;
//   - otherwise ASCII when it begins (after white space) with the keyword "solid" and its
//     first 512 bytes hold no NUL byte;
//   - otherwise it is treated as a malformed binary file (too short, or a triangle count
//     that does not match the size).
// Errors are InputError naming the file and, for ASCII, the line.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "grancal/mesh/transform.hpp"
#include "grancal/mesh/triangle_mesh.hpp"

namespace grancal::mesh {

enum class StlFormat { ascii, binary };

struct StlContents {
  TriangleSoup triangles;  // as stored in the file (facet normals are ignored)
  StlFormat format = StlFormat::binary;
  std::string name;  // ASCII: the name after the first "solid"; binary: empty
};

// Parses STL content already in memory; `file` is used in error messages.
StlContents parse_stl(std::string_view content, const std::string& file);
// Reads and parses a file.
StlContents read_stl_triangles(const std::filesystem::path& path);

struct LoadedStl {
  TriangleMesh mesh;
  StlFormat format = StlFormat::binary;
  std::size_t triangles_in_file = 0;
};

// Reads the file, applies the load transform (scale, translate, rotate), welds vertices and
// drops degenerate (zero-area) triangles, logging a warning that counts them.
LoadedStl load_stl(const std::filesystem::path& path, const LoadTransform& transform = {},
                   const MeshBuildOptions& options = {});
// load_stl(...).mesh
TriangleMesh read_stl(const std::filesystem::path& path, const LoadTransform& transform = {},
                      const MeshBuildOptions& options = {});

// Writes the triangles atomically; facet normals follow the right-hand rule of the vertex order.
// ASCII coordinates are written with round-trip precision; binary ones as 32-bit floats.
void write_stl(const std::filesystem::path& path, std::span<const TriangleVertices> triangles, StlFormat format,
               std::string_view solid_name = "grancal");
void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh, StlFormat format,
               std::string_view solid_name = "grancal");

std::string_view to_string(StlFormat format);

}  // namespace grancal::mesh
