#include "grancal/io/vtk.hpp"

#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <fmt/format.h>
#include <ostream>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/io/vtk_appended.hpp"
#include "grancal/io/xml.hpp"

namespace grancal::io {

namespace {

// ------------------------------------------------------------------ writing

// Where the arrays of one file go: inline ASCII text, or compressed into the appended block.
struct ArrayWriter {
  VtkFormat format;
  std::string appended;

  void header(std::ostream& out) const {
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\""
        << (format == VtkFormat::binary ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n  <PolyData>\n";
  }

  template <typename T>
  void array(std::ostream& out, const char* vtk_type, const char* name, int components, const std::vector<T>& values) {
    out << "        <DataArray type=\"" << vtk_type << "\" Name=\"" << name << "\"";
    if (components != 1) out << " NumberOfComponents=\"" << components << "\"";
    if (format == VtkFormat::binary) {
      out << " format=\"appended\" offset=\"" << appended.size() << "\"/>\n";
      appended += vtk_appended::compress(values.data(), values.size() * sizeof(T));
      return;
    }
    out << " format=\"ascii\">\n";
    for (std::size_t k = 0; k < values.size(); ++k) {
      if constexpr (std::is_floating_point_v<T>) out << fmt::format("{:.17g}", values[k]);
      else out << values[k];
      out << ((k + 1) % static_cast<std::size_t>(components) == 0 ? '\n' : ' ');
    }
    out << "        </DataArray>\n";
  }

  void vectors(std::ostream& out, const char* name, const std::vector<Vec3>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const Vec3& p : v) flat.insert(flat.end(), {p.x, p.y, p.z});
    array(out, "Float64", name, 3, flat);
  }

  void points(std::ostream& out, const std::vector<Vec3>& points) {
    out << "      <Points>\n";
    vectors(out, "Points", points);
    out << "      </Points>\n";
  }

  // Cells of `per_cell` consecutive indices each (Verts: 1, Polys: 3).
  void cells(std::ostream& out, const char* section, const std::vector<std::int64_t>& connectivity, int per_cell) {
    out << "      <" << section << ">\n";
    array(out, "Int64", "connectivity", 1, connectivity);
    std::vector<std::int64_t> offsets;
    offsets.reserve(connectivity.size() / static_cast<std::size_t>(per_cell));
    for (std::size_t k = 1; k * static_cast<std::size_t>(per_cell) <= connectivity.size(); ++k)
      offsets.push_back(static_cast<std::int64_t>(k) * per_cell);
    array(out, "Int64", "offsets", 1, offsets);
    out << "      </" << section << ">\n";
  }

