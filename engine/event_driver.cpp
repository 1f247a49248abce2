#include "engine/event_driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "engine/branchless.hpp"
#include "engine/collision_time.hpp"
#include "engine/prefetch.hpp"

namespace riser {

EventDriver::EventDriver(ParticleArrays& particles, EventDriverSettings settings)
    : p_(particles), settings_(std::move(settings)) {
  grid_.configure(settings_.domain, settings_.cell_size_m);
  // Flight keeps columns and rows in 16 bits; enlarge the cells if the grid is wider.
  while (grid_.nx() > 32767 || grid_.ny() > 32767) {
    settings_.cell_size_m *= 2.0;
    grid_.configure(settings_.domain, settings_.cell_size_m);
  }
  build_neighbour_tables();
  const Domain& dom = settings_.domain;
  for (Side side : {Side::left, Side::right, Side::bottom, Side::top})
    reflects_[static_cast<int>(side)] = dom.reflects(side);
  width_ = dom.width;
  height_ = dom.height;
  periodic_x_ = dom.periodic_x();
  periodic_y_ = dom.periodic_y();
  // Along a periodic axis of one or two cells the cells before and after one coincide.
  pairs_once_ = (!periodic_x_ || grid_.nx() >= 3) && (!periodic_y_ || grid_.ny() >= 3);
}

void EventDriver::build_neighbour_tables() {
  const Domain& dom = settings_.domain;
  column_nb_.resize(3 * grid_.nx());
  row_nb_.resize(3 * grid_.ny());
  for (int d = -1; d <= 1; ++d) {
    for (int ix = 0; ix < grid_.nx(); ++ix) {
      const int jx = grid_.shifted_column(ix, d);
      // A wrapped neighbour lies one period away: shifting i by that period replaces a
      // minimum-image test on every pair.
      const double shift = jx - ix == d ? 0.0 : (d > 0 ? -dom.width : dom.width);
      column_nb_[3 * ix + d + 1] = {jx, shift};
    }
    for (int iy = 0; iy < grid_.ny(); ++iy) {
      const int jy = grid_.shifted_row(iy, d);
      const double shift = jy - iy == d ? 0.0 : (d > 0 ? -dom.height : dom.height);
      row_nb_[3 * iy + d + 1] = {jy < 0 ? -1 : jy * grid_.nx(), shift};
    }
  }
  column_edge_.resize(2 * grid_.nx());
  for (int ix = 0; ix < grid_.nx(); ++ix) {
    const double w = grid_.cell_width();
    column_edge_[2 * ix] = grid_.shifted_column(ix, -1) >= 0 ? ix * w : -kNever;
    column_edge_[2 * ix + 1] = grid_.shifted_column(ix, 1) >= 0 ? (ix + 1) * w : kNever;
  }
  row_edge_.resize(2 * grid_.ny());
  for (int iy = 0; iy < grid_.ny(); ++iy) {
    const double h = grid_.cell_height();
    row_edge_[2 * iy] = grid_.shifted_row(iy, -1) >= 0 ? iy * h : -kNever;
    row_edge_[2 * iy + 1] = grid_.shifted_row(iy, 1) >= 0 ? (iy + 1) * h : kNever;
  }
}

void EventDriver::cell_insert(int i, int ix, int iy) {
  Flight& q = f_[i];
  const int cell = grid_.index(ix, iy);
  q.next = head_[cell];
  head_[cell] = i;
  q.cell = cell;
  q.ix = static_cast<std::int16_t>(ix);
  q.iy = static_cast<std::int16_t>(iy);
}

void EventDriver::cell_remove(int i) {
  int* link = &head_[f_[i].cell];
  while (*link != i) link = &f_[*link].next;
  *link = f_[i].next;
}

void EventDriver::for_each_particle(const WorkerPool::Chunk& body) {
  if (pool_) {
    pool_->for_each_chunk(f_.size(), body);
  } else {
    body(0, f_.size());
  }
}

void EventDriver::fold_periodic_images() {
  // Periodic images are folded back here, where no prediction depends on them yet.
  const Domain& dom = settings_.domain;
  const std::size_t n = p_.size();
  if (dom.periodic_x())
    for (std::size_t i = 0; i < n; ++i) p_.x[i] -= dom.width * std::floor(p_.x[i] / dom.width);
  if (dom.periodic_y())
    for (std::size_t i = 0; i < n; ++i) p_.y[i] -= dom.height * std::floor(p_.y[i] / dom.height);
}

void EventDriver::sort_by_cell() {
  // Slots in cell order (a counting sort), so that particles near in space are near in
  // memory and a prediction touches a few cache lines, not one per neighbour.
  const int n = static_cast<int>(p_.size());
  std::vector<int> cell(n), start(grid_.cell_count() + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell[i] = grid_.index(grid_.column_of(p_.x[i]), grid_.row_of(p_.y[i]));
    ++start[cell[i] + 1];
  }
  for (int c = 0; c < grid_.cell_count(); ++c) start[c + 1] += start[c];
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[start[cell[i]]++] = i;
  p_.permute(order);
}

inline void EventDriver::predict_crossing(int i) {
  // The edge ahead comes from a table and is chosen without a branch (the sign of a
  // velocity is a coin toss); an edge with no cell beyond is infinitely far (border cells
  // on non-periodic sides extend without limit, so a particle beyond an outflow stays in
  // the last row until it is removed at the end of the step).
  const Flight& q = f_[i];
  const bool right = q.vx > 0.0, up = q.vy > 0.0;
  const double gx = (column_edge_[2 * q.ix + right] - q.x) / q.vx;
  const double gy = (row_edge_[2 * q.iy + up] - q.y) / q.vy;
  const double tx = q.vx != 0.0 ? gx : kNever;
  const double ty = q.vy != 0.0 ? gy : kNever;
  const std::int32_t dx = (tx < kNever) & !right, dy = 2 + ((ty < kNever) & !up);
  const double t = std::min(tx, ty);
  pred_[i].cross_dir = tx <= ty ? dx : dy;
  // Round-off can put a centre a hair outside its cell: cross at once, never in the past.
  pred_[i].cross_time = t < kNever ? q.t + std::max(t, 0.0) : kNever;
}

void EventDriver::rebuild(double horizon, bool prune) {
  const int n = static_cast<int>(p_.size());
  velocities_changed_ = false;
  pruned_ = prune;
  fold_periodic_images();
  // Particles move a fraction of a cell per step, so the order of a sort stays good for
  // many rebuilds; the rebuild count (checkpointed) keeps a resumed run on the same
  // schedule.
  if (counters_.rebuilds % kSortEvery == 0) sort_by_cell();
  f_.resize(n);
  pred_.resize(n);
  body_.resize(n);
  if (prune) speed_.resize(n);
  cell_of_.resize(n);
  // A pruned step crosses no cells. Its events are the few collisions (the riser's steps
  // crossed sixty times as many cells as they had collisions), and with the velocities
  // changed from outside at every step, the rebuild's lists hold only until the step
  // ends. So every particle stays on the list of the cell it is in now, and a search
  // reaches as far as anyone can move before the horizon: a particle of cell c has gone
  // at most cell_speed_[c] times the time since the rebuild (raised when a collision
  // speeds one up), from inside c. Pairs tested once start from each particle's walls,
  // taken here.
  const bool pairs_once = prune && pairs_once_;
  fixed_cells_ = pairs_once;
  horizon_ = horizon;
  rebuilt_at_ = now_;
  for_each_particle([this, prune, pairs_once](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (prune) speed_[i] = std::sqrt(p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
      const int ix = grid_.column_of(p_.x[i]), iy = grid_.row_of(p_.y[i]);
      const int cell = grid_.index(ix, iy);
      f_[i] = Flight{p_.x[i], p_.y[i], p_.vx[i], p_.vy[i], now_, p_.radius[i], -1, cell,
                     static_cast<std::int16_t>(ix), static_cast<std::int16_t>(iy), 0};
      cell_of_[i] = cell;
      body_[i] = Body{p_.omega[i], p_.mass[i], p_.inertia[i], p_.last_collision_s[i]};
      if (pairs_once) {
        Prediction& q = pred_[i];
        q.event_time = kNever;
        q.cross_time = kNever;
        q.partner = kNoPartner;
        q.partner_count = 0;
        q.cross_dir = 0;
        predict_wall(static_cast<int>(i), f_[i].x, f_[i].y);
      }
    }
  });
  link_cells(prune);
  if (prune && pairs_once_) {
    predict_pairs_once(horizon);
    needs_rebuild_ = false;
    ++counters_.rebuilds;
    return;
  }
  // Every particle's first prediction from its whole neighbourhood: each writes only its
  // own, so the threads share the loop and any split gives the same predictions.
  auto predict_range = [this, horizon, prune](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const int i = static_cast<int>(k);
      const Flight& q = f_[i];
      double best = kNever;
      int partner = kNoPartner;
      if (prune) {
        CellRef cells[9];
        scan_cells(i, cells, reachable_block(q, speed_[i], horizon, cells), q.x, q.y, best, partner);
      } else {
        scan_block(i, q.x, q.y, best, partner);
      }
      Prediction& pr = pred_[i];
      pr.event_time = best;
      pr.cross_time = kNever;
      pr.partner = partner;
      pr.partner_count = 0;
      pr.cross_dir = 0;
      predict_wall(i, q.x, q.y);
      predict_crossing(i);
    }
  };
  for_each_particle(predict_range);
  needs_rebuild_ = false;
  ++counters_.rebuilds;
}

