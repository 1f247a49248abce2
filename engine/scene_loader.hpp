#pragma once
// Scene files: TOML read with toml++. Every key is checked for type and range; unknown keys
// are refused. Errors name the file, the key and its line, all of them at once.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene.hpp"

namespace riser {

class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// Loads `file`, then applies overrides of the form "dotted.key=value" (the value is read
// as TOML; a bare word is taken as a string), validated like the file itself.
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// The same from text; `source_name` labels messages and `base_dir` resolves relative paths.
Scene parse_scene(std::string_view text, const std::string& source_name,
                  const std::filesystem::path& base_dir,
                  const std::vector<std::string>& overrides = {});

// The scene text with the overrides written into it (TOML again, comments dropped), for
// saving a scene changed in the app as a new preset. Throws SceneError like parse_scene.
std::string scene_text_with_overrides(std::string_view text, const std::string& source_name,
                                      const std::filesystem::path& base_dir,
                                      const std::vector<std::string>& overrides);

}  // namespace riser
