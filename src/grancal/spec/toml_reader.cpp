#include "grancal/spec/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <fmt/format.h>

namespace grancal::spec::detail {

namespace {

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::string join_quoted(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "'" : ", '") + item + "'";
  return s;
}

// The dotted key an override wrote, from its source path "--set KEY=VALUE".
std::optional<std::string> override_key(const Where& where) {
  if (!where.file.starts_with(override_source_prefix)) return std::nullopt;
  const std::string text = where.file.substr(override_source_prefix.size());
  return text.substr(0, text.find('='));
}

}  // namespace

Where to_where(const toml::source_region& region, const std::string& fallback_file) {
  Where w;
  if (!region.path) {
    w.file = fallback_file;
    return w;
  }
  w.file = *region.path;
  if (w.file.starts_with(override_source_prefix)) return w;  // the override text says it all
  w.line = static_cast<int>(region.begin.line);
  w.column = static_cast<int>(region.begin.column);
  return w;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::vector<std::string> close_matches(std::string_view key, const std::set<std::string>& candidates,
                                       std::size_t max_count) {
  // Close: a few edits (more for long dotted paths), or the same key with a part left off
  // ("rotation.speed" for "rotation.speed_rpm").
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 8);
  const auto split = [](std::string_view k) {
    const std::size_t dot = k.rfind('.');
    return dot == std::string_view::npos ? std::pair{std::string_view{}, k}
                                         : std::pair{k.substr(0, dot), k.substr(dot + 1)};
  };
  const auto [parent, leaf] = split(key);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& c : candidates) {
    // the distance is at least the lengths' difference: past the limit, no need to compute it
    // (a megabyte-long junk key is then as cheap as a typo: found by fuzz_case_toml)
    const std::size_t gap = key.size() > c.size() ? key.size() - c.size() : c.size() - key.size();
    const std::size_t d = gap > limit ? gap : edit_distance(key, c);
    const auto [c_parent, c_leaf] = split(c);
    const bool same_stem = c_parent == parent && leaf.size() >= 2 && (c_leaf.starts_with(leaf) || leaf.starts_with(c_leaf));
    if (d <= limit || same_stem) scored.emplace_back(d, c);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < max_count; ++i) out.push_back(scored[i].second);
  return out;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

TableReader::TableReader(const toml::table* table, std::string path, Where where, std::string file,
                         KeyRegistry& keys)
    : table_(table), path_(std::move(path)), where_(std::move(where)), file_(std::move(file)), keys_(&keys) {
  if (!path_.empty()) keys_->tables.insert(path_);
}

TableReader root_reader(const toml::table& root, const std::string& file, KeyRegistry& keys) {
  Where where;
  where.file = file;  // a missing top-level table points at the file, not at line 1
  return TableReader(&root, "", where, file, keys);
}

std::string TableReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

Where TableReader::where(std::string_view key) const {
  if (table_ != nullptr) {
    if (const toml::node* node = table_->get(key)) return to_where(node->source(), file_);
  }
  return where_;
}

bool TableReader::has(std::string_view key) {
  keys_->values.insert(key_path(key));
  return table_ != nullptr && table_->contains(key);
}

void TableReader::declare(std::initializer_list<std::string_view> keys) {
  for (auto key : keys) keys_->values.insert(key_path(key));
}

const toml::node* TableReader::find(std::string_view key) {
  keys_->values.insert(key_path(key));
  if (table_ == nullptr) return nullptr;
  const toml::node* node = table_->get(key);
  if (node != nullptr) used_.insert(std::string(key));
  return node;
}

void TableReader::fail_missing(std::initializer_list<std::string_view> wanted, const std::string& message) const {
  // A missing key is often a misspelt one: report the misspelling, it says more.
  if (table_ != nullptr) {
    std::set<std::string> candidates;
    for (auto key : wanted) candidates.insert(key_path(key));
    for (auto&& [key, node] : *table_) {
      if (used_.contains(key.str())) continue;
      const std::string full = key_path(key.str());
      const std::vector<std::string> matches = close_matches(full, candidates);
      if (matches.empty()) continue;
      throw InputError(to_where(key.source(), file_), fmt::format("unknown key '{}' (did you mean '{}'?)", full, matches[0]));
    }
  }
  fail(message);
}

const toml::node& TableReader::require(std::string_view key) {
  const toml::node* node = find(key);
  if (node == nullptr) fail_missing({key}, fmt::format("missing required key '{}'", key_path(key)));
  return *node;
}

