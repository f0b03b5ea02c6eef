// tviv.render and tviv.write_png. The options go through the scene parser (render/scene.hpp),
// so a bad width or variant is refused with the scene's own error line. A series is rendered by
// `tviv render`'s scene runner (apps/tviv/scene_runner.hpp), so framing, colours and the
// automatic tau are the command's and the image is its image; projected tets (an in-memory
// mesh) are drawn whole, framed on the grid's box.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>

#include "module_common.hpp"
#include "scene_runner.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/render/auto_tau.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::python {

namespace {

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
  ProgressRelay relay(progress, series.step_count() > 1 ? series.step_count() - 1 : 0);
  relay.run([&] {
    // `tviv render`'s own scene runner: each step pair is extracted, projected, drawn and
    // dropped; framing, colours and the automatic tau are the command's.
    cli::SceneRunOptions options;
    options.on_pair = [&] { relay.advance(); };
    image = std::move(cli::run_scene(scene, series, options).display);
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
