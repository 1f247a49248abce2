#pragma once
// MP4 (H.264) movies from numbered PNG frames, encoded by FFmpeg's command-line tool
// (Debian: ffmpeg), the same encoder for the headless mode and the app.
#include <filesystem>
#include <string>

namespace riser::render {

// Encodes dir/frame_00000.png, frame_00001.png, ... at `fps` into `out` (written to a
// temporary name and renamed). Throws riser::OutputError with FFmpeg's message on failure.
void encode_movie(const std::filesystem::path& frames_dir, double fps, const std::filesystem::path& out);

// The name of frame k in a frames directory.
std::string frame_name(int k);

}  // namespace riser::render
