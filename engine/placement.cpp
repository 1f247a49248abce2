#include "engine/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/random.hpp"

namespace riser {
namespace {

// Random sequential addition works up to about this area fraction; denser packings start
// from a jittered triangular lattice instead.
constexpr double kMaxRandomSequential = 0.45;

struct Region {
  double x0, y0, x1, y1;
};

// Centres may lie where the whole disk is inside the region; on a periodic axis that the
// region spans completely, anywhere along it.
Region centre_region(const Scene& s, const RandomPlacement& rp, double r) {
  const Domain& d = s.domain;
  Region g{0.0, 0.0, d.width, d.height};
  if (rp.region) g = {(*rp.region)[0], (*rp.region)[1], (*rp.region)[2], (*rp.region)[3]};
  const bool wrap_x = d.periodic_x() && g.x0 <= 0.0 && g.x1 >= d.width;
  const bool wrap_y = d.periodic_y() && g.y0 <= 0.0 && g.y1 >= d.height;
  if (wrap_x) {
    g.x0 = 0.0;
    g.x1 = d.width;
  } else {
    g.x0 += r;
    g.x1 -= r;
  }
  if (wrap_y) {
    g.y0 = 0.0;
    g.y1 = d.height;
  } else {
    g.y0 += r;
    g.y1 -= r;
  }
  return g;
}

// Spatial hash for overlap checks during placement (cells of one diameter).
class PlacementHash {
 public:
  PlacementHash(const Domain& d, double diameter) : dom_(d), diameter_(diameter) {
    nx_ = std::max(1, static_cast<int>(d.width / diameter));
    ny_ = std::max(1, static_cast<int>(d.height / diameter));
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
  }
  bool fits(double x, double y) const {
    const int cx = col(x), cy = row(y);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        int jx = cx + dx, jy = cy + dy;
        if (dom_.periodic_x()) jx = (jx + nx_) % nx_;
        if (dom_.periodic_y()) jy = (jy + ny_) % ny_;
        if (jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
        for (const auto& q : cells_[jy * nx_ + jx]) {
          const Vec2 r = dom_.minimum_image(x - q.first, y - q.second);
          if (dot(r, r) < diameter_ * diameter_) return false;
        }
      }
    }
    return true;
  }
  void add(double x, double y) { cells_[row(y) * nx_ + col(x)].emplace_back(x, y); }

 private:
  int col(double x) const {
    return std::clamp(static_cast<int>(x / dom_.width * nx_), 0, nx_ - 1);
  }
  int row(double y) const {
    return std::clamp(static_cast<int>(y / dom_.height * ny_), 0, ny_ - 1);
  }
  const Domain& dom_;
  double diameter_;
  int nx_, ny_;
  std::vector<std::vector<std::pair<double, double>>> cells_;
};

std::vector<std::pair<double, double>> random_sequential(const Scene& s, const Region& g,
                                                         std::uint64_t n, Random& rng) {
  // A small separation margin keeps fresh neighbours from starting in contact.
  const double d = s.particles.diameter_m * (1.0 + 1e-9);
  PlacementHash hash(s.domain, d);
  std::vector<std::pair<double, double>> out;
  out.reserve(n);
  const std::uint64_t max_attempts = 2000 * n + 100000;
  std::uint64_t attempts = 0;
  while (out.size() < n) {
    if (++attempts > max_attempts)
      throw PlacementError(fmt::format(
          "random placement found room for only {} of {} particles; lower "
          "particles.random.area_fraction or enlarge the region",
          out.size(), n));
    const double x = rng.uniform(g.x0, g.x1), y = rng.uniform(g.y0, g.y1);
    if (!hash.fits(x, y)) continue;
    hash.add(x, y);
    out.emplace_back(x, y);
  }
  return out;
}

std::vector<std::pair<double, double>> jittered_lattice(const Scene& s, const Region& g,
                                                        std::uint64_t n, Random& rng) {
  // Triangular lattice with the largest spacing that holds n sites, randomly thinned to n,
  // each site jittered within its clearance.
  const double d = s.particles.diameter_m;
  const double w = g.x1 - g.x0, h = g.y1 - g.y0;
  double spacing = std::sqrt(w * h / (static_cast<double>(n) * std::sqrt(3.0) / 2.0));
  std::vector<std::pair<double, double>> sites;
  for (int attempt = 0; attempt < 200; ++attempt) {
    sites.clear();
    const double dy = spacing * std::sqrt(3.0) / 2.0;
    for (int row = 0; g.y0 + row * dy <= g.y1 + 1e-15; ++row) {
      const double y = g.y0 + row * dy;
      const double shift = (row % 2) ? 0.5 * spacing : 0.0;
      for (double x = g.x0 + shift; x <= g.x1 + 1e-15; x += spacing) sites.emplace_back(x, y);
    }
    if (sites.size() >= n && spacing >= d) break;
    spacing *= 0.99;
  }
  if (sites.size() < n || spacing < d * (1.0 + 1e-9))
    throw PlacementError(fmt::format(
        "cannot place {} particles of diameter {} m in the region: lower "
        "particles.random.area_fraction",
        n, d));
  for (std::size_t i = sites.size() - 1; i > 0; --i) {
    const std::size_t j = rng.next_u64() % (i + 1);
    std::swap(sites[i], sites[j]);
  }
  sites.resize(n);
  const double clearance = 0.5 * (spacing - d) * (1.0 - 1e-9);
  for (auto& [x, y] : sites) {
    const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double r = clearance * std::sqrt(rng.uniform());
    x = std::clamp(x + r * std::cos(a), g.x0, g.x1);
    y = std::clamp(y + r * std::sin(a), g.y0, g.y1);
  }
  return sites;
}

}  // namespace

