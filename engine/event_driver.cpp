#include "engine/event_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "engine/collision_time.hpp"

namespace riser {

EventDriver::EventDriver(ParticleArrays& particles, EventDriverSettings settings)
    : p_(particles), settings_(std::move(settings)) {
  grid_.configure(settings_.domain, settings_.cell_size_m);
}

void EventDriver::rebuild() {
  const int n = static_cast<int>(p_.size());
  const Domain& dom = settings_.domain;
  t_local_.assign(n, now_);
  count_.assign(n, 0);
  // A rebuild after feed or removal renumbers slots; the TC clock restarts, which at
  // worst lets one collision per particle dissipate that the remedy would have spared.
  last_collision_.assign(n, -std::numeric_limits<double>::infinity());
  event_time_.assign(n, kNever);
  event_partner_.assign(n, kNoPartner);
  event_partner_count_.assign(n, 0);
  cross_time_.assign(n, kNever);
  cross_dir_.assign(n, 0);

  grid_.reset(n);
  for (int i = 0; i < n; ++i) {
    // Periodic images are folded back here, where no prediction depends on them yet.
    if (dom.periodic_x()) p_.x[i] -= dom.width * std::floor(p_.x[i] / dom.width);
    if (dom.periodic_y()) p_.y[i] -= dom.height * std::floor(p_.y[i] / dom.height);
    grid_.insert(i, grid_.index(grid_.column_of(p_.x[i]), grid_.row_of(p_.y[i])));
  }
  auto pair = [&](int i, int j) {
    double rx = p_.x[i] - p_.x[j], ry = p_.y[i] - p_.y[j];
    if (dom.periodic_x()) rx -= dom.width * std::nearbyint(rx / dom.width);
    if (dom.periodic_y()) ry -= dom.height * std::nearbyint(ry / dom.height);
    const double t = pair_contact_time(rx, ry, p_.vx[i] - p_.vx[j], p_.vy[i] - p_.vy[j],
                                       p_.radius[i] + p_.radius[j]);
    if (t < kNever) {
      consider(i, j, now_ + t);
      consider(j, i, now_ + t);
    }
  };
  // Each unordered pair once: later entries of the same cell, then 4 forward cells.
  static constexpr int kForward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (int i = 0; i < n; ++i) {
    predict_wall(i, p_.x[i], p_.y[i]);
    predict_crossing(i);
    for (int j = grid_.next(i); j >= 0; j = grid_.next(j)) pair(i, j);
    const int cell = grid_.cell_of(i);
    const int ix = grid_.column(cell), iy = grid_.row(cell);
    for (const auto& d : kForward) {
      const int jx = grid_.shifted_column(ix, d[0]);
      const int jy = grid_.shifted_row(iy, d[1]);
      if (jx < 0 || jy < 0) continue;
      const int other = grid_.index(jx, jy);
      if (other == cell) continue;
      for (int j = grid_.first(other); j >= 0; j = grid_.next(j)) pair(i, j);
    }
  }
  std::vector<double> keys(n);
  for (int i = 0; i < n; ++i) keys[i] = next_time(i);
  heap_.build(keys);
  needs_rebuild_ = false;
  ++counters_.rebuilds;
}

void EventDriver::consider(int i, int partner, double time) {
  if (time < event_time_[i]) {
    event_time_[i] = time;
    event_partner_[i] = partner;
    event_partner_count_[i] = partner >= 0 ? count_[partner] : 0;
  }
}

void EventDriver::predict(int i) {
  event_time_[i] = kNever;
  event_partner_[i] = kNoPartner;
  const double dt = now_ - t_local_[i];
  const double xi = p_.x[i] + p_.vx[i] * dt;
  const double yi = p_.y[i] + p_.vy[i] * dt;
  grid_.for_each_neighbour_cell(grid_.cell_of(i),
                                [&](int cell) { predict_pairs_in_cell(i, cell, xi, yi); });
  predict_wall(i, xi, yi);
  schedule(i);
}

void EventDriver::predict_pairs_in_cell(int i, int cell, double xi, double yi) {
  const Domain& dom = settings_.domain;
  const double w = dom.width, h = dom.height;
  const bool px = dom.periodic_x(), py = dom.periodic_y();
  const double* x = p_.x.data();
  const double* y = p_.y.data();
  const double* vx = p_.vx.data();
  const double* vy = p_.vy.data();
  const double* rad = p_.radius.data();
  const double* tl = t_local_.data();
  const double vxi = vx[i], vyi = vy[i], ri = rad[i];
  for (int j = grid_.first(cell); j >= 0; j = grid_.next(j)) {
    if (j == i) continue;
    const double dtj = now_ - tl[j];
    double rx = xi - (x[j] + vx[j] * dtj);
    double ry = yi - (y[j] + vy[j] * dtj);
    // Minimum image: both centres lie inside their cells, so one shift suffices.
    if (px) rx += rx > 0.5 * w ? -w : (rx < -0.5 * w ? w : 0.0);
    if (py) ry += ry > 0.5 * h ? -h : (ry < -0.5 * h ? h : 0.0);
    const double t = pair_contact_time(rx, ry, vxi - vx[j], vyi - vy[j], ri + rad[j]);
    if (now_ + t < event_time_[i]) {
      event_time_[i] = now_ + t;
      event_partner_[i] = j;
      event_partner_count_[i] = count_[j];
    }
  }
}

void EventDriver::predict_wall(int i, double xi, double yi) {
  const Domain& dom = settings_.domain;
  const double r = p_.radius[i];
  if (dom.reflects(Side::left))
    consider(i, kWallLeft, now_ + wall_contact_time(xi, p_.vx[i], r, 0.0, false));
  if (dom.reflects(Side::right))
    consider(i, kWallRight, now_ + wall_contact_time(xi, p_.vx[i], r, dom.width, true));
  if (dom.reflects(Side::bottom))
    consider(i, kWallBottom, now_ + wall_contact_time(yi, p_.vy[i], r, 0.0, false));
  if (dom.reflects(Side::top))
    consider(i, kWallTop, now_ + wall_contact_time(yi, p_.vy[i], r, dom.height, true));
}

void EventDriver::predict_crossing(int i) {
  // Border cells on non-periodic sides extend without limit, so a particle beyond an
  // outflow stays in the last row until it is removed at the end of the step.
  const int cell = grid_.cell_of(i);
  const int ix = grid_.column(cell), iy = grid_.row(cell);
  const double vx = p_.vx[i], vy = p_.vy[i];
  double tx = kNever, ty = kNever;
  std::int8_t dx = 0, dy = 2;
  if (vx > 0.0 && grid_.shifted_column(ix, 1) >= 0) {
    tx = ((ix + 1) * grid_.cell_width() - p_.x[i]) / vx;
  } else if (vx < 0.0 && grid_.shifted_column(ix, -1) >= 0) {
    tx = (ix * grid_.cell_width() - p_.x[i]) / vx;
    dx = 1;
  }
  if (vy > 0.0 && grid_.shifted_row(iy, 1) >= 0) {
    ty = ((iy + 1) * grid_.cell_height() - p_.y[i]) / vy;
  } else if (vy < 0.0 && grid_.shifted_row(iy, -1) >= 0) {
    ty = (iy * grid_.cell_height() - p_.y[i]) / vy;
    dy = 3;
  }
  const double t = std::min(tx, ty);
  cross_dir_[i] = tx <= ty ? dx : dy;
  // Round-off can put a centre a hair outside its cell: cross at once, never in the past.
  cross_time_[i] = t < kNever ? t_local_[i] + std::max(t, 0.0) : kNever;
}

void EventDriver::advance_to(double t_end) {
  if (needs_rebuild_) rebuild();
  if (!p_.empty()) {
    const std::uint64_t cap = settings_.max_events_per_step;
    const std::uint64_t stall_cap = std::max<std::uint64_t>(100000, 20ULL * p_.size());
    std::uint64_t events = 0, same_instant = 0;
    while (heap_.top_key() <= t_end) {
      const int i = heap_.top();
      const double t = heap_.top_key();
      same_instant = t == now_ ? same_instant + 1 : 0;
      now_ = t;
      if (++events > cap)
        fail(fmt::format("the step reached the event cap engine.max_events_per_step = {}", cap),
             i);
      if (same_instant > stall_cap)
        fail(fmt::format("{} events in a row happened at one instant", same_instant), i);
      if (cross_time_[i] <= event_time_[i]) {
        handle_crossing(i);
      } else {
        handle_interaction(i);
      }
    }
  }
  synchronize(t_end);
}

void EventDriver::handle_crossing(int i) {
  ++counters_.cell_crossings;
  const Domain& dom = settings_.domain;
  bring_to(i, cross_time_[i]);
  const int cell = grid_.cell_of(i);
  int ix = grid_.column(cell), iy = grid_.row(cell);
  const int dir = cross_dir_[i];
  // The new cell follows from the crossing direction, not from the (rounded) position.
  if (dir == 0) {
    if (ix == grid_.nx() - 1) p_.x[i] -= dom.width;
    ix = grid_.shifted_column(ix, 1);
  } else if (dir == 1) {
    if (ix == 0) p_.x[i] += dom.width;
    ix = grid_.shifted_column(ix, -1);
  } else if (dir == 2) {
    if (iy == grid_.ny() - 1) p_.y[i] -= dom.height;
    iy = grid_.shifted_row(iy, 1);
  } else {
    if (iy == 0) p_.y[i] += dom.height;
    iy = grid_.shifted_row(iy, -1);
  }
  grid_.move(i, grid_.index(ix, iy));
  predict_crossing(i);

  const int partner = event_partner_[i];
  if (partner >= 0 && count_[partner] != event_partner_count_[i]) {
    ++counters_.stale_events;
    predict(i);
    return;
  }
  // The held prediction is still exact; only the strip of cells that just came into the
  // neighbourhood can hold an earlier partner.
  const double xi = p_.x[i], yi = p_.y[i];
  for (int k = -1; k <= 1; ++k) {
    int jx = ix, jy = iy;
    if (dir == 0) { jx = grid_.shifted_column(ix, 1); jy = grid_.shifted_row(iy, k); }
    if (dir == 1) { jx = grid_.shifted_column(ix, -1); jy = grid_.shifted_row(iy, k); }
    if (dir == 2) { jy = grid_.shifted_row(iy, 1); jx = grid_.shifted_column(ix, k); }
    if (dir == 3) { jy = grid_.shifted_row(iy, -1); jx = grid_.shifted_column(ix, k); }
    if (jx < 0 || jy < 0) continue;
    predict_pairs_in_cell(i, grid_.index(jx, jy), xi, yi);
  }
  schedule(i);
}

void EventDriver::handle_interaction(int i) {
  const int partner = event_partner_[i];
  if (partner >= 0) {
    if (count_[partner] != event_partner_count_[i]) {
      ++counters_.stale_events;
      predict(i);
      return;
    }
    collide_pair(i, partner);
    predict(i);
    predict(partner);
  } else if (partner != kNoPartner) {
    collide_with_wall(i, partner);
    predict(i);
  } else {
    schedule(i);
  }
}

void EventDriver::collide_pair(int a, int b) {
  bring_to(a, now_);
  bring_to(b, now_);
  const Domain& dom = settings_.domain;
  double rx = p_.x[b] - p_.x[a], ry = p_.y[b] - p_.y[a];
  if (dom.periodic_x()) rx -= dom.width * std::nearbyint(rx / dom.width);
  if (dom.periodic_y()) ry -= dom.height * std::nearbyint(ry / dom.height);
  const double dist = std::sqrt(rx * rx + ry * ry);
  const Vec2 n{rx / dist, ry / dist};

  SphereState sa{{p_.vx[a], p_.vy[a]}, p_.omega[a], p_.radius[a], p_.mass[a], p_.inertia[a]};
  SphereState sb{{p_.vx[b], p_.vy[b]}, p_.omega[b], p_.radius[b], p_.mass[b], p_.inertia[b]};
  const double cn = dot(n, sa.v - sb.v);
  CollisionParams params = settings_.particle;
  if (settings_.remedy.makes_elastic(now_, last_collision_[a], last_collision_[b], cn)) {
    params = CollisionParams{1.0, 0.0, 0.0};
    ++counters_.collapse_remedies;
  }
  if (settings_.spin) {
    collide_spheres(sa, sb, n, params);
  } else {
    collide_smooth(sa, sb, n, params.e);
  }
  p_.vx[a] = sa.v.x; p_.vy[a] = sa.v.y; p_.omega[a] = sa.omega;
  p_.vx[b] = sb.v.x; p_.vy[b] = sb.v.y; p_.omega[b] = sb.omega;
  ++count_[a];
  ++count_[b];
  last_collision_[a] = last_collision_[b] = now_;
  ++counters_.collisions_pp;
  predict_crossing(a);
  predict_crossing(b);
}

void EventDriver::collide_with_wall(int a, int wall) {
  bring_to(a, now_);
  Vec2 n;
  switch (wall) {
    case kWallLeft: n = {-1.0, 0.0}; break;
    case kWallRight: n = {1.0, 0.0}; break;
    case kWallBottom: n = {0.0, -1.0}; break;
    default: n = {0.0, 1.0}; break;
  }
  SphereState sa{{p_.vx[a], p_.vy[a]}, p_.omega[a], p_.radius[a], p_.mass[a], p_.inertia[a]};
  const double cn = dot(n, sa.v);
  CollisionParams params = settings_.wall;
  if (settings_.remedy.makes_elastic(now_, last_collision_[a], last_collision_[a], cn)) {
    params = CollisionParams{1.0, 0.0, 0.0};
    ++counters_.collapse_remedies;
  }
  if (settings_.spin) {
    collide_wall(sa, n, params);
  } else {
    // Smooth wall: only the normal component reverses.
    const double vn = dot(n, sa.v);
    if (vn > 0.0) sa.v -= (1.0 + params.e) * vn * n;
  }
  p_.vx[a] = sa.v.x; p_.vy[a] = sa.v.y; p_.omega[a] = sa.omega;
  ++count_[a];
  last_collision_[a] = now_;
  ++counters_.collisions_pw;
  predict_crossing(a);
}

void EventDriver::synchronize(double t) {
  const int n = static_cast<int>(p_.size());
  for (int i = 0; i < n; ++i) bring_to(i, t);
  now_ = t;
}

void EventDriver::fail(const std::string& why, int particle) const {
  const double dt = now_ - t_local_[particle];
  throw StepFailure(fmt::format(
      "at t = {:.9g} s {} near particle id {} at ({:.6g}, {:.6g}) m. This is most likely "
      "inelastic collapse: set collision.collapse_model = \"tc\" (now \"{}\") or raise "
      "collision.tc (now {:g} s); if the burst is genuine, raise engine.max_events_per_step.",
      now_, why, p_.id[particle], p_.x[particle] + p_.vx[particle] * dt,
      p_.y[particle] + p_.vy[particle] * dt,
      settings_.remedy.model == CollapseModel::none
          ? "none"
          : (settings_.remedy.model == CollapseModel::tc ? "tc" : "normal_speed"),
      settings_.remedy.tc_s));
}

}  // namespace riser
