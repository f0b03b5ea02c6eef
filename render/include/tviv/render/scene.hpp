#pragma once
// A render scene: what to draw and which effects to pay for, read from JSON.
//
//   {
//     "data": "viscous-fingers/data.csv",   // as --data: a file, a list of files, a .pvd/.csv
//                                           // series, GRID+Q, or a synthetic name
//     "array": "",                          // scalar array ("" = the first)
//     "interval": [20, 40],                 // [alpha, beta]
//     "steps": [1, 2],                      // first and last step, 1-based, inclusive
//                                           // (default: every step of the series, as extract)
//     "projection_direction": [0, 0, 0, 1], // 4D direction the 4-simplices are projected along
//     "camera": {"projection": "orthographic", "view_direction": [0.3, -0.5, -1],
//                "frame": "volume",         // volume (the box of what is drawn) | grid
//                "fovy": 30, "eye": [..], "target": [..], "up": [..], "half_height": 1},
//     "image": {"width": 512, "height": 512, "bits": 8,
//               "legend": false},           // the time colour bar (render/legend.hpp)
//     "transfer": {"tau": "auto",           // "auto" | "auto-reference" | a number "colours": "paper", "surface_opacity": 0.5,
//                  "boundary_colours": {"volume_start": [1, 1, 0], ...}},
//     "variant": "ray",                     // ray (default) | exact | cheap | plain
//     "classification": "geometry_shader",  // where PT classification runs: geometry_shader | cpu | cpu_covering
//     "effects": ["volume",                 // default ["volume"]
//                 {"boundary_surfaces": ["alpha_start", "beta_end"]},
//                 {"volumetric_boundaries": ["volume_start", "volume_end"]},
//                 "maximum_intensity", "priority_sort", "reference",
//                 "preview"]                 // the approximate whole-run preview of the volume
//   }
//
// docs/scene-format.md documents every key. Only "data" and "interval" are required; without "effects" a scene draws the volume alone
// (the one effect that shows the whole interval volume, and the cheapest). An effect given as a
// bare string ("boundary_surfaces") means all four of its kind. Unknown keys, wrong types and bad values are
// InputErrors whose `where` is the key's JSON path (for example "camera.projection").
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"