ParticleArrays place_initial_particles(const Scene& scene) {
  const ParticleSpec& ps = scene.particles;
  ParticleArrays p;
  if (!ps.random) {
    p.reserve(ps.list.size());
    std::uint64_t id = 0;
    for (const auto& q : ps.list)
      p.add(id++, q.x, q.y, q.vx, q.vy, q.omega, ps.diameter_m, ps.density_kg_m3);
    return p;
  }
  const RandomPlacement& rp = *ps.random;
  const double r = 0.5 * ps.diameter_m;
  Region g = centre_region(scene, rp, r);
  if (g.x1 <= g.x0 || g.y1 <= g.y0)
    throw PlacementError("particles.random.region leaves no room for a particle centre");
  double region_area = scene.domain.area();
  if (rp.region)
    region_area = ((*rp.region)[2] - (*rp.region)[0]) * ((*rp.region)[3] - (*rp.region)[1]);
  const std::uint64_t n =
      rp.count > 0 ? rp.count
                   : static_cast<std::uint64_t>(
                         std::llround(rp.area_fraction * region_area / (std::numbers::pi * r * r)));
  Random rng(scene.seed);
  const double fraction = static_cast<double>(n) * std::numbers::pi * r * r / region_area;
  // On a periodic axis the lattice must not wrap onto itself: keep a seam of one diameter.
  if (fraction > kMaxRandomSequential) {
    if (g.x1 >= scene.domain.width) g.x1 = scene.domain.width - ps.diameter_m;
    if (g.y1 >= scene.domain.height) g.y1 = scene.domain.height - ps.diameter_m;
  }
  const auto centres = fraction > kMaxRandomSequential ? jittered_lattice(scene, g, n, rng)
                                                      : random_sequential(scene, g, n, rng);
  // Gaussian velocities, then exact zero mean and exact temperature.
  std::vector<double> vx(n), vy(n);
  double mx = 0.0, my = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    vx[i] = rng.normal();
    vy[i] = rng.normal();
    mx += vx[i];
    my += vy[i];
  }
  if (n > 1) {
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
  } else {
    mx = my = 0.0;
  }
  double sq = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    vx[i] -= mx;
    vy[i] -= my;
    sq += vx[i] * vx[i] + vy[i] * vy[i];
  }
  const double theta = sq > 0.0 ? 0.5 * sq / static_cast<double>(n) : 0.0;
  const double scale = theta > 0.0 ? std::sqrt(rp.temperature_m2_s2 / theta) : 0.0;
  p.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i)
    p.add(i, centres[i].first, centres[i].second, rp.mean_velocity.x + scale * vx[i],
          rp.mean_velocity.y + scale * vy[i], 0.0, ps.diameter_m, ps.density_kg_m3);
  return p;
}

}  // namespace riser
