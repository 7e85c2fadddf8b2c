#pragma once
// Little binary serialisation for checkpoints and bed files: trivially copyable values and
// vectors of them, written in the machine's byte order with a magic tag and version, and
// closed by a checksum (64-bit FNV-1a of every byte before it).
//
// The reader trusts nothing: an array or string length is checked against the bytes left
// in the file before anything is allocated, and check_checksum() refuses a damaged file.
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "grancal/core/error.hpp"

namespace grancal {

// 64-bit FNV-1a, fed in pieces.
class Fnv1a64 {
 public:
  void add(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= static_cast<unsigned char>(p[i]);
      h_ *= 0x100000001b3ULL;
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  template <typename T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    value<std::uint64_t>(v.size());
    write(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void string(const std::string& s) {
    value<std::uint64_t>(s.size());
    write(s.data(), s.size());
  }
  // Appends the checksum of everything written so far (the reader's check_checksum()).
  void checksum() {
    const std::uint64_t h = hash_.value();
    out_.write(reinterpret_cast<const char*>(&h), sizeof h);
  }

 private:
  void write(const char* p, std::size_t n) {
    hash_.add(p, n);
    out_.write(p, static_cast<std::streamsize>(n));
  }
  std::ostream& out_;
  Fnv1a64 hash_;
};

class BinaryReader {
 public:
  // `source` names the file in messages. The stream's size (when it can seek) bounds every
  // length read from it.
  BinaryReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {
    const auto here = in_.tellg();
    if (here >= 0 && in_.seekg(0, std::ios::end)) {
      const auto end = in_.tellg();
      if (end >= here) left_ = static_cast<std::uint64_t>(end - here);
      in_.seekg(here);
    }
    in_.clear();
  }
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
    if (n > max_elements || n > left_ / sizeof(T))
      throw Error(fmt::format("{}: damaged file: an array of {} elements of {} bytes is longer than the {} bytes left",
                              source_, n, sizeof(T), left_));
    std::vector<T> v(n);
    read(reinterpret_cast<char*>(v.data()), n * sizeof(T));
    return v;
  }
  std::string string() {
    const auto n = value<std::uint64_t>();
    if (n > (1u << 20) || n > left_)
      throw Error(fmt::format("{}: damaged file: a string of {} bytes is longer than the {} bytes left", source_, n, left_));
    std::string s(n, '\0');
    read(s.data(), n);
    return s;
  }
  // Reads the stored checksum and refuses the file unless it matches what was read.
  void check_checksum() {
    const std::uint64_t computed = hash_.value();
    std::uint64_t stored = 0;
    read(reinterpret_cast<char*>(&stored), sizeof stored);
    if (stored != computed) throw Error(source_ + ": damaged file: checksum mismatch (the file was changed or cut short)");
    if (left_ != 0) throw Error(fmt::format("{}: damaged file: {} unexpected bytes after the checksum", source_, left_));
  }
  std::uint64_t bytes_left() const { return left_; }
  const std::string& source() const { return source_; }

 private:
  void read(char* p, std::size_t n) {
    if (n > left_) throw Error(source_ + ": damaged file: truncated (it ends in the middle of its data)");
    in_.read(p, static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) throw Error(source_ + ": damaged file: truncated (it ends in the middle of its data)");
    left_ -= n;
    hash_.add(p, n);
  }
  std::istream& in_;
  std::string source_;
  std::uint64_t left_ = std::numeric_limits<std::uint64_t>::max();
  Fnv1a64 hash_;
};

}  // namespace grancal
