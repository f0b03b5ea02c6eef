// Notebook 6: the analogues of the paper's figures (1, 4 and 7, 8, 9, 10-11, 12-13, 15-16) on
// real and synthetic data, each with the command that made it. Figures that the `tviv render`
// command draws are made by running it (so the command shown is the one that ran); figures of
// library-level variants (time slices, the Table 1 baseline) are drawn here with the library.
#include <cstdlib>
#include <memory>

#include "notebook.hpp"
#include "pipeline.hpp"
#include "tviv/core/synthetic.hpp"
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
    report.code("tviv extract --data blobs --synth-dims 24 24 24 --steps 1:2 --alpha 20 --beta 40 --slice 0.5 -o slice.vtu");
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
      ProjectOptions po;
      po.decomposition = d;
      po.spatial_node_count = std::uint64_t(node_count(plate.grid()));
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
    figure_by_command(report, "fig12_vf_2steps.png",
                      "render --data " + vf_csv + " --steps 1:2 --interval 20 40 --effects volume" + sz,
                      "viscous fingers, steps 1-2, [20, 40]: green t1, red t2, yellow both");
    if (!options.quick)
      figure_by_command(report, "fig13_vf_3steps.png",
                        "render --data " + vf_csv + " --steps 1:3 --interval 20 40 --effects volume" + sz,
                        "viscous fingers, steps 1-3: blue t1, green t2, red t3");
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
  figure_by_command(report, "fig16_cylinder_priority.png",
                    "render --data synthetic:tapered-cylinder --interval 0.7 0.9 --effects "
                    "volumetric_boundaries priority_sort" + sz,
                    "the same on a curvilinear grid (synthetic tapered cylinder)");
  report.write();
  return 0;
}
