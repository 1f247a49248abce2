#include "app/gui/preset_library.hpp"

#include <algorithm>
#include <cstdlib>

#include "engine/scene_loader.hpp"

namespace riser::gui {

std::vector<PresetEntry> list_presets(const std::filesystem::path& dir) {
  std::vector<PresetEntry> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".toml") continue;
    PresetEntry p;
    p.file = e.path();
    p.name = e.path().stem().string();
    try {
      const Scene s = load_scene(e.path());
      p.title = s.title;
      p.description = s.description;
    } catch (const SceneError& err) {
      p.title = p.name;
      p.error = err.problems().empty() ? "cannot load" : err.problems().front();
    }
    out.push_back(std::move(p));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::filesystem::path presets_dir() {
  if (const char* env = std::getenv("RISERLAB_PRESETS"); env && *env) return env;
  return RISER_PRESETS_DIR;
}

}  // namespace riser::gui
