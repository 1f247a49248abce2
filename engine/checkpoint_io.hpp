#pragma once
// The bytes of a checkpoint: a writer that appends plain values, vectors and strings, and a
// reader that checks every length against what is left, so that a damaged or hostile file
// gives a CheckpointError naming what was being read, never a crash or a huge allocation.
// Values are stored in the machine's byte order; the file header records it (checkpoint.hpp).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace riser {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* b = reinterpret_cast<const char*>(&v);
    bytes_.append(b, sizeof(T));
  }
  template <class T, class Allocator>
  void put_vector(const std::vector<T, Allocator>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    if (!s.empty()) bytes_.append(s.data(), s.size());
  }
  // A section name, checked on reading: a misaligned reader stops at the next tag.
  void tag(std::string_view name) { put_string(name); }

  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T, class Allocator = std::allocator<T>>
  std::vector<T, Allocator> get_vector(const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n > (bytes_.size() - pos_) / sizeof(T)) fail(what, "its length runs past the end");
    std::vector<T, Allocator> v(static_cast<std::size_t>(n));
    // memcpy from or to a null pointer is undefined even for zero bytes (an empty vector).
    if (!v.empty()) std::memcpy(v.data(), bytes_.data() + pos_, v.size() * sizeof(T));
    pos_ += v.size() * sizeof(T);
    return v;
  }
  std::string get_string(const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n > bytes_.size() - pos_) fail(what, "its length runs past the end");
    std::string s(bytes_.substr(pos_, static_cast<std::size_t>(n)));
    pos_ += s.size();
    return s;
  }
  void expect_tag(std::string_view name) {
    const std::string got = get_string("a section name");
    if (got != name) fail("a section name", "expected '" + std::string(name) + "', found '" + got.substr(0, 40) + "'");
  }
  bool at_end() const { return pos_ == bytes_.size(); }

  [[noreturn]] void fail(const char* what, const std::string& problem) const {
    throw CheckpointError(std::string("while reading ") + what + ": " + problem);
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (bytes_.size() - pos_ < n) fail(what, "the data ends early");
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace riser
