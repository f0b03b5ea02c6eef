#pragma once
// How fuzz_scene turns its input into a scene: the input is the scene file (JSON), read with
// read_scene_file, then used the way `tviv render` uses it before loading data: written back as
// JSON, and a camera and colour map derived from it.
#include <string_view>

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "tviv/render/scene.hpp"

namespace tviv::fuzz {

inline void feed_scene(std::string_view bytes) {
  const render::Scene scene = render::read_scene_file(put_file("input.json", bytes));
  (void)render::scene_to_json(scene).dump();
  (void)render::scene_camera(scene, {0, 0, 0}, {1, 2, 3});
  (void)render::scene_colour_map(scene, {0.0, 0.5, 2.0});
}

}  // namespace tviv::fuzz