void TableReader::fail(std::string_view key, const std::string& message) const {
  throw InputError(where(key), fmt::format("'{}': {}", key_path(key), message));
}

void TableReader::fail(const std::string& message) const { throw InputError(where_, message); }

void TableReader::wrong_type(std::string_view key, const toml::node& node, std::string_view expected) const {
  fail(key, fmt::format("expected {}, got {}", expected, type_name(node)));
}

double TableReader::checked_number(std::string_view key, const toml::node& node, const Range& range) const {
  double v = 0.0;
  if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else {
    wrong_type(key, node, "a number");
  }
  if (!range.contains(v)) fail(key, fmt::format("expected {}, got {}", range.wording, v));
  return v;
}

double TableReader::number(std::string_view key, const Range& range) {
  return checked_number(key, require(key), range);
}

std::optional<double> TableReader::optional_number(std::string_view key, const Range& range) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  return checked_number(key, *node, range);
}

double TableReader::number_or(std::string_view key, double fallback, const Range& range) {
  return optional_number(key, range).value_or(fallback);
}

std::optional<std::int64_t> TableReader::optional_integer(std::string_view key, std::int64_t min_value) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  std::int64_t v = 0;
  if (const auto* i = node->as_integer()) {
    v = i->get();
  } else if (const auto* f = node->as_floating_point();
             f != nullptr && std::isfinite(f->get()) && std::floor(f->get()) == f->get() && std::abs(f->get()) < 9e15) {
    v = static_cast<std::int64_t>(f->get());  // 1.2e4 is a fine way to write 12000
  } else {
    wrong_type(key, *node, "an integer");
  }
  if (v < min_value) fail(key, fmt::format("expected an integer >= {}, got {}", min_value, v));
  return v;
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t min_value) {
  require(key);
  return *optional_integer(key, min_value);
}

bool TableReader::boolean_or(std::string_view key, bool fallback) {
  const toml::node* node = find(key);
  if (node == nullptr) return fallback;
  const auto* b = node->as_boolean();
  if (b == nullptr) wrong_type(key, *node, "a boolean (true or false)");
  return b->get();
}

bool TableReader::boolean(std::string_view key) {
  require(key);
  return boolean_or(key, false);
}

std::size_t TableReader::choice(std::string_view key, std::initializer_list<std::string_view> choices) {
  require(key);
  return choice_or(key, choices, 0);
}

std::optional<std::string> TableReader::optional_string(std::string_view key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const auto* s = node->as_string();
  if (s == nullptr) wrong_type(key, *node, "a string");
  return s->get();
}

std::string TableReader::string(std::string_view key) {
  require(key);
  return *optional_string(key);
}

std::size_t TableReader::choice_or(std::string_view key, std::initializer_list<std::string_view> choices,
                                   std::size_t fallback) {
  const auto value = optional_string(key);
  if (!value) return fallback;
  std::size_t index = 0;
  std::string wording;
  for (auto c : choices) {
    if (*value == c) return index;
    wording += fmt::format("{}\"{}\"", index == 0 ? "" : (index + 1 == choices.size() ? " or " : ", "), c);
    ++index;
  }
  fail(key, fmt::format("expected {}, got \"{}\"", wording, *value));
}

Vec3 TableReader::vec3_or(std::string_view key, Vec3 fallback) {
  const toml::node* node = find(key);
  if (node == nullptr) return fallback;
  const auto* array = node->as_array();
  if (array == nullptr || array->size() != 3) wrong_type(key, *node, "an array of 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = checked_number(key, *array->get(static_cast<std::size_t>(i)), any_finite);
  return v;
}

std::vector<double> TableReader::number_list(std::string_view key, const Range& range) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  if (array == nullptr) wrong_type(key, node, "an array of numbers");
  std::vector<double> out;
  for (const auto& element : *array) out.push_back(checked_number(key, element, range));
  return out;
}

std::vector<std::string> TableReader::string_list(std::string_view key) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  if (array == nullptr) wrong_type(key, node, "an array of strings");
  std::vector<std::string> out;
  for (const auto& element : *array) {
    if (!element.is_string()) wrong_type(key, element, "a string in the array");
    out.push_back(element.as_string()->get());
  }
  return out;
}

TableReader TableReader::child(const toml::table* table, std::string path, Where where) {
  return TableReader(table, std::move(path), std::move(where), file_, *keys_);
}