  void footer(std::ostream& out) const {
    out << "    </Piece>\n  </PolyData>\n";
    if (format == VtkFormat::binary) {
      out << "  <AppendedData encoding=\"raw\">\n   _";
      out.write(appended.data(), static_cast<std::streamsize>(appended.size()));
      out << "\n  </AppendedData>\n";
    }
    out << "</VTKFile>\n";
  }
};

// The time as FieldData, always ASCII (one number; read back by read_time).
void write_time(std::ostream& out, double time) {
  out << "    <FieldData>\n"
         "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
      << fmt::format("{:.17g}", time) << "</DataArray>\n    </FieldData>\n";
}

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

std::size_t parse_count(const std::filesystem::path& path, const xml::Element& e, const char* key);

// The appended block of the file being read (set by read_snapshot_vtp for its duration).
struct AppendedBlock {
  std::string data;
  bool compressed = false;
};
thread_local const AppendedBlock* current_appended = nullptr;

template <typename T>
void widen(const std::vector<unsigned char>& bytes, std::vector<double>& out) {
  const std::size_t n = bytes.size() / sizeof(T);
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    T v;
    std::memcpy(&v, bytes.data() + k * sizeof(T), sizeof(T));
    out.push_back(static_cast<double>(v));
  }
}

std::vector<double> appended_numbers(const std::filesystem::path& path, const xml::Element& array) {
  const std::string name = array.attribute("Name").value_or("?");
  if (current_appended == nullptr) fail_at(path, array.line, "DataArray '" + name + "' is appended, but the file has no <AppendedData>");
  const std::size_t offset = parse_count(path, array, "offset");
  const std::string where = fmt::format("{}:{}: DataArray '{}'", path.string(), array.line, name);
  std::vector<unsigned char> bytes;
  if (current_appended->compressed) {
    bytes = vtk_appended::decompress(current_appended->data, offset, where);
  } else {  // [UInt64 byte count][bytes]
    const std::string& d = current_appended->data;
    if (offset + 8 > d.size()) fail_at(path, array.line, "DataArray '" + name + "': offset past the appended data");
    std::uint64_t size = 0;
    std::memcpy(&size, d.data() + offset, 8);
    if (size > d.size() - offset - 8) fail_at(path, array.line, "DataArray '" + name + "': its data runs past the end of the file");
    bytes.assign(d.begin() + static_cast<long>(offset + 8), d.begin() + static_cast<long>(offset + 8 + size));
  }
  const std::string type = array.attribute("type").value_or("?");
  std::vector<double> out;
  if (type == "Float64") widen<double>(bytes, out);
  else if (type == "Float32") widen<float>(bytes, out);
  else if (type == "Int64") widen<std::int64_t>(bytes, out);
  else if (type == "UInt64") widen<std::uint64_t>(bytes, out);
  else if (type == "Int32") widen<std::int32_t>(bytes, out);
  else if (type == "UInt32") widen<std::uint32_t>(bytes, out);
  else if (type == "Int8") widen<std::int8_t>(bytes, out);
  else if (type == "UInt8") widen<std::uint8_t>(bytes, out);
  else fail_at(path, array.line, "DataArray '" + name + "' has type '" + type + "', expected Float64, Float32 or an integer type");
  return out;
}

std::vector<double> parse_numbers(const std::filesystem::path& path, const xml::Element& array) {
  const std::string format = array.attribute("format").value_or("ascii");
  if (format == "appended") return appended_numbers(path, array);
  if (format != "ascii") {
    fail_at(path, array.line, "DataArray '" + array.attribute("Name").value_or("?") + "' has format '" + format +
                                  "'; grancal reads ascii and appended arrays (inline base64 'binary' is not supported)");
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
  // points * components may wrap for a damaged NumberOfPoints: compare by division
  if (values.size() % static_cast<std::size_t>(components) != 0 ||
      values.size() / static_cast<std::size_t>(components) != points) {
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

void write_snapshot_vtp(const std::filesystem::path& path, const Snapshot& s, VtkFormat format) {
  validate(s, path.string());
  write_file_atomically(path, [&](std::ostream& out) {
    ArrayWriter w{format, {}};
    w.header(out);
    write_time(out, s.time);
    out << fmt::format("    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                       s.size());
    out << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    w.array(out, "Int64", "id", 1, s.id);
    w.array(out, "Int32", "type", 1, s.type);
    w.array(out, "Float64", "radius", 1, s.radius);
    w.vectors(out, "velocity", s.velocity);
    if (s.has_omega()) w.vectors(out, "angular_velocity", s.omega);
    if (s.has_force()) w.vectors(out, "force", s.force);
    out << "      </PointData>\n";
    w.points(out, s.position);
    std::vector<std::int64_t> verts(s.size());
    for (std::size_t i = 0; i < verts.size(); ++i) verts[i] = static_cast<std::int64_t>(i);
    w.cells(out, "Verts", verts, 1);
    w.footer(out);
  });
}

void write_mesh_vtp(const std::filesystem::path& path, const TriangleMeshView& mesh, double time, VtkFormat format) {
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
    ArrayWriter w{format, {}};
    w.header(out);
    write_time(out, time);
    out << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                       mesh.vertices.size(), mesh.triangles.size());
    w.points(out, mesh.vertices);
    w.cells(out, "Polys", connectivity, 3);
    w.footer(out);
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
  std::string content;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot open '" + path.string() + "'");
    content.assign(std::istreambuf_iterator<char>(in), {});
  }
  vtk_appended::Split split;
  try {
    split = vtk_appended::split(content);
  } catch (const Error& e) {
    throw Error(path.string() + ": " + e.what());
  }
  const auto root = xml::parse(split.xml, path.string());
  AppendedBlock block{std::move(split.appended), root->attribute("compressor").has_value()};
  if (block.compressed && root->attribute("compressor").value_or("") != "vtkZLibDataCompressor")
    fail_at(path, root->line, "compressor '" + *root->attribute("compressor") + "': only vtkZLibDataCompressor is supported");
  if (root->attribute("header_type").value_or("UInt32") != "UInt64" && !block.data.empty())
    fail_at(path, root->line, "appended data needs header_type=\"UInt64\" (grancal's and ParaView's default)");
  if (root->attribute("byte_order").value_or("LittleEndian") != "LittleEndian" || !vtk_appended::host_is_little_endian())
    fail_at(path, root->line, "only little-endian files are read, on little-endian hosts");
  struct Guard {
    explicit Guard(const AppendedBlock* b) { current_appended = b; }
    ~Guard() { current_appended = nullptr; }
  } guard(block.data.empty() ? nullptr : &block);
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
