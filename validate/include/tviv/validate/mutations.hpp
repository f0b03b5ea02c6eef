#pragma once
// Deliberately broken inputs, for showing that a validator can fail (a validator that never
// fails is not trusted), and the mutation catalog: named one-defect mutations of every stage's
// output (table entries, the 4D volume, its slices and boundary pieces, the projection, rendered
// images), the validators that look at each stage, and the matrix "mutation x validator ->
// caught / missed / not applicable" that `tviv validate --mutations`, notebook 05 and
// tests/validate/mutation_catalog_test.cpp show and assert.
//
// Conventions of the catalog:
//  - Every mutation starts from one correct, small, built-in input (MutationFixtures: a tiny
//    interval table, two synthetic series extracted with the 4-cube table, their projection
//    along t, a small rendered image) and applies ONE defect; the choice of where (which entry,
//    simplex, tetrahedron, pixel) is a function of the seed only, so the matrix is deterministic.
//  - A validator applies to the subjects of its input kind (MutationInput) and says pass or
//    fail; a cell is "caught" when it passes the correct input and fails the mutated one. A
//    validator that fails the correct input is reported (MutationMatrix::baseline_failures) and
//    its cells on that input are not counted as caught.
//  - Validators are registered generically (mutation_validators()): a new check is one line
//    there, and a new column of the matrix.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tviv/core/time_series.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/image.hpp"
#include "tviv/validate/consistency.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {
namespace render {
class GlRenderer;
}

struct RetriangulatedCell {
  SimplexMesh4 mesh;      // the volume with that cell's simplices replaced
  std::int64_t cell = -1;  // spatial cell index in the regular grid
};

// One interior cell of a regular grid's extracted volume (steps 0 and 1 of `series`, the 4-cube
// `table`) re-triangulated by the table entry of its x-mirrored case, mapped back: the same
// points and the same region, but its faces triangulated with another vertex order, which is
// what a table built without lexicographic insertion would do. Only cells whose outer 3-faces
// come out differently count (the others would be a no-op). The first such cell in index order,
// or nothing if the volume has none (a linear field, say).
std::optional<RetriangulatedCell> retriangulate_cell_mirrored(const SimplexMesh4& mesh,
                                                              const TimeSeries& series,
                                                              double alpha, double beta,
                                                              const IntervalTable& table);

// ---------------------------------------------------------------------------------------------
// The mutation catalog.

// Where in the pipeline a defect is made.
enum class MutationStage { table, volume, slice, boundary, projection, image };
const char* to_string(MutationStage stage);

// What a validator reads. Slice and boundary mutations change the volume or its boundary
// pieces, so they are volume subjects.
enum class MutationInput { table, volume, projection, image };
const char* to_string(MutationInput input);

// One correct volume input: a synthetic series on a box grid, its extracted volume and what
// the volume checks need to know about it.
struct MutationVolumeInput {
  std::string name;
  TimeSeries series;
  double alpha = 0, beta = 0;
  VolumeContext context;
  std::optional<double> expected_volume;  // the closed form of the total 4-volume
  std::string expected_volume_what;
  SimplexMesh4 mesh;
};

// Every correct input of the catalog, built once (make_mutation_fixtures; a second or two).
struct MutationFixtures {
  // Table stage: the complete interval table of the tetrahedron, and the same generated with
  // the exact kernel (compare_tables' independent reference).
  LookupTable table, reference_table;
  // Volume stage. "linear": f = a . (x, y, z, t) with generic a (alpha and beta crossings,
  // fully inside cells, a closed-form volume). "plateau": f = max(alpha, linear), so every
  // node below the slab sits exactly at alpha (a plateau at alpha, as integer data has).
  MutationVolumeInput linear, plateau;
  std::unique_ptr<IntervalTable> table3;  // the 3-cube table, for the slice checks
  std::unique_ptr<IntervalTable> table4;  // the 4-cube table the volumes were extracted with
  // Projection stage: the linear volume's simplices in a 3^3 block of interior cells, projected
  // along t (Table 2), and the block's fully inside cells.
  SimplexMesh4 projected;
  ProjectionFrame frame;
  ThickTetMesh tets;
  std::vector<ConstantCell> constant_cells;
  LinearField linear_field;  // the linear volume's field, for check_linear_thickness
  // Image stage: the projection rendered by the PT renderer (depth image, exact variant).
  render::Camera camera;
  double tau = 0;
  render::ImageF image;
  std::shared_ptr<render::GlRenderer> renderer;  // OSMesa; the matrix runs serially
  const MutationVolumeInput& volume(const std::string& name) const;
  MutationFixtures();
  ~MutationFixtures();
  MutationFixtures(const MutationFixtures&) = delete;
  MutationFixtures& operator=(const MutationFixtures&) = delete;
};
std::shared_ptr<const MutationFixtures> make_mutation_fixtures();

