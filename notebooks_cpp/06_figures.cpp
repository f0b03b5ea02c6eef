// Notebook 6: the analogues of the paper's figures (1, 4 and 7, 8, 9, 10-11, 12-13, 15-16) on
// real and synthetic data, each with the command that made it. Figures that the `tviv render`
// command draws are made by running it (so the command shown is the one that ran); figures of
// library-level variants (time slices, the Table 1 baseline) are drawn here with the library.
#include <cmath>
#include <cstdlib>
#include <memory>

#include "exposure.hpp"
#include "notebook.hpp"
#include "pipeline.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/geometry/slice.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

const std::string kTviv = std::string(TVIV_BINARY_DIR) + "/apps/tviv";

// Runs `tviv ARGS -o DIR/PNG --quiet`; embeds the image with its command, or records the failure.
void figure_by_command(Report& report, const std::string& png, const std::string& args,
                       const std::string& caption) {
  const std::string shown = "tviv " + args + " -o " + png;
  const std::string cmd = "'" + kTviv + "' " + args + " -o '" + (report.dir() / png).string() +
                          "' --quiet > /dev/null 2> '" + (report.dir() / (png + ".err")).string() + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0 || !fs::exists(report.dir() / png)) {
    std::ifstream err(report.dir() / (png + ".err"));
    std::string line;
    std::getline(err, line);
    report.text("**Failed** (`" + shown + "`): " + line);
    return;
  }
  fs::remove(report.dir() / (png + ".err"));
  report.image(png, caption);
  report.code(shown);
}


// The exposure-rule tau (exposure.hpp) for the volume of `series` over [alpha, beta] seen along
// tviv render's default view direction; optical depth does not depend on the framing.
double volume_tau(render::GlRenderer& gl, const TimeSeries& series, double alpha, double beta,
                  int size) {
  const SimplexMesh4 mesh = extract(series, alpha, beta);
  const ThickTetMesh tets = project_simplices(mesh, projection_options(series.grid()),
                                              ProjectionKernel::filtered);
  std::vector<double> times;
  for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
  render::DrawList list;
  list.volumes.push_back({&tets, 1.0 / (times.back() - times.front()), render::ColorMap::paper(times)});
  std::array<double, 3> lo, hi;
  render::bounds(list, lo, hi);
  const render::Camera cam = render::fit_camera(lo, hi, {0.35, -0.55, -1.0},
                                                render::Projection::orthographic, size, size);
  return exposure_tau(gl, list, cam);
}

