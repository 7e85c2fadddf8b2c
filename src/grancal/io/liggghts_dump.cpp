#include "grancal/io/liggghts_dump.hpp"

#include <algorithm>
#include <charconv>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "grancal/core/error.hpp"

namespace grancal::io {

namespace {

class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& path) : in_(path), file_(path.string()) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error("'" + file_ + "' is a folder, not a LIGGGHTS dump");
    if (!in_) throw Error("cannot open LIGGGHTS dump '" + file_ + "' for reading");
    const auto size = std::filesystem::file_size(path, ec);
    size_ = ec ? 0 : static_cast<std::uint64_t>(size);
  }
  // Bytes of the file not read yet (0 when unknown).
  std::uint64_t bytes_left() {
    const auto at = in_.tellg();
    return at < 0 || static_cast<std::uint64_t>(at) > size_ ? 0 : size_ - static_cast<std::uint64_t>(at);
  }
  // Next line, or nullopt at end of file.
  std::optional<std::string> next() {
    std::string line;
    if (!std::getline(in_, line)) return std::nullopt;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  }
  std::string require(const std::string& expected) {
    auto l = next();
    if (!l) fail("unexpected end of file, expected " + expected);
    return *l;
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError({file_, line_, 0}, what); }
  int line() const { return line_; }
  const std::string& file() const { return file_; }

 private:
  std::ifstream in_;
  std::string file_;
  int line_ = 0;
  std::uint64_t size_ = 0;
};

std::vector<std::string> split(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> words;
  for (std::string w; ss >> w;) words.push_back(w);
  return words;
}

template <typename T>
T parse_number(LineReader& r, const std::string& word, const std::string& what) {
  T v{};
  auto [next, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || next != word.data() + word.size()) r.fail("expected " + what + ", found '" + word + "'");
  return v;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Column index of each quantity in the ATOMS line; -1 when absent.
struct Columns {
  int id = -1, type = -1, x = -1, y = -1, z = -1, vx = -1, vy = -1, vz = -1;
  int ox = -1, oy = -1, oz = -1, fx = -1, fy = -1, fz = -1, radius = -1;
  int count = 0;
};

Columns parse_columns(LineReader& r, const std::string& header) {
  std::vector<std::string> words = split(header);  // "ITEM:" "ATOMS" names...
  std::map<std::string, int> index;
  for (std::size_t k = 2; k < words.size(); ++k) index.emplace(words[k], static_cast<int>(k - 2));
  auto find = [&](std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (auto it = index.find(n); it != index.end()) return it->second;
    }
    return -1;
  };
  Columns c;
  c.count = static_cast<int>(words.size()) - 2;
  c.id = find({"id"});
  c.type = find({"type"});
  c.x = find({"x", "xu"});
  c.y = find({"y", "yu"});
  c.z = find({"z", "zu"});
  c.radius = find({"radius"});
  c.vx = find({"vx"}), c.vy = find({"vy"}), c.vz = find({"vz"});
  c.ox = find({"omegax"}), c.oy = find({"omegay"}), c.oz = find({"omegaz"});
  c.fx = find({"fx"}), c.fy = find({"fy"}), c.fz = find({"fz"});
  const std::pair<int, const char*> needed[] = {{c.id, "id"}, {c.x, "x"}, {c.y, "y"}, {c.z, "z"}, {c.radius, "radius"}};
  for (const auto& [col, name] : needed) {
    if (col < 0) r.fail(fmt::format("the ATOMS header lacks the column '{}' (needed: id x y z radius; found: {})", name,
                                    header.substr(std::min<std::size_t>(header.size(), 12))));
  }
  auto all_or_none = [&](int a, int b, int d, const char* names) {
    if ((a < 0) != (b < 0) || (a < 0) != (d < 0)) r.fail(fmt::format("the ATOMS header has only some of {}", names));
  };
  all_or_none(c.vx, c.vy, c.vz, "vx vy vz");
  all_or_none(c.ox, c.oy, c.oz, "omegax omegay omegaz");
  all_or_none(c.fx, c.fy, c.fz, "fx fy fz");
  return c;
}