void EventDriver::predict_pairs_once(double horizon) {
  // A pruned rebuild tests each pair once, from the particle whose cell comes first (its
  // own cell's later slots and the four cells after it in the grid), and offers the time
  // to both. The earlier of two offers wins, the lower partner slot on a tie (a wall's
  // code is below every slot), so that the order of the offers, and with it the split
  // among the threads, does not matter. Offers to a slot of another thread's range wait
  // in this thread's list until the loop ends. The predictions start from the walls and
  // crossings the flight records' pass took.
  const std::size_t n = f_.size();
  const std::size_t parts = pool_ ? static_cast<std::size_t>(pool_->threads()) : 1;
  foreign_offers_.resize(parts);
  for (auto& offers : foreign_offers_) offers.clear();
  auto offer = [this](int j, double time, int partner) {
    Prediction& q = pred_[j];
    if (time < q.event_time || (time == q.event_time && partner < q.partner)) {
      q.event_time = time;
      q.partner = partner;
    }
  };
  const double time = std::max(horizon - now_, 0.0);
  const double w = grid_.cell_width(), h = grid_.cell_height();
  const double slack = cell_slack();
  const double far = std::min(w, h) - slack;  // the least gap to a cell beyond the block
  auto pairs = [&](std::size_t part, std::size_t begin, std::size_t end) {
    std::vector<PairOffer>& foreign = foreign_offers_[part];
    const Flight* f = f_.data();
    const double now = now_;
    for (std::size_t k = begin; k < end; ++k) {
      const int i = static_cast<int>(k);
      const Flight& qi = f[i];
      CellRef cells[4];
      const int count = reachable_forward_cells(qi, speed_[i], horizon, cells);
      auto test = [&](int j, double xs, double ys) {
        const Flight& q = f[j];
        const double t = now + pair_contact_time(xs - q.x, ys - q.y, qi.vx - q.vx, qi.vy - q.vy, qi.r + q.r);
        if (t == kNever) return;  // most pairs never meet
        offer(i, t, j);
        if (static_cast<std::size_t>(j) >= begin && static_cast<std::size_t>(j) < end)
          offer(j, t, i);
        else
          foreign.push_back({j, i, t});
      };
      // Every particle's clock is now: no flight to extrapolate.
      for (int j = qi.next; j >= 0; j = f[j].next) test(j, qi.x, qi.y);
      for (int c = 0; c < count; ++c)
        for (int j = head_[cells[c].cell]; j >= 0; j = f[j].next)
          test(j, qi.x + cells[c].shift_x, qi.y + cells[c].shift_y);
      // Beyond the 3 x 3 block, a cell or more away, a pair can meet only if the faster
      // of the two closes that gap: r_i + r_j + 2 v T >= a cell. So the fast particles
      // alone search there (a slow one of the pair is found by the fast one), each as far
      // as it and a particle as fast can close: one fast particle does not widen everyone's search.
      const double speed = speed_[i];
      const double near = qi.r + largest_radius_ + slack;
      if (near + 2.0 * speed * time < far) continue;
      for_each_cell_within(qi.x, qi.y, near + 2.0 * speed * time,
                           [&](int cell, double sx, double sy, double gap, int column, int row) {
                             if (std::abs(column - qi.ix) < 2 && std::abs(row - qi.iy) < 2) return;
                             if (gap > near + (speed + std::min(cell_speed_[cell], speed)) * time) return;
                             for (int j = head_[cell]; j >= 0; j = f[j].next) test(j, qi.x + sx, qi.y + sy);
                           });
    }
  };
  if (pool_)
    pool_->for_each_part(n, pairs);
  else
    pairs(0, 0, n);
  for (const auto& offers : foreign_offers_)
    for (const PairOffer& o : offers) offer(o.slot, o.time, o.partner);
}

