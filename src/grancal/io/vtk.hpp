#pragma once
// VTK XML output for ParaView and the readers grancal's own tools use to load it back.
//   .vtp  PolyData: particles as Points + Verts with PointData arrays id, type, radius,
//         velocity, angular_velocity, force (the last two only when known), and the time as
//         FieldData "TimeValue"; or a triangle mesh as Points + Polys.
//   .pvd  Collection: (time, file) entries, optionally with group and part attributes so
//         that particles and meshes of one run share one collection.
// Files are written through grancal::write_file_atomically, as binary (the arrays appended
// and zlib-compressed, vtk_appended.hpp: what ParaView writes itself) or as ASCII; the time
// FieldData is ASCII in both.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "grancal/core/vec3.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::io {

enum class VtkFormat { binary, ascii };

void write_snapshot_vtp(const std::filesystem::path& path, const Snapshot& snapshot, VtkFormat format = VtkFormat::binary);

struct TriangleMeshView {
  const std::vector<Vec3>& vertices;
  const std::vector<std::array<int, 3>>& triangles;  // indices into vertices
};
void write_mesh_vtp(const std::filesystem::path& path, const TriangleMeshView& mesh, double time = 0.0,
                    VtkFormat format = VtkFormat::binary);

struct PvdEntry {
  double time = 0;
  std::string file;   // as written in the collection (usually relative to the .pvd)
  std::string group;  // empty when absent
  int part = 0;
};
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

// Reads a .vtp written by write_snapshot_vtp (or any PolyData with those PointData names,
// ASCII or appended raw zlib-compressed / uncompressed): Points and the arrays id, type,
// radius, velocity, angular_velocity, force. Absent id/type default to 0..N-1 / 1, absent
// velocity to zero; radius is required. Throws grancal::InputError (file:line) for a missing
// array, a count that does not match NumberOfPoints, unparsable numbers, inline base64
// ("binary") arrays, corrupt compressed data.
Snapshot read_snapshot_vtp(const std::filesystem::path& path);

// Reads a .pvd collection. Entry files are returned resolved against the .pvd's folder.
std::vector<PvdEntry> read_pvd(const std::filesystem::path& path);

}  // namespace grancal::io
