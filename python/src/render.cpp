// tviv.render and tviv.write_png. The options go through the scene parser (render/scene.hpp),
// so a bad width or variant is refused with the scene's own error line; framing (the grid's
// box), colours (the paper's scheme over the step times) and the automatic tau are the scene's
// rules, as `tviv render --effects volume` applies them.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>

#include "module_common.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/render/auto_tau.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::python {

namespace {

// Appends `pair` to `all` (the pairs' points are their own; a point on a shared step appears
// once per pair, which draws the same).
void append_tets(ThickTetMesh& all, const ThickTetMesh& pair) {
  if (all.points.empty()) all.origin = pair.origin;
  const auto offset = static_cast<std::uint32_t>(all.points.size());
  for (const auto& p : pair.points)
    all.points.push_back({p[0] + (pair.origin[0] - all.origin[0]),
                          p[1] + (pair.origin[1] - all.origin[1]),
                          p[2] + (pair.origin[2] - all.origin[2])});
  all.t.insert(all.t.end(), pair.t.begin(), pair.t.end());
  all.dt.insert(all.dt.end(), pair.dt.begin(), pair.dt.end());
  all.f.insert(all.f.end(), pair.f.begin(), pair.f.end());
  for (const auto& tet : pair.tets)
    all.tets.push_back({tet[0] + offset, tet[1] + offset, tet[2] + offset, tet[3] + offset});
  all.tet_class.insert(all.tet_class.end(), pair.tet_class.begin(), pair.tet_class.end());
}

render::ImageF draw(const ThickTetMesh& mesh, const std::vector<double>& times,
                    const std::array<Vec3, 2>& box, const render::Scene& scene) {
  const render::Camera camera = render::scene_camera(scene, box[0], box[1]);
  double tau = scene.tau;
  if (!(tau > 0)) {
    render::AutoTauOptions o;
    o.rule = scene.tau_reference ? render::AutoTauRule::reference : render::AutoTauRule::splat;
    tau = render::auto_tau(mesh, camera, o);
    const double diagonal = std::hypot(box[1][0] - box[0][0], box[1][1] - box[0][1],
                                       box[1][2] - box[0][2]);
    const double span = times.back() - times.front();
    if (!(tau > 0)) tau = 50.0 / (diagonal * (span > 0 ? span : 1.0));  // nothing covered
  }
  render::DrawList list;
  list.variant = scene.variant;
  list.classification = scene.classification;
  list.volumes.push_back({&mesh, tau, render::scene_colour_map(scene, times)});
  render::GlRenderer renderer(scene.width, scene.height);
  return render::tone_map(renderer.render(list, camera));
}

py::array_t<float> image_array(render::ImageF&& image) {
  const py::ssize_t h = image.height, w = image.width;
  return adopt_vector(std::move(image.data), {h, w, 4});
}

py::array_t<float> render_any(const py::object& source, std::optional<double> alpha,
                              std::optional<double> beta, int width, int height,
                              std::optional<double> tau, const std::string& variant,
                              const py::object& progress) {
  const bool from_series = py::isinstance<TimeSeries>(source);
  if (!from_series && !py::isinstance<Tets>(source))
    throw py::type_error("tviv.render: expected a tviv.Series or tviv.Tets");
  if (from_series && (!alpha || !beta))
    throw InputError("", "tviv.render", "alpha and beta are needed to render a series");
  nlohmann::json j = {{"data", "(python)"},
                      {"interval", {alpha.value_or(0.0), beta.value_or(0.0)}},
                      {"image", {{"width", width}, {"height", height}}},
                      {"variant", variant},
                      {"effects", {"volume"}}};
  if (tau) j["transfer"]["tau"] = *tau;
  if (from_series) cli::check_interval(*alpha, *beta);
  const render::Scene scene = render::parse_scene(j, "tviv.render");
  render::ImageF image;
  if (!from_series) {
    const auto& tets = source.cast<const Tets&>();
    py::gil_scoped_release release;
    image = draw(tets.mesh, tets.step_times, tets.grid_box, scene);
    return image_array(std::move(image));
  }
  const auto& series = source.cast<const TimeSeries&>();
  if (series.step_count() < 2)
    throw InputError("", "--steps", "extraction needs at least two time steps, the series has " +
                                        std::to_string(series.step_count()));
  ProgressRelay relay(progress, series.step_count() - 1);
  relay.run([&] {
    // Streamed: each step pair is extracted, projected and appended as tetrahedra, so the 4D
    // volume is never held whole.
    const GridTables tables = make_grid_tables(series.grid());
    ThickTetMesh all;
    stream_projection(series, tables, interval_options(scene.alpha, scene.beta),
                      projection_options(series.grid(), scene.projection_direction),
                      ProjectionKernel::filtered, [&](const ProjectedPair& pair) {
                        append_tets(all, pair.tets);
                        relay.advance();
                      });
    std::vector<double> times;
    for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
    image = draw(all, times, grid_bounds(series.grid()), scene);
  });
  return image_array(std::move(image));
}

void write_png(const std::string& path, const py::array_t<float, py::array::c_style | py::array::forcecast>& image,
               int bits) {
  if (image.ndim() != 3 || image.shape(2) != 4)
    throw InputError(path, "", "expected an (H, W, 4) image");
  render::ImageF copy(static_cast<int>(image.shape(1)), static_cast<int>(image.shape(0)));
  std::copy(image.data(), image.data() + copy.data.size(), copy.data.begin());  // ImageF owns its pixels
  py::gil_scoped_release release;
  render::write_png(path, copy, bits);
}

}  // namespace

void register_render(py::module_& m) {
  m.def("render", &render_any, py::arg("source"), py::arg("alpha") = py::none(),
        py::arg("beta") = py::none(), py::arg("width") = 512, py::arg("height") = 512,
        py::arg("tau") = py::none(), py::arg("variant") = "ray", py::arg("progress") = py::none(),
        "An (H, W, 4) float32 image (RGB and opacity in [0, 1], row 0 at the top) of a series' "
        "interval volume [alpha, beta] (streamed pair by pair) or of projected tets, with the "
        "projected-tetrahedra renderer (OSMesa); the GIL is released.");
  m.def("write_png", &write_png, py::arg("path"), py::arg("image"), py::arg("bits") = 8,
        "Writes an (H, W, 4) image from tviv.render as PNG (8 or 16 bits per channel).");
}

}  // namespace tviv::python
