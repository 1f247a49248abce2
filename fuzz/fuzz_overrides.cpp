// libFuzzer target: `--set` overrides on the mini riser (make test-fuzz). Each line of the
// input is one "dotted.key=value". Any lines must give a SceneError (naming the override)
// or a scene; a scene small enough runs a few steps, which may end in a PlacementError or
// a StepFailure, never in a crash. A scene the overrides make must also survive being
// saved as a preset (what the app's "save scene" does) and loaded again.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene_loader.hpp"
#include "small_scene.hpp"

namespace {

const std::filesystem::path kBase = RISER_FUZZ_BASE_SCENE;

const std::string& base_text() {
  static const std::string text = [] {
    std::ifstream in(kBase);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

std::vector<std::string> lines_of(std::string_view input) {
  std::vector<std::string> out;
  while (!input.empty() && out.size() < 32) {
    const auto end = input.find('\n');
    std::string line(input.substr(0, end));
    if (!line.empty()) out.push_back(std::move(line));
    if (end == std::string_view::npos) break;
    input.remove_prefix(end + 1);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> overrides = lines_of(std::string_view(reinterpret_cast<const char*>(data), size));
  riser::Scene s;
  try {
    s = riser::parse_scene(base_text(), kBase.string(), kBase.parent_path(), overrides);
  } catch (const riser::SceneError&) {
    return 0;
  }
  try {
    const std::string saved = riser::scene_text_with_overrides(base_text(), kBase.string(), kBase.parent_path(), overrides);
    riser::parse_scene(saved, "saved.toml", kBase.parent_path());
  } catch (const riser::SceneError&) {
    // Overrides the loader accepted must make a preset the loader accepts.
    __builtin_trap();
  }
  riser::fuzz::run_a_few_steps(s);
  return 0;
}
