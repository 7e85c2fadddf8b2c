#include "grancal/mesh/stl.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <sstream>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::mesh {

namespace {

constexpr std::size_t binary_header_bytes = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t binary_record_bytes = 50;  // normal, 3 vertices (12 float32), uint16 attribute

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x | 0x20) == (y | 0x20);  // ASCII letters only; keywords are letters
         });
}

std::uint32_t read_u32_le(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

float read_f32_le(const char* p) { return std::bit_cast<float>(read_u32_le(p)); }

void append_u32_le(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void append_f32_le(std::string& out, double v) { append_u32_le(out, std::bit_cast<std::uint32_t>(static_cast<float>(v))); }

bool looks_like_ascii(std::string_view content) {
  std::size_t i = 0;
  while (i < content.size() && is_space(content[i])) ++i;
  const std::string_view rest = content.substr(i);
  if (rest.size() < 5 || !iequals(rest.substr(0, 5), "solid")) return false;
  if (rest.size() > 5 && !is_space(rest[5])) return false;
  return content.substr(0, 512).find('\0') == std::string_view::npos;
}

bool binary_size_matches(std::string_view content) {
  if (content.size() < binary_header_bytes) return false;
  const std::uint64_t n = read_u32_le(content.data() + 80);
  return content.size() == binary_header_bytes + binary_record_bytes * n;
}

// ---- binary -----------------------------------------------------------------------------

StlContents parse_binary(std::string_view content, const std::string& file) {
  const SourceLocation where{file, 0, 0};
  if (content.size() < binary_header_bytes)
    throw InputError(where, fmt::format("truncated binary STL: {} bytes, but a binary STL needs at least {} (80-byte "
                                        "header and triangle count), and the file does not begin with 'solid'",
                                        content.size(), binary_header_bytes));
  const std::uint64_t n = read_u32_le(content.data() + 80);
  const std::uint64_t expected = binary_header_bytes + binary_record_bytes * n;
  if (content.size() != expected)
    throw InputError(where, fmt::format("binary STL header declares {} triangles, which need {} bytes, but the file has {} "
                                        "bytes{}",
                                        n, expected, content.size(), content.size() < expected ? " (truncated)" : ""));
  StlContents out;
  out.format = StlFormat::binary;
  out.triangles.resize(n);
  for (std::uint64_t t = 0; t < n; ++t) {
    const char* record = content.data() + binary_header_bytes + binary_record_bytes * t;
    for (int k = 0; k < 3; ++k) {
      const char* p = record + 12 + 12 * k;  // skip the 12-byte facet normal
      Vec3 v{read_f32_le(p), read_f32_le(p + 4), read_f32_le(p + 8)};
      if (!isfinite(v))
        throw InputError(where, fmt::format("binary STL triangle {} (byte offset {}): vertex {} has a non-finite coordinate",
                                            t, binary_header_bytes + binary_record_bytes * t, k + 1));
      out.triangles[t][k] = v;
    }
  }
  return out;
}

// ---- ASCII ------------------------------------------------------------------------------

struct Token {
  std::string_view text;  // empty at end of input
  int line = 0;
};

class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text) : text_(text) {}

  // The next token; at the end of the input an empty token on the last line with content.
  Token next() {
    skip_space();
    if (pos_ == text_.size()) return {{}, last_content_line_};
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    last_content_line_ = line_;
    return {text_.substr(start, pos_ - start), line_};
  }

  // Returns the remainder of the current line (e.g. a solid's name), trimmed.
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n' && is_space(text_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ > start) last_content_line_ = line_;
    std::size_t end = pos_;
    while (end > start && is_space(text_[end - 1])) --end;
    return text_.substr(start, end - start);
  }

  int line() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int last_content_line_ = 1;

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
};

class AsciiParser {
 public:
  AsciiParser(std::string_view text, const std::string& file) : tokens_(text), file_(file) {}

  StlContents parse() {
    StlContents out;
    out.format = StlFormat::ascii;
    expect("solid", "at the start of an ASCII STL");
    out.name = std::string(tokens_.rest_of_line());
    for (;;) {
      const Token t = tokens_.next();
      if (iequals(t.text, "facet")) {
        out.triangles.push_back(parse_facet_body());
      } else if (iequals(t.text, "endsolid")) {
        tokens_.rest_of_line();
        const Token after = tokens_.next();
        if (after.text.empty()) return out;
        if (!iequals(after.text, "solid")) fail(after, "'solid' or the end of the file after 'endsolid'");
        tokens_.rest_of_line();
      } else {
        fail(t, "'facet' or 'endsolid'");
      }
    }
  }

 private:
  Tokenizer tokens_;
  const std::string& file_;

  [[noreturn]] void fail(const Token& t, std::string_view expected) const {
    if (t.text.empty()) throw InputError({file_, t.line, 0}, fmt::format("unexpected end of file: expected {}", expected));
    throw InputError({file_, t.line, 0}, fmt::format("expected {}, got '{}'", expected, t.text));
  }

  void expect(std::string_view keyword, std::string_view context) {
    const Token t = tokens_.next();
    if (!iequals(t.text, keyword)) fail(t, fmt::format("'{}' {}", keyword, context));
  }

