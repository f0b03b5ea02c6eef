#include "tviv/render/scene.hpp"

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/render/legend.hpp"

namespace tviv::render {

using nlohmann::json;

const char* to_string(SurfaceBoundary b) {
  static const char* names[] = {"alpha_start", "beta_start", "alpha_end", "beta_end"};
  return names[int(b)];
}
const char* to_string(VolumeBoundary b) {
  static const char* names[] = {"iso_alpha", "iso_beta", "volume_start", "volume_end"};
  return names[int(b)];
}

const std::vector<std::string>& scene_keys() {
  // The one list: parse_scene accepts exactly these (Reader::only_keys), and
  // docs/scene-format.md documents exactly these (tests/render/scene_doc_test.cpp).
  static const std::vector<std::string> keys = {
      "comment", "data", "array", "interval", "steps", "projection_direction",
      "camera", "camera.projection", "camera.frame", "camera.view_direction", "camera.fovy",
      "camera.eye", "camera.target", "camera.up", "camera.half_height",
      "image", "image.width", "image.height", "image.bits", "image.legend",
      "transfer", "transfer.tau", "transfer.colours", "transfer.surface_opacity",
      "transfer.surface_colours", "transfer.surface_colours.alpha_start",
      "transfer.surface_colours.beta_start", "transfer.surface_colours.alpha_end",
      "transfer.surface_colours.beta_end",
      "transfer.boundary_colours", "transfer.boundary_colours.iso_alpha",
      "transfer.boundary_colours.iso_beta", "transfer.boundary_colours.volume_start",
      "transfer.boundary_colours.volume_end",
      "variant", "classification", "effects"};
  return keys;
}

const std::vector<std::string>& scene_effect_names() {
  static const std::vector<std::string> names = {
      "volume", "boundary_surfaces", "volumetric_boundaries", "maximum_intensity",
      "priority_sort", "reference", "preview"};
  return names;
}

namespace {

// The keys directly inside the object at `path` ("" = the top level), from scene_keys().
std::set<std::string> child_keys(const std::string& path) {
  std::set<std::string> out;
  const std::string prefix = path.empty() ? "" : path + ".";
  for (const std::string& key : scene_keys())
    if (key.size() > prefix.size() && key.compare(0, prefix.size(), prefix) == 0 &&
        key.find('.', prefix.size()) == std::string::npos)
      out.insert(key.substr(prefix.size()));
  return out;
}

struct Reader {
  std::string source;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(source, path.empty() ? "scene" : path, what);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }
  void only_keys(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, "expected an object");
    const std::set<std::string> allowed = child_keys(path);
    for (const auto& [key, value] : j.items())
      if (!allowed.count(key)) {
        std::string known;
        for (const auto& k : allowed) known += (known.empty() ? "" : ", ") + k;
        fail(join(path, key), "unknown key (known: " + known + ")");
      }
  }
  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    return v;
  }
  double positive(const json& j, const std::string& path) const {
    const double v = number(j, path);
    if (!(v > 0)) fail(path, "must be positive");
    return v;
  }
  int integer(const json& j, const std::string& path, int lo, int hi) const {
    if (!j.is_number_integer()) fail(path, "expected an integer");
    const auto v = j.get<std::int64_t>();
    if (v < lo || v > hi)
      fail(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
    return int(v);
  }
  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string");
    return j.get<std::string>();
  }
  template <std::size_t N>
  std::array<double, N> vec(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != N) fail(path, "expected an array of " + std::to_string(N) + " numbers");
    std::array<double, N> v;
    for (std::size_t i = 0; i < N; ++i) v[i] = number(j[i], index(path, i));
    return v;
  }
  glm::dvec3 vec3(const json& j, const std::string& path) const {
    const auto v = vec<3>(j, path);
    return {v[0], v[1], v[2]};
  }
  std::array<float, 3> colour(const json& j, const std::string& path) const {
    const auto v = vec<3>(j, path);
    for (std::size_t i = 0; i < 3; ++i)
      if (v[i] < 0 || v[i] > 1) fail(index(path, i), "colour components must be in [0, 1]");
    return {float(v[0]), float(v[1]), float(v[2])};
  }
  bool boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false");
    return j.get<bool>();
  }
};

