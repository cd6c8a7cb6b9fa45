#pragma once
/// \file fnv1a.hpp
/// FNV-1a, 64 bit: the one content hash of graspbench (model weights, scene files, cache keys, seeds of
/// purposes). Not cryptographic; it detects changed content, not tampering.
///
/// graspbench's offset basis is 1469598103934665603, not the published 14695981039346656037 (a digit short).
/// It is kept on purpose: every model file's weights_fnv1a64, every cache key and every trial seed (through
/// the seeds of purposes) was made with it, and changing it would reject those files and move every seeded
/// result. The algorithm is FNV-1a all the same (the tests check the published vectors with the published basis).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace graspbench {

/// Incremental FNV-1a 64: feeding bytes in pieces gives the same value as feeding them at once.
class Fnv1a64 {
 public:
  static constexpr std::uint64_t kOffsetBasis = 1469598103934665603ULL;  ///< graspbench's (see above)
  static constexpr std::uint64_t kPublishedOffsetBasis = 14695981039346656037ULL;
  static constexpr std::uint64_t kPrime = 1099511628211ULL;

  constexpr explicit Fnv1a64(std::uint64_t offset_basis = kOffsetBasis) : state_(offset_basis) {}

  constexpr Fnv1a64& add(std::string_view bytes) {
    for (char c : bytes) state_ = (state_ ^ static_cast<unsigned char>(c)) * kPrime;
    return *this;
  }
  Fnv1a64& add(const void* data, std::size_t size) {
    return add(std::string_view(static_cast<const char*>(data), size));
  }
  /// The object representation of a trivially copyable value (host byte order: for local cache keys only).
  template <class T>
  Fnv1a64& addValue(const T& value) {
    return add(&value, sizeof value);
  }
  constexpr std::uint64_t value() const { return state_; }
  /// value() as 16 lower-case hex digits.
  std::string hex() const;

 private:
  std::uint64_t state_;
};

constexpr std::uint64_t fnv1a64(std::string_view bytes) { return Fnv1a64().add(bytes).value(); }

/// `value` as 16 lower-case hex digits, zero-padded.
std::string hex64(std::uint64_t value);

/// Feeds a file's bytes into `hash`; throws std::runtime_error naming the file when it cannot be read.
void addFileBytes(Fnv1a64& hash, const std::filesystem::path& file);

/// FNV-1a 64 of a file's bytes as 16 hex digits; throws std::runtime_error naming the file when it cannot be read.
std::string fileFnv1a64(const std::filesystem::path& file);

}  // namespace graspbench