namespace tviv::render {

// The four boundary surfaces (paper 4.3.2) and the four volumetric boundaries (4.3.3).
enum class SurfaceBoundary { alpha_start, beta_start, alpha_end, beta_end };
enum class VolumeBoundary { iso_alpha, iso_beta, volume_start, volume_end };
const char* to_string(SurfaceBoundary b);
const char* to_string(VolumeBoundary b);

// What a fitted camera frames: the box of what the scene draws (the default: what is drawn is
// centred and fills the view), or the grid's box (the same view for every interval and step
// range, to compare images).
enum class Framing { grid, volume };

struct SceneCamera {
  Projection projection = Projection::orthographic;
  Framing frame = Framing::volume;
  glm::dvec3 view_direction{0.35, -0.55, -1.0};  // used unless eye and target are both given
  double fovy_degrees = 30.0;
  std::optional<glm::dvec3> eye, target, up;
  std::optional<double> half_height;  // orthographic, explicit camera only
};

struct Scene {
  std::vector<std::string> data;
  std::string array;
  double alpha = 0, beta = 0;
  // 1-based inclusive; last_step 0 = the series' last step. The default is every step of the
  // series (as `tviv extract`); a long series is streamed pair by pair (apps/tviv/scene_runner).
  std::size_t first_step = 1, last_step = 0;
  bool all_steps() const { return last_step == 0; }
  std::array<double, 4> projection_direction{0, 0, 0, 1};
  SceneCamera camera;
  int width = 512, height = 512, bits = 8;
  // The time colour legend drawn into the image (render/legend.hpp); needs the volume.
  bool legend = false;
  // Extinction per unit length per unit time; 0 = auto: 50 / (diagonal of the data's box x the
  // time span), so that a ray across the whole box through the whole span has depth about 50 (interval volumes fill a small part of it).
  double tau = 0.0;
  // "tau": "auto-reference": the auto rule with the CPU reference integrator's estimate instead
  // of the frame drawn at tau 1 (additive) or the mass splat (maximum intensity;
  // render/auto_tau.hpp): exact per-pixel depths at low resolution, far slower.
  bool tau_reference = false;
  // Empty: the paper's scheme for the step count. Otherwise one per step (checked when parsed
  // if the scene names its steps, else when the series is opened: check_scene_colours).
  std::vector<std::array<float, 3>> colours;
  double surface_opacity = 0.3;
  std::array<std::array<float, 3>, 4> surface_colours{{{1, 1, 1}, {1, 0.8f, 0.2f},
                                                       {0.6f, 0.8f, 1}, {1, 0.4f, 0.8f}}};
  std::array<std::array<float, 3>, 4> boundary_colours{{{0.2f, 0.6f, 1}, {1, 0.3f, 1},
                                                        {1, 1, 0}, {1, 0, 0}}};
  // ray: exact, and with the geometry shader the fastest path (bench/RESULTS.md, Rendering);
  // exact is the paper's PT with dz and dt at the thick vertex.
  PtVariant variant = PtVariant::ray;
  PtClassification classification = DrawList{}.classification;
  // Effects.
  bool volume = false;
  std::vector<SurfaceBoundary> boundary_surfaces;
  std::vector<VolumeBoundary> volumetric_boundaries;
  bool maximum_intensity = false;
  bool priority_sort = false;
  bool reference = false;
  // The volume as the whole-run preview (geometry/preview.hpp): the nodes' time in the
  // interval as an emission volume, no extraction or projection; approximate, and reported so.
  bool preview = false;

  bool needs_boundaries() const {
    return !boundary_surfaces.empty() || !volumetric_boundaries.empty();
  }
};

// Parses and checks a scene; `source` names it in errors. Relative data paths are kept as given
// (resolve them with resolve_scene_paths).
Scene parse_scene(const nlohmann::json& json, const std::string& source);
// parse_scene of the file, its relative data paths made relative to the file's folder.
Scene read_scene_file(const std::filesystem::path& file);

// Finds the scene's relative data paths: each in the first of `folders` where it exists (an
// empty path is the working directory); one that none has becomes the first folder's, and is
// returned (as the scene gave it) so that the caller can say where it looked. A single entry
// naming a synthetic field ("ramp" or "synthetic:ramp", as `--data` takes it) is left as it
// is; so are absolute paths. A PLOT3D "GRID+Q" entry is tried whole, then half by half.
// `tviv render` looks in the scene file's folder, then the working directory, then the data
// folder (docs/scene-format.md).
std::vector<std::string> resolve_scene_paths(Scene& scene,
                                             const std::vector<std::filesystem::path>& folders);
// The same with the one folder `folder` (the scene file's folder).
void resolve_scene_paths(Scene& scene, const std::filesystem::path& folder);

// Every key path parse_scene accepts ("camera.frame", "transfer.boundary_colours.iso_alpha"),
// the one list the parser checks objects against and docs/scene-format.md documents.
const std::vector<std::string>& scene_keys();
// The effect names "effects" accepts.
const std::vector<std::string>& scene_effect_names();

// The scene as JSON (every field), so that a scene built from command-line flags can be saved.
nlohmann::json scene_to_json(const Scene& scene);

// The camera for a scene over the box [lo, hi].
Camera scene_camera(const Scene& scene, const std::array<double, 3>& lo,
                    const std::array<double, 3>& hi);

// InputError ("transfer.colours") unless the scene's colours are the paper's or one per step of
// the `step_count` steps drawn.
void check_scene_colours(const Scene& scene, std::size_t step_count);

// Colour map of the scene over the given step times.
ColorMap scene_colour_map(const Scene& scene, const std::vector<double>& step_times);

}  // namespace tviv::render
