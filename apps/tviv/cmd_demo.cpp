// tviv demo: the main job on embedded default data. A synthetic two-step field (moving Gaussian
// blobs) is extracted as a 4D interval volume, projected along t and rendered with the
// projected-tetrahedra renderer: green where the interval volume is at t1, red at t2, yellow
// where it stays. Writes the PNG and the scene it used, and prints where (unless --quiet). The
// scene names no variant: the demo draws with the default one, as a scene of the user's would.
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "extraction.hpp"
#include "scene_runner.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::cli {

namespace {
const char* kDemoScene = R"({
  "comment": "tviv demo: blobs moving between two time steps, interval [20, 40]",
  "data": "synthetic:blobs",
  "interval": [20, 40],
  "steps": [1, 2],
  "camera": {"projection": "orthographic", "view_direction": [0.35, -0.55, -1.0]},
  "image": {"width": 512, "height": 512, "legend": true},
  "transfer": {"tau": "auto", "colours": "paper"},
  "effects": ["volume"]
})";
}  // namespace

void register_demo(CLI::App& app, Context& ctx) {
  auto* sub = app.add_subcommand(
      "demo", "render the embedded default scene (a moving two-step interval volume) to PNG");
  auto out_dir = std::make_shared<std::string>("tviv-demo");
  sub->add_option("-o,--output", *out_dir, "output folder (created)");
  ctx.add(sub, [out_dir, &ctx] {
    std::error_code ec;
    std::filesystem::create_directories(*out_dir, ec);
    if (ec) throw InputError(*out_dir, "output folder", "cannot create it: " + ec.message());
    const std::filesystem::path dir(*out_dir);
    const nlohmann::json j = nlohmann::json::parse(kDemoScene);
    const render::Scene scene = render::parse_scene(j, "embedded demo scene");
    keep_large_blocks_out_of_the_heap();
    const SceneRunResult res = run_scene(scene, {});
    const auto png = dir / "demo.png", scene_file = dir / "demo-scene.json";
    render::write_png(png, res.display, scene.bits);
    write_file_atomically(scene_file, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
    if (!ctx.common.quiet) {
      for (const auto& s : res.stages)
        std::cerr << "  " << s.name << ": " << s.seconds << " s"
                  << (s.detail.empty() ? "" : " (" + s.detail + ")") << "\n";
      std::cout << "wrote " << png.string() << " (scene: " << scene_file.string() << ")\n";
    }
    return kExitOk;
  });
}

}  // namespace tviv::cli
