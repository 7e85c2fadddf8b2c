#include "grancal/io/vtk.hpp"

#include <charconv>
#include <fmt/format.h>
#include <ostream>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/io/xml.hpp"

namespace grancal::io {

namespace {

// ------------------------------------------------------------------ writing

void write_header(std::ostream& out) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n";
}

void write_time(std::ostream& out, double time) {
  out << "    <FieldData>\n"
         "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
      << fmt::format("{:.17g}", time) << "</DataArray>\n    </FieldData>\n";
}

void write_vectors(std::ostream& out, const char* name, const std::vector<Vec3>& values) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& v : values) out << fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x, v.y, v.z);
  out << "        </DataArray>\n";
}

template <typename T>
void write_scalars(std::ostream& out, const char* vtk_type, const char* name, const std::vector<T>& values) {
  out << "        <DataArray type=\"" << vtk_type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const T& v : values) {
    if constexpr (std::is_floating_point_v<T>) out << fmt::format("{:.17g}\n", v);
    else out << v << '\n';
  }
  out << "        </DataArray>\n";
}

void write_points(std::ostream& out, const std::vector<Vec3>& points) {
  out << "      <Points>\n";
  write_vectors(out, "Points", points);
  out << "      </Points>\n";
}

// Cells of `per_cell` consecutive indices each (Verts: 1, Polys: 3).
void write_cells(std::ostream& out, const char* section, const std::vector<std::int64_t>& connectivity, int per_cell) {
  out << "      <" << section << ">\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::int64_t c : connectivity) out << c << '\n';
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 1; k * static_cast<std::size_t>(per_cell) <= connectivity.size(); ++k) out << k * per_cell << '\n';
  out << "        </DataArray>\n      </" << section << ">\n";
}

void write_footer(std::ostream& out) { out << "    </Piece>\n  </PolyData>\n</VTKFile>\n"; }

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// ------------------------------------------------------------------ reading

struct ArrayText {
  const xml::Element* element = nullptr;
  int components = 1;
};

std::string file_of(const std::filesystem::path& p) { return p.string(); }

[[noreturn]] void fail_at(const std::filesystem::path& path, int line, const std::string& what) {
  throw InputError({file_of(path), line, 0}, what);
}

std::vector<double> parse_numbers(const std::filesystem::path& path, const xml::Element& array) {
  const std::string format = array.attribute("format").value_or("ascii");
  if (format != "ascii") {
    fail_at(path, array.line, "DataArray '" + array.attribute("Name").value_or("?") + "' has format '" + format +
                                  "'; only ascii is supported (grancal writes ascii)");
  }
  std::vector<double> values;
  const char* p = array.text.data();
  const char* end = p + array.text.size();
  int line = array.text_line > 0 ? array.text_line : array.line;
  for (;;) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) {
      if (*p == '\n') ++line;
      ++p;
    }
    if (p >= end) break;
    double v = 0;
    auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc()) {
      const char* stop = p;
      while (stop < end && *stop != ' ' && *stop != '\n' && *stop != '\t' && *stop != '\r') ++stop;
      fail_at(path, line, "DataArray '" + array.attribute("Name").value_or("?") + "': expected a number, found '" +
                              std::string(p, stop) + "'");
    }
    values.push_back(v);
    p = next;
  }
  return values;
}

std::size_t parse_count(const std::filesystem::path& path, const xml::Element& e, const char* key) {
  const auto text = e.attribute(key);
  if (!text) fail_at(path, e.line, std::string("<") + e.name + "> lacks the attribute " + key);
  std::size_t n = 0;
  auto [next, ec] = std::from_chars(text->data(), text->data() + text->size(), n);
  if (ec != std::errc() || next != text->data() + text->size()) {
    fail_at(path, e.line, std::string(key) + "=\"" + *text + "\" is not a non-negative integer");
  }
  return n;
}