int EventDriver::reachable_forward_cells(const Flight& q, double speed, double horizon, CellRef* out) const {
  // The four neighbour cells after q's in the grid's order (right; and the row above),
  // occupied and within reach as in reachable_block.
  static constexpr int kForward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  const Reach reach = reach_of(q, speed, horizon);
  const Axis* cols = &column_nb_[3 * q.ix];
  const Axis* rows = &row_nb_[3 * q.iy];
  int count = 0;
  for (const auto& d : kForward) {
    const int c = d[0] + 1, r = d[1] + 1;
    const bool on_grid = (rows[r].index >= 0) & (cols[c].index >= 0);
    const int cell = on_grid ? rows[r].index + cols[c].index : 0;
    out[count] = {cell, cols[c].shift, rows[r].shift};
    count += on_grid && head_[cell] >= 0 && reach(cell, c, r);
  }
  return count;
}

void EventDriver::link_cells(bool prune) {
  // Each cell's list in slot order: linked in reverse. When pruning, the same pass takes
  // each occupied cell's fastest speed (only occupied cells are ever asked, so a cell's
  // first particle here sets it) and the largest radius. The threads share it by ranges of
  // cells, each scanning every slot's cell and linking those in its range: the same lists
  // as one thread's, and with the ranges split where the slots split (they are sorted by
  // cell every kSortEvery rebuilds) each links mostly the records it wrote (a serial pass
  // pulled the other thread's half across the cores).
  const int n = static_cast<int>(f_.size());
  const int cells = grid_.cell_count();
  head_.resize(cells);
  if (prune) cell_speed_.resize(cells);
  // Shared on the terms of for_each_particle's loops.
  const std::size_t parts =
      pool_ && f_.size() >= WorkerPool::kMinParallel ? static_cast<std::size_t>(pool_->threads()) : 1;
  cell_split_.assign(parts + 1, cells);
  part_radius_.assign(parts, 0.0);
  part_speed_.assign(parts, 0.0);
  cell_split_[0] = 0;
  for (std::size_t k = 1; k < parts; ++k)
    cell_split_[k] = std::max(cell_split_[k - 1], cell_of_[f_.size() * k / parts]);
  auto link = [this, n, prune](std::size_t part) {
    const int first = cell_split_[part], last = cell_split_[part + 1];
    std::fill(head_.begin() + first, head_.begin() + last, -1);
    double radius = 0.0, fastest = 0.0;
    for (int i = n - 1; i >= 0; --i) {
      const int cell = cell_of_[i];
      if (cell < first || cell >= last) continue;
      if (prune) {
        cell_speed_[cell] = head_[cell] < 0 ? speed_[i] : std::max(cell_speed_[cell], speed_[i]);
        radius = std::max(radius, f_[i].r);
        fastest = std::max(fastest, speed_[i]);
      }
      f_[i].next = head_[cell];
      head_[cell] = i;
    }
    part_radius_[part] = radius;
    part_speed_[part] = fastest;
  };
  if (parts > 1) {
    pool_->for_each_chunk(
        parts, [&](std::size_t begin, std::size_t end) { for (std::size_t k = begin; k < end; ++k) link(k); }, 0);
  } else {
    link(0);
  }
  if (prune) {
    largest_radius_ = *std::max_element(part_radius_.begin(), part_radius_.end());
    fastest_ = *std::max_element(part_speed_.begin(), part_speed_.end());
  }
  // The searches of a pruned step (for_each_cell_within) reach as far as anyone can fly
  // before it ends. Only when that can span more than kNarrowSearchCells cells are the
  // occupied ones listed for it (a pass over the grid that the riser's steps need not make;
  // a collision that speeds one up later leaves the search on its plain path).
  occupied_.clear();
  occupied_listed_ = false;
  if (prune) {
    const double reach = 2.0 * largest_radius_ + cell_slack() + 2.0 * fastest_ * std::max(horizon_ - rebuilt_at_, 0.0);
    const double span = (2.0 * reach / grid_.cell_width() + 2.0) * (2.0 * reach / grid_.cell_height() + 2.0);
    if (span > kNarrowSearchCells) {
      occupied_listed_ = true;
      for (int c = 0; c < cells; ++c)
        if (head_[c] >= 0) occupied_.push_back(c);
    }
  }
}

void EventDriver::consider(int i, int partner, double time) {
  Prediction& q = pred_[i];
  if (time < q.event_time) {
    q.event_time = time;
    q.partner = partner;
    q.partner_count = partner >= 0 ? f_[partner].count : 0;
  }
}

EventDriver::CellRef EventDriver::neighbour(int ix, int iy, int dx, int dy) const {
  const Axis& c = column_nb_[3 * ix + dx + 1];
  const Axis& r = row_nb_[3 * iy + dy + 1];
  if (c.index < 0 || r.index < 0) return {-1, 0.0, 0.0};
  return {r.index + c.index, c.shift, r.shift};
}

inline EventDriver::Earliest EventDriver::scan_lists(const Flight& qi, double xi, double yi, const int* heads,
                                                     int count, Earliest best) const {
  // The particles of all the lists go through one queue, each taking its list successor's
  // place, so that the loop ends once and not once per list: with a fraction of a particle
  // per cell, where a list ends is a coin toss, and each mispredicted end costs more than a
  // pair test. A taken slot adds at most one, so no more wait than there are lists (9).
  const Flight* f = f_.data();
  const double now = now_;
  int ring[16];
  unsigned waiting = 0;
  for (int k = 0; k < count; ++k) {
    ring[waiting & 15] = heads[k];
    waiting += heads[k] >= 0;
  }
  for (unsigned m = 0; m < waiting; ++m) {
    const int j = ring[m & 15];
    const Flight& q = f[j];
    ring[waiting & 15] = q.next;
    waiting += q.next >= 0;
    const double dtj = now - q.t;
    const double rx = xi - (q.x + q.vx * dtj);
    const double ry = yi - (q.y + q.vy * dtj);
    // j == i gives r = 0, v = 0: no contact, so it needs no test of its own.
    const double t = now + pair_contact_time_selected(rx, ry, qi.vx - q.vx, qi.vy - q.vy, qi.r + q.r);
    const bool earlier = t < best.time;
    best.time = earlier ? t : best.time;
    best.partner = earlier ? j : best.partner;
  }
  return best;
}

