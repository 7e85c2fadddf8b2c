#pragma once
// Little binary serialisation for checkpoints and bed files: trivially copyable values and
// vectors of them, written in the machine's byte order with a magic tag and version.
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "grancal/core/error.hpp"

namespace grancal {

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  template <typename T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    value<std::uint64_t>(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void string(const std::string& s) {
    value<std::uint64_t>(s.size());
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }

 private:
  std::ostream& out_;
};

class BinaryReader {
 public:
  BinaryReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}
  template <typename T>
  T value() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    read(reinterpret_cast<char*>(&v), sizeof(T));
    return v;
  }
  template <typename T>
  std::vector<T> vector(std::uint64_t max_elements = std::uint64_t{1} << 32) {
    const auto n = value<std::uint64_t>();
    if (n > max_elements) throw Error(source_ + ": corrupt file (implausible array length)");
    std::vector<T> v(n);
    read(reinterpret_cast<char*>(v.data()), n * sizeof(T));
    return v;
  }
  std::string string() {
    const auto n = value<std::uint64_t>();
    if (n > (1u << 20)) throw Error(source_ + ": corrupt file (implausible string length)");
    std::string s(n, '\0');
    read(s.data(), n);
    return s;
  }
  const std::string& source() const { return source_; }

 private:
  void read(char* p, std::size_t n) {
    in_.read(p, static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) throw Error(source_ + ": truncated file");
  }
  std::istream& in_;
  std::string source_;
};

}  // namespace grancal
