#pragma once
// The degeneracy stress suite for projection: generated families of 4-simplex meshes, each run
// through every classifier, the decomposition and every thickness validator.
//
// Families built here (no extraction needed): Kuhn-triangulated plates (every 4-cube cell of a
// grid x time split into 24 positively oriented 4-simplices over its 16 nodes, with node
// VertexKeys as extraction would give them) on regular, offset (2^30), tiny (1e-9),
// curvilinear, collapsed and 1-ulp-perturbed grids, along t and along directions that make
// points coincident, collinear and coplanar; integer-lattice and 1-ulp-perturbed lattice
// simplices; random simplices; one hand-made simplex per class. Families through extraction:
// make_extraction_stress_cases.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {

struct PlateSpec {
  Index3 cells{2, 2, 2};
  Vec3 origin{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  std::vector<double> times{0, 1};
  double jitter = 0.0;          // node displacement, fraction of the spacing (curvilinear)
  bool collapse = false;        // collapse the last x layer of cells and the first y=0 x-edges
  bool ulp_perturb = false;     // move every space-time node by one ulp on a random axis
  std::uint64_t seed = 1;
};

// The Kuhn triangulation of every cell x [t_k, t_k+1]. Point i is space-time node i (spatial
// node + step * node count), key {i, i, 0}; simplex_cell = spatial cell + step * cell count.
// `constant_cells` gets every cell with thickness t_k+1 - t_k; `node_count` the spatial nodes.
SimplexMesh4 make_kuhn_plate(const PlateSpec& spec, std::vector<ConstantCell>* constant_cells,
                             std::uint64_t* node_count);

struct StressCase {
  std::string family;
  SimplexMesh4 mesh;
  ProjectOptions options;                    // direction, shortcut node count
  std::vector<ConstantCell> constant_cells;  // empty when the family has none
  std::optional<LinearField> linear;         // the field, when it is linear (check_linear_thickness)
};

// Every built-in family. `scale` multiplies the sizes (1 = quick, for tests).
std::vector<StressCase> make_stress_cases(std::uint64_t seed = 1, int scale = 1);

// Families that go through extraction (the lazily cached 4-cube table and the prism table):
// integer values with many exactly at alpha and beta, plateaus, the constant plate, a linear
// field, a curvilinear grid, a tetrahedral grid, coordinates offset by 2^30, cells of size
// 1e-9, and values 1 ulp off the isovalues. Each comes with its fully-inside cells.
std::vector<StressCase> make_extraction_stress_cases(std::uint64_t seed = 1, int scale = 1);

struct StressResult {
  std::string family;
  std::uint64_t simplices = 0, tets = 0;
  std::array<std::uint64_t, kProjectionClassCount> class_count{};
  std::uint64_t shortcut_decided = 0;
  std::uint64_t shortcut_differences = 0;  // shortcut vs full exact classification (must be 0)
  std::uint64_t exact_differences = 0;     // filtered vs exact constructions (must be 0)
  std::uint64_t naive_differences = 0;     // naive double vs exact (reported)
  double max_dt_error = 0.0;               // |dt filtered - dt exact constructions|, max
  double max_dt_relative_error = 0.0;
  std::vector<ThicknessReport> reports;    // finite, simplex-volume, fibre, thick-vertex,
                                           // constant-thickness, linear-thickness
  bool table1_fails_constant = false;      // when the family has constant cells
  bool table1_fails_linear = false;        // when the family's field is linear
  bool passed = true;
};

struct StressRunOptions {
  int fibre_samples = 1000;
  int samples_per_cell = 4;
  bool exact_constructions = true;  // also run the (slow) Epeck classifier
  std::uint64_t seed = 1;
};

StressResult run_stress_case(const StressCase& c, const StressRunOptions& options = {});

}  // namespace tviv
