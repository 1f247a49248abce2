#pragma once
// `riser render`: movie frames of a run through OSMesa, with no display (issue 5).
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace riser::app {

struct RenderOptions {
  std::string scene, resume;
  std::vector<std::string> overrides;
  double until_s = -1.0;
  std::string frames;
  double every_s = 0.02;
  std::string size = "1280x720";
  std::string field = "solids_fraction";
  std::string color = "vertical_velocity";
  std::string zoom_at = "auto";
  double zoom_height_m = 0.0;
  bool arrows = false;
  std::string movie;
  double fps = 0.0;
  bool quiet = false;
};

CLI::App* add_render_command(CLI::App& app, RenderOptions& o);
// Exit code as riser's: 0, 1 (the run or an output failed), 2 (bad input), 130.
int run_render(const RenderOptions& o);

}  // namespace riser::app