TableReader TableReader::optional_table(std::string_view key) {
  keys_->tables.insert(key_path(key));
  const toml::node* node = table_ != nullptr ? table_->get(key) : nullptr;
  if (node == nullptr) return child(nullptr, key_path(key), where_);
  used_.insert(std::string(key));
  const auto* table = node->as_table();
  if (table == nullptr) wrong_type(key, *node, "a table");
  Where w = to_where(table->source(), file_);
  if (w.line == 0 && !table->empty()) w = to_where(table->cbegin()->first.source(), file_);
  return child(table, key_path(key), w);
}

TableReader TableReader::table(std::string_view key) {
  TableReader t = optional_table(key);
  if (!t.present()) fail(fmt::format("missing required table [{}]", key_path(key)));
  return t;
}

std::vector<TableReader> TableReader::table_list(std::string_view key) {
  keys_->tables.insert(key_path(key));
  std::vector<TableReader> out;
  const toml::node* node = table_ != nullptr ? table_->get(key) : nullptr;
  if (node == nullptr) return out;
  used_.insert(std::string(key));
  const auto* array = node->as_array();
  if (array == nullptr) wrong_type(key, *node, "an array of tables ([[" + key_path(key) + "]])");
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const auto* table = element.as_table();
    if (table == nullptr) wrong_type(key, element, "a table in the array");
    out.push_back(child(table, fmt::format("{}[{}]", key_path(key), i), to_where(table->source(), file_)));
  }
  return out;
}

std::vector<std::pair<std::string, TableReader>> TableReader::child_tables(std::string_view hint) {
  std::vector<std::pair<std::string, TableReader>> out;
  if (table_ == nullptr) return out;
  for (auto&& [key, node] : *table_) {
    const std::string name(key.str());
    if (!node.is_table()) {
      throw InputError(to_where(key.source(), file_),
                       fmt::format("'{}': expected a table, got {} ({})", key_path(name), type_name(node), hint));
    }
    out.emplace_back(name, optional_table(name));
  }
  return out;
}

std::size_t TableReader::exactly_one_of(std::initializer_list<std::string_view> keys, bool required) {
  std::vector<std::string_view> given;
  std::size_t index = keys.size(), i = 0;
  std::string wording;
  for (auto key : keys) {
    keys_->alternatives.insert(key_path(key));
    if (table_ != nullptr && table_->contains(key)) {
      given.push_back(key);
      index = i;
    }
    wording += fmt::format("{}{}", i == 0 ? "" : (i + 1 == keys.size() ? " or " : ", "), key);
    ++i;
  }
  if (given.size() > 1) {
    // Point at the one written last (an override counts as written after the file).
    const auto written_after = [this](std::string_view a, std::string_view b) {
      const Where wa = where(a), wb = where(b);
      if (wa.line == 0 || wb.line == 0) return wa.line == 0 && wb.line != 0;
      return std::tie(wa.line, wa.column) > std::tie(wb.line, wb.column);
    };
    std::sort(given.begin(), given.end(), [&](auto a, auto b) { return written_after(b, a); });
    fail(given.back(), fmt::format("give exactly one of {} in [{}]; '{}' is given too", wording, path_, given.front()));
  }
  if (given.empty() && required) fail_missing(keys, fmt::format("[{}] needs exactly one of {}", path_, wording));
  return index;
}

void TableReader::forbid(std::string_view key, const std::string& reason) {
  if (table_ != nullptr && table_->contains(key)) fail(key, reason);
}

void TableReader::finish() const {
  if (table_ == nullptr) return;
  for (auto&& [key, node] : *table_) {
    if (used_.contains(key.str())) continue;
    const Where where = to_where(key.source(), file_);
    const std::string full = override_key(where).value_or(key_path(key.str()));
    std::set<std::string> candidates = keys_->values;
    candidates.insert(keys_->tables.begin(), keys_->tables.end());
    candidates.insert(keys_->alternatives.begin(), keys_->alternatives.end());
    std::erase_if(candidates, [&](const std::string& c) { return full.starts_with(c + "."); });  // ancestors
    const auto matches = close_matches(full, candidates);
    std::string message = fmt::format("unknown key '{}'", full);
    if (!matches.empty()) message += fmt::format(" (did you mean {}?)", join_quoted(matches));
    throw InputError(where, message);
  }
}

}  // namespace grancal::spec::detail