void EventDriver::scan_block(int i, double xi, double yi, double& best, int& partner) const {
  const Flight& qi = f_[i];
  const int nx = grid_.nx();
  if (qi.ix > 0 && qi.iy > 0 && qi.ix < nx - 1 && qi.iy < grid_.ny() - 1) {
    // Inside the grid (most cells): nine cells at fixed offsets and no image shifts.
    int heads[9];
    const int* row = head_.data() + (qi.iy - 1) * nx + qi.ix;
    for (int r = 0; r < 3; ++r, row += nx)
      for (int c = 0; c < 3; ++c) heads[3 * r + c] = row[c - 1];
    const Earliest e = scan_lists(qi, xi, yi, heads, 9, {best, partner});
    best = e.time;
    partner = e.partner;
    return;
  }
  CellRef cells[9];
  const int count = block_cells(qi.ix, qi.iy, cells, [](int, int, int) { return true; });
  scan_cells(i, cells, count, xi, yi, best, partner);
}

EventDriver::Reach EventDriver::reach_of(const Flight& q, double speed, double horizon) const {
  // A particle j of a neighbour cell lies beyond the edge that cell shares with q's
  // (across both edges for a corner cell), so their distance is at least q's gap to that
  // edge (the larger gap, for a corner). Going straight they close it at no more than
  // |v_q| + the cell's fastest speed, and touch at r_q + r_j <= r_q + the largest radius.
  // A cell whose gap exceeds that reach by the horizon cannot hold q's next event before
  // it. The tolerance covers the round-off of the cell assignment.
  const double w = grid_.cell_width(), h = grid_.cell_height();
  return {{q.x - q.ix * w, 0.0, (q.ix + 1) * w - q.x},
          {q.y - q.iy * h, 0.0, (q.iy + 1) * h - q.y},
          q.r + largest_radius_,
          cell_slack(),
          std::max(horizon - now_, 0.0),
          speed,
          cell_speed_.data()};
}

int EventDriver::reachable_block(const Flight& q, double speed, double horizon, CellRef* out) const {
  return block_cells(q.ix, q.iy, out, reach_of(q, speed, horizon));
}

void EventDriver::predict(int i) {
  if (fixed_cells_) {
    predict_within_step(i);
    return;
  }
  const Flight& q = f_[i];
  const double dt = now_ - q.t;
  const double xi = q.x + q.vx * dt;
  const double yi = q.y + q.vy * dt;
  double best = kNever;
  int partner = kNoPartner;
  scan_block(i, xi, yi, best, partner);
  Prediction& pr = pred_[i];
  pr.event_time = best;
  pr.partner = partner;
  pr.partner_count = partner >= 0 ? f_[partner].count : 0;
  predict_wall(i, xi, yi);
  schedule(i);
}

template <class Visit>
void EventDriver::for_each_cell_within(double x, double y, double reach, Visit&& visit) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return;  // a broken state: the step's checks report it
  // No reach beyond the domain's size matters (and a huge one must not overflow the index);
  // a NaN (times of a broken state) reaches nothing, rather than an undefined cell index.
  reach = reach > 0.0 ? std::min(reach, 2.0 * (width_ + height_)) : 0.0;
  const double w = grid_.cell_width(), h = grid_.cell_height();
  const int nx = grid_.nx(), ny = grid_.ny();
  // One axis: the cells' range, and for each its index, the image shift that brings the
  // point next to it, and the gap; border cells of a non-periodic axis extend without end.
  struct Span {
    int first, last;
  };
  auto span = [reach](double s, double side, int count, bool periodic) {
    Span r{floor_to_int((s - reach) / side), floor_to_int((s + reach) / side)};
    if (!periodic) r = {std::clamp(r.first, 0, count - 1), std::clamp(r.last, 0, count - 1)};
    return r;
  };
  auto place = [](int virtual_index, int count, double side, double period, double s, bool periodic,
                  const std::vector<double>& edges, int& index, double& shift, double& gap) {
    const int wraps = periodic ? floor_to_int(static_cast<double>(virtual_index) / count) : 0;
    index = virtual_index - wraps * count;
    shift = -wraps * period;
    const double lo = periodic ? index * side : edges[2 * index];
    const double hi = periodic ? (index + 1) * side : edges[2 * index + 1];
    const double p = s + shift;
    gap = std::max({lo - p, p - hi, 0.0});
  };
  const Span cols = span(x, w, nx, periodic_x_), rows = span(y, h, ny, periodic_y_);
  const double span_cells = (rows.last - rows.first + 1.0) * (cols.last - cols.first + 1.0);
  if (occupied_listed_ && fixed_cells_ && span_cells > 2.0 * static_cast<double>(occupied_.size()) + kNarrowSearchCells) {
    // A reach of many cells (a particle far faster than the rest, or a broken state's
    // speeds): walking every cell of the span would cost more than the particles
    // themselves, and an event cap of a million such searches would be a hang. The
    // occupied cells instead, each at every image within the span.
    auto first_image = [](const Span& sp, int index, int count, bool periodic) {
      if (!periodic) return index >= sp.first && index <= sp.last ? index : sp.last + 1;
      return sp.first + ((index - sp.first) % count + count) % count;
    };
    for (int cell : occupied_) {
      const int row0 = grid_.row(cell), column0 = cell - row0 * nx;
      for (int vr = first_image(rows, row0, ny, periodic_y_); vr <= rows.last; vr += ny) {
        int row;
        double shift_y, gap_y;
        place(vr, ny, h, height_, y, periodic_y_, row_edge_, row, shift_y, gap_y);
        for (int vc = first_image(cols, column0, nx, periodic_x_); vc <= cols.last; vc += nx) {
          int column;
          double shift_x, gap_x;
          place(vc, nx, w, width_, x, periodic_x_, column_edge_, column, shift_x, gap_x);
          visit(cell, shift_x, shift_y, std::max(gap_x, gap_y), vc, vr);
        }
      }
    }
    return;
  }
  for (int vr = rows.first; vr <= rows.last; ++vr) {
    int row;
    double shift_y, gap_y;
    place(vr, ny, h, height_, y, periodic_y_, row_edge_, row, shift_y, gap_y);
    for (int vc = cols.first; vc <= cols.last; ++vc) {
      int column;
      double shift_x, gap_x;
      place(vc, nx, w, width_, x, periodic_x_, column_edge_, column, shift_x, gap_x);
      const int cell = grid_.index(column, row);
      if (head_[cell] >= 0) visit(cell, shift_x, shift_y, std::max(gap_x, gap_y), vc, vr);
    }
  }
}

