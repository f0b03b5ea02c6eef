// The correct inputs of the mutation catalog (mutations.hpp): small, synthetic, built once.
#include <algorithm>
#include <stdexcept>

#include "tviv/core/grid.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/reference.hpp"
#include "tviv/validate/mutations.hpp"

namespace tviv {
namespace {

// 6^3 nodes on [0, 1]^3, two steps at t = 0 and 1: large enough for interior cells of every
// kind (crossed by alpha, by beta, fully inside), small enough that the whole matrix takes
// seconds.
constexpr std::int64_t kNodes = 6;
// A generic gradient (no two axes alike, so cells meet many different cases) whose rise over a
// space-time cell (0.2 (1 + 0.7 + 0.4) + 0.3 = 0.72) is below the slab width 1: some cells lie
// fully inside, and no cell has nodes both below alpha and at or above beta (which keeps the
// plateau field's volume in closed form, below).
constexpr std::array<double, 4> kGradient{1.0, 0.7, 0.4, 0.3};

template <class F>
TimeSeries sampled(const RegularGrid& grid, F f) {
  std::vector<std::vector<double>> fields;
  const std::vector<double> times{0.0, 1.0};
  for (double t : times) {
    std::vector<double> v(static_cast<std::size_t>(node_count(grid)));
    for (std::int64_t i = 0; i < node_count(grid); ++i) {
      const Vec3 p = node_position(grid, i);
      v[static_cast<std::size_t>(i)] = f(p, t);
    }
    fields.push_back(std::move(v));
  }
  return make_in_memory_series(grid, times, std::move(fields), "mutation catalog");
}

double linear(const Vec3& p, double t) {
  return kGradient[0] * p[0] + kGradient[1] * p[1] + kGradient[2] * p[2] + kGradient[3] * t;
}

MutationVolumeInput volume_input(std::string name, TimeSeries series, double alpha, double beta,
                                 const IntervalTable& table4) {
  MutationVolumeInput in{std::move(name), std::move(series), alpha, beta, {}, {}, {}, {}};
  in.context = volume_context(in.series, 0, 1, alpha, beta);
  ExtractTables tables;
  tables.cube4 = &table4;
  ExtractOptions eo;
  eo.alpha = alpha;
  eo.beta = beta;
  in.mesh = extract_interval_volume(in.series, tables, eo);
  return in;
}

}  // namespace

MutationFixtures::MutationFixtures() = default;
MutationFixtures::~MutationFixtures() = default;

const MutationVolumeInput& MutationFixtures::volume(const std::string& name) const {
  if (name == linear.name) return linear;
  if (name == plateau.name) return plateau;
  throw std::logic_error("mutation catalog: no volume input '" + name + "'");
}

std::shared_ptr<const MutationFixtures> make_mutation_fixtures() {
  auto fx = std::make_shared<MutationFixtures>();
  // The tetrahedron's 81 interval entries: every kind of entry the checks know (prisms, wedges,
  // vertical simplices, faces shared with neighbours) at a cost of milliseconds per check.
  fx->table = generate_table(make_simplex(3), TableType::interval);
  fx->reference_table = generate_table(make_simplex(3), TableType::interval, TableKernel::exact);
  fx->table3 = make_interval_table(make_cube(3));
  fx->table4 = make_interval_table(make_cube(4));

  RegularGrid grid;
  grid.dims = {kNodes, kNodes, kNodes};
  const double h = 1.0 / double(kNodes - 1);
  grid.spacing = {h, h, h};
  const std::array<double, 4> lo{0, 0, 0, 0}, hi{1, 1, 1, 1};

  fx->linear = volume_input("linear", sampled(grid, linear), 0.9, 1.9, *fx->table4);
  fx->linear.expected_volume = linear_slab_volume(lo, hi, kGradient, 0.0, 0.9, 1.9);
  fx->linear.expected_volume_what = "closed-form slab volume";

  // max(alpha, linear): nodes below alpha sit at alpha. No cell has a node at alpha below the
  // slab and one at or above beta (see kGradient), so cells crossing beta have linear values and
  // the region is exactly {linear <= beta} in the box.
  static constexpr double pa = 1.0, pb = 2.0;
  fx->plateau = volume_input("plateau",
                             sampled(grid, [](const Vec3& p, double t) {
                               return std::max(pa, linear(p, t));
                             }),
                             pa, pb, *fx->table4);
  fx->plateau.expected_volume = halfspace_box_volume(lo, hi, kGradient, pb);
  fx->plateau.expected_volume_what = "closed-form half-space volume";

  ProjectOptions po = projection_options(grid);
  po.parallel = false;
  fx->frame = make_projection_frame(po.direction);
  // The projection input: the linear volume's simplices in the 3 x 3 x 3 block of interior cells
  // (crossed by alpha and beta, and fully inside ones), small enough that sampling checks see
  // every simplex's shadow many times.
  auto in_block = [&](std::uint64_t cell) {
    const std::int64_t n = kNodes - 1, c = static_cast<std::int64_t>(cell) % (n * n * n);
    const std::int64_t i = c % n, j = c / n % n, k = c / (n * n);
    return i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3;
  };
  fx->projected = fx->linear.mesh;
  fx->projected.simplices.clear();
  fx->projected.simplex_cell.clear();
  for (std::size_t k = 0; k < fx->linear.mesh.simplices.size(); ++k)
    if (in_block(fx->linear.mesh.simplex_cell[k])) {
      fx->projected.simplices.push_back(fx->linear.mesh.simplices[k]);
      fx->projected.simplex_cell.push_back(fx->linear.mesh.simplex_cell[k]);
    }
  fx->tets = project_simplices(fx->projected, po);
  for (const ConstantCell& c : fully_inside_cells(fx->linear.series, fx->linear.alpha, fx->linear.beta))
    if (in_block(c.cell)) fx->constant_cells.push_back(c);
  fx->linear_field.gradient = kGradient;
  fx->linear_field.alpha = fx->linear.alpha;
  fx->linear_field.beta = fx->linear.beta;
  fx->linear_field.times = {0.0, 1.0};
  fx->linear_field.cell_count = static_cast<std::uint64_t>(cell_count(grid));

  // A small image: large enough that one tetrahedron covers pixels, small enough for the CPU
  // reference to take milliseconds.
  constexpr int kPixels = 64;
  fx->tau = 2.0;
  {
    render::DrawList list;
    list.volumes.push_back({&fx->tets, fx->tau, render::ColorMap::paper({0.0, 1.0})});
    std::array<double, 3> blo, bhi;
    render::bounds(list, blo, bhi);
    fx->camera = render::fit_camera(blo, bhi, {0.31, 0.23, -1.0}, render::Projection::orthographic,
                                    kPixels, kPixels);
  }
  fx->renderer = std::make_shared<render::GlRenderer>(kPixels, kPixels);
  fx->image = render_volume(*fx, fx->tets, fx->tau, false);
  return fx;
}

render::ImageF render_volume(const MutationFixtures& fx, const ThickTetMesh& tets, double tau,
                             bool reference) {
  render::DrawList list;
  list.volumes.push_back({&tets, tau, render::ColorMap::paper({0.0, 1.0})});
  list.variant = render::PtVariant::exact;
  return reference ? render::render_reference(list, fx.camera)
                   : fx.renderer->render(list, fx.camera);
}

MutationSubject correct_subject(const std::shared_ptr<const MutationFixtures>& fx,
                                MutationInput input, const std::string& volume) {
  MutationSubject s;
  s.input = input;
  s.fixtures = fx;
  switch (input) {
    case MutationInput::table:
      s.table = fx->table;
      break;
    case MutationInput::volume:
      s.volume = &fx->volume(volume);
      s.mesh = s.volume->mesh;
      break;
    case MutationInput::projection:
      s.volume = &fx->linear;
      s.mesh = fx->projected;
      s.tets = fx->tets;
      break;
    case MutationInput::image:
      s.volume = &fx->linear;
      s.tets = fx->tets;
      s.image = fx->image;
      break;
  }
  return s;
}

}  // namespace tviv
