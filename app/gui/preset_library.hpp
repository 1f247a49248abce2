#pragma once
// The presets the app offers: every scene file in a directory, with its title and
// description for the list. A file that does not load is listed with its error.
#include <filesystem>
#include <string>
#include <vector>

namespace riser::gui {

struct PresetEntry {
  std::filesystem::path file;
  std::string name;  // file stem, e.g. riser-non-ideal
  std::string title, description;
  std::string error;  // empty when the scene loads
};

std::vector<PresetEntry> list_presets(const std::filesystem::path& dir);
// The presets directory: $RISERLAB_PRESETS, else the source tree's presets/.
std::filesystem::path presets_dir();

}  // namespace riser::gui
