#pragma once
// One target per single-file format: the input is the whole file, named with the format's
// extension. The dataset is read with default options (NaN/Inf rejected, all arrays decoded).
#include "fuzz_support.hpp"
#include "tviv/core/io.hpp"

#define TVIV_FUZZ_DATASET(extension)                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    using namespace tviv::fuzz;                                                       \
    const auto file = put_file("input" extension, as_view(data, size));               \
    return expect_clean([&] { tviv::read_dataset(file.string()); });                  \
  }