void EventDriver::predict_within_step(int i) {
  // i goes straight from here until the step ends, a particle of cell c has gone at most
  // cell_speed_[c] times the time since the rebuild from inside c and goes on no faster
  // (rebuild), so a partner's cell lies within their contact distance plus both ways.
  const Flight& q = f_[i];
  const double dt = now_ - q.t;
  const double xi = q.x + q.vx * dt;
  const double yi = q.y + q.vy * dt;
  const double ahead = std::max(horizon_ - now_, 0.0), since = std::max(horizon_ - rebuilt_at_, 0.0);
  const double near = q.r + largest_radius_ + std::sqrt(q.vx * q.vx + q.vy * q.vy) * ahead + cell_slack();
  // The cells without an image shift go through scan_lists, nine at a time (in a dense
  // bed these searches are most of the work); the few across a periodic side one by one.
  Earliest best{kNever, kNoPartner};
  int heads[9];
  int count = 0;
  auto flush = [&] {
    best = scan_lists(q, xi, yi, heads, count, best);
    count = 0;
  };
  for_each_cell_within(xi, yi, near + fastest_ * since, [&](int cell, double sx, double sy, double gap, int, int) {
    if (gap > near + cell_speed_[cell] * since) return;
    if (sx == 0.0 && sy == 0.0) {
      heads[count++] = head_[cell];
      if (count == 9) flush();
      return;
    }
    const CellRef ref{cell, sx, sy};
    scan_cells(i, &ref, 1, xi, yi, best.time, best.partner);
  });
  if (count > 0) flush();
  Prediction& pr = pred_[i];
  pr.event_time = best.time;
  const int partner = best.partner;
  pr.partner = partner;
  pr.partner_count = partner >= 0 ? f_[partner].count : 0;
  predict_wall(i, xi, yi);
  schedule(i);
}

void EventDriver::scan_cells(int i, const CellRef* cells, int count, double xi, double yi,
                             double& best, int& partner) const {
  // List by list with the branches in the pair test: here come the rebuild's searches of
  // the riser's wide cells, where lists are long and most pairs far apart leave at the
  // first test, so the queue and the selected test of scan_lists would cost more than the
  // mispredictions they save (callgrind on the riser, 2026-12-14).
  const Flight* f = f_.data();
  const Flight& qi = f[i];
  const double now = now_;
  double t_best = best;
  int p_best = partner;
  for (int k = 0; k < count; ++k) {
    const double xs = xi + cells[k].shift_x, ys = yi + cells[k].shift_y;
    for (int j = head_[cells[k].cell]; j >= 0; j = f[j].next) {
      const Flight& q = f[j];
      const double dtj = now - q.t;
      const double rx = xs - (q.x + q.vx * dtj);
      const double ry = ys - (q.y + q.vy * dtj);
      const double t = now + pair_contact_time(rx, ry, qi.vx - q.vx, qi.vy - q.vy, qi.r + q.r);
      if (t < t_best) {
        t_best = t;
        p_best = j;
      }
    }
  }
  best = t_best;
  partner = p_best;
}

void EventDriver::predict_wall(int i, double xi, double yi) {
  // The earliest of the reflecting sides first, then one comparison with the pair event.
  // The side is tested before the velocity's sign: the first never changes in a run, so an
  // open side costs no mispredicted branch.
  const Flight& q = f_[i];
  double t = kNever;
  int wall = kNoPartner;
  auto earliest = [&](double tw, int code) {
    if (tw < t) {
      t = tw;
      wall = code;
    }
  };
  if (reflects_[0] && q.vx < 0.0) earliest(wall_contact_time(xi, q.vx, q.r, 0.0, false), kWallLeft);
  if (reflects_[1] && q.vx > 0.0) earliest(wall_contact_time(xi, q.vx, q.r, width_, true), kWallRight);
  if (reflects_[2] && q.vy < 0.0) earliest(wall_contact_time(yi, q.vy, q.r, 0.0, false), kWallBottom);
  if (reflects_[3] && q.vy > 0.0) earliest(wall_contact_time(yi, q.vy, q.r, height_, true), kWallTop);
  if (wall != kNoPartner) consider(i, wall, now_ + t);
}

void EventDriver::prepare(double t_end) {
  // Predictions pruned to the last step's end hold no further: rebuild them.
  if (pruned_) needs_rebuild_ = true;
  if (needs_rebuild_) rebuild(t_end, velocities_changed_ && settings_.prune_rebuilds);
  // Only the events of this step are queued: a pass over the predictions, where a queue
  // of every particle would sort keys that the next rebuild throws away.
  const int n = static_cast<int>(p_.size());
  keys_.resize(n);
  for_each_particle([this](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) keys_[i] = next_time(static_cast<int>(i));
  });
  heap_.build(keys_, t_end);
  looking_ahead_ = p_.size() >= settings_.look_ahead_particles && head_.size() >= 3;
  prepared_ = true;
  prepared_for_ = t_end;
  step_start_ = now_;
}

void EventDriver::process_events(double t_end) {
  if (needs_rebuild_ || !prepared_ || prepared_for_ != t_end) prepare(t_end);
  prepared_ = false;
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
      // Events come in time order, which is random in space: beyond the caches (10^5
      // particles), each would wait for its memory. Asking for the next buckets' memory
      // lets those waits overlap this event's work.
      if (looking_ahead_) prefetch_upcoming();
      if (pred_[i].cross_time <= pred_[i].event_time) {
        handle_crossing(i);
      } else {
        handle_interaction(i);
      }
    }
  }
}