// Values of one array, checked to hold `points * components` numbers.
std::vector<double> read_array(const std::filesystem::path& path, const xml::Element& array, std::size_t points,
                               int components) {
  const std::string name = array.attribute("Name").value_or("?");
  const int declared = array.attribute("NumberOfComponents") ? static_cast<int>(parse_count(path, array, "NumberOfComponents")) : 1;
  if (declared != components) {
    fail_at(path, array.line, fmt::format("DataArray '{}' has {} components, expected {}", name, declared, components));
  }
  std::vector<double> values = parse_numbers(path, array);
  if (values.size() != points * static_cast<std::size_t>(components)) {
    fail_at(path, array.line, fmt::format("DataArray '{}' holds {} values, expected {} ({} points x {} components, "
                                          "NumberOfPoints of the Piece)",
                                          name, values.size(), points * static_cast<std::size_t>(components), points,
                                          components));
  }
  return values;
}

std::vector<Vec3> to_vectors(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

const xml::Element* named_array(const xml::Element* section, const std::string& name) {
  if (section == nullptr) return nullptr;
  for (const xml::Element* a : section->children_named("DataArray")) {
    if (a->attribute("Name").value_or("") == name) return a;
  }
  return nullptr;
}

const xml::Element& require_child(const std::filesystem::path& path, const xml::Element& parent, const char* name) {
  const xml::Element* c = parent.child(name);
  if (c == nullptr) fail_at(path, parent.line, std::string("<") + parent.name + "> has no <" + name + "> element");
  return *c;
}

const xml::Element& polydata_piece(const std::filesystem::path& path, const xml::Element& root) {
  if (root.name != "VTKFile" || root.attribute("type").value_or("") != "PolyData") {
    fail_at(path, root.line, "expected <VTKFile type=\"PolyData\"> (a .vtp file)");
  }
  const xml::Element& poly = require_child(path, root, "PolyData");
  const auto pieces = poly.children_named("Piece");
  if (pieces.size() != 1) fail_at(path, poly.line, fmt::format("expected exactly one <Piece>, found {}", pieces.size()));
  return *pieces.front();
}

double read_time(const std::filesystem::path& path, const xml::Element& root) {
  const xml::Element* field = root.child("PolyData") ? root.child("PolyData")->child("FieldData") : nullptr;
  const xml::Element* t = named_array(field, "TimeValue");
  if (t == nullptr) return 0.0;
  const auto v = parse_numbers(path, *t);
  if (v.size() != 1) fail_at(path, t->line, "FieldData TimeValue must hold one number");
  return v.front();
}

}  // namespace

void write_snapshot_vtp(const std::filesystem::path& path, const Snapshot& s) {
  validate(s, path.string());
  write_file_atomically(path, [&](std::ostream& out) {
    write_header(out);
    write_time(out, s.time);
    out << fmt::format("    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                       s.size());
    out << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    write_scalars(out, "Int64", "id", s.id);
    write_scalars(out, "Int32", "type", s.type);
    write_scalars(out, "Float64", "radius", s.radius);
    write_vectors(out, "velocity", s.velocity);
    if (s.has_omega()) write_vectors(out, "angular_velocity", s.omega);
    if (s.has_force()) write_vectors(out, "force", s.force);
    out << "      </PointData>\n";
    write_points(out, s.position);
    std::vector<std::int64_t> verts(s.size());
    for (std::size_t i = 0; i < verts.size(); ++i) verts[i] = static_cast<std::int64_t>(i);
    write_cells(out, "Verts", verts, 1);
    write_footer(out);
  });
}

void write_mesh_vtp(const std::filesystem::path& path, const TriangleMeshView& mesh, double time) {
  std::vector<std::int64_t> connectivity;
  connectivity.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    for (int k : t) {
      if (k < 0 || static_cast<std::size_t>(k) >= mesh.vertices.size()) {
        throw Error(fmt::format("{}: triangle refers to vertex {}, the mesh has {}", path.string(), k,
                                mesh.vertices.size()));
      }
      connectivity.push_back(k);
    }
  }
  write_file_atomically(path, [&](std::ostream& out) {
    write_header(out);
    write_time(out, time);
    out << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                       mesh.vertices.size(), mesh.triangles.size());
    write_points(out, mesh.vertices);
    write_cells(out, "Polys", connectivity, 3);
    write_footer(out);
  });
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    for (const PvdEntry& e : entries) {
      out << fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"{}\" part=\"{}\" file=\"{}\"/>\n", e.time,
                         xml_escape(e.group), e.part, xml_escape(e.file));
    }
    out << "  </Collection>\n</VTKFile>\n";
  });
}