template <class E>
E pick(const Reader& r, const json& j, const std::string& path,
       std::initializer_list<std::pair<const char*, E>> choices) {
  const std::string s = r.string(j, path);
  std::string known;
  for (const auto& [name, value] : choices) {
    if (s == name) return value;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  r.fail(path, "unknown value '" + s + "' (expected one of: " + known + ")");
}

template <class E>
std::vector<E> pick_list(const Reader& r, const json& j, const std::string& path,
                         std::initializer_list<std::pair<const char*, E>> choices) {
  std::vector<E> out;
  if (!j.is_array() || j.empty()) r.fail(path, "expected a non-empty array of names");
  for (std::size_t i = 0; i < j.size(); ++i) {
    const E e = pick<E>(r, j[i], Reader::index(path, i), choices);
    for (E have : out)
      if (have == e) r.fail(Reader::index(path, i), "named twice");
    out.push_back(e);
  }
  return out;
}

const std::initializer_list<std::pair<const char*, SurfaceBoundary>> kSurfaceNames = {
    {"alpha_start", SurfaceBoundary::alpha_start},
    {"beta_start", SurfaceBoundary::beta_start},
    {"alpha_end", SurfaceBoundary::alpha_end},
    {"beta_end", SurfaceBoundary::beta_end}};
const std::initializer_list<std::pair<const char*, VolumeBoundary>> kVolumeNames = {
    {"iso_alpha", VolumeBoundary::iso_alpha},
    {"iso_beta", VolumeBoundary::iso_beta},
    {"volume_start", VolumeBoundary::volume_start},
    {"volume_end", VolumeBoundary::volume_end}};

}  // namespace

