#pragma once
// Framing a scene's camera before anything is drawn (a streamed run draws each step pair as it
// comes, so the camera cannot wait for the volume):
//  - frame "grid": the grid's box, or with a projection direction other than t the box of the
//    grid x the time span projected; it needs nothing from the volume, and gives one view for
//    every interval and step range;
//  - frame "volume" (the default: what is drawn is centred): the box of the interval volume
//    from the node values alone
//    (geometry/volume_bounds.hpp: inside nodes and edge crossings, one scan of the values per
//    step, no extraction), which is the box of the projected tetrahedra. The steps are then
//    read twice (once for the box, once for the stream); nothing of the volume is held. The
//    preview frames its emission volume, which it holds anyway. Boundaries lie inside the
//    volume, so a scene of boundaries alone is framed on the volume's box too. An empty volume
//    is framed on the grid's box.
#include <array>

#include "scene_stages.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::cli {

struct SceneFraming {
  std::array<double, 3> lo{}, hi{};  // the framed box (world coordinates)
  render::Camera camera;
  double diagonal = 0;  // of the box
  double span = 0;      // of the series' times
};

// The camera for `scene` on `series`; `preview` is the preview's emission volume when the scene
// draws one. Logs a "frame" stage when the volume's box is scanned.
SceneFraming frame_scene(const render::Scene& scene, const TimeSeries& series,
                         const ProjectionFrame& frame, const ThickTetMesh* preview, StageLog& log);

}  // namespace tviv::cli
