#pragma once
// Event-driven free flight with sequential hard-sphere collisions (MODEL.md 2 and 3,
// stage 3). Between events every particle moves in a straight line; each particle keeps its
// own clock (its position is stored at t_local), so an event touches only its partners.
//
// Each particle holds its earliest predicted interaction (a partner particle or a wall)
// and, separately, its next cell crossing; a queue over particles orders the earlier of the
// two. Predictions are invalidated lazily: an event remembers its partner's collision
// counter and is recomputed when popped if the partner has collided since (DynamO). The
// future-event list is a calendar queue, so the cost per event does not grow with N.
// A step whose velocities were changed from outside (forces) crosses no cells: its
// particles stay on the rebuild's lists and the searches reach as far as anyone can fly
// before the step ends (rebuild()).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/cell_grid.hpp"
#include "engine/checkpoint_io.hpp"
#include "engine/collapse_remedy.hpp"
#include "engine/collision_model.hpp"
#include "engine/domain.hpp"
#include "engine/calendar_queue.hpp"
#include "engine/huge_page_allocator.hpp"
#include "engine/particles.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

// Thrown when a step cannot finish: the event cap was reached or time stopped advancing.
class StepFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EventDriverSettings {
  Domain domain;
  CollisionParams particle;  // particle-particle
  CollisionParams wall;      // particle-wall
  CollapseRemedy remedy;
  double cell_size_m = 0.0;  // neighbour-cell side; must be >= the largest diameter
  bool spin = true;          // false: no friction anywhere, spins never change
  std::uint64_t max_events_per_step = 0;  // hard cap on events inside one advance_to
  bool prune_rebuilds = true;  // see EngineSpec::prune_rebuilds
  std::size_t look_ahead_particles = 32768;  // see EngineSpec::look_ahead_particles
};

struct EventCounters {
  std::uint64_t collisions_pp = 0;
  std::uint64_t collisions_pw = 0;
  std::uint64_t collapse_remedies = 0;  // collisions made elastic by the remedy
  std::uint64_t cell_crossings = 0;
  std::uint64_t stale_events = 0;  // predictions dropped because a partner had collided
  std::uint64_t rebuilds = 0;      // full re-predictions after velocities changed
};

class EventDriver {
 public:
  EventDriver(ParticleArrays& particles, EventDriverSettings settings);

  // Particle velocities or the particle set changed outside the driver (forces, feed,
  // removal): every prediction is void and is rebuilt on the next advance.
  void invalidate() {
    needs_rebuild_ = true;
    velocities_changed_ = true;
  }

  // Threads to share the rebuild's predictions with (not owned; null: none).
  void set_worker_pool(WorkerPool* pool) { pool_ = pool; }

  // Processes every event up to t_end (s) in time order, then brings every particle to
  // t_end. Throws StepFailure instead of hanging.
  void advance_to(double t_end) {
    prepare(t_end);
    process_events(t_end);
    synchronize(t_end);
  }
  // advance_to in its three parts: prepare rebuilds the predictions if they are void
  // (with the worker pool) and queues the events up to t_end; process_events runs them on
  // the calling thread alone, so other work can share the step beside it; synchronize
  // brings every particle to t and writes the particle arrays (with the pool).
  void prepare(double t_end);
  void process_events(double t_end);
  void synchronize(double t);

  double now() const { return now_; }
  const EventCounters& counters() const { return counters_; }
  const EventDriverSettings& settings() const { return settings_; }
  const CellGrid& grid() const { return grid_; }

  // Live parameter changes, applied between steps; predictions stay valid since collision
  // times do not depend on these.
  void set_particle_params(const CollisionParams& p) { settings_.particle = p; }
  void set_wall_params(const CollisionParams& p) { settings_.wall = p; }
  void set_remedy(const CollapseRemedy& r) { settings_.remedy = r; }
  void set_spin(bool on) { settings_.spin = on; }

  // Checkpoints: the counters, the clock and, when the predictions are still valid, the
  // whole flight state, so that a resumed run pops the same events in the same order.
  // restore() expects the particle arrays already restored and checks every index.
  void save(ByteWriter& w) const;
  void restore(ByteReader& r);

 private:
  static constexpr int kWallLeft = -1, kWallRight = -2, kWallBottom = -3, kWallTop = -4;
  static constexpr int kNoPartner = -5;