// The interval volumes at the first and last step as priority-sorted layers (the last in front),
// each with a constant colour and its own exposure-rule tau; returns the two taus.
std::array<double, 2> draw_priority_layers(render::GlRenderer& gl, const TimeSeries& series,
                                           double alpha, double beta, int size,
                                           const fs::path& png) {
  const SimplexMesh4 mesh = extract(series, alpha, beta);
  const BoundaryClassifier classifier(series.grid_ptr(), 0, series.step_count() - 1, alpha, beta);
  const BoundaryPieces pieces = extract_boundary_pieces(mesh, classifier);
  const ThickTetMesh start = render::unit_thickness(pieces.volume_start);
  const ThickTetMesh end = render::unit_thickness(pieces.volume_end);
  const auto b = grid_bounds(series.grid());
  const double diagonal = std::hypot(b[1][0] - b[0][0], b[1][1] - b[0][1], b[1][2] - b[0][2]);
  const std::array<float, 3> colours[2] = {{1.0f, 0.85f, 0.1f}, {0.9f, 0.1f, 0.1f}};
  render::DrawList both;
  both.variant = render::PtVariant::plain;
  both.volumes.push_back({&start, 4.0 / diagonal, render::ColorMap::constant(colours[0])});
  both.volumes.push_back({&end, 4.0 / diagonal, render::ColorMap::constant(colours[1])});
  std::array<double, 3> lo, hi;
  render::bounds(both, lo, hi);
  const render::Camera cam = render::fit_camera(lo, hi, {0.35, -0.55, -1.0},
                                                render::Projection::orthographic, size, size);
  std::array<double, 2> taus{};
  std::vector<render::ImageF> layers;  // front (last step) first
  for (int i : {1, 0}) {
    render::DrawList one;
    one.variant = render::PtVariant::plain;
    one.volumes.push_back(both.volumes[std::size_t(i)]);
    taus[std::size_t(i)] = one.volumes[0].tau = exposure_tau(gl, one, cam);
    const float c[3] = {colours[i][0], colours[i][1], colours[i][2]};
    layers.push_back(render::tone_map_constant(gl.render(one, cam), c));
  }
  render::write_png(png, render::composite_over(layers));
  return taus;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "06_figures", "The paper's figures, on real and synthetic data");
  const int size = options.quick ? 192 : 512;
  const std::string sz = " --size " + std::to_string(size) + " " + std::to_string(size);
  std::unique_ptr<render::GlRenderer> gl;
  try {
    gl = std::make_unique<render::GlRenderer>(size, size);
  } catch (const std::exception& e) {
    report.skipped(std::string("library-drawn figures (no OpenGL: ") + e.what() + ")");
  }

  // Figure 1: time slicing of the blobs at t1, (t1 + t2) / 2, t2.
  report.heading("Figure 1: time slices at t1, (t1 + t2)/2 and t2");
  if (gl) {
    SyntheticOptions so;
    so.dims = {24, 24, 24};
    const TimeSeries blobs = make_synthetic_series("blobs", so).slice(0, 1);
    const SimplexMesh4 mesh = extract(blobs, 20, 40);
    const auto b = grid_bounds(blobs.grid());
    const render::Camera cam = render::fit_camera(b[0], b[1], {0.35, -0.55, -1.0},
                                                  render::Projection::orthographic, size, size);
    for (double c : {0.0, 0.5, 1.0}) {
      const TetMesh3 slice = slice_at_time(mesh, c, 0.0, 1.0);
      const ThickTetMesh thick = render::unit_thickness(slice);
      render::DrawList list;
      list.volumes.push_back({&thick, 6.0, render::ColorMap::constant({0.9f, 0.8f, 0.3f})});
      const std::string png = "fig1_slice_" + fmt(c, 1) + ".png";
      render::write_png(report.dir() / png, render::tone_map(gl->render(list, cam)));
      report.image(png, "slice at t = " + fmt(c, 1) + " (" + fmt_int(slice.tets.size()) + " tetrahedra)");
    }
    report.code("tviv extract --data blobs --synth-dims 24 24 24 --steps 1:2 --alpha 20 --beta 40 "
                "--slice 0.5 -o blobs.tv4   # the slice is written beside it: blobs_slice_0.5.vtu");
  }

  // Figures 4 and 7: the constant plate with Table 1 (no dt) and with Table 2 (dt).
  report.heading("Figures 4 and 7: the constant plate without and with dt");
  if (gl) {
    const TimeSeries plate = make_synthetic_series("constant-plate");
    const SimplexMesh4 mesh = extract(plate, 0.5, 1.5);
    const auto b = grid_bounds(plate.grid());
    const render::Camera cam = render::fit_camera(b[0], b[1], {0.0, 0.0, -1.0},
                                                  render::Projection::orthographic, size, size);
    for (Decomposition d : {Decomposition::table1, Decomposition::table2}) {
      ProjectOptions po = projection_options(plate.grid());
      po.decomposition = d;
      const ThickTetMesh tets = project_simplices(mesh, po);
      render::DrawList list;
      list.volumes.push_back({&tets, 0.4, render::ColorMap::constant({0.3f, 0.9f, 0.4f})});
      const bool t1 = d == Decomposition::table1;
      const std::string png = t1 ? "fig4_table1.png" : "fig7_table2.png";
      render::write_png(report.dir() / png, render::tone_map(gl->render(list, cam)));
      report.image(png, t1 ? "Figure 4 analogue: Table 1 (overlaps counted, the pattern)"
                           : "Figure 7 analogue: Table 2 with dt (uniform)");
    }
    report.code("tviv project --data constant-plate --alpha 0.5 --beta 1.5 [--table1] -o plate.vtu");
    report.text("With `--table1` the command writes the mesh and exits 1: its own thickness and "
                "fibre checks fail, as they must on the paper's wrong first attempt.");
  }

  report.heading("Figure 8: the test function (ramp), green at t1 to red at t2");
  figure_by_command(report, "fig8_ramp.png", "render --data synthetic:ramp --interval 8 12 --effects volume" + sz,
                    "direct rendering of a linear ramp in time");
  report.heading("Figure 9: surface boundaries (alpha and beta at t1 and t2) with the volume");
  figure_by_command(report, "fig9_surfaces.png",
                    "render --data synthetic:blobs --steps 1:2 --interval 20 40 --effects volume "
                    "boundary_surfaces" + sz,
                    "the four surface boundaries embedded in the volume");
  report.heading("Figures 10 and 11: volumetric boundaries");
  figure_by_command(report, "fig10_11_boundaries.png",
                    "render --data synthetic:blobs --steps 1:2 --interval 20 40 --effects "
                    "volumetric_boundaries" + sz,
                    "time-varying isosurfaces at alpha and beta, interval volumes at t1 and t2");

  const bool vf = report.has_data("viscous-fingers/data.csv");
  const std::string vf_csv = "'" + report.data("viscous-fingers/data.csv").string() + "'";
  report.heading("Figures 12 and 13: real data over two and three time steps");
  if (vf) {
    const TimeSeries fingers = open_series({report.data("viscous-fingers/data.csv").string()});
    report.text("tau is given explicitly (`--tau`): the exposure rule of notebooks_cpp/exposure.hpp "
                "(95 % of covered pixels at optical depth 2.5 or less), computed by this notebook "
                "with the library. The renderer's automatic tau (a fixed depth across the grid's "
                "box) leaves this thin layer nearly black.");
    std::string tau12 = "", tau13 = "";
    if (gl) tau12 = " --tau " + fmt_sci(volume_tau(*gl, fingers.slice(0, 1), 20, 40, size), 3);
    figure_by_command(report, "fig12_vf_2steps.png",
                      "render --data " + vf_csv + " --steps 1:2 --interval 20 40 --effects volume" + sz + tau12,
                      "viscous fingers, steps 1-2, [20, 40]: green t1, red t2, yellow both");
    if (!options.quick) {
      if (gl) tau13 = " --tau " + fmt_sci(volume_tau(*gl, fingers.slice(0, 2), 20, 40, size), 3);
      figure_by_command(report, "fig13_vf_3steps.png",
                        "render --data " + vf_csv + " --steps 1:3 --interval 20 40 --effects volume" + sz + tau13,
                        "viscous fingers, steps 1-3: blue t1, green t2, red t3");
    }
  } else {
    report.skipped("viscous fingers (real data absent)");
    figure_by_command(report, "fig13_blobs_3steps.png",
                      "render --data synthetic:blobs --steps 1:3 --interval 20 40 --effects volume" + sz,
                      "blobs over three steps: blue t1, green t2, red t3");
  }
  report.heading("Figures 15 and 16: interval volumes at t1 and t2, priority-sorted (MIP-like)");
  figure_by_command(report, "fig15_priority.png",
                    "render --data " + (vf ? vf_csv : std::string("synthetic:blobs")) +
                        " --steps 1:2 --interval 20 40 --effects volumetric_boundaries "
                        "priority_sort" + sz,
                    "interval volumes at t1 (yellow) and t2 (red), t2 in front by priority");
  if (vf && gl) {
    const TimeSeries fingers = open_series({report.data("viscous-fingers/data.csv").string()});
    const auto taus = draw_priority_layers(*gl, fingers.slice(0, 1), 20, 40, size,
                                           report.dir() / "fig15_priority_exposed.png");
    report.text("`tviv render` gives the layers a fixed tau (4 / box diagonal), dark on this thin "
                "layer. The same two layers drawn by this notebook with the library, framed on the "
                "volume, each with its exposure-rule tau (t1: " + fmt_sci(taus[0], 3) + ", t2: " +
                fmt_sci(taus[1], 3) + "), t2 composited over t1:");
    report.image("fig15_priority_exposed.png",
                 "viscous fingers [20, 40]: interval volume at t1 (yellow) under t2 (red)");
  }
  figure_by_command(report, "fig16_cylinder_priority.png",
                    "render --data synthetic:tapered-cylinder --interval 0.7 0.9 --effects "
                    "volumetric_boundaries priority_sort" + sz,
                    "the same on a curvilinear grid (synthetic tapered cylinder)");
  if (gl) {
    const auto taus = draw_priority_layers(*gl, make_synthetic_series("tapered-cylinder"), 0.7, 0.9,
                                           size, report.dir() / "fig16_cylinder_priority_exposed.png");
    report.text("The same layers drawn by this notebook, framed on the volume, exposure-rule tau "
                "(t1: " + fmt_sci(taus[0], 3) + ", t2: " + fmt_sci(taus[1], 3) + "):");
    report.image("fig16_cylinder_priority_exposed.png",
                 "synthetic tapered cylinder [0.7, 0.9]: interval volume at t1 (yellow) under t2 (red)");
  }
  report.write();
  return 0;
}