void EventDriver::prefetch_upcoming() {
  const int now = heap_.current_bucket();
  if (heap_.epoch() != staged_epoch_) {
    // The buckets are numbered anew (a step's queue, a new year): nothing is listed for
    // them yet, and the stages fill again over the next few buckets.
    staged_epoch_ = heap_.epoch();
    staged_ = now;
    for (LookAheadBucket& listed : look_ahead_) listed.count = 0;
  }
  // Once per bucket (about every event; a loop per stage would guess wrong which stages
  // have work at every event): stage s looks kLookAheadStages - s buckets ahead, so a
  // bucket reaches each stage a bucket after the one before it, and each reads only what
  // the previous one asked for. All six in one pass, without a call and a switch each.
  while (staged_ < now) {
    const int farthest = ++staged_ + kLookAheadStages;
    heap_.prefetch_entry_after(farthest, 0);
    heap_.prefetch_entry_after(farthest - 1, 1);
    heap_.prefetch_entry_after(farthest - 2, 2);
    list_upcoming(farthest - 3);
    prefetch_cell_heads(farthest - 4);
    prefetch_neighbours(farthest - 5);
  }
}

// What a bucket's events will read, one dependency deeper per stage (prefetch_upcoming):
// its first three queue entries, one after the other (a bucket holds one or two); each
// event's records, listed for the stages after; then for a collision its partner's
// records, both bodies, the partner's queue entry and the cell heads of its block, then
// the particles of that block (the partner's block, which reaches beyond it, is asked for
// when the collision starts: prefetch_block_at); for a crossing the heads of its old and
// new cells and of the strip it comes next to and its partner's record (whose collision
// count tells whether the prediction still holds), then the cells' first particles. A
// wall event counts as its own partner and an empty cell as particle 0, selected without
// a branch: those are coin tosses, and a wasted prefetch costs less than a mispredicted
// guess. (Crossing or collision is a coin toss too, but asking for both kinds' lines and
// selecting by mask was 8 % slower than the branch.)
inline bool EventDriver::partner_collided_since(int i) const {
  const Prediction& q = pred_[i];
  return q.partner >= 0 && f_[q.partner].count != q.partner_count;
}

inline void EventDriver::prefetch_block_at(int cell) const {
  const int last = static_cast<int>(head_.size()) - 3;
  for (int first : block_rows(cell, grid_.nx(), last))
    for (int c = 0; c < 3; ++c) prefetch(&f_[slot_or_zero(head_[first + c])]);
}

inline void EventDriver::list_upcoming(int bucket) {
  LookAheadBucket& listed = look_ahead_[bucket & (kLookAheadRing - 1)];
  listed.count = 0;
  for (int j = heap_.first_in_bucket(bucket); j >= 0 && listed.count < kLookAheadWidth; j = heap_.next_in_bucket(j)) {
    listed.event[listed.count++].particle = j;
    prefetch(&f_[j]);
    prefetch(&pred_[j]);
  }
}

inline void EventDriver::prefetch_cell_heads(int bucket) {
  LookAheadBucket& listed = look_ahead_[bucket & (kLookAheadRing - 1)];
  const int nx = grid_.nx();
  const int last = static_cast<int>(head_.size()) - 3;
  for (int k = 0; k < listed.count; ++k) {
    LookAheadEvent& e = listed.event[k];
    const Prediction& pj = pred_[e.particle];
    e.cell = f_[e.particle].cell;
    e.crossing = pj.cross_time <= pj.event_time;
    e.partner = select_int(pj.partner >= 0, e.particle, pj.partner);
    prefetch(&f_[e.partner]);  // a crossing reads its collision count, a collision all of it
    if (e.crossing) {
      // handle_crossing: the old cell's list, the new cell's head and the strip beyond it.
      const StripStep step = strip_step(pj.cross_dir);
      e.strip = e.cell + 2 * step.along;
      e.across = step.across;
      prefetch(&head_[e.cell]);
      prefetch(&head_[std::clamp(e.cell + step.along, 0, last)]);
      for (int c : strip_cells(e, last)) prefetch(&head_[c]);
    } else {
      for (int first : block_rows(e.cell, nx, last)) {
        prefetch(&head_[first]);
        prefetch(&head_[first + 2]);
      }
      prefetch(&pred_[e.partner]);
      prefetch(&body_[e.particle]);
      prefetch(&body_[e.partner]);
      heap_.prefetch_entry(e.partner);
    }
  }
}

inline void EventDriver::prefetch_neighbours(int bucket) {
  const LookAheadBucket& listed = look_ahead_[bucket & (kLookAheadRing - 1)];
  const int last = static_cast<int>(head_.size()) - 3;
  for (int k = 0; k < listed.count; ++k) {
    const LookAheadEvent& e = listed.event[k];
    if (e.crossing) {
      prefetch(&f_[slot_or_zero(head_[e.cell])]);
      // A crossing whose partner has collided since predicts anew from its new cell's
      // whole block (the partner's record, asked for by the stage before, tells; a guess,
      // as the partner may still collide before the crossing comes).
      if (partner_collided_since(e.particle)) {
        const int new_cell = e.cell + (e.strip - e.cell) / 2;  // the strip is two cells on
        prefetch_block_at(new_cell);  // its rows are kept on the grid
        continue;
      }
      for (int c : strip_cells(e, last)) prefetch(&f_[slot_or_zero(head_[c])]);
    } else {
      prefetch_block_at(e.cell);
    }
  }
}

