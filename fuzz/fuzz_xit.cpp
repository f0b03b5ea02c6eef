// libFuzzer target: the IJK .xit table reader (see fuzz_xit_input.hpp).
#include "fuzz_xit_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  return expect_clean([&] { feed_xit(as_view(data, size)); });
}
