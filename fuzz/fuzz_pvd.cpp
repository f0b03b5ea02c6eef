// libFuzzer target: open_series on a .pvd collection, steps a.vti and b.vti beside it (see
// fuzz_inputs.hpp).
#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tviv::fuzz::write_step_files();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  return expect_clean([&] { feed_series(".pvd", as_view(data, size)); });
}