void EventDriver::handle_crossing(int i) {
  ++counters_.cell_crossings;
  const Domain& dom = settings_.domain;
  bring_to(i, pred_[i].cross_time);
  Flight& q = f_[i];
  int ix = q.ix, iy = q.iy;
  const int dir = pred_[i].cross_dir;
  // The new cell follows from the crossing direction, not from the (rounded) position, by
  // table rather than by a four-way branch on a random direction. Only periodic sides are
  // ever crossed at the grid's border (predict_crossing), and there the image shifts.
  static constexpr int kStepX[4] = {1, -1, 0, 0}, kStepY[4] = {0, 0, 1, -1};
  auto step = [](int& index, int delta, int count, double& coordinate, double side) {
    index += delta;
    if (index == count) {
      index = 0;
      coordinate -= side;
    } else if (index < 0) {
      index = count - 1;
      coordinate += side;
    }
  };
  step(ix, kStepX[dir], grid_.nx(), q.x, dom.width);
  step(iy, kStepY[dir], grid_.ny(), q.y, dom.height);
  cell_remove(i);
  cell_insert(i, ix, iy);
  predict_crossing(i);

  if (partner_collided_since(i)) {
    ++counters_.stale_events;
    predict(i);
    return;
  }
  // The held prediction is still exact; only the strip of cells that just came into the
  // neighbourhood can hold an earlier partner.
  Earliest e{pred_[i].event_time, kNoPartner};
  const int nx = grid_.nx();
  if (ix > 0 && iy > 0 && ix < nx - 1 && iy < grid_.ny() - 1) {
    // Inside the grid: the strip's middle cell lies one step along the crossing, its ends
    // one step across either way, all without image shifts.
    const StripStep strip = strip_step(dir);
    const int* middle = head_.data() + q.cell + strip.along;
    const int heads[3] = {middle[-strip.across], middle[0], middle[strip.across]};
    e = scan_lists(q, q.x, q.y, heads, 3, e);
    if (e.partner >= 0) consider(i, e.partner, e.time);
    schedule(i);
    return;
  }
  CellRef strip[3];
  int count = 0;
  for (int k = -1; k <= 1; ++k) {
    const CellRef c = dir == 0   ? neighbour(ix, iy, 1, k)
                      : dir == 1 ? neighbour(ix, iy, -1, k)
                      : dir == 2 ? neighbour(ix, iy, k, 1)
                                 : neighbour(ix, iy, k, -1);
    if (c.cell >= 0 && head_[c.cell] >= 0) strip[count++] = c;
  }
  scan_cells(i, strip, count, q.x, q.y, e.time, e.partner);
  if (e.partner >= 0) consider(i, e.partner, e.time);
  schedule(i);
}