Scene parse_scene(const json& j, const std::string& source) {
  Reader r{source};
  Scene s;
  r.only_keys(j, "");
  if (!j.contains("data")) r.fail("data", "missing (a file, a list of files, or synthetic:NAME)");
  if (j["data"].is_string()) {
    s.data = {j["data"].get<std::string>()};
  } else if (j["data"].is_array() && !j["data"].empty()) {
    for (std::size_t i = 0; i < j["data"].size(); ++i)
      s.data.push_back(r.string(j["data"][i], Reader::index("data", i)));
  } else {
    r.fail("data", "expected a string or a non-empty array of strings");
  }
  for (std::size_t i = 0; i < s.data.size(); ++i)
    if (s.data[i].empty()) r.fail(Reader::index("data", i), "empty path");
  if (j.contains("array")) s.array = r.string(j["array"], "array");
  if (!j.contains("interval")) r.fail("interval", "missing ([alpha, beta])");
  const auto iv = r.vec<2>(j["interval"], "interval");
  s.alpha = iv[0], s.beta = iv[1];
  if (s.alpha > s.beta) r.fail("interval", "alpha must not exceed beta");
  if (j.contains("steps")) {
    const json& st = j["steps"];
    if (!st.is_array() || st.size() != 2) r.fail("steps", "expected [first, last] (1-based)");
    s.first_step = std::size_t(r.integer(st[0], "steps[0]", 1, 1 << 30));
    s.last_step = std::size_t(r.integer(st[1], "steps[1]", 1, 1 << 30));
    if (s.last_step <= s.first_step) r.fail("steps", "need at least two steps (first < last)");
  }
  if (j.contains("projection_direction")) {
    s.projection_direction = r.vec<4>(j["projection_direction"], "projection_direction");
    double n = 0;
    for (double v : s.projection_direction) n += v * v;
    if (n == 0) r.fail("projection_direction", "must not be zero");
  }
  if (j.contains("camera")) {
    const json& c = j["camera"];
    r.only_keys(c, "camera");
    if (c.contains("frame"))
      s.camera.frame = pick<Framing>(r, c["frame"], "camera.frame",
                                     {{"grid", Framing::grid}, {"volume", Framing::volume}});
    if (c.contains("projection"))
      s.camera.projection = pick<Projection>(r, c["projection"], "camera.projection",
                                             {{"orthographic", Projection::orthographic},
                                              {"perspective", Projection::perspective}});
    if (c.contains("view_direction")) {
      s.camera.view_direction = r.vec3(c["view_direction"], "camera.view_direction");
      if (glm::length(s.camera.view_direction) == 0)
        r.fail("camera.view_direction", "must not be zero");
    }
    if (c.contains("fovy")) {
      s.camera.fovy_degrees = r.positive(c["fovy"], "camera.fovy");
      if (s.camera.fovy_degrees >= 170) r.fail("camera.fovy", "must be below 170 degrees");
    }
    if (c.contains("eye")) s.camera.eye = r.vec3(c["eye"], "camera.eye");
    if (c.contains("target")) s.camera.target = r.vec3(c["target"], "camera.target");
    if (c.contains("up")) s.camera.up = r.vec3(c["up"], "camera.up");
    if (c.contains("half_height")) s.camera.half_height = r.positive(c["half_height"], "camera.half_height");
    if (s.camera.eye.has_value() != s.camera.target.has_value())
      r.fail(s.camera.eye ? "camera.target" : "camera.eye", "eye and target go together");
    if (s.camera.eye && glm::length(*s.camera.eye - *s.camera.target) == 0)
      r.fail("camera.eye", "must differ from camera.target");
  }
  if (j.contains("image")) {
    const json& im = j["image"];
    r.only_keys(im, "image");
    if (im.contains("width")) s.width = r.integer(im["width"], "image.width", 1, 8192);
    if (im.contains("height")) s.height = r.integer(im["height"], "image.height", 1, 8192);
    if (im.contains("bits")) {
      s.bits = r.integer(im["bits"], "image.bits", 8, 16);
      if (s.bits != 8 && s.bits != 16) r.fail("image.bits", "must be 8 or 16");
    }
    if (im.contains("legend")) s.legend = r.boolean(im["legend"], "image.legend");
  }
  if (j.contains("transfer")) {
    const json& tr = j["transfer"];
    r.only_keys(tr, "transfer");
    if (tr.contains("tau")) {
      s.tau_reference = tr["tau"] == "auto-reference";
      s.tau = tr["tau"] == "auto" || s.tau_reference ? 0.0 : r.positive(tr["tau"], "transfer.tau");
    }
    if (tr.contains("colours")) {
      const json& cs = tr["colours"];
      if (cs.is_string()) {
        if (cs.get<std::string>() != "paper")
          r.fail("transfer.colours", "expected \"paper\" or a list of [r, g, b] per step");
      } else if (cs.is_array() && !cs.empty()) {
        for (std::size_t i = 0; i < cs.size(); ++i)
          s.colours.push_back(r.colour(cs[i], Reader::index("transfer.colours", i)));
      } else {
        r.fail("transfer.colours", "expected \"paper\" or a list of [r, g, b] per step");
      }
    }
    if (tr.contains("surface_opacity")) {
      const double o = r.number(tr["surface_opacity"], "transfer.surface_opacity");
      if (o < 0 || o >= 1) r.fail("transfer.surface_opacity", "must be in [0, 1)");
      s.surface_opacity = o;
    }
    if (tr.contains("surface_colours")) {
      const json& bc = tr["surface_colours"];
      r.only_keys(bc, "transfer.surface_colours");
      for (const auto& [name, e] : kSurfaceNames)
        if (bc.contains(name))
          s.surface_colours[int(e)] = r.colour(bc[name], "transfer.surface_colours." + std::string(name));
    }
    if (tr.contains("boundary_colours")) {
      const json& bc = tr["boundary_colours"];
      r.only_keys(bc, "transfer.boundary_colours");
      for (const auto& [name, e] : kVolumeNames)
        if (bc.contains(name))
          s.boundary_colours[int(e)] = r.colour(bc[name], "transfer.boundary_colours." + std::string(name));
    }
  }
  if (j.contains("variant"))
    s.variant = pick<PtVariant>(r, j["variant"], "variant",
                                {{"exact", PtVariant::exact}, {"cheap", PtVariant::cheap},
                                 {"plain", PtVariant::plain}, {"ray", PtVariant::ray}});
  if (j.contains("classification"))
    s.classification = pick<PtClassification>(
        r, j["classification"], "classification",
        {{"geometry_shader", PtClassification::geometry_shader}, {"cpu", PtClassification::cpu},
         {"cpu_covering", PtClassification::cpu_covering}});
  const json default_effects = json::array({"volume"});
  const json& ef = j.contains("effects") ? j["effects"] : default_effects;
  if (!ef.is_array() || ef.empty()) r.fail("effects", "expected a non-empty array");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < ef.size(); ++i) {
    const std::string path = Reader::index("effects", i);
    std::string name;
    const json* arg = nullptr;
    if (ef[i].is_string()) {
      name = ef[i].get<std::string>();
    } else if (ef[i].is_object() && ef[i].size() == 1) {
      name = ef[i].begin().key();
      arg = &ef[i].begin().value();
    } else {
      r.fail(path, "expected an effect name or {\"name\": [which]}");
    }
    if (!seen.insert(name).second) r.fail(path, "effect '" + name + "' named twice");
    const std::string apath = arg ? path + "." + name : path;
    if (name == "volume") {
      s.volume = true;
    } else if (name == "boundary_surfaces") {
      s.boundary_surfaces = arg ? pick_list<SurfaceBoundary>(r, *arg, apath, kSurfaceNames)
                                : std::vector<SurfaceBoundary>{SurfaceBoundary::alpha_start,
                                                               SurfaceBoundary::beta_start,
                                                               SurfaceBoundary::alpha_end,
                                                               SurfaceBoundary::beta_end};
    } else if (name == "volumetric_boundaries") {
      s.volumetric_boundaries =
          arg ? pick_list<VolumeBoundary>(r, *arg, apath, kVolumeNames)
              : std::vector<VolumeBoundary>{VolumeBoundary::iso_alpha, VolumeBoundary::iso_beta,
                                            VolumeBoundary::volume_start,
                                            VolumeBoundary::volume_end};
    } else if (name == "maximum_intensity" || name == "priority_sort" || name == "reference" ||
               name == "preview") {
      if (arg) r.fail(apath, "this effect takes no argument");
      (name == "maximum_intensity" ? s.maximum_intensity
       : name == "priority_sort"   ? s.priority_sort
       : name == "preview"         ? s.preview
                                   : s.reference) = true;
    } else {
      std::string known;
      for (const std::string& e : scene_effect_names()) known += (known.empty() ? "" : ", ") + e;
      r.fail(path, "unknown effect '" + name + "' (known: " + known + ")");
    }
  }
  if (!s.volume && s.volumetric_boundaries.empty() && s.boundary_surfaces.empty())
    r.fail("effects", "nothing to draw: name volume, boundary_surfaces or volumetric_boundaries");
  if (s.preview && (!s.volume || s.needs_boundaries() || s.maximum_intensity))
    r.fail("effects", "preview draws the volume alone, additively: name volume and no boundaries "
                      "or maximum_intensity");
  if (s.maximum_intensity && !s.volume)
    r.fail("effects", "maximum_intensity applies to the volume: name volume too");
  if (s.legend && !s.volume)
    r.fail("image.legend", "the legend shows the volume's time colours: name volume too");
  if (s.legend && (s.width < kLegendMinWidth || s.height < kLegendMinHeight))
    r.fail("image.legend", "needs an image of at least " + std::to_string(kLegendMinWidth) + " x " +
                               std::to_string(kLegendMinHeight) + " pixels");
  if (s.priority_sort && s.volumetric_boundaries.empty())
    r.fail("effects", "priority_sort orders volumetric boundaries: name volumetric_boundaries too");
  // Every step by default: the count is known once the series is open (check_scene_colours);
  // fewer than two colours are wrong whatever it is.
  if (!s.colours.empty() && s.colours.size() < 2)
    r.fail("transfer.colours", "need one colour per step (at least two)");
  if (!s.all_steps()) {
    try {
      check_scene_colours(s, s.last_step - s.first_step + 1);
    } catch (const InputError& e) {
      r.fail(e.where(), e.detail());
    }
  }
  return s;
}