void read_atom_line(LineReader& r, const std::string& line, const Columns& c, Snapshot& s) {
  const std::vector<std::string> w = split(line);
  if (static_cast<int>(w.size()) < c.count) {
    r.fail(fmt::format("atom line has {} values, the ATOMS header names {} columns", w.size(), c.count));
  }
  auto num = [&](int col) { return parse_number<double>(r, w[static_cast<std::size_t>(col)], "a number"); };
  auto vec = [&](int a, int b, int d) { return Vec3{num(a), num(b), num(d)}; };
  s.id.push_back(parse_number<std::int64_t>(r, w[static_cast<std::size_t>(c.id)], "an integer atom id"));
  s.type.push_back(c.type >= 0 ? parse_number<int>(r, w[static_cast<std::size_t>(c.type)], "an integer type") : 1);
  s.position.push_back(vec(c.x, c.y, c.z));
  s.velocity.push_back(c.vx >= 0 ? vec(c.vx, c.vy, c.vz) : Vec3{});
  if (c.ox >= 0) s.omega.push_back(vec(c.ox, c.oy, c.oz));
  if (c.fx >= 0) s.force.push_back(vec(c.fx, c.fy, c.fz));
  const double radius = num(c.radius);
  if (!(radius > 0.0)) r.fail(fmt::format("radius {} of atom {} is not > 0", radius, s.id.back()));
  s.radius.push_back(radius);
}

// Reads one timestep; the "ITEM: TIMESTEP" line has just been read.
Snapshot read_step(LineReader& r, double dt) {
  Snapshot s;
  const auto step_words = split(r.require("the timestep number"));
  if (step_words.empty()) r.fail("expected the timestep number, found an empty line");
  const auto step = parse_number<std::int64_t>(r, step_words[0], "a timestep number");
  s.time = static_cast<double>(step) * dt;
  std::optional<std::size_t> atoms;
  for (;;) {
    const std::string item = r.require("ITEM: NUMBER OF ATOMS / BOX BOUNDS / ATOMS");
    if (starts_with(item, "ITEM: NUMBER OF ATOMS")) {
      const auto words = split(r.require("the number of atoms"));
      if (words.empty()) r.fail("expected the number of atoms, found an empty line");
      atoms = parse_number<std::size_t>(r, words[0], "the number of atoms");
    } else if (starts_with(item, "ITEM: BOX BOUNDS")) {
      for (int k = 0; k < 3; ++k) r.require("a box bounds line");
    } else if (starts_with(item, "ITEM: ATOMS")) {
      if (!atoms) r.fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      const Columns c = parse_columns(r, item);
      // an atom line holds at least one character and a separator per column: a count the
      // rest of the file cannot hold is refused before anything is allocated
      const std::uint64_t room = (r.bytes_left() + 1) / (2 * static_cast<std::uint64_t>(c.count));
      if (*atoms > room)
        r.fail(fmt::format("NUMBER OF ATOMS is {}, but the rest of the file has room for at most {} atom lines of {} "
                           "columns (a damaged or cut dump?)",
                           *atoms, room, c.count));
      s.reserve(*atoms, c.ox >= 0, c.fx >= 0);
      for (std::size_t i = 0; i < *atoms; ++i) {
        read_atom_line(r, r.require(fmt::format("atom line {} of {}", i + 1, *atoms)), c, s);
      }
      return s;
    } else if (starts_with(item, "ITEM:")) {
      r.fail("unexpected item '" + item + "' inside a timestep");
    } else if (!split(item).empty()) {
      r.fail("expected an 'ITEM:' line, found '" + item + "'");
    }
  }
}

}  // namespace

std::vector<Snapshot> read_liggghts_dump(const std::filesystem::path& path, double dt) {
  require_positive("dt (LIGGGHTS timestep, s)", dt);
  LineReader r(path);
  std::vector<Snapshot> steps;
  while (auto line = r.next()) {
    if (starts_with(*line, "ITEM: TIMESTEP")) {
      steps.push_back(read_step(r, dt));
      validate(steps.back(), fmt::format("{}:{}", r.file(), r.line()));
    } else if (!split(*line).empty()) {
      r.fail("expected 'ITEM: TIMESTEP', found '" + *line + "' (is this a LIGGGHTS dump custom file?)");
    }
  }
  if (steps.empty()) throw Error("LIGGGHTS dump '" + path.string() + "' holds no timestep (no 'ITEM: TIMESTEP' line)");
  return steps;
}

std::vector<Snapshot> read_liggghts_dumps(const std::vector<std::filesystem::path>& paths, double dt) {
  std::vector<Snapshot> all;
  for (const auto& p : paths) {
    for (Snapshot& s : read_liggghts_dump(p, dt)) all.push_back(std::move(s));
  }
  std::stable_sort(all.begin(), all.end(), [](const Snapshot& a, const Snapshot& b) { return a.time < b.time; });
  return all;
}

}  // namespace grancal::io