  double number(std::string_view what, bool require_finite) {
    const Token t = tokens_.next();
    if (t.text.empty()) fail(t, fmt::format("a number for the {}", what));
    std::string_view s = t.text;
    if (s.front() == '+') s.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec == std::errc::result_out_of_range && end == s.data() + s.size()) {
      if (require_finite) throw InputError({file_, t.line, 0}, fmt::format("{} '{}' is out of range (not finite)", what, t.text));
      return 0.0;
    }
    if (ec != std::errc() || end != s.data() + s.size()) fail(t, fmt::format("a number for the {}", what));
    if (require_finite && !std::isfinite(value))
      throw InputError({file_, t.line, 0}, fmt::format("{} '{}' is not finite", what, t.text));
    return value;
  }

  TriangleVertices parse_facet_body() {
    expect("normal", "after 'facet'");
    for (const char* c : {"x", "y", "z"}) number(fmt::format("facet normal's {} component", c), false);  // ignored
    expect("outer", "after the facet normal");
    expect("loop", "after 'outer'");
    TriangleVertices tri;
    for (int k = 0; k < 3; ++k) {
      expect("vertex", k == 0 ? "after 'outer loop'" : "(a triangle has three vertices)");
      tri[k].x = number("vertex x coordinate", true);
      tri[k].y = number("vertex y coordinate", true);
      tri[k].z = number("vertex z coordinate", true);
    }
    expect("endloop", "after the third vertex");
    expect("endfacet", "after 'endloop'");
    return tri;
  }
};

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0}, "cannot open the file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError({path.string(), 0, 0}, "failed while reading the file");
  return std::move(buffer).str();
}

Vec3 facet_normal(const TriangleVertices& t) {
  const Vec3 n = cross(t[1] - t[0], t[2] - t[0]);
  const double length = norm(n);
  return length > 0.0 ? n / length : Vec3{};
}

std::string binary_stl(std::span<const TriangleVertices> triangles, std::string_view solid_name) {
  std::string out;
  out.reserve(binary_header_bytes + binary_record_bytes * triangles.size());
  // The header must not begin with "solid", or readers would take the file for ASCII.
  std::string header = fmt::format("binary STL {} written by grancal", solid_name).substr(0, 80);
  header.resize(80, ' ');
  out += header;
  append_u32_le(out, static_cast<std::uint32_t>(triangles.size()));
  for (const TriangleVertices& t : triangles) {
    const Vec3 n = facet_normal(t);
    for (const Vec3& v : {n, t[0], t[1], t[2]}) {
      append_f32_le(out, v.x);
      append_f32_le(out, v.y);
      append_f32_le(out, v.z);
    }
    out.push_back('\0');
    out.push_back('\0');
  }
  return out;
}

void write_ascii_stl(std::ostream& out, std::span<const TriangleVertices> triangles, std::string_view solid_name) {
  auto it = std::ostreambuf_iterator<char>(out);
  it = fmt::format_to(it, "solid {}\n", solid_name);
  for (const TriangleVertices& t : triangles) {
    const Vec3 n = facet_normal(t);
    it = fmt::format_to(it, "  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
    for (const Vec3& v : t) it = fmt::format_to(it, "      vertex {} {} {}\n", v.x, v.y, v.z);
    it = fmt::format_to(it, "    endloop\n  endfacet\n");
  }
  fmt::format_to(it, "endsolid {}\n", solid_name);
}

}  // namespace

StlContents parse_stl(std::string_view content, const std::string& file) {
  if (binary_size_matches(content)) return parse_binary(content, file);
  if (looks_like_ascii(content)) return AsciiParser(content, file).parse();
  return parse_binary(content, file);  // reports why it is not a valid binary STL
}

StlContents read_stl_triangles(const std::filesystem::path& path) { return parse_stl(read_whole_file(path), path.string()); }

LoadedStl load_stl(const std::filesystem::path& path, const LoadTransform& transform, const MeshBuildOptions& options) {
  validate(transform);
  StlContents contents = read_stl_triangles(path);
  apply_in_place(transform, std::span<TriangleVertices>(contents.triangles));
  LoadedStl loaded;
  loaded.format = contents.format;
  loaded.triangles_in_file = contents.triangles.size();
  loaded.mesh = TriangleMesh::from_soup(contents.triangles, options);
  if (loaded.mesh.degenerate_dropped() > 0)
    log::warn("{}: dropped {} degenerate (zero-area) triangle{} of {}", path.string(), loaded.mesh.degenerate_dropped(),
              loaded.mesh.degenerate_dropped() == 1 ? "" : "s", loaded.triangles_in_file);
  if (loaded.mesh.empty()) log::warn("{}: the mesh has no triangles", path.string());
  return loaded;
}

TriangleMesh read_stl(const std::filesystem::path& path, const LoadTransform& transform, const MeshBuildOptions& options) {
  return load_stl(path, transform, options).mesh;
}

void write_stl(const std::filesystem::path& path, std::span<const TriangleVertices> triangles, StlFormat format,
               std::string_view solid_name) {
  if (solid_name.find_first_of(" \t\r\n") != std::string_view::npos || solid_name.empty())
    throw ParameterError("STL solid name", "must be one non-empty word");
  if (format == StlFormat::binary) {
    write_file_atomically(path, binary_stl(triangles, solid_name));
  } else {
    write_file_atomically(path, [&](std::ostream& out) { write_ascii_stl(out, triangles, solid_name); });
  }
}

void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh, StlFormat format, std::string_view solid_name) {
  write_stl(path, mesh.to_soup(), format, solid_name);
}

std::string_view to_string(StlFormat format) { return format == StlFormat::ascii ? "ascii" : "binary"; }

}  // namespace grancal::mesh
