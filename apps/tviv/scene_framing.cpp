#include "scene_framing.hpp"

#include <algorithm>
#include <cmath>

#include "tviv/core/grid.hpp"
#include "tviv/geometry/volume_bounds.hpp"

namespace tviv::cli {

using namespace tviv::render;

namespace {

// The grid's box; along a direction other than t, the box of the grid x [t_first, t_last]
// projected (its 16 corners).
VolumeBox grid_box(const TimeSeries& series, const ProjectionFrame& frame) {
  const auto gb = grid_bounds(series.grid());
  VolumeBox box;
  if (frame.along_t()) {
    box.lo = gb[0], box.hi = gb[1];
    return box;
  }
  const double t0 = series.time(0), t1 = series.time(series.step_count() - 1);
  for (int i = 0; i < 16; ++i)
    box.add(frame.project({i & 1 ? gb[1][0] : gb[0][0], i & 2 ? gb[1][1] : gb[0][1],
                           i & 4 ? gb[1][2] : gb[0][2], i & 8 ? t1 : t0}));
  return box;
}

}  // namespace

SceneFraming frame_scene(const Scene& scene, const TimeSeries& series,
                         const ProjectionFrame& frame, const ThickTetMesh* preview, StageLog& log) {
  VolumeBox box = grid_box(series, frame);
  if (scene.camera.frame == Framing::volume) {
    VolumeBox drawn;
    auto t = log.time("frame");
    if (preview) {
      for (const auto& p : world_points(*preview)) drawn.add(p);
    } else {
      drawn = interval_volume_box(series, scene.alpha, scene.beta, frame);
    }
    t.done(preview ? "box of the preview volume"
                   : "box of the interval volume from the node values (inside nodes, crossings)");
    if (!drawn.empty()) box = drawn;
  }
  SceneFraming f;
  f.lo = box.lo, f.hi = box.hi;
  f.camera = scene_camera(scene, f.lo, f.hi);
  f.diagonal = std::hypot(f.hi[0] - f.lo[0], f.hi[1] - f.lo[1], f.hi[2] - f.lo[2]);
  f.span = series.time(series.step_count() - 1) - series.time(0);
  return f;
}

}  // namespace tviv::cli
