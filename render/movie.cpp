#include "render/movie.hpp"

#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "engine/atomic_file.hpp"

extern char** environ;

namespace riser::render {

std::string frame_name(int k) { return fmt::format("frame_{:05d}.png", k); }

void encode_movie(const std::filesystem::path& frames_dir, double fps, const std::filesystem::path& out) {
  const std::filesystem::path tmp = out.parent_path() / (out.stem().string() + ".partial" + out.extension().string());
  const std::filesystem::path log = out.parent_path() / (out.stem().string() + ".ffmpeg.log");
  // yuv420p for players that know nothing else; even sizes, which it needs.
  std::vector<std::string> args = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", fmt::format("{:g}", fps),
                                   "-i", (frames_dir / "frame_%05d.png").string(), "-c:v", "libx264",
                                   "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-movflags", "+faststart", tmp.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw OutputError(fmt::format("{}: cannot run ffmpeg (install the Debian package ffmpeg)", out.string()));
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  std::stringstream message;
  message << in.rdbuf();
  std::error_code ec;
  std::filesystem::remove(log, ec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp, ec);
    throw OutputError(fmt::format("{}: ffmpeg failed: {}", out.string(), message.str()));
  }
  std::filesystem::rename(tmp, out, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot move the movie into place: {}", out.string(), ec.message()));
}

}  // namespace riser::render
