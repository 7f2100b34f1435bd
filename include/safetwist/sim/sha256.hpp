#pragma once
/// \file
/// SHA-256 (FIPS 180-4): the digests that identify a sweep (its resolved scenario text and
/// the contents of every file it read), so that merge can tell shards of one sweep from
/// shards of another. Not real-time (sha256File reads a file).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace safetwist::sim {

/// Incremental SHA-256: update() any number of times, then digest() once.
class Sha256 {
 public:
  Sha256() noexcept;
  void update(const void* data, std::size_t size) noexcept;
  /// The 32-byte digest of everything given to update(); the object is spent afterwards.
  std::array<std::uint8_t, 32> digest() noexcept;

 private:
  void compress(const std::uint8_t* block) noexcept;  // one 64-byte block into state_
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};  // the bytes of an incomplete block
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes given so far
};

/// The digest of `data` as 64 lowercase hexadecimal digits.
std::string sha256Hex(std::string_view data);

/// The digest of the contents of the file at `path` as 64 lowercase hexadecimal digits;
/// throws ConfigError ("PATH: cannot read ...") if it cannot be read.
std::string sha256FileHex(const std::string& path);

}  // namespace safetwist::sim