Scene read_scene_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open scene file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file.string(), at_byte(e.byte), "not valid JSON");
  } catch (const json::exception& e) {  // e.g. a number out of range (1e999)
    throw InputError(file.string(), "", std::string("not usable JSON: ") + e.what());
  }
  Scene s = parse_scene(j, file.string());
  resolve_scene_paths(s, file.has_parent_path() ? file.parent_path() : std::filesystem::path("."));
  return s;
}

namespace {

namespace fs = std::filesystem;

// `relative` in the first of `folders` where it exists (an empty folder is the working
// directory); nullopt where none has it.
std::optional<std::string> find_in(const std::string& relative, const std::vector<fs::path>& folders) {
  std::error_code ec;
  for (const fs::path& folder : folders) {
    const fs::path p = folder.empty() ? fs::path(relative) : folder / relative;
    if (fs::exists(p, ec)) return p.string();
  }
  return std::nullopt;
}

// Where a path is looked for when it is found nowhere: the first folder's (the scene's own).
std::string first_choice(const std::string& relative, const std::vector<fs::path>& folders) {
  return folders.empty() || folders.front().empty() ? relative : (folders.front() / relative).string();
}

}  // namespace

std::vector<std::string> resolve_scene_paths(Scene& scene, const std::vector<fs::path>& folders) {
  std::vector<std::string> missing;
  // One entry naming a synthetic field is that field, as on the command line (--data ramp or
  // --data synthetic:ramp): not a file to look for.
  if (scene.data.size() == 1) {
    const std::string& d = scene.data.front();
    if (d.rfind("synthetic:", 0) == 0 || is_synthetic_name(d)) return missing;
  }
  for (std::string& d : scene.data) {
    if (d.rfind("synthetic:", 0) == 0 || fs::path(d).is_absolute()) continue;
    if (const auto found = find_in(d, folders)) {
      d = *found;
      continue;
    }
    // "GRID+SOLUTION" (PLOT3D): each half found on its own; the whole was tried first because
    // a file name may hold '+'.
    if (d.find('+') != std::string::npos) {
      std::string out;
      bool all = true;
      std::stringstream parts(d);
      for (std::string part; std::getline(parts, part, '+');) {
        std::optional<std::string> p =
            fs::path(part).is_absolute() ? std::optional<std::string>(part) : find_in(part, folders);
        if (!p) {
          all = false;
          p = first_choice(part, folders);
        }
        out += (out.empty() ? "" : "+") + *p;
      }
      if (!all) missing.push_back(d);
      d = out;
      continue;
    }
    missing.push_back(d);
    d = first_choice(d, folders);
  }
  return missing;
}

