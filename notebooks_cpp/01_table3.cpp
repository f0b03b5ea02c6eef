// Notebook 1: the paper's Table 3 reproduced. For each data set: 4D interval volume
// construction and decomposition time, 4-simplices, tetrahedra with volume, render time,
// tetrahedra per 4-simplex and the class histogram, beside the paper's own rows.
#include <cmath>
#include <memory>

#include "notebook.hpp"
#include "tviv/core/derived_series.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

struct DataSet {
  std::string name, command;
  TimeSeries series;
  double alpha, beta;
};

double tet_volume(const ThickTetMesh& m, const std::array<std::uint32_t, 4>& t) {
  const auto &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]], &d = m.points[t[3]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "01_table3", "The paper's Table 3, reproduced");
  report.text("Construction and decomposition time = table entries generated on first use + "
              "4-simplex extraction + projection, classification and decomposition into "
              "tetrahedra (wall clock, both cores, cold table cache), as in the paper. Render time "
              "= one 512 x 512 frame of the exact per-fragment PT variant with additive "
              "compositing on OSMesa llvmpipe (CPU), after one warm-up frame. *With volume* counts "
              "tetrahedra whose volume is not zero.");

  std::vector<DataSet> sets;
  sets.push_back({"Test function (ramp, 2 x 20 x 10 x 10)", "--data ramp --alpha 8 --beta 12",
                  make_synthetic_series("ramp"), 8, 12});
  const bool vf = report.has_data("viscous-fingers/data.csv");
  if (vf) {
    const TimeSeries fingers = open_series({report.data("viscous-fingers/data.csv").string()});
    sets.push_back({"Viscous fingers steps 1-2 (2 x 64^3)",
                    "--data viscous-fingers/data.csv --steps 1:2 --alpha 20 --beta 40",
                    fingers.slice(0, 1), 20, 40});
    if (!options.quick) {
      sets.push_back({"Viscous fingers steps 1-3 (3 x 64^3)",
                      "--data viscous-fingers/data.csv --steps 1:3 --alpha 20 --beta 40",
                      fingers.slice(0, 2), 20, 40});
      sets.push_back({"Viscous fingers 1-2 on a TetGen sphere (tetrahedral)",
                      "--data viscous-fingers/data.csv --steps 1:2 --resample-tetgen sphere "
                      "--alpha 20 --beta 40",
                      sample_on_tetgen_mesh(fingers.slice(0, 1), "sphere", 0.0005), 20, 40});
    }
  } else {
    report.skipped("viscous fingers (real data absent)");
  }
  if (report.has_data("plot3d-combustor/combq.bin") && !options.quick) {
    const std::string spec = report.data("plot3d-combustor/combxyz.bin").string() + "+" +
                             report.data("plot3d-combustor/combq.bin").string();
    SeriesOptions so;
    so.array = "density";
    sets.push_back({"Combustor (curvilinear 2 x 57 x 33 x 25), density x (1 + 0.05 t)",
                    "--data 'combxyz.bin+combq.bin' --array density --scale-steps 2 --scale 0.05 "
                    "--alpha 0.4 --beta 0.5 (a known time transformation: the data is steady)",
                    scaled_in_time(open_series({spec}, so), 2, 0.05), 0.4, 0.5});
  }
  if (options.quick) report.text("*--quick: the large data sets are left out.*");

  std::unique_ptr<render::GlRenderer> renderer;
  try {
    renderer = std::make_unique<render::GlRenderer>(512, 512);
  } catch (const std::exception& e) {
    report.skipped(std::string("rendering (no OpenGL context: ") + e.what() + ")");
  }
  if (renderer)
    report.text("Renderer: " + renderer->info().renderer + ", OpenGL " + renderer->info().version);

  std::vector<std::vector<std::string>> rows, hist_rows;
  for (const DataSet& d : sets) {
    const bool tetrahedral = grid_kind(d.series.grid()) == GridKind::Tetrahedral;
    const auto start = std::chrono::steady_clock::now();
    const auto table = make_interval_table(tetrahedral ? make_prism(make_simplex(3)) : make_cube(4));
    ExtractTables tables;
    (tetrahedral ? tables.prism : tables.cube4) = table.get();
    ExtractOptions eo;
    eo.alpha = d.alpha;
    eo.beta = d.beta;
    ExtractStats es;
    const SimplexMesh4 simplices = extract_interval_volume(d.series, tables, eo, &es);
    ProjectOptions po;
    po.spatial_node_count = std::uint64_t(node_count(d.series.grid()));
    ProjectStats ps;
    const ThickTetMesh tets = project_simplices(simplices, po, &ps);
    const double construct_s = seconds_since(start);
    std::uint64_t with_volume = 0;
    for (const auto& t : tets.tets) with_volume += tet_volume(tets, t) != 0.0;

    std::string render_ms = "-";
    if (renderer) {
      render::DrawList list;
      std::vector<double> times;
      for (std::size_t k = 0; k < d.series.step_count(); ++k) times.push_back(d.series.time(k));
      const auto b = grid_bounds(d.series.grid());
      const double diag = std::hypot(b[1][0] - b[0][0], b[1][1] - b[0][1], b[1][2] - b[0][2]);
      // tau as the scene's auto rule: depth about 12 across the box and the whole span.
      list.volumes.push_back({&tets, 12.0 / (diag * (times.back() - times.front())),
                              render::ColorMap::paper(times)});
      const render::Camera cam = render::fit_camera(b[0], b[1], {0.35, -0.55, -1.0},
                                                    render::Projection::orthographic, 512, 512);
      renderer->render(list, cam);  // warm-up (shader compilation, first-draw costs)
      const double s = time_best([&] { renderer->render(list, cam); }, 2);
      render_ms = fmt(1000 * s, 0);
      const std::string png = "table3_" + std::to_string(rows.size()) + ".png";
      render::write_png(report.dir() / png, render::tone_map(renderer->render(list, cam)));
    }
    rows.push_back({d.name, fmt(construct_s, 3) + " s", fmt_int(simplices.simplices.size()),
                    fmt_int(with_volume) + " of " + fmt_int(tets.tets.size()), render_ms + " ms",
                    fmt(ps.tets_per_simplex(), 2)});
    std::vector<std::string> h{d.name};
    for (int c = 0; c < kProjectionClassCount; ++c) h.push_back(fmt_int(ps.class_count[c]));
    hist_rows.push_back(h);
  }

  report.heading("This run");
  report.table({"data set", "construction + decomposition", "4-simplices",
                "tetrahedra with volume", "render 512^2", "tets per 4-simplex"},
               rows);
  report.heading("The paper's Table 3 (Pentium IV 3.4 GHz, Quadro FX 3000, 2005)");
  report.table({"data set", "construction + decomposition", "4-simplices", "tetrahedra (with volume)",
                "render", "tets per 4-simplex"},
               {{"Test function (2x20x10x10)", "75 ms", "9,720", "27,054", "30 ms", "2.78"},
                {"Vortex (2x128^3)", "12.2 s", "319,304", "882,044", "970 ms", "2.76"},
                {"Tapered cylinder (curvilinear 2x64x64x32)", "18.5 s", "349,624", "941,098",
                 "1,030 ms", "2.69"},
                {"Vortex (3x128^3)", "22.5 s", "654,846", "1,807,460", "1,980 ms", "2.76"}});
  report.text("The paper's vortex and tapered cylinder data are not available here; viscous "
              "fingers (64^3, real) and the combustor (curvilinear, real) stand in for them. The "
              "test function's exact formula is not given in the paper; ours is f = x + 4t "
              "(`tviv synth --list`), so its counts need not match.");
  report.heading("Class histogram (4-simplices per projection class)");
  std::vector<std::string> header{"data set"};
  for (int c = 0; c < kProjectionClassCount; ++c)
    header.push_back(std::string("class ") +
                     std::string(projection_class_name(static_cast<ProjectionClass>(c))));
  report.table(header, hist_rows);
  report.heading("Images");
  for (std::size_t i = 0; i < sets.size() && renderer; ++i)
    report.image("table3_" + std::to_string(i) + ".png", sets[i].name + " (`tviv render " + sets[i].command + "`)");
  report.write();
  return 0;
}
