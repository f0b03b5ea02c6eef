#pragma once
// Runs a render scene through the whole pipeline: open the series, make the table, extract the
// 4D interval volume, project it, extract boundaries (only when an effect needs them), render
// with the projected-tetrahedra renderer and/or the CPU reference, composite, compare. Every
// stage that runs is timed and listed in the report; stages the scene does not need do not run.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

struct StageTime {
  std::string name;
  double seconds = 0;
  std::string detail;
};

struct SceneRunOptions {
  bool reference_only = false;  // draw with the CPU reference instead of the PT renderer
  bool compare = false;         // draw both and compare (also set by the scene's "reference")
};

struct SceneRunResult {
  render::ImageF display;                 // the image written (RGB in [0, 1])
  render::ImageF reference_display;       // when compared
  render::ImageF difference;              // when compared: |PT - reference| x 10
  std::vector<StageTime> stages;
  render::GlInfo gl;
  nlohmann::json counts = nlohmann::json::object();
  nlohmann::json metrics = nlohmann::json::object();  // when compared
  bool ran(const std::string& stage) const {
    for (const auto& s : stages)
      if (s.name == stage) return true;
    return false;
  }
};

SceneRunResult run_scene(const render::Scene& scene, const SceneRunOptions& options);

// The report as JSON: scene, stages, counts, metrics, GL strings.
nlohmann::json scene_report(const render::Scene& scene, const SceneRunResult& result);

}  // namespace tviv::cli