void resolve_scene_paths(Scene& scene, const fs::path& folder) {
  resolve_scene_paths(scene, std::vector<fs::path>{folder});
}

json scene_to_json(const Scene& s) {
  json j;
  j["data"] = s.data;
  j["array"] = s.array;
  j["interval"] = {s.alpha, s.beta};
  if (!s.all_steps()) j["steps"] = {s.first_step, s.last_step};  // absent: every step
  j["projection_direction"] = s.projection_direction;
  json c;
  c["projection"] = s.camera.projection == Projection::orthographic ? "orthographic" : "perspective";
  c["frame"] = s.camera.frame == Framing::grid ? "grid" : "volume";
  c["view_direction"] = {s.camera.view_direction.x, s.camera.view_direction.y,
                         s.camera.view_direction.z};
  c["fovy"] = s.camera.fovy_degrees;
  auto v3 = [](const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); };
  if (s.camera.eye) c["eye"] = v3(*s.camera.eye);
  if (s.camera.target) c["target"] = v3(*s.camera.target);
  if (s.camera.up) c["up"] = v3(*s.camera.up);
  if (s.camera.half_height) c["half_height"] = *s.camera.half_height;
  j["camera"] = c;
  j["image"] = {{"width", s.width}, {"height", s.height}, {"bits", s.bits}, {"legend", s.legend}};
  json tr;
  if (s.tau > 0) tr["tau"] = s.tau;
  else tr["tau"] = s.tau_reference ? "auto-reference" : "auto";
  if (s.colours.empty()) tr["colours"] = "paper";
  else tr["colours"] = s.colours;
  tr["surface_opacity"] = s.surface_opacity;
  for (const auto& [name, e] : kSurfaceNames) tr["surface_colours"][name] = s.surface_colours[int(e)];
  for (const auto& [name, e] : kVolumeNames) tr["boundary_colours"][name] = s.boundary_colours[int(e)];
  j["transfer"] = tr;
  j["variant"] = to_string(s.variant);
  j["classification"] = to_string(s.classification);
  json ef = json::array();
  if (s.volume) ef.push_back("volume");
  if (!s.boundary_surfaces.empty()) {
    json w = json::array();
    for (auto b : s.boundary_surfaces) w.push_back(to_string(b));
    ef.push_back({{"boundary_surfaces", w}});
  }
  if (!s.volumetric_boundaries.empty()) {
    json w = json::array();
    for (auto b : s.volumetric_boundaries) w.push_back(to_string(b));
    ef.push_back({{"volumetric_boundaries", w}});
  }
  if (s.maximum_intensity) ef.push_back("maximum_intensity");
  if (s.priority_sort) ef.push_back("priority_sort");
  if (s.reference) ef.push_back("reference");
  if (s.preview) ef.push_back("preview");
  j["effects"] = ef;
  return j;
}

