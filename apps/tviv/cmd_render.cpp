// tviv render: draw a scene (JSON file, or built from flags) with the projected-tetrahedra
// renderer, the CPU reference, or both compared.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "distributed.hpp"
#include "extraction.hpp"
#include "scene_runner.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::cli {

namespace {

struct RenderArgs {
  std::string scene_file, output, save_scene;
  bool reference = false, compare = false, json = false;
  // The series options (declared once, series_arg.hpp): --data, --array and --steps override the
  // scene's keys; the others (--synth-steps, --synth-dims, --times, ...) say how to open it.
  SeriesArgs series;
  // Scene-building flags (override the file's keys).
  std::string variant, classification, projection, frame, colours;
  double alpha = 0, beta = 0;
  std::vector<double> interval, view, direction, size;
  std::vector<std::string> effects;
  std::string tau;  // a number > 0, auto or auto-reference; "" = the scene's
  int bits = 0;
  bool legend = false;
};

std::filesystem::path sibling(const std::filesystem::path& out, const std::string& suffix) {
  return out.parent_path() / (out.stem().string() + suffix + out.extension().string());
}

nlohmann::json build_scene_json(const RenderArgs& a) {
  nlohmann::json j = nlohmann::json::object();
  if (!a.scene_file.empty()) {
    std::error_code ec;
    if (std::filesystem::is_directory(a.scene_file, ec))  // opens, then fails on the first read
      throw InputError(a.scene_file, "", "is a folder, expected a scene file");
    std::ifstream in(a.scene_file, std::ios::binary);
    if (!in) throw InputError(a.scene_file, "", "cannot open scene file");
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(a.scene_file, at_byte(e.byte), "not valid JSON");
    }
    if (!j.is_object()) throw InputError(a.scene_file, "scene", "expected a JSON object");
  }
  if (!a.series.data.empty()) j["data"] = a.series.data;
  if (!a.series.array.empty()) j["array"] = a.series.array;
  if (!a.interval.empty()) j["interval"] = a.interval;
  if (const std::string& steps = a.series.steps; !steps.empty()) {
    const auto colon = steps.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("");
      std::size_t u1 = 0, u2 = 0;
      const std::string head = steps.substr(0, colon), tail = steps.substr(colon + 1);
      const long first = std::stol(head, &u1), last = std::stol(tail, &u2);
      if (u1 != head.size() || u2 != tail.size()) throw std::invalid_argument("");
      j["steps"] = {first, last};
    } catch (const std::logic_error&) {
      throw InputError("", "--steps " + steps, "expected i:j with whole numbers");
    }
  }
  if (!a.effects.empty()) j["effects"] = a.effects;
  if (!a.variant.empty()) j["variant"] = a.variant;
  if (!a.classification.empty()) j["classification"] = a.classification;
  if (!a.projection.empty()) j["camera"]["projection"] = a.projection;
  if (!a.frame.empty()) j["camera"]["frame"] = a.frame;
  if (!a.view.empty()) j["camera"]["view_direction"] = a.view;
  if (!a.direction.empty()) j["projection_direction"] = a.direction;
  if (!a.size.empty()) {
    j["image"]["width"] = int(a.size[0]);
    j["image"]["height"] = int(a.size[1]);
  }
  if (a.bits) j["image"]["bits"] = a.bits;
  if (!a.tau.empty()) {
    // 0 and negative numbers are refused as the scene file refuses them (they used to become auto).
    double tau = 0;
    std::size_t used = 0;
    try {
      tau = std::stod(a.tau, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (a.tau == "auto" || a.tau == "auto-reference") j["transfer"]["tau"] = a.tau;
    else if (used == a.tau.size() && std::isfinite(tau) && tau > 0) j["transfer"]["tau"] = tau;
    else throw InputError("", "--tau " + a.tau, "expected a number > 0, auto or auto-reference");
  }
  if (a.legend) j["image"]["legend"] = true;
  return j;
}

// The data folder: TVIV_DATA_DIR, else the folder the build was configured with (CMake's
// TVIV_DATA_DIR); "" when neither is set.
std::filesystem::path data_folder() {
  if (const char* env = std::getenv("TVIV_DATA_DIR"); env && *env) return env;
#ifdef TVIV_DEFAULT_DATA_DIR
  return TVIV_DEFAULT_DATA_DIR;
#else
  return {};
#endif
}

// A scene file's relative data paths: in the scene file's folder, then the working directory,
// then the data folder; one found in none is an error saying where it was looked for.
void resolve_scene_data(render::Scene& scene, const std::string& scene_file) {
  const std::filesystem::path file(scene_file), data = data_folder();
  std::vector<std::filesystem::path> folders = {file.parent_path(), {}};
  if (!data.empty()) folders.push_back(data);
  const std::vector<std::string> missing = render::resolve_scene_paths(scene, folders);
  if (missing.empty()) return;
  const std::string scene_folder = file.has_parent_path() ? file.parent_path().string() : ".";
  throw InputError(scene_file, "data",
                   "'" + missing.front() + "' not found in the scene's folder (" + scene_folder +
                       "), the working directory" +
                       (data.empty() ? std::string(" or a data folder (TVIV_DATA_DIR is not set)")
                                     : " or the data folder (" + data.string() +
                                           ", TVIV_DATA_DIR)"));
}

}  // namespace

