// Little-endian encoding of numbers and strings into a byte buffer, and a reader
// that checks every length against what is left: a short or damaged buffer gives
// an error, never a read past its end. The saved state is written with it.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "minor/pose2d.h"

namespace minor {

class ByteWriter {
 public:
  void u8(uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u16(uint16_t v) { put(v, 2); }
  void u32(uint32_t v) { put(v, 4); }
  void u64(uint64_t v) { put(v, 8); }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f32(float v) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    u32(b);
  }
  void f64(double v) {
    uint64_t b;
    std::memcpy(&b, &v, 8);
    u64(b);
  }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void text(const std::string& s) {
    u64(s.size());
    bytes_ += s;
  }
  void pose(const Pose2D& p) {
    f64(p.x);
    f64(p.y);
    f64(p.theta);
  }
  /// A four-letter section name, checked by the reader.
  void tag(const char (&t)[5]) { bytes_.append(t, 4); }

  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  void put(uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  std::string bytes_;
};

/// Reads what a ByteWriter wrote. After the first failure every read fails and
/// returns zero; error() says where it went wrong.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : data_(bytes) {}

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  size_t left() const { return data_.size() - pos_; }
  void fail(const std::string& why) {
    if (error_.empty())
      error_ = why + " (at byte " + std::to_string(pos_) + ")";
  }

  uint8_t u8() { return static_cast<uint8_t>(get(1)); }
  uint16_t u16() { return static_cast<uint16_t>(get(2)); }
  uint32_t u32() { return static_cast<uint32_t>(get(4)); }
  uint64_t u64() { return get(8); }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  float f32() {
    const uint32_t b = u32();
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  }
  double f64() {
    const uint64_t b = u64();
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  bool boolean() {
    const uint8_t v = u8();
    if (v > 1)
      fail("a flag is neither 0 nor 1");
    return v == 1;
  }
  std::string text() {
    const uint64_t n = u64();
    if (!ok() || n > left()) {
      fail("a string runs past the end");
      return {};
    }
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Pose2D pose() {
    Pose2D p;
    p.x = f64();
    p.y = f64();
    p.theta = f64();
    return p;
  }
  /// A count of items of at least `item_bytes` each: refused when the rest of
  /// the buffer cannot hold that many (so that no damaged count allocates).
  size_t count(size_t item_bytes) {
    const uint64_t n = u64();
    if (ok() && item_bytes > 0 && n > left() / item_bytes) {
      fail("a count of " + std::to_string(n) + " runs past the end");
      return 0;
    }
    return ok() ? static_cast<size_t>(n) : 0;
  }
  void tag(const char (&t)[5]) {
    if (!ok())
      return;
    if (left() < 4 || data_.compare(pos_, 4, t, 4) != 0) {
      fail(std::string("section '") + t + "' missing");
      return;
    }
    pos_ += 4;
  }

 private:
  uint64_t get(int n) {
    if (!ok())
      return 0;
    if (left() < static_cast<size_t>(n)) {
      fail("the data ends early");
      return 0;
    }
    uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= static_cast<uint64_t>(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
    pos_ += n;
    return v;
  }
  const std::string& data_;
  size_t pos_ = 0;
  std::string error_;
};

}  // namespace minor