Camera scene_camera(const Scene& s, const std::array<double, 3>& lo,
                    const std::array<double, 3>& hi) {
  if (!s.camera.eye) {
    Camera cam = fit_camera(lo, hi, s.camera.view_direction, s.camera.projection, s.width,
                            s.height, s.camera.fovy_degrees);
    if (s.camera.up) cam.up = *s.camera.up;
    return cam;
  }
  Camera cam = fit_camera(lo, hi, *s.camera.target - *s.camera.eye, s.camera.projection, s.width,
                          s.height, s.camera.fovy_degrees);
  cam.eye = *s.camera.eye;
  cam.target = *s.camera.target;
  if (s.camera.up) cam.up = *s.camera.up;
  if (s.camera.half_height) cam.ortho_half_height = *s.camera.half_height;
  // Near and far planes that hold the whole box from this eye.
  const glm::dvec3 l(lo[0], lo[1], lo[2]), h(hi[0], hi[1], hi[2]);
  const double radius = 0.5 * glm::length(h - l) + 1e-9;
  const double dist = glm::dot(0.5 * (l + h) - cam.eye, cam.forward());
  cam.near_plane = std::max(1e-3 * radius, dist - 1.1 * radius);
  cam.far_plane = dist + 1.1 * radius;
  if (s.camera.projection == Projection::orthographic && cam.near_plane <= 1e-3 * radius) {
    cam.near_plane = dist - 1.1 * radius;  // orthographic allows planes behind the eye
  }
  return cam;
}

void check_scene_colours(const Scene& s, std::size_t step_count) {
  if (!s.colours.empty() && s.colours.size() != step_count)
    throw InputError("", "transfer.colours",
                     "need one colour per step (" + std::to_string(step_count) + ")");
}

ColorMap scene_colour_map(const Scene& s, const std::vector<double>& times) {
  if (s.colours.empty()) return ColorMap::paper(times);
  ColorMap m;
  m.times = times;
  m.colours = s.colours;
  return m;
}

}  // namespace tviv::render
