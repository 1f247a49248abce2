#include "app/progress.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

#include <fmt/format.h>

namespace riser::app {

Progress::Progress(double start_s, double end_s, bool enabled)
    : start_s_(start_s),
      end_s_(end_s),
      enabled_(enabled),
      tty_(::isatty(STDERR_FILENO) != 0),
      wall_start_(std::chrono::steady_clock::now()),
      last_draw_(wall_start_) {}

std::string Progress::line(double t, std::size_t particles) const {
  const double span = std::max(end_s_ - start_s_, 1e-300);
  const double frac = std::clamp((t - start_s_) / span, 0.0, 1.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  const double rate = wall > 0.0 ? (t - start_s_) / wall : 0.0;
  std::string eta = "--:--";
  if (rate > 0.0) {
    const auto left = static_cast<long>(std::lround((end_s_ - t) / rate));
    eta = fmt::format("{}:{:02d}:{:02d}", left / 3600, (left / 60) % 60, left % 60);
  }
  return fmt::format("t = {:.4f} / {:.4f} s  {:5.1f}%  {:.3g} sim-s/s  {} particles  ETA {}", t,
                     end_s_, 100.0 * frac, rate, particles, eta);
}

void Progress::update(double t, std::size_t particles) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    const double span = std::max(end_s_ - start_s_, 1e-300);
    const int filled = static_cast<int>(std::clamp((t - start_s_) / span, 0.0, 1.0) * 30.0);
    fmt::print(stderr, "\r[{}{}] {}\x1b[K", std::string(filled, '#'), std::string(30 - filled, '.'),
               line(t, particles));
    std::fflush(stderr);
  } else {
    const int decile = static_cast<int>(std::floor(10.0 * (t - start_s_) / std::max(end_s_ - start_s_, 1e-300)));
    if (decile > last_decile_ && decile < 10) {
      last_decile_ = decile;
      fmt::print(stderr, "riser: {}\n", line(t, particles));
    }
  }
}

void Progress::finish(double t, std::size_t particles) {
  if (!enabled_) return;
  if (tty_) {
    fmt::print(stderr, "\r[{}] {}\x1b[K\n", std::string(30, '#'), line(t, particles));
  } else {
    fmt::print(stderr, "riser: {}\n", line(t, particles));
  }
}

}  // namespace riser::app
