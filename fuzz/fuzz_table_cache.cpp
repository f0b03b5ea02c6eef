// libFuzzer target: read_table_cache. The file ends in an FNV-1a checksum of every preceding
// byte; a mutated input would almost never pass it and the parser behind it would go untested,
// so the harness rewrites the last 8 bytes to the checksum of the rest (inputs shorter than the
// magic plus checksum are passed unchanged). Seeds are valid cache files, which this leaves
// unchanged.
#include <string>

#include "fuzz_support.hpp"
#include "tviv/geometry/table_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  std::string bytes(as_view(data, size));
  if (bytes.size() >= 16) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64, as table_cache.cpp
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i) {
      h ^= static_cast<std::uint8_t>(bytes[i]);
      h *= 1099511628211ull;
    }
    for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>((h >> (8 * i)) & 0xff);
  }
  const auto file = put_file("input.tvlc", bytes);
  return expect_clean([&] { tviv::read_table_cache(file); });
}
