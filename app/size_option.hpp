#pragma once
// The `--size WIDTHxHEIGHT` option of riser render, riser plot and riserlab.
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

namespace riser::app {

// Width and height in pixels, or nothing if `text` is not WxH within [min, 8192] each.
inline std::optional<std::pair<int, int>> parse_size(const std::string& text, int min_width, int min_height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < min_width ||
      h < min_height || w > 8192 || h > 8192)
    return std::nullopt;
  return std::pair{w, h};
}

}  // namespace riser::app
