#include "grancal/spec/overrides.hpp"

#include <cctype>
#include <fmt/format.h>
#include <optional>

#include "grancal/core/error.hpp"
#include "grancal/spec/toml_reader.hpp"

namespace grancal::spec::detail {

namespace {

struct PathSegment {
  std::string name;
  std::optional<std::size_t> index;  // name[index]
};

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  SourceLocation where;
  where.file = source;
  throw InputError(where, message);
}

bool is_key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}

PathSegment parse_segment(std::string_view text, const std::string& source) {
  PathSegment seg;
  const std::size_t bracket = text.find('[');
  seg.name = std::string(text.substr(0, bracket));
  bool ok = !seg.name.empty();
  for (char c : seg.name) ok = ok && is_key_char(c);
  if (ok && bracket != std::string_view::npos) {
    const std::string_view inside = text.substr(bracket + 1);
    ok = inside.size() >= 2 && inside.back() == ']';
    const std::string_view digits = ok ? inside.substr(0, inside.size() - 1) : std::string_view{};
    for (char c : digits) ok = ok && std::isdigit(static_cast<unsigned char>(c)) != 0;
    ok = ok && !digits.empty() && digits.size() < 9;
    if (ok) seg.index = std::stoul(std::string(digits));
  }
  if (!ok) fail(source, fmt::format("malformed key segment '{}' (expected name or name[index])", text));
  return seg;
}

std::vector<PathSegment> parse_key(std::string_view key, const std::string& source) {
  std::vector<PathSegment> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    segments.push_back(parse_segment(key.substr(start, dot - start), source));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return segments;
}

bool is_bare_word(std::string_view value) {
  if (value.empty() || std::isalpha(static_cast<unsigned char>(value[0])) == 0) return false;
  for (char c : value) {
    if (!is_key_char(c) && c != '.') return false;
  }
  return true;
}

// The override's value as a TOML node whose source path is the override text.
toml::table parse_value(const std::string& value, const std::string& source) {
  // one value and nothing after it: no comment, no second key, no list of values
  if (value.find_first_of("\n\r") != std::string::npos) fail(source, "the value holds a line break");
  try {
    const toml::table probe = toml::parse(std::string_view("v = [" + value + "]"), std::string_view(source));
    const toml::array* a = probe.get_as<toml::array>("v");
    if (a == nullptr || a->size() != 1)
      fail(source, fmt::format("'{}' is more than one value (quote a string, bracket an array)", value));
  } catch (const toml::parse_error&) {
    if (!is_bare_word(value))
      fail(source, fmt::format("'{}' is not a TOML value (a number, \"string\", true/false or [array]), or has text "
                               "after its value", value));
  }
  try {
    return toml::parse(std::string_view("v = " + value), std::string_view(source));
  } catch (const toml::parse_error&) {
    if (!is_bare_word(value)) {
      fail(source, fmt::format("'{}' is not a TOML value (a number, \"string\", true/false or [array])", value));
    }
    return toml::parse(std::string_view("v = \"" + value + "\""), std::string_view(source));
  }
}

// Pairs are symmetric: materials.pair.A.B may be written as materials.pair.B.A in the file.
void redirect_symmetric_pair(const toml::table& root, std::vector<PathSegment>& segments) {
  if (segments.size() < 4 || segments[0].name != "materials" || segments[1].name != "pair") return;
  const toml::node_view pair = root["materials"]["pair"];
  const std::string& a = segments[2].name;
  const std::string& b = segments[3].name;
  if (!pair[a][b].is_table() && pair[b][a].is_table()) std::swap(segments[2].name, segments[3].name);
}

toml::table& descend(toml::table& table, const PathSegment& seg, const toml::source_region& region,
                     const std::string& source) {
  toml::node* node = table.get(seg.name);
  if (node == nullptr) {
    if (seg.index) fail(source, fmt::format("there is no [[{}]] array to index", seg.name));
    node = &table.insert_or_assign(toml::key(seg.name, region), toml::table{}).first->second;
  }
  if (seg.index) {
    auto* array = node->as_array();
    if (array == nullptr || *seg.index >= array->size() || !array->get(*seg.index)->is_table()) {
      fail(source, fmt::format("'{}[{}]' does not exist ({} has {} entries)", seg.name, *seg.index, seg.name,
                               array != nullptr ? array->size() : 0));
    }
    return *array->get(*seg.index)->as_table();
  }
  auto* sub = node->as_table();
  if (sub == nullptr) fail(source, fmt::format("'{}' is a value, not a table", seg.name));
  return *sub;
}

void apply_one(toml::table& root, const std::string& text) {
  const std::string source = std::string(override_source_prefix) + text;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    fail(source, "expected key=value, e.g. materials.pair.particle.particle.mu=0.75");
  }
  std::vector<PathSegment> segments = parse_key(std::string_view(text).substr(0, eq), source);
  if (segments.back().index) fail(source, "the last part of the key must name a value, not an array entry");
  toml::table parsed = parse_value(text.substr(eq + 1), source);
  toml::node& value = *parsed.get("v");
  const toml::source_region region = value.source();

  redirect_symmetric_pair(root, segments);
  toml::table* table = &root;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) table = &descend(*table, segments[i], region, source);
  table->insert_or_assign(toml::key(segments.back().name, region), std::move(value));
}

}  // namespace

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const auto& text : overrides) apply_one(root, text);
}

}  // namespace grancal::spec::detail
