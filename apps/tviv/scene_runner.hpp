#pragma once
// Runs a render scene through the whole pipeline as one stream: open the series, frame the
// camera (scene_framing.hpp), then per step pair extract the 4D interval volume, project it,
// draw it (scene_canvas.hpp) and add it to the automatic tau's estimate (scene_tau.hpp), and
// drop it; finally scale by tau, add the boundaries, tone map, composite (scene_layers.hpp) and
// compare. Memory holds two steps, one pair and the images, whatever the number of steps
// (tests/apps/memory_test.cpp). Every stage that runs is timed (summed over the pairs) and
// listed in the report; stages the scene does not need do not run.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene_stages.hpp"
#include "series_arg.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

class SceneCanvas;

struct SceneRunOptions {
  bool reference_only = false;  // draw with the CPU reference instead of the PT renderer
  bool compare = false;         // draw both and compare (also set by the scene's "reference")
  bool progress = false;        // a progress line per step pair on a terminal's standard error
  // How to open the scene's data besides its data, array and steps (which the scene gives):
  // --synth-steps, --synth-dims, --times, ... (series_arg.hpp).
  SeriesArgs series;
  // Where the step pairs' pieces come from (pipeline.hpp): empty for this process's own
  // extraction; under mpirun the ranks' stream (distributed.hpp).
  PieceSource source;
  // Called after each step pair (the Python module's progress callback and Ctrl-C check); an
  // exception thrown from it stops the run and comes out of run_scene.
  std::function<void()> on_pair;
  // A scene drawn on every rank of a distributed run (distributed_render.cpp): share_canvas is
  // called on each canvas before the stream (its index; it may make the canvas record its pieces
  // instead of adding them), after_stream on every process once its pairs are drawn, with the
  // canvases and the counts (it brings the other ranks' pieces to rank 0, in pair order, and
  // ends the run on the others).
  std::function<void(std::size_t, SceneCanvas&)> share_canvas;
  std::function<void(std::vector<std::unique_ptr<SceneCanvas>>&, nlohmann::json&)> after_stream;
};

struct SceneRunResult {
  render::ImageF display;                 // the image written (RGB in [0, 1])
  render::ImageF reference_display;       // when compared
  render::ImageF difference;              // when compared: |PT - reference| x 10
  std::vector<StageTime> stages;
  render::GlInfo gl;
  nlohmann::json counts = nlohmann::json::object();
  nlohmann::json metrics = nlohmann::json::object();  // when compared
  std::vector<std::string> warnings;  // the reader's, about the scene's series (TimeSeries)
  bool ran(const std::string& stage) const {
    for (const auto& s : stages)
      if (s.name == stage) return true;
    return false;
  }
};

SceneRunResult run_scene(const render::Scene& scene, const SceneRunOptions& options);

// The same on a series already open (the scene's data, array and steps are not used; every step
// of `series` is drawn). The caller sets the memory policy of its process: the commands call
// keep_large_blocks_out_of_the_heap() (extraction.hpp) first, a library caller need not.
SceneRunResult run_scene(const render::Scene& scene, const TimeSeries& series,
                         const SceneRunOptions& options);

// The report as JSON: scene, stages, counts, metrics, GL strings, warnings.
nlohmann::json scene_report(const render::Scene& scene, const SceneRunResult& result);

}  // namespace tviv::cli
