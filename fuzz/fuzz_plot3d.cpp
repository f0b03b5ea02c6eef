// libFuzzer target: PLOT3D. The input is a grid file, optionally followed by the separator
// below and a Q (solution) file; the pair is read as the spec "input.xyz+input.q".
#include "fuzz_support.hpp"
#include "tviv/core/io.hpp"

namespace {
constexpr std::string_view kSeparator = "\n--tviv-fuzz-plot3d-solution--\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tviv::fuzz;
  const std::string_view input = as_view(data, size);
  const std::size_t cut = input.find(kSeparator);
  const auto grid = put_file("input.xyz", input.substr(0, cut));
  std::string spec = grid.string();
  if (cut != std::string_view::npos)
    spec += "+" + put_file("input.q", input.substr(cut + kSeparator.size())).string();
  return expect_clean([&] { tviv::read_dataset(spec); });
}
