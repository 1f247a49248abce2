#pragma once
// The frames of a movie as FFmpeg's ffprobe counts them, for the tests of riser render and
// the app's recording.
#include <cstdio>
#include <filesystem>
#include <string>

namespace riser::test {

// -1 if ffprobe cannot read the file.
inline int ffprobe_frame_count(const std::filesystem::path& movie) {
  const std::string cmd = "ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames "
                          "-of default=nokey=1:noprint_wrappers=1 " + movie.string();
  FILE* pipe = ::popen(cmd.c_str(), "r");
  int frames = -1;
  if (pipe && std::fscanf(pipe, "%d", &frames) != 1) frames = -1;
  if (pipe) ::pclose(pipe);
  return frames;
}

}  // namespace riser::test
