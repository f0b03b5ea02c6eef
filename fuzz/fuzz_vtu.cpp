// libFuzzer target: read_dataset on a .vtu file (see fuzz_inputs.hpp).
#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  return expect_clean([&] { feed_dataset(".vtu", as_view(data, size)); });
}