  // Every prediction anew at now_. With prune (the velocities were changed from outside,
  // and will be again), only events up to horizon are predicted exactly: cells out of
  // reach within it are not searched, and the next advance rebuilds.
  void rebuild(double horizon, bool prune);
  void predict(int i);                 // full prediction for i at now_
  // predict() in a step whose particles stay on the rebuild's cell lists (fixed_cells_):
  // every cell from which a particle can reach i before the step ends.
  void predict_within_step(int i);
  // After a collision in such a step: the particle's new speed raises its cell's bound.
  void note_speed(int i) {
    const Flight& q = f_[i];
    const double s = std::sqrt(q.vx * q.vx + q.vy * q.vy);
    cell_speed_[q.cell] = std::max(cell_speed_[q.cell], s);
    fastest_ = std::max(fastest_, s);
  }
  // Calls visit(cell, shift_x, shift_y, gap, column, row) for every occupied cell whose
  // box comes within reach of (x, y) along both axes (gap: the larger of the two
  // distances, 0 inside), each periodic image within reach on its own; column and row
  // count from the grid's first, beyond it on periodic axes.
  template <class Visit>
  void for_each_cell_within(double x, double y, double reach, Visit&& visit) const;
  // A neighbour cell and the periodic image shift that brings its particles next to i.
  struct CellRef {
    int cell;
    double shift_x, shift_y;
  };
  // The cell at column/row offset (dx, dy) from (ix, iy); cell -1 when off the grid.
  CellRef neighbour(int ix, int iy, int dx, int dy) const;
  // Earliest contact of i (at xi, yi now) with the particles of its own and the eight
  // neighbouring cells, improving on (best, partner).
  void scan_block(int i, double xi, double yi, double& best, int& partner) const;
  // The occupied cells of that block for which keep(cell, column 0-2, row 0-2) holds, in
  // row-major order.
  template <class Keep>
  int block_cells(int ix, int iy, CellRef* out, Keep&& keep) const {
    // Every one of the nine is tested and appended without a branch (an occupied cell
    // within reach is a coin toss); keep() is asked of empty cells too, and ignored.
    const Axis* cols = &column_nb_[3 * ix];
    const Axis* rows = &row_nb_[3 * iy];
    int count = 0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const bool on_grid = (rows[r].index >= 0) & (cols[c].index >= 0);
        const int cell = on_grid ? rows[r].index + cols[c].index : 0;
        out[count] = {cell, cols[c].shift, rows[r].shift};
        count += on_grid & (head_[cell] >= 0) & keep(cell, c, r);
      }
    }
    return count;
  }
  // Runs body over the slots [0, f_.size()), shared with the pool when there is one.
  void for_each_particle(const WorkerPool::Chunk& body);
  // Earliest contact of i (at xi, yi now) with the particles of the given cells,
  // improving on (best, partner).
  void scan_cells(int i, const CellRef* cells, int count, double xi, double yi, double& best,
                  int& partner) const;
  void sort_by_cell();
  void fold_periodic_images();
  static constexpr std::uint64_t kSortEvery = 16;  // rebuilds between sorts by cell
  // Beyond the caches an event's work is mostly waiting for memory: events come in time
  // order, which is random in space. The queue's next buckets say which particles come
  // next, so their memory is asked for a few buckets ahead, in stages (prefetch_upcoming);
  // within the caches that costs more than it saves (settings: look_ahead_particles).
  static constexpr int kLookAheadStages = 6;  // prefetch_upcoming runs them by name
  static constexpr int kLookAheadRing = 8;   // buckets listed at once (> the stages)
  static constexpr int kLookAheadWidth = 8;  // events listed per bucket (one or two are)
  static_assert((kLookAheadRing & (kLookAheadRing - 1)) == 0, "a power of two, for a bucket's slot");
  void prefetch_upcoming();
  // Its stages after the first three, for one bucket each (event_driver.cpp says what).
  void list_upcoming(int bucket);
  void prefetch_cell_heads(int bucket);
  void prefetch_neighbours(int bucket);
  // The first particles of the 3 x 3 block around a cell (at the grid's border, clamped
  // like block_rows: a wasted prefetch, never a read out of range).
  void prefetch_block_at(int cell) const;
  struct LookAheadEvent {
    int particle, cell, partner;  // partner: the particle itself for a wall or no partner
    bool crossing;
    int strip, across;  // a crossing's strip: the cells strip - across, strip, strip + across
  };
  // The first cells of the three rows of the 3 x 3 block around a cell, and a crossing's
  // strip of three, kept on the grid (a clamped border row only asks for a line it does
  // not need).
  static std::array<int, 3> block_rows(int cell, int nx, int last) {
    return {std::clamp(cell - nx - 1, 0, last), std::clamp(cell - 1, 0, last), std::clamp(cell + nx - 1, 0, last)};
  }
  static std::array<int, 3> strip_cells(const LookAheadEvent& e, int last) {
    return {std::clamp(e.strip - e.across, 0, last), std::clamp(e.strip, 0, last),
            std::clamp(e.strip + e.across, 0, last)};
  }
  struct LookAheadBucket {
    int count = 0;
    LookAheadEvent event[kLookAheadWidth];
  };
  bool looking_ahead_ = false;  // set by prepare()
  LookAheadBucket look_ahead_[kLookAheadRing];
  std::uint64_t staged_epoch_ = ~0ULL;  // the queue's bucket numbering that staged_ counts in
  int staged_ = 0;                      // the current bucket when the stages last ran
  void predict_wall(int i, double xi, double yi);
  void predict_crossing(int i);
  void consider(int i, int partner, double time);
  void schedule(int i) { heap_.update(i, next_time(i)); }
  double next_time(int i) const {
    const Prediction& q = pred_[i];
    return q.cross_time < q.event_time ? q.cross_time : q.event_time;
  }
  void bring_to(int i, double t) {
    Flight& q = f_[i];
    const double dt = t - q.t;
    q.x += q.vx * dt;
    q.y += q.vy * dt;
    q.t = t;
  }
  // Whether i's predicted partner has collided since the prediction (which is then stale).
  bool partner_collided_since(int i) const;
  void handle_crossing(int i);
  // Inside the grid, a crossing in direction dir (0:+x 1:-x 2:+y 3:-y) moves its particle
  // `along` in the cell index, and the strip that comes into reach runs `across` it.
  struct StripStep {
    int along, across;
  };
  StripStep strip_step(int dir) const {
    const int nx = grid_.nx();
    const int along[4] = {1, -1, nx, -nx}, across[4] = {nx, nx, 1, 1};
    return {along[dir], across[dir]};
  }
  void handle_interaction(int i);
  void collide_pair(int a, int b);
  // The parameters of a collision at now_ whose partners last collided at last_a and
  // last_b, approaching at cn: elastic when the collapse remedy says so (and counted).
  CollisionParams remedied(const CollisionParams& params, double last_a, double last_b, double cn);
  void collide_with_wall(int a, int wall);
  [[noreturn]] void fail(const std::string& why, int particle) const;

  // The hot state of one particle during free flight, one cache line: a prediction reads
  // a neighbour's line and nothing else. ParticleArrays stays the state of record; it is
  // copied in at a rebuild and written back when the particles are synchronised.
  struct alignas(64) Flight {
    double x, y;        // position at time t, m
    double vx, vy;      // m/s
    double t;           // the particle's own clock, s
    double r;           // radius, m
    int next;           // neighbour-cell list (singly linked: lists hold ~0.4 particles)
    int cell;
    std::int16_t ix, iy;  // the cell's column and row, kept to avoid a division
    std::uint32_t count;  // collisions so far (validity token for partners' predictions)
  };
  static_assert(sizeof(Flight) == 64);

  // The earliest contact of i (flight qi, seen at xi, yi) with the particles of the lists
  // that start at slots heads[0 ... count - 1] (no image shifts, at most 9 lists), improving
  // on best; for cells of a fraction of a particle each. By value, so that the compiler
  // keeps all of it in registers.
  struct Earliest {
    double time;
    int partner;
  };
  Earliest scan_lists(const Flight& qi, double xi, double yi, const int* heads, int count, Earliest best) const;
  void cell_insert(int i, int ix, int iy);
  // The occupied cells of the 3 x 3 block around q's cell that q can reach before the
  // horizon, going straight at its speed (the neighbour's fastest particle coming straight at it).
  int reachable_block(const Flight& q, double speed, double horizon, CellRef* out) const;
  // Whether q, at the given speed, can meet a particle of the neighbour cell at column
  // offset c - 1 and row offset r - 1 before the horizon (reach_of explains the bound).
  struct Reach {
    double gap_x[3], gap_y[3];
    double contact, slack, time, speed;
    const double* cell_speed;
    bool operator()(int cell, int c, int r) const {
      return std::max(gap_x[c], gap_y[r]) <= contact + (speed + cell_speed[cell]) * time + slack;
    }
  };
  Reach reach_of(const Flight& q, double speed, double horizon) const;
  // What every reach adds for the round-off of the cell assignment (a centre a hair
  // outside the cell it was put in), m.
  double cell_slack() const { return 1e-9 * (grid_.cell_width() + grid_.cell_height()); }
  // The same for the four cells after q's (half the block: each pair is tested once).
  int reachable_forward_cells(const Flight& q, double speed, double horizon, CellRef* out) const;
  // A pruned rebuild's pair predictions, each pair tested once (needs three or more cells
  // along a periodic axis, so that the cells before and after one are distinct).
  void predict_pairs_once(double horizon);
  // A rebuild's cell lists (and, when pruning, the cells' fastest speeds and the largest
  // radius) from cell_of_.
  void link_cells(bool prune);
  std::vector<int> cell_of_;          // each slot's cell at the rebuild
  std::vector<int> occupied_;         // a pruned rebuild's occupied cells, in order, when
  bool occupied_listed_ = false;      // its searches can span more than:
  static constexpr double kNarrowSearchCells = 64.0;
  std::vector<int> cell_split_;       // the cell ranges of the threads' links
  std::vector<double> part_radius_;   // the largest radius of each range
  std::vector<double> part_speed_;    // and the largest speed, when pruning
  struct PairOffer {
    int slot, partner;
    double time;
  };
  bool pairs_once_ = false;
  std::vector<std::vector<PairOffer>> foreign_offers_;  // per thread of a rebuild
  void cell_remove(int i);

  ParticleArrays& p_;
  EventDriverSettings settings_;
  CellGrid grid_;  // geometry only; the lists live in Flight and head_
  CalendarQueue heap_;  // future-event list (EventHeap is its reference in tests)
  std::vector<double> keys_;  // scratch for building heap_
  bool prepared_ = false;     // heap_ holds the events up to prepared_for_, not yet run
  double prepared_for_ = 0.0;
  double step_start_ = 0.0;   // the clock when the step was prepared (for diagnostics)
  WorkerPool* pool_ = nullptr;  // shares the rebuild's predictions; null: the caller alone
  EventCounters counters_;
  double now_ = 0.0;
  bool needs_rebuild_ = true;
  bool velocities_changed_ = false;  // by invalidate(), since the last rebuild
  bool pruned_ = false;  // the predictions hold only up to the last step's end
  // A pruned step keeps every particle on the cell list of its place at the rebuild and
  // crosses no cells: each search reaches as far as the particles can move before the
  // step ends (rebuild explains why). horizon_ is that end, rebuilt_at_ the rebuild's
  // time, fastest_ the largest speed any particle has had since.
  bool fixed_cells_ = false;
  double horizon_ = 0.0, rebuilt_at_ = 0.0, fastest_ = 0.0;
  double largest_radius_ = 0.0;      // m, at the last rebuild
  std::vector<double> cell_speed_;   // fastest particle of each occupied cell, m/s
  std::vector<double> speed_;        // each particle's speed at a pruned rebuild, m/s

  // The records an event reads, on huge pages once they are large (huge_page_allocator.hpp).
  LargeVector<Flight> f_;
  LargeVector<int> head_;  // first particle of each cell, -1 if empty
  // For each column (row) and offset -1, 0, +1: the neighbour column (row, as the index
  // of its first cell), -1 off the grid, and the periodic image shift.
  struct Axis {
    int index;
    double shift;
  };
  std::vector<Axis> column_nb_, row_nb_;
  // For each column (row): its lower and upper edge, m, infinitely far where no cell lies
  // beyond.
  std::vector<double> column_edge_, row_edge_;
  void build_neighbour_tables();
  bool reflects_[4] = {};  // per Side: a wall or an inflow, which reflect particles
  double width_ = 0.0, height_ = 0.0;
  bool periodic_x_ = false, periodic_y_ = false;
  // What each particle expects next, indexed like ParticleArrays: half a cache line. Every
  // event reads its prediction, and a crossing (five events in six at area fraction 0.05)
  // nothing else of the kind, so the predictions take half the memory they would with the
  // bodies in the same line (1.5-2.3 % less time at N = 10^5, docs/performance.md).
  struct alignas(32) Prediction {
    double event_time;          // earliest predicted interaction, s
    double cross_time;          // next cell crossing, s
    int partner;                // particle slot, a wall code, or kNoPartner
    std::uint32_t partner_count;  // the partner's collision count when predicted
    std::int32_t cross_dir;     // 0:+x 1:-x 2:+y 3:-y
  };
  static_assert(sizeof(Prediction) == 32);
  // What a collision reads besides the flight records and predictions, which a crossing
  // never does (the look-ahead asks for both bodies of a collision). The spin and the last
  // collision time are the driver's during a step and are written back with the positions.
  struct alignas(32) Body {
    double omega;               // rad/s
    double mass, inertia;       // kg, kg m^2
    double last_collision_s;    // for the collapse remedy
  };
  static_assert(sizeof(Body) == 32);
  // What a checkpoint keeps of a prediction; the rest is in the particle arrays, which are
  // synchronised at every step's end.
  struct SavedPrediction {
    double event_time, cross_time;
    int partner;
    std::uint32_t partner_count;
    std::int32_t cross_dir;
  };
  LargeVector<Prediction> pred_;
  LargeVector<Body> body_;
};

}  // namespace riser
