// libFuzzer target: render scene files (see fuzz_scene_input.hpp).
#include "fuzz_scene_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  return expect_clean([&] { feed_scene(as_view(data, size)); });
}
