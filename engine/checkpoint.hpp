#pragma once
// Checkpoint files (issue 4): everything a run needs to continue exactly where it stopped.
//
// Layout: the magic "RISERCKP", a format version (uint32), a byte-order mark (uint32
// 0x01020304 as written), the payload length (uint64), the payload's CRC-32 (zlib), then
// the payload. A truncated file, a checksum mismatch, another format version or byte order
// is refused with a message that says which. Files are written atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/checkpoint_io.hpp"

namespace riser {

// 2: the pressure-correction factor; 3: count_dispersion; 4: height_m, energy_above_floor_j;
// 5: the implicit drag (no gas sources pending between steps).
inline constexpr std::uint32_t kCheckpointVersion = 5;

// What a resumed run needs to rebuild its scene: the scene file's text, where it was (for
// messages and relative paths) and the overrides it was run with.
struct CheckpointScene {
  std::string source;
  std::string text;
  std::vector<std::string> overrides;
};

void write_checkpoint_file(const std::filesystem::path& path, const std::string& payload);
// Returns the payload; throws CheckpointError naming the file and the problem.
std::string read_checkpoint_file(const std::filesystem::path& path);
// The same checks on a file's bytes already in memory; `name` is used in messages.
std::string checkpoint_payload_of(std::string_view bytes, const std::string& name);

void save_scene_source(ByteWriter& w, const CheckpointScene& s);
CheckpointScene load_scene_source(ByteReader& r);

}  // namespace riser
