#pragma once
// How fuzz_table_cache turns its input into a read_table_cache call (shared with the replay of
// committed inputs in tests/geometry/fuzz_regression_test.cpp). The file ends in an FNV-1a
// checksum of every preceding byte; a mutated input would almost never pass it and the parser
// behind it would go untested, so the last 8 bytes are rewritten to the checksum of the rest
// (inputs shorter than the magic plus checksum are passed unchanged). Valid cache files, the
// seeds, are left unchanged by this.
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "tviv/geometry/table_cache.hpp"

namespace tviv::fuzz {

inline std::string with_cache_checksum(std::string_view input) {
  std::string bytes(input);
  if (bytes.size() >= 16) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64, as geometry/src/table_cache.cpp
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i) {
      h ^= static_cast<std::uint8_t>(bytes[i]);
      h *= 1099511628211ull;
    }
    for (int i = 0; i < 8; ++i)
      bytes[bytes.size() - 8 + i] = static_cast<char>((h >> (8 * i)) & 0xff);
  }
  return bytes;
}

inline void feed_table_cache(std::string_view input) {
  read_table_cache(put_file("input.tvlc", with_cache_checksum(input)));
}

}  // namespace tviv::fuzz