void register_render(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand(
      "render", "render a scene (JSON) of a time-varying interval volume to PNG");
  auto a = std::make_shared<RenderArgs>();
  sub->add_option("scene", a->scene_file, "scene file (JSON); flags below override its keys");
  sub->add_option("-o,--output", a->output, "output PNG")->required();
  sub->add_flag("--reference", a->reference, "draw with the CPU reference integrator instead");
  sub->add_flag("--compare", a->compare,
                "draw with both, report the error, write OUT_reference.png and OUT_diff.png "
                "(|PT - reference| x 10)");
  sub->add_flag("--json", a->json, "print the stage report as JSON on standard output");
  sub->add_option("--save-scene", a->save_scene, "also write the effective scene as JSON");
  add_series_options(sub, a->series, false);
  add_interval_options(sub, a->alpha, a->beta, a->interval);
  sub->add_option("--effects", a->effects,
                  "what to draw, comma-separated (default: volume, and nothing else is computed): "
                  "volume (the interval volume, coloured by time), boundary_surfaces, "
                  "volumetric_boundaries, maximum_intensity (with volume: each pixel the largest "
                  "optical depth of one tetrahedron on its ray, instead of their sum), "
                  "priority_sort (with volumetric_boundaries), reference (also draw with the CPU "
                  "reference and compare), preview (with volume: the approximate whole-run preview)")
      ->delimiter(',');
  sub->add_option("--variant", a->variant, "ray (default: exact, fastest), exact (the paper's PT), cheap, plain");
  sub->add_option("--classification", a->classification,
                  "where PT classification runs: geometry_shader (default), cpu, or cpu_covering "
                  "(the CPU's covering triangles for the orthographic ray variant)");
  sub->add_option("--projection", a->projection, "orthographic (default) or perspective");
  sub->add_option("--frame", a->frame,
                  "what the camera frames: volume (default: the interval volume's box, from the node "
                  "values before the stream, so what is drawn is centred) or grid (the grid's box: "
                  "the same view for every interval and steps, to compare images)");
  sub->add_option("--view", a->view, "view direction x,y,z")->expected(3)->delimiter(',');
  sub->add_option("--direction", a->direction, "4D projection direction x,y,z,t")->expected(4)->delimiter(',');
  sub->add_option("--size", a->size, "image width,height")->expected(2)->delimiter(',');
  sub->add_option("--bits", a->bits, "PNG bits per channel: 8 or 16");
  sub->add_option("--tau", a->tau, "extinction: a number > 0, auto (default) or auto-reference");
  sub->add_flag("--legend", a->legend,
                "draw the time colour legend (a bar of the step times' colours, labelled with the "
                "times) along the bottom of the image");
  ctx.add(sub, [a, sub, &ctx] {
    if (resolve_interval(sub, a->alpha, a->beta, a->interval, false)) a->interval = {a->alpha, a->beta};
    const nlohmann::json j = build_scene_json(*a);
    const std::string source = a->scene_file.empty() ? "scene (from flags)" : a->scene_file;
    render::Scene scene = render::parse_scene(j, source);
    // Paths from --data are the command line's (relative to the working directory); paths
    // from the file are looked for beside it, then as the command line would, then in the
    // data folder (so that a bundled scene copied elsewhere still finds its data).
    if (!a->scene_file.empty() && a->series.data.empty()) resolve_scene_data(scene, a->scene_file);
    const std::filesystem::path out(a->output);
    if (out.extension() != ".png")
      throw InputError(a->output, "", "output must be a .png file");
    SceneRunOptions opt;
    opt.reference_only = a->reference;
    opt.compare = a->compare;
    opt.progress = !ctx.common.quiet;
    opt.series = a->series;
    const auto distributed = distributed_run(ctx);
    opt.source = piece_source(distributed);
    if (distributed && draws_on_every_rank(scene)) share_scene_drawing(*distributed, opt);
    if (opt.reference_only && (opt.compare || scene.reference))
      throw InputError("", "--reference", "cannot be combined with --compare / the reference effect");
    keep_large_blocks_out_of_the_heap();  // freed per-pair buffers go back to the system
    const SceneRunResult res = [&] {
      try {
        return run_scene(scene, opt);
      } catch (const InputError& e) {
        // The scene's steps go through the --steps parser; when they came from the scene file,
        // name the file and its key instead of an option the user did not type.
        if (!a->scene_file.empty() && a->series.steps.empty() && e.file().empty() &&
            e.where().rfind("--steps", 0) == 0)
          throw InputError(a->scene_file, "steps", e.detail());
        // The colours are checked against the step count once the series is open.
        if (!a->scene_file.empty() && e.file().empty() && e.where() == "transfer.colours")
          throw InputError(a->scene_file, e.where(), e.detail());
        throw;
      }
    }();
    only_root_from_here(ctx);  // a scene drawn without a stream (preview) is rank 0's alone
    // The outputs are one result: if a later one cannot be written (its path is a folder, the
    // disk is full) the earlier ones are removed again, so a failed run leaves no part of it.
    std::vector<std::string> written;
    try {
      render::write_png(out, res.display, scene.bits);
      written.push_back(out.string());
      if (res.reference_display.width > 0) {
        render::write_png(sibling(out, "_reference"), res.reference_display, scene.bits);
        written.push_back(sibling(out, "_reference").string());
        render::write_png(sibling(out, "_diff"), res.difference, 8);
        written.push_back(sibling(out, "_diff").string());
      }
      if (!a->save_scene.empty()) {
        const auto sj = render::scene_to_json(scene).dump(2) + "\n";
        write_file_atomically(a->save_scene, [&](std::ostream& os) { os << sj; });
      }
    } catch (...) {
      std::error_code ignored;
      for (const auto& w : written) std::filesystem::remove(w, ignored);
      throw;
    }
    if (!ctx.common.quiet)
      for (const std::string& w : res.warnings) std::cerr << "tviv render: warning: " << w << "\n";
    nlohmann::json report = scene_report(scene, res);
    report["written"] = written;
    if (distributed) report["distributed"] = distributed->ranks_json();
    if (a->json) {
      std::cout << report.dump(2) << "\n";
    } else if (!ctx.common.quiet) {
      for (const auto& w : written) std::cout << "wrote " << w << "\n";
    }
    if (!ctx.common.quiet) {
      for (const auto& s : res.stages)
        std::cerr << "  " << s.name << ": " << s.seconds << " s" << (s.detail.empty() ? "" : " (" + s.detail + ")") << "\n";
      if (!res.metrics.empty())
        std::cerr << "  PT vs reference: max abs " << res.metrics["max_abs"].get<double>()
                  << ", RMSE " << res.metrics["rmse"].get<double>() << ", PSNR "
                  << res.metrics["psnr_db"].get<double>() << " dB\n";
    }
    if (res.counts.contains("simplices"))  // as extract, validate and project warn
      warn_if_empty_volume("render", res.counts["simplices"].get<std::uint64_t>(), scene.alpha, scene.beta);
    return kExitOk;
  });
}

}  // namespace tviv::cli
