#pragma once
// Series targets: the input is the collection file (.pvd or .csv); two small valid step files,
// a.vti and b.vti (a 3 x 2 x 2 regular grid, values 0..11 and 1..12), lie beside it so that the
// seeds reference real steps. The series is opened and its first steps loaded (lazily loaded
// steps are where a bad reference surfaces).
#include <algorithm>

#include "fuzz_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv::fuzz {

inline void write_step_files() {
  for (int k = 0; k < 2; ++k) {
    Dataset d;
    d.grid = RegularGrid{{3, 2, 2}, {0, 0, 0}, {1, 1, 1}};
    DataArray a{"f", 1, {}};
    for (int i = 0; i < 12; ++i) a.values.push_back(i + k);
    d.point_arrays.push_back(a);
    write_dataset(scratch_dir() / (k == 0 ? "a.vti" : "b.vti"), d);
  }
}

inline int open_and_load(const std::string& name, std::string_view bytes) {
  const auto file = put_file(name, bytes);
  return expect_clean([&] {
    const TimeSeries s = open_series({file.string()});
    for (std::size_t k = 0; k < std::min<std::size_t>(s.step_count(), 4); ++k) s.values(k);
  });
}

}  // namespace tviv::fuzz

#define TVIV_FUZZ_SERIES(extension)                                                   \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                                \
    tviv::fuzz::write_step_files();                                                   \
    return 0;                                                                         \
  }                                                                                   \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return tviv::fuzz::open_and_load("input" extension, tviv::fuzz::as_view(data, size)); \
  }
