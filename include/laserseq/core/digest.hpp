#pragma once
/// @file
/// A 64-bit FNV-1a digest, written "fnv1a64:" and 16 hex digits: enough to notice that a file or an
/// instance changed, not a cryptographic hash.

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace laserseq {

/// Incremental FNV-1a (64 bit). Plain value; deterministic across platforms for the same bytes (values are
/// added by their object representation: the same on every little-endian IEEE-754 platform).
class Fnv1a64 {
 public:
  /// Adds bytes.
  Fnv1a64& bytes(const void* data, std::size_t n) noexcept {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ULL;
    }
    return *this;
  }
  /// Adds a string's characters.
  Fnv1a64& text(std::string_view s) noexcept { return bytes(s.data(), s.size()); }
  /// Adds a trivially copyable value's bytes.
  template <class T>
    requires std::is_trivially_copyable_v<T>
  Fnv1a64& value(const T& v) noexcept {
    return bytes(&v, sizeof v);
  }
  /// The digest so far.
  [[nodiscard]] std::uint64_t digest() const noexcept { return h_; }
  /// "fnv1a64:" and the digest in 16 hex digits.
  [[nodiscard]] std::string str() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "fnv1a64:%016" PRIx64, h_);
    return buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace laserseq
