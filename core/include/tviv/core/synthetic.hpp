#pragma once
// Synthetic time-varying fields with known structure, for demos, tests and benchmarks. Each is
// named; its formula is in synthetic.cpp beside its generator. Steps are computed when loaded,
// so a long synthetic series costs the memory of the steps in use only.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/time_series.hpp"

namespace tviv {

struct SyntheticOptions {
  Index3 dims{0, 0, 0};  // nodes per axis; 0 = the field's default
  int steps = 0;         // time steps; 0 = the field's default
  double t0 = 0.0;       // time of step 0
  double time_step = 1.0;
  std::array<double, 4> linear{1.0, 0.5, 0.25, 2.0};  // "linear": f = a x + b y + c z + d t
  double plate_value = 1.0;                           // "constant-plate"
  double tet_max_volume = 0.0;  // tetrahedral fields: TetGen volume bound (0 = default)
  std::uint64_t seed = 1;       // "blobs": blob placement
};

struct SyntheticInfo {
  std::string name;
  std::string description;
  std::array<double, 2> suggested_interval;  // an interval that shows the field's structure
};

const std::vector<SyntheticInfo>& synthetic_fields();
bool is_synthetic_name(const std::string& name);

// The named series; throws InputError listing the names for an unknown one, or for bad options.
TimeSeries make_synthetic_series(const std::string& name, const SyntheticOptions& options = {});

// Tetrahedral meshes made with TetGen ("box": the unit cube; "sphere": a subdivided icosahedron
// of radius 1), with at most `max_volume` per tetrahedron.
TetrahedralGrid tetgen_mesh(const std::string& shape, double max_volume);

}  // namespace tviv