Snapshot read_snapshot_vtp(const std::filesystem::path& path) {
  const auto root = xml::parse_file(path.string());
  const xml::Element& piece = polydata_piece(path, *root);
  const std::size_t n = parse_count(path, piece, "NumberOfPoints");
  const xml::Element& points = require_child(path, piece, "Points");
  const auto point_arrays = points.children_named("DataArray");
  if (point_arrays.size() != 1) fail_at(path, points.line, "<Points> must hold exactly one DataArray");
  const xml::Element* data = piece.child("PointData");

  Snapshot s;
  s.time = read_time(path, *root);
  s.position = to_vectors(read_array(path, *point_arrays.front(), n, 3));
  const xml::Element* radius = named_array(data, "radius");
  if (radius == nullptr) fail_at(path, data ? data->line : piece.line, "no PointData array named 'radius'");
  s.radius = read_array(path, *radius, n, 1);
  if (const xml::Element* a = named_array(data, "id")) {
    for (double v : read_array(path, *a, n, 1)) s.id.push_back(static_cast<std::int64_t>(v));
  } else {
    for (std::size_t i = 0; i < n; ++i) s.id.push_back(static_cast<std::int64_t>(i));
  }
  if (const xml::Element* a = named_array(data, "type")) {
    for (double v : read_array(path, *a, n, 1)) s.type.push_back(static_cast<int>(v));
  } else {
    s.type.assign(n, 1);
  }
  if (const xml::Element* a = named_array(data, "velocity")) s.velocity = to_vectors(read_array(path, *a, n, 3));
  else s.velocity.assign(n, Vec3{});
  if (const xml::Element* a = named_array(data, "angular_velocity")) s.omega = to_vectors(read_array(path, *a, n, 3));
  if (const xml::Element* a = named_array(data, "force")) s.force = to_vectors(read_array(path, *a, n, 3));
  validate(s, path.string());
  return s;
}

std::vector<PvdEntry> read_pvd(const std::filesystem::path& path) {
  const auto root = xml::parse_file(path.string());
  if (root->name != "VTKFile" || root->attribute("type").value_or("") != "Collection") {
    fail_at(path, root->line, "expected <VTKFile type=\"Collection\"> (a .pvd file)");
  }
  const xml::Element& collection = require_child(path, *root, "Collection");
  std::vector<PvdEntry> entries;
  for (const xml::Element* d : collection.children_named("DataSet")) {
    PvdEntry e;
    const auto file = d->attribute("file");
    if (!file || file->empty()) fail_at(path, d->line, "<DataSet> lacks the attribute file");
    const std::string t = d->attribute("timestep").value_or("0");
    auto [next, ec] = std::from_chars(t.data(), t.data() + t.size(), e.time);
    if (ec != std::errc() || next != t.data() + t.size()) fail_at(path, d->line, "timestep=\"" + t + "\" is not a number");
    e.group = d->attribute("group").value_or("");
    if (d->attribute("part")) e.part = static_cast<int>(parse_count(path, *d, "part"));
    const std::filesystem::path f(*file);
    e.file = (f.is_absolute() ? f : path.parent_path() / f).string();
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace grancal::io
