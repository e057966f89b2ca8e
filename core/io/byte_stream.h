// Values appended to and read back from a string of bytes, as their bytes: the MPI ranks of a study
// exchange their results this way (core/study/replica_result.h) and a run writes its checkpoints so
// (core/sim/checkpoint.h). Both ends are the same build on the same kind of machine, so byte order
// and layout agree; the checkpoint's header says which build wrote it.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace sg {

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  // `what` names the bytes in messages ("checkpoint run/checkpoint.sgc").
  ByteReader(const std::string& bytes, std::string what, std::size_t at = 0)
      : bytes_(bytes), what_(std::move(what)), at_(at) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  // A flag: a byte that must be 0 or 1 (any other value is not a bool, and loading it would be undefined).
  void get(bool& v) {
    std::uint8_t b = 0;
    get(b);
    if (b > 1) fail("holds a flag of value " + std::to_string(b) + " (0 or 1 allowed)");
    v = b == 1;
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    need(n);
    s.assign(bytes_, at_, n);
    at_ += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - at_) / sizeof(T)) fail("cut short");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));  // an empty vector's data() may be null
    at_ += n * sizeof(T);
  }
  // A count that must equal `expected` (a vector's length restored into a state of fixed size).
  void expect(std::uint64_t got, std::uint64_t expected, const char* of) const {
    if (got != expected)
      fail(std::string("holds ") + std::to_string(got) + " " + of + " where " + std::to_string(expected) +
           " were expected");
  }
  bool done() const { return at_ == bytes_.size(); }
  std::size_t position() const { return at_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(what_ + ": " + why + " (at byte " + std::to_string(at_) + " of " +
                             std::to_string(bytes_.size()) + ")");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) fail("cut short");
  }
  const std::string& bytes_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace sg
