#pragma once
// Strict, location-aware reading of a toml++ table (internal to the spec module).
//
// A TableReader hands out the values of one TOML table by key, type-checked and
// range-checked, and remembers which keys it was asked for: finish() then rejects every key
// nobody asked for, naming the closest valid keys. Every error is a grancal::InputError
// at the offending value's file:line:column (or at the `--set` override that wrote it).
// All keys asked for are collected in a KeyRegistry: the valid keys of this case.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "grancal/core/vec3.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::spec::detail {

// Source locations of values written by `--set` carry this prefix in their path.
inline constexpr std::string_view override_source_prefix = "--set ";

Where to_where(const toml::source_region& region, const std::string& fallback_file);

// Levenshtein distance (insert, delete, substitute: cost 1 each).
std::size_t edit_distance(std::string_view a, std::string_view b);

// Up to max_count candidates close to key (edit distance small relative to the key length),
// closest first.
std::vector<std::string> close_matches(std::string_view key, const std::set<std::string>& candidates,
                                       std::size_t max_count = 3);

struct KeyRegistry {
  std::set<std::string> values;  // dotted paths of value keys asked for
  std::set<std::string> tables;  // dotted paths of tables asked for
  // The unused alternatives of exactly-one-of groups: suggested for typos, not settable.
  std::set<std::string> alternatives;
};

// A closed or half-open interval a number must lie in, with its wording for messages.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
  const char* wording;
  bool contains(double v) const;
};
inline constexpr Range any_finite{-1e308, 1e308, false, false, "a finite number"};
inline constexpr Range positive{0.0, 1e308, true, false, "a finite number > 0"};
inline constexpr Range non_negative{0.0, 1e308, false, false, "a finite number >= 0"};
inline constexpr Range unit_open_closed{0.0, 1.0, true, false, "a number in (0, 1]"};
inline constexpr Range unit_open{0.0, 1.0, true, true, "a number in (0, 1)"};
inline constexpr Range poisson{-1.0, 0.5, true, true, "a number in (-1, 0.5)"};

class TableReader {
 public:
  // table may be null (an absent optional table); where locates it (or its parent).
  TableReader(const toml::table* table, std::string path, Where where, std::string file, KeyRegistry& keys);

  bool present() const { return table_ != nullptr; }
  const std::string& path() const { return path_; }
  const Where& where() const { return where_; }
  Where where(std::string_view key) const;  // the key's value, or the table when absent
  std::string key_path(std::string_view key) const;

  bool has(std::string_view key);  // also marks the key as valid (not as used)
  void declare(std::initializer_list<std::string_view> keys);  // valid keys of an absent table

  double number(std::string_view key, const Range& range = any_finite);
  std::optional<double> optional_number(std::string_view key, const Range& range = any_finite);
  double number_or(std::string_view key, double fallback, const Range& range = any_finite);
  std::int64_t integer(std::string_view key, std::int64_t min_value);
  std::optional<std::int64_t> optional_integer(std::string_view key, std::int64_t min_value);
  bool boolean(std::string_view key);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::optional<std::string> optional_string(std::string_view key);
  // One of `choices`; returns its index.
  std::size_t choice(std::string_view key, std::initializer_list<std::string_view> choices);
  std::size_t choice_or(std::string_view key, std::initializer_list<std::string_view> choices, std::size_t fallback);
  Vec3 vec3_or(std::string_view key, Vec3 fallback);
  std::vector<double> number_list(std::string_view key, const Range& range = any_finite);
  std::vector<std::string> string_list(std::string_view key);

  TableReader table(std::string_view key);           // required
  TableReader optional_table(std::string_view key);  // absent: present() is false
  std::vector<TableReader> table_list(std::string_view key);  // [[key]]; empty if absent
  // Every entry of this table, each of which must be a table (e.g. [materials.types.NAME]).
  std::vector<std::pair<std::string, TableReader>> child_tables(std::string_view hint);

  // Exactly one of keys present (or at most one, when required is false); returns its index
  // or keys.size() when none is.
  std::size_t exactly_one_of(std::initializer_list<std::string_view> keys, bool required = true);

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[noreturn]] void fail(const std::string& message) const;
  // A key that this table has but that is not used in the current mode: an error saying why.
  void forbid(std::string_view key, const std::string& reason);
  // Rejects every key that was not asked for.
  void finish() const;

 private:
  const toml::node* find(std::string_view key);  // marks used; nullptr if absent
  const toml::node& require(std::string_view key);
  [[noreturn]] void fail_missing(std::initializer_list<std::string_view> wanted, const std::string& message) const;
  [[noreturn]] void wrong_type(std::string_view key, const toml::node& node, std::string_view expected) const;
  double checked_number(std::string_view key, const toml::node& node, const Range& range) const;
  TableReader child(const toml::table* table, std::string path, Where where);

  const toml::table* table_;
  std::string path_;
  Where where_;
  std::string file_;
  KeyRegistry* keys_;
  std::set<std::string, std::less<>> used_;
};

// The root reader of a parsed document.
TableReader root_reader(const toml::table& root, const std::string& file, KeyRegistry& keys);

}  // namespace grancal::spec::detail