// `tets` rendered as the fixture's image is (exact variant, the paper's colour map, extinction
// tau): by the PT renderer, or by the CPU reference integrator.
render::ImageF render_volume(const MutationFixtures& fixtures, const ThickTetMesh& tets,
                             double tau, bool reference);

// What a validator looks at: one stage's output, correct or mutated. Only the fields of its
// input kind are meaningful.
struct MutationSubject {
  MutationInput input = MutationInput::volume;
  std::shared_ptr<const MutationFixtures> fixtures;
  LookupTable table;                          // table
  const MutationVolumeInput* volume = nullptr;  // volume, projection: where the mesh came from
  SimplexMesh4 mesh;                          // volume, projection (the projected volume)
  std::optional<BoundaryPieces> pieces;       // volume: set when the boundary pieces are mutated
  ThickTetMesh tets;                          // projection, image
  render::ImageF image;                       // image: the PT depth image under test
};

// The correct subject of an input kind; `volume` names the volume input ("linear" or
// "plateau") for volume subjects.
MutationSubject correct_subject(const std::shared_ptr<const MutationFixtures>& fixtures,
                                MutationInput input, const std::string& volume = "linear");

struct Mutation {
  std::string name;         // "stage.what", unique
  MutationStage stage = MutationStage::volume;
  MutationInput input = MutationInput::volume;
  std::string volume = "linear";  // the volume input, for volume subjects
  std::string description;  // one line: the defect
  // Applies the defect to a copy of the correct subject. Throws std::logic_error if the input
  // has no place for it (a catalog bug, not a result).
  std::function<MutationSubject(const MutationSubject& correct, std::uint64_t seed)> apply;
};

// The catalog (at least 25 mutations), in a fixed order.
const std::vector<Mutation>& mutation_catalog();
const Mutation* find_mutation(const std::string& name);

struct ValidatorVerdict {
  bool passed = true;
  std::string detail;  // one line: the failing check's worst offender, or what was measured
};

struct MutationValidator {
  std::string name;          // unique column name ("volume.facets", ...)
  MutationInput input = MutationInput::volume;
  std::string description;   // one line: what it checks
  // Why the validator exists although it catches no mutation of the catalog (empty: it must
  // catch at least one).
  std::string silent_reason;
  // nullopt: does not apply to this subject (e.g. no closed-form volume for it).
  std::function<std::optional<ValidatorVerdict>(const MutationSubject&)> run;
  // Optional: the bytes of what the validator reads. Where a mutation leaves them equal to the
  // correct subject's, the verdict is the correct subject's (validators are deterministic), and
  // the run is skipped (TetGen forks four processes per run).
  std::function<std::string(const MutationSubject&)> reads = nullptr;
};

// Every validator of validate/ (table checks, consistency checks, thickness checks) and the
// image comparisons of render/, wrapped for the catalog. Register a new check here.
const std::vector<MutationValidator>& mutation_validators();

enum class MutationCell { not_applicable, caught, missed };
const char* to_string(MutationCell cell);

struct MutationMatrix {
  std::vector<std::string> mutations, validators;  // rows, columns
  std::vector<std::vector<MutationCell>> cells;    // [mutation][validator]
  std::vector<std::vector<std::string>> details;   // the failing check's line where caught
  // Validators that fail a correct input (their column is not trusted on that input): "name
  // on input: detail".
  std::vector<std::string> baseline_failures;
  std::vector<std::string> inputs;  // one line per correct input: what it is, its size
  double seconds = 0;
  std::size_t caught_by(std::size_t mutation) const;   // validators that catch it
  std::size_t catches(std::size_t validator) const;    // mutations it catches
  // Mutations caught by no validator; validators that catch none and have no silent_reason.
  std::vector<std::string> uncaught_mutations() const;
  std::vector<std::string> blind_validators() const;
  bool passed() const;  // no uncaught mutation, no blind validator, no baseline failure
};

// Runs every mutation of the catalog through every validator that applies (seed: where the
// defects go).
MutationMatrix run_mutation_matrix(std::uint64_t seed = 1);

// Text (one row per mutation, a column per validator, "caught by" count), Markdown (the same
// as a table) and JSON renderings.
std::string mutation_matrix_text(const MutationMatrix& m);
std::string mutation_matrix_markdown(const MutationMatrix& m);
std::string mutation_matrix_json(const MutationMatrix& m);

}  // namespace tviv