void EventDriver::handle_interaction(int i) {
  const int partner = pred_[i].partner;
  if (partner >= 0) {
    if (partner_collided_since(i)) {
      ++counters_.stale_events;
      predict(i);
      return;
    }
    // The partner's block reaches a row or a column beyond i's, which no stage of the
    // look-ahead asked for: asked for now, it comes while i's own block is searched.
    if (looking_ahead_) prefetch_block_at(f_[partner].cell);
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

CollisionParams EventDriver::remedied(const CollisionParams& params, double last_a, double last_b, double cn) {
  // An elastic, smooth collision is already what the remedy would make it: left as it is,
  // and not counted as remedied.
  if (params.elastic_and_smooth() || !settings_.remedy.makes_elastic(now_, last_a, last_b, cn)) return params;
  ++counters_.collapse_remedies;
  return CollisionParams{1.0, 0.0, 0.0};
}

void EventDriver::collide_pair(int a, int b) {
  bring_to(a, now_);
  bring_to(b, now_);
  Flight &fa = f_[a], &fb = f_[b];
  // Contact distances are at most a third of a periodic side (it has three cells at least),
  // so one image shift, not a division, finds the minimum image.
  auto nearest_image = [](double r, double side) { return r > 0.5 * side ? r - side : (r < -0.5 * side ? r + side : r); };
  double rx = fb.x - fa.x, ry = fb.y - fa.y;
  if (periodic_x_) rx = nearest_image(rx, width_);
  if (periodic_y_) ry = nearest_image(ry, height_);
  const Vec2 r{rx, ry};
  const Vec2 n = r / norm(r);

  Body &ca = body_[a], &cb = body_[b];
  SphereState sa{{fa.vx, fa.vy}, ca.omega, fa.r, ca.mass, ca.inertia};
  SphereState sb{{fb.vx, fb.vy}, cb.omega, fb.r, cb.mass, cb.inertia};
  const double cn = dot(n, sa.v - sb.v);
  const CollisionParams params = remedied(settings_.particle, ca.last_collision_s, cb.last_collision_s, cn);
  if (settings_.spin) {
    collide_spheres(sa, sb, n, params);
  } else {
    collide_smooth(sa, sb, n, params.e);
  }
  fa.vx = sa.v.x; fa.vy = sa.v.y; ca.omega = sa.omega;
  fb.vx = sb.v.x; fb.vy = sb.v.y; cb.omega = sb.omega;
  ++fa.count;
  ++fb.count;
  ca.last_collision_s = cb.last_collision_s = now_;
  ++counters_.collisions_pp;
  if (fixed_cells_) {
    note_speed(a);
    note_speed(b);
  } else {
    predict_crossing(a);
    predict_crossing(b);
  }
}

void EventDriver::collide_with_wall(int a, int wall) {
  bring_to(a, now_);
  Flight& fa = f_[a];
  Vec2 n;
  switch (wall) {
    case kWallLeft: n = {-1.0, 0.0}; break;
    case kWallRight: n = {1.0, 0.0}; break;
    case kWallBottom: n = {0.0, -1.0}; break;
    default: n = {0.0, 1.0}; break;
  }
  Body& ca = body_[a];
  SphereState sa{{fa.vx, fa.vy}, ca.omega, fa.r, ca.mass, ca.inertia};
  const double cn = dot(n, sa.v);
  const CollisionParams params = remedied(settings_.wall, ca.last_collision_s, ca.last_collision_s, cn);
  if (settings_.spin) {
    collide_wall(sa, n, params);
  } else {
    // Smooth wall: only the normal component reverses.
    const double vn = dot(n, sa.v);
    if (vn > 0.0) sa.v -= (1.0 + params.e) * vn * n;
  }
  fa.vx = sa.v.x; fa.vy = sa.v.y; ca.omega = sa.omega;
  ++fa.count;
  ca.last_collision_s = now_;
  ++counters_.collisions_pw;
  if (fixed_cells_) {
    note_speed(a);
  } else {
    predict_crossing(a);
  }
}

void EventDriver::synchronize(double t) {
  // Each particle on its own: the threads share the loop. A step that crossed no cells
  // brings those that left through a periodic side back here, as a crossing would have.
  const bool fold_x = fixed_cells_ && periodic_x_, fold_y = fixed_cells_ && periodic_y_;
  auto body = [this, t, fold_x, fold_y](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const int i = static_cast<int>(k);
      bring_to(i, t);
      if (fold_x) f_[i].x -= width_ * std::floor(f_[i].x / width_);
      if (fold_y) f_[i].y -= height_ * std::floor(f_[i].y / height_);
      p_.x[i] = f_[i].x;
      p_.y[i] = f_[i].y;
      p_.vx[i] = f_[i].vx;
      p_.vy[i] = f_[i].vy;
      p_.omega[i] = body_[i].omega;
      p_.last_collision_s[i] = body_[i].last_collision_s;
    }
  };
  for_each_particle(body);
  now_ = t;
}

void EventDriver::fail(const std::string& why, int particle) const {
  const Flight& q = f_[particle];
  const double dt = now_ - q.t;
  const std::string where = fmt::format("at t = {:.9g} s {} near particle id {} at ({:.6g}, {:.6g}) m.", now_, why,
                                        p_.id[particle], q.x + q.vx * dt, q.y + q.vy * dt);
  // A particle that crosses the whole domain within the step (a mistyped velocity, or a
  // step far too long for the speeds) makes events without end as surely as a collapse.
  int fastest = 0;
  double top = 0.0;
  for (int i = 0; i < static_cast<int>(f_.size()); ++i) {
    const double v = std::hypot(f_[i].vx, f_[i].vy);
    if (v > top) {
      top = v;
      fastest = i;
    }
  }
  const double crossings = top * (prepared_for_ - step_start_) / (width_ + height_);
  if (crossings > 1.0)
    throw StepFailure(fmt::format(
        "{} The fastest particle, id {}, moves at {:.3g} m/s and goes {:.3g} times the domain's width plus "
        "height in this step of {:.3g} s: if that speed is not meant, check the particle's velocity (the "
        "scene's particles, or the checkpoint); if it is, shorten time.dt or raise engine.max_events_per_step.",
        where, p_.id[fastest], top, crossings, prepared_for_ - step_start_));
  throw StepFailure(fmt::format(
      "{} This is most likely inelastic collapse: set collision.collapse_model = \"tc\" (now \"{}\") or raise "
      "collision.tc (now {:g} s); if the burst is genuine, raise engine.max_events_per_step.",
      where,
      settings_.remedy.model == CollapseModel::none
          ? "none"
          : (settings_.remedy.model == CollapseModel::tc ? "tc" : "normal_speed"),
      settings_.remedy.tc_s));
}

void EventDriver::save(ByteWriter& w) const {
  w.tag("driver");
  w.put(counters_);
  w.put(now_);
  // 0: the predictions follow; 1: the next advance rebuilds them; 2: and prunes them,
  // because the velocities were changed from outside (as after a step's forces).
  const bool rebuild_next = needs_rebuild_ || pruned_;
  w.put<std::uint8_t>(!rebuild_next ? 0 : (velocities_changed_ ? 2 : 1));
  if (rebuild_next) return;
  w.put_vector(f_);
  w.put_vector(head_);
  std::vector<SavedPrediction> saved(pred_.size());
  for (std::size_t i = 0; i < pred_.size(); ++i) {
    const Prediction& q = pred_[i];
    saved[i] = {q.event_time, q.cross_time, q.partner, q.partner_count, q.cross_dir};
  }
  w.put_vector(saved);
}

void EventDriver::restore(ByteReader& r) {
  r.expect_tag("driver");
  counters_ = r.get<EventCounters>("the event counters");
  now_ = r.get<double>("the event clock");
  if (!std::isfinite(now_)) r.fail("the event clock", "not a finite time");
  const std::uint8_t rebuild_flag = r.get<std::uint8_t>("the rebuild flag");
  needs_rebuild_ = rebuild_flag != 0;
  velocities_changed_ = rebuild_flag == 2;
  pruned_ = false;
  fixed_cells_ = false;
  occupied_listed_ = false;
  if (needs_rebuild_) return;
  f_ = r.get_vector<Flight, HugePageAllocator<Flight>>("the flight records");
  head_ = r.get_vector<int, HugePageAllocator<int>>("the neighbour-cell lists");
  const auto saved = r.get_vector<SavedPrediction>("the predictions");
  const int n = static_cast<int>(p_.size());
  pred_.resize(saved.size());
  body_.resize(saved.size());
  for (std::size_t i = 0; i < saved.size() && static_cast<int>(i) < n; ++i) {
    const SavedPrediction& q = saved[i];
    pred_[i] = {q.event_time, q.cross_time, q.partner, q.partner_count, q.cross_dir};
    body_[i] = {p_.omega[i], p_.mass[i], p_.inertia[i], p_.last_collision_s[i]};
  }
  if (static_cast<int>(f_.size()) != n || static_cast<int>(pred_.size()) != n ||
      static_cast<int>(head_.size()) != grid_.cell_count())
    r.fail("the flight state", "its sizes do not match the particles and the neighbour cells");
  auto slot_ok = [n](int j) { return j >= -1 && j < n; };
  for (int c : head_)
    if (!slot_ok(c)) r.fail("the neighbour-cell lists", "a slot out of range");
  for (const Flight& q : f_)
    if (!slot_ok(q.next) || q.cell < 0 || q.cell >= grid_.cell_count())
      r.fail("the flight records", "a cell or slot out of range");
  for (const Flight& q : f_)
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.vx) || !std::isfinite(q.vy) ||
        !std::isfinite(q.t) || !(q.r > 0.0))
      r.fail("the flight records", "a position, velocity, clock or radius that is no number");
  for (const Prediction& q : pred_)
    if (q.partner < kNoPartner || q.partner >= n || q.cross_dir < 0 || q.cross_dir > 3)
      r.fail("the predictions", "a partner out of range");
  for (const Prediction& q : pred_)
    if (std::isnan(q.event_time) || std::isnan(q.cross_time)) r.fail("the predictions", "a time that is no number");
  // Every slot on exactly one list, the list of its own cell (no cycles, no strays).
  std::vector<char> seen(n, 0);
  int listed = 0;
  for (int c = 0; c < grid_.cell_count(); ++c)
    for (int j = head_[c]; j >= 0; j = f_[j].next) {
      if (seen[j] || f_[j].cell != c) r.fail("the neighbour-cell lists", "they are inconsistent");
      seen[j] = 1;
      ++listed;
    }
  if (listed != n) r.fail("the neighbour-cell lists", "some particles are on no list");
  // The queue is built from the predictions at the start of every advance: it pops in
  // (time, slot) order whatever its layout, so a resumed run pops the same events.
}

}  // namespace riser
