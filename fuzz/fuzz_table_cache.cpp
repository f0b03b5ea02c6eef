// libFuzzer target: read_table_cache, checksum fixed up (see fuzz_table_cache_input.hpp).
#include "fuzz_table_cache_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  return expect_clean([&] { feed_table_cache(as_view(data, size)); });
}
