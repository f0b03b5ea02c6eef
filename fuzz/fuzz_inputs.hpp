#pragma once
// How each core fuzz target turns its input bytes into a reader call. Shared by the libFuzzer
// targets (fuzz_<target>.cpp) and by the regression test that replays committed crash inputs
// (tests/core/regression_test.cpp), so a committed input means the same thing in both.
// Each feed_* may throw tviv::InputError (an accepted outcome); anything else is a bug.
#include <algorithm>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv::fuzz {

// Single-file formats: the input is the whole file, named with the format's extension, read
// with default options (NaN/Inf rejected, all arrays decoded).
inline void feed_dataset(const std::string& extension, std::string_view bytes) {
  read_dataset(put_file("input" + extension, bytes).string());
}

// PLOT3D: a grid file, optionally followed by kPlot3dSeparator and a Q (solution) file; the pair
// is read as the spec "input.xyz+input.q".
inline constexpr std::string_view kPlot3dSeparator = "\n--tviv-fuzz-plot3d-solution--\n";
inline void feed_plot3d(std::string_view bytes) {
  const std::size_t cut = bytes.find(kPlot3dSeparator);
  std::string spec = put_file("input.xyz", bytes.substr(0, cut)).string();
  if (cut != std::string_view::npos)
    spec += "+" + put_file("input.q", bytes.substr(cut + kPlot3dSeparator.size())).string();
  read_dataset(spec);
}

// Series: the input is the collection file (.pvd or .csv); two small valid step files, a.vti
// and b.vti (a 3 x 2 x 2 regular grid, values 0..11 and 1..12), lie beside it so that seeds can
// reference real steps. The series is opened and its first steps loaded (lazily loaded steps
// are where a bad reference surfaces).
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
inline void feed_series(const std::string& extension, std::string_view bytes) {
  const TimeSeries s = open_series({put_file("input" + extension, bytes).string()});
  for (std::size_t k = 0; k < std::min<std::size_t>(s.step_count(), 4); ++k) s.values(k);
}

// Dispatch by target name (the folder names under tests/data/regressions/). Returns false
// for a name this header does not know.
inline bool feed(const std::string& target, std::string_view bytes) {
  for (const char* ext : {"vti", "vts", "vtu", "vtk", "nrrd"})
    if (target == ext) return feed_dataset(std::string(".") + ext, bytes), true;
  if (target == "plot3d") return feed_plot3d(bytes), true;
  if (target == "pvd" || target == "csv") {
    write_step_files();
    return feed_series("." + target, bytes), true;
  }
  return false;
}

}  // namespace tviv::fuzz
