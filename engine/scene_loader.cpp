#include "engine/scene_loader.hpp"

#include "engine/stability.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "engine/cell_grid.hpp"

namespace riser {

SceneError::SceneError(std::vector<std::string> problems)
    : std::runtime_error([&] {
        std::string all;
        for (const auto& p : problems) all += (all.empty() ? "" : "\n") + p;
        return all;
      }()),
      problems_(std::move(problems)) {}

namespace {

// "file:line:col" of a node, or the --set argument it came from.
std::string where(const toml::source_region& src, const std::string& fallback) {
  const std::string path = src.path ? *src.path : fallback;
  if (path.rfind("--set ", 0) == 0 || src.begin.line == 0) return path;
  return fmt::format("{}:{}:{}", path, src.begin.line, src.begin.column);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diag = up;
    }
  }
  return row[b.size()];
}

struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const {
    if (hi == HUGE_VAL) return fmt::format("must be {} {:g}", lo_open ? ">" : ">=", lo);
    if (lo == -HUGE_VAL) return fmt::format("must be {} {:g}", hi_open ? "<" : "<=", hi);
    return fmt::format("must be in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  }
};
constexpr Range kPositive{0.0, HUGE_VAL, true, false};
constexpr Range kNonNegative{0.0, HUGE_VAL, false, false};
constexpr Range kUnit{0.0, 1.0, false, false};

// Collects every problem of one scene, so the user sees them all at once.
class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(const toml::source_region& src, const std::string& key, const std::string& what) {
    list_.push_back(fmt::format("{}: {}: {}", where(src, file_), key, what));
  }
  void add_plain(const std::string& what) { list_.push_back(fmt::format("{}: {}", file_, what)); }
  void add_plain_raw(std::string what) { list_.push_back(std::move(what)); }
  bool empty() const { return list_.empty(); }
  std::vector<std::string> take() { return std::move(list_); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> list_;
};

// One TOML table being read: remembers which keys were used, so that the rest can be
// reported as unknown, with the nearest known key as a suggestion.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, Problems& problems)
      : table_(table), prefix_(std::move(prefix)), problems_(problems) {}

  std::string full(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  const toml::node* node(std::string_view key) {
    known_.insert(std::string(key));
    return table_.get(key);
  }
  bool has(std::string_view key) const { return table_.contains(key); }

  std::optional<double> real(std::string_view key, std::optional<double> def, Range range) {
    const toml::node* n = node(key);
    if (!n) {
      if (!def) missing(key);
      return def;
    }
    if (!n->is_number()) {
      problems_.add(n->source(), full(key), fmt::format("expected a number, got {}", type_name(*n)));
      return def;
    }
    const double v = n->value<double>().value_or(0.0);
    if (!std::isfinite(v) || !range.contains(v)) {
      problems_.add(n->source(), full(key), fmt::format("{:g} {}", v, range.describe()));
      return def;
    }
    return v;
  }

  std::optional<std::int64_t> integer(std::string_view key, std::optional<std::int64_t> def,
                                      std::int64_t lo,
                                      std::int64_t hi = std::numeric_limits<std::int64_t>::max()) {
    const toml::node* n = node(key);
    if (!n) {
      if (!def) missing(key);
      return def;
    }
    if (!n->is_integer()) {
      problems_.add(n->source(), full(key),
                    fmt::format("expected an integer, got {}", type_name(*n)));
      return def;
    }
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < lo) {
      problems_.add(n->source(), full(key), fmt::format("{} must be >= {}", v, lo));
      return def;
    }
    if (v > hi) {
      problems_.add(n->source(), full(key), fmt::format("{} must be <= {}", v, hi));
      return def;
    }
    return v;
  }

  std::optional<std::string> string(std::string_view key, std::optional<std::string> def) {
    const toml::node* n = node(key);
    if (!n) {
      if (!def) missing(key);
      return def;
    }
    if (!n->is_string()) {
      problems_.add(n->source(), full(key), fmt::format("expected a string, got {}", type_name(*n)));
      return def;
    }
    return std::string(*n->value<std::string_view>());
  }

  template <class Enum>
  Enum choice(std::string_view key, Enum def,
              const std::vector<std::pair<std::string_view, Enum>>& options) {
    const toml::node* n = node(key);
    if (!n) return def;
    std::string names;
    for (const auto& [name, value] : options) names += (names.empty() ? "" : ", ") + std::string(name);
    if (n->is_string()) {
      const auto s = *n->value<std::string_view>();
      for (const auto& [name, value] : options)
        if (name == s) return value;
      problems_.add(n->source(), full(key), fmt::format("\"{}\" is not one of: {}", s, names));
    } else {
      problems_.add(n->source(), full(key), fmt::format("expected one of: {}", names));
    }
    return def;
  }

  // A fixed-length array of numbers.
  template <std::size_t N>
  std::optional<std::array<double, N>> numbers(std::string_view key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    std::array<double, N> out{};
    bool ok = a && a->size() == N;
    for (std::size_t i = 0; ok && i < N; ++i) {
      ok = (*a)[i].is_number() && std::isfinite((*a)[i].value<double>().value_or(NAN));
      if (ok) out[i] = *(*a)[i].value<double>();
    }
    if (!ok) {
      problems_.add(n->source(), full(key), fmt::format("expected an array of {} numbers", N));
      return std::nullopt;
    }
    return out;
  }

  bool flag(std::string_view key, bool def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (!n->is_boolean()) {
      problems_.add(n->source(), full(key), fmt::format("expected true or false, got {}", type_name(*n)));
      return def;
    }
    return *n->value<bool>();
  }

  const toml::table* subtable(std::string_view key) {
    const toml::node* n = node(key);
    if (!n) return nullptr;
    if (!n->is_table()) {
      problems_.add(n->source(), full(key), fmt::format("expected a table, got {}", type_name(*n)));
      return nullptr;
    }
    return n->as_table();
  }

  void missing(std::string_view key) {
    problems_.add(table_.source(), full(key), "required key is missing");
  }

  // Reports keys present in the table but never asked for.
  void finish() {
    for (const auto& [k, v] : table_) {
      const std::string key(k.str());
      if (known_.count(key)) continue;
      std::string hint;
      std::size_t best = 3;
      for (const auto& cand : known_) {
        const std::size_t d = edit_distance(key, cand);
        if (d < best) {
          best = d;
          hint = fmt::format(" (did you mean '{}'?)", full(cand));
        }
      }
      problems_.add(v.source(), full(key), "unknown key" + hint);
    }
  }

  Problems& problems() { return problems_; }
  const toml::table& table() const { return table_; }

 private:
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }
  const toml::table& table_;
  std::string prefix_;
  Problems& problems_;
  std::set<std::string> known_;
};

const std::vector<std::pair<std::string_view, BoundaryKind>> kBoundaryKinds = {
    {"wall", BoundaryKind::wall},
    {"periodic", BoundaryKind::periodic},
    {"inflow", BoundaryKind::inflow},
    {"outflow", BoundaryKind::outflow}};

const std::vector<std::pair<std::string_view, CollapseModel>> kCollapseModels = {
    {"tc", CollapseModel::tc},
    {"normal_speed", CollapseModel::normal_speed},
    {"none", CollapseModel::none}};

// Applies one --set override to the parsed document.
void apply_override(toml::table& root, const std::string& arg, Problems& problems) {
  const auto eq = arg.find('=');
  const std::string label = "--set " + arg;
  if (eq == std::string::npos || eq == 0) {
    problems.add_plain(fmt::format("{}: expected key=value", label));
    return;
  }
  const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view(label));
  } catch (const toml::parse_error&) {
    // A bare word such as `wall` is taken as a string.
    std::string quoted = "v = \"";
    for (char c : value) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += c;
    }
    quoted += '"';
    try {
      parsed = toml::parse(quoted, std::string_view(label));
    } catch (const toml::parse_error& e) {
      problems.add_plain(fmt::format("{}: cannot read the value: {}", label, e.description()));
      return;
    }
  }
  toml::node* v = parsed.get("v");
  if (!v) {
    problems.add_plain(fmt::format("{}: expected key=value", label));
    return;
  }
  // Walk or create the tables along the dotted path.
  toml::table* t = &root;
  std::string path;
  std::stringstream parts(key);
  std::vector<std::string> names;
  for (std::string part; std::getline(parts, part, '.');) names.push_back(part);
  for (std::size_t i = 0; i + 1 < names.size(); ++i) {
    path += (path.empty() ? "" : ".") + names[i];
    toml::node* next = t->get(names[i]);
    if (!next) {
      t->insert(names[i], toml::table{});
      next = t->get(names[i]);
    }
    if (!next->is_table()) {
      problems.add_plain(fmt::format("{}: '{}' is not a table", label, path));
      return;
    }
    t = next->as_table();
  }
  if (names.empty() || names.back().empty()) {
    problems.add_plain(fmt::format("{}: empty key", label));
    return;
  }
  // Moving the concrete node keeps its source (the --set label) for error messages.
  const std::string leaf = names.back();
  v->visit([&](auto&& concrete) { t->insert_or_assign(leaf, std::move(concrete)); });
}

CollisionParams read_collision(TableReader& r, const CollisionParams& def) {
  CollisionParams c;
  c.e = *r.real("e", def.e, kUnit);
  c.mu = *r.real("mu", def.mu, kNonNegative);
  c.beta0 = *r.real("beta0", def.beta0, Range{-1.0, 1.0});
  return c;
}

void read_domain(TableReader& r, Domain& d) {
  d.width = r.real("width", std::nullopt, kPositive).value_or(0.0);
  d.height = r.real("height", std::nullopt, kPositive).value_or(0.0);
  const char* names[4] = {"left", "right", "bottom", "top"};
  for (int s = 0; s < 4; ++s) d.sides[s] = r.choice(names[s], BoundaryKind::wall, kBoundaryKinds);
  auto check_pair = [&](Side a, Side b) {
    const bool pa = d.side(a) == BoundaryKind::periodic, pb = d.side(b) == BoundaryKind::periodic;
    if (pa != pb) {
      const toml::node* n = r.table().get(to_string(pa ? b : a));
      r.problems().add(n ? n->source() : r.table().source(), r.full(to_string(pa ? b : a)),
                       fmt::format("must be \"periodic\" because domain.{} is periodic",
                                   to_string(pa ? a : b)));
    }
  };
  check_pair(Side::left, Side::right);
  check_pair(Side::bottom, Side::top);
}

// Explicit particles remember where they were written, for overlap messages.
struct Origin {
  toml::source_region src;
  std::string label;  // "file.csv:12" for CSV rows
};

void read_particle_list(TableReader& r, ParticleSpec& ps, std::vector<Origin>& origins) {
  const toml::node* n = r.node("list");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) {
    r.problems().add(n->source(), r.full("list"),
                     "expected an array of tables ([[particles.list]] with x, y, vx, vy, omega)");
    return;
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::table& t = *(*a)[k].as_table();
    TableReader e(t, fmt::format("{}[{}]", r.full("list"), k), r.problems());
    InitialParticle q;
    q.x = e.real("x", std::nullopt, Range{}).value_or(0.0);
    q.y = e.real("y", std::nullopt, Range{}).value_or(0.0);
    q.vx = *e.real("vx", 0.0, Range{});
    q.vy = *e.real("vy", 0.0, Range{});
    q.omega = *e.real("omega", 0.0, Range{});
    e.finish();
    ps.list.push_back(q);
    origins.push_back({t.source(), ""});
  }
}

// CSV with a header naming x, y and optionally vx, vy, omega, in any order.
void read_particle_csv(TableReader& r, const std::filesystem::path& base_dir, ParticleSpec& ps,
                       std::vector<Origin>& origins) {
  const toml::node* n = r.node("csv");
  if (!n) return;
  const auto name = r.string("csv", std::string{});
  if (!name || name->empty()) return;
  std::filesystem::path path = *name;
  if (path.is_relative()) path = base_dir / path;
  std::ifstream in(path);
  if (!in) {
    r.problems().add(n->source(), r.full("csv"), fmt::format("cannot open '{}'", path.string()));
    return;
  }
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string col; std::getline(ss, col, ',');) {
      col.erase(std::remove_if(col.begin(), col.end(), ::isspace), col.end());
      header.push_back(col);
    }
  }
  auto column = [&](const char* c) {
    const auto it = std::find(header.begin(), header.end(), c);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int cx = column("x"), cy = column("y"), cvx = column("vx"), cvy = column("vy"),
            cw = column("omega");
  if (cx < 0 || cy < 0) {
    r.problems().add_plain(fmt::format("{}:1: the header must name columns x and y (and may name "
                                       "vx, vy, omega); got '{}'",
                                       path.string(), line));
    return;
  }
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    auto value = [&](int c, double def) -> std::optional<double> {
      if (c < 0) return def;
      if (c >= static_cast<int>(cells.size())) return std::nullopt;
      try {
        std::size_t used = 0;
        const double v = std::stod(cells[c], &used);
        if (!std::isfinite(v)) return std::nullopt;
        return v;
      } catch (const std::exception&) {
        return std::nullopt;
      }
    };
    const auto x = value(cx, 0), y = value(cy, 0), vx = value(cvx, 0), vy = value(cvy, 0),
               w = value(cw, 0);
    if (!x || !y || !vx || !vy || !w) {
      r.problems().add_plain(
          fmt::format("{}:{}: expected finite numbers in every column, got '{}'", path.string(), lineno, line));
      continue;
    }
    ps.list.push_back({*x, *y, *vx, *vy, *w});
    origins.push_back({n->source(), fmt::format("{}:{}", path.string(), lineno)});
  }
}

void read_random(TableReader& r, RandomPlacement& rp) {
  if (r.has("area_fraction") == r.has("count")) {
    r.problems().add(r.table().source(), r.full("area_fraction"),
                     "give exactly one of area_fraction and count");
  }
  rp.area_fraction = r.real("area_fraction", 0.0, Range{0.0, 0.85, true, false}).value_or(0.0);
  rp.count = static_cast<std::uint64_t>(r.integer("count", 0, 1).value_or(0));
  rp.temperature_m2_s2 = *r.real("temperature", 0.0, kNonNegative);
  if (auto mv = r.numbers<2>("mean_velocity")) rp.mean_velocity = {(*mv)[0], (*mv)[1]};
  if (auto reg = r.numbers<4>("region")) {
    if ((*reg)[2] <= (*reg)[0] || (*reg)[3] <= (*reg)[1]) {
      r.problems().add(r.table().get("region")->source(), r.full("region"),
                       "expected [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
    } else {
      rp.region = *reg;
    }
  }
}

// Initial particles of an explicit list must lie inside the domain without touching walls
// or each other.
void check_explicit_particles(const Scene& s, const std::vector<Origin>& origins, Problems& pr) {
  const double r = 0.5 * s.particles.diameter_m;
  const Domain& d = s.domain;
  auto label = [&](std::size_t i) {
    return origins[i].label.empty() ? where(origins[i].src, pr.file()) : origins[i].label;
  };
  const int n = static_cast<int>(s.particles.list.size());
  bool all_inside = true;
  for (int i = 0; i < n; ++i) {
    const InitialParticle& q = s.particles.list[i];
    std::string why;
    auto check = [&](Side side, double gap_to_side) {
      if (d.side(side) == BoundaryKind::periodic) {
        if (gap_to_side < 0.0) why = fmt::format("its centre is outside the {} side", to_string(side));
      } else if (d.side(side) == BoundaryKind::outflow) {
        if (gap_to_side < 0.0) why = fmt::format("its centre is beyond the {} outflow", to_string(side));
      } else if (gap_to_side < r) {
        why = fmt::format("it overlaps the {} wall", to_string(side));
      }
    };
    check(Side::left, q.x);
    check(Side::right, d.width - q.x);
    check(Side::bottom, q.y);
    check(Side::top, d.height - q.y);
    if (!why.empty()) {
      all_inside = false;
      pr.add_plain_raw(fmt::format("{}: particles: particle {} at ({:g}, {:g}): {}", label(i), i, q.x,
                               q.y, why));
    }
  }
  if (!all_inside || n < 2 || d.width <= 0 || d.height <= 0) return;
  CellGrid grid;
  grid.configure(d, s.particles.diameter_m);
  grid.reset(n);
  for (int i = 0; i < n; ++i)
    grid.insert(i, grid.index(grid.column_of(s.particles.list[i].x), grid.row_of(s.particles.list[i].y)));
  int reported = 0;
  for (int i = 0; i < n && reported < 10; ++i) {
    const InitialParticle& a = s.particles.list[i];
    grid.for_each_neighbour_cell(grid.cell_of(i), [&](int cell) {
      for (int j = grid.first(cell); j >= 0; j = grid.next(j)) {
        if (j <= i || reported >= 10) continue;
        const InitialParticle& b = s.particles.list[j];
        const double dist = norm(d.minimum_image(a.x - b.x, a.y - b.y));
        if (dist < 2.0 * r) {
          ++reported;
          pr.add_plain_raw(fmt::format(
              "{}: particles: particle {} overlaps particle {} ({}): centres {:g} m apart, "
              "diameter {:g} m",
              label(j), j, i, label(i), dist, 2.0 * r));
        }
      }
    });
  }
}

Scene build_scene(toml::table& root, const std::string& source_name,
                  const std::filesystem::path& base_dir, const std::vector<std::string>& overrides) {
  Problems problems(source_name);
  for (const auto& o : overrides) apply_override(root, o, problems);

  Scene s;
  s.source = source_name;
  TableReader top(root, "", problems);
  s.title = top.string("title", std::nullopt).value_or("");
  s.description = *top.string("description", std::string{});
  s.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0).value_or(1));
  if (auto g = top.numbers<2>("gravity")) s.gravity_m_s2 = {(*g)[0], (*g)[1]};

  if (const toml::table* t = top.subtable("domain")) {
    TableReader r(*t, "domain", problems);
    read_domain(r, s.domain);
    r.finish();
  } else {
    top.missing("domain");
  }

  std::vector<Origin> origins;
  if (const toml::table* t = top.subtable("particles")) {
    TableReader r(*t, "particles", problems);
    s.particles.diameter_m = r.real("diameter", std::nullopt, kPositive).value_or(5e-4);
    s.particles.density_kg_m3 = r.real("density", std::nullopt, kPositive).value_or(2620.0);
    int ways = 0;
    if (const toml::table* rt = r.subtable("random")) {
      TableReader rr(*rt, "particles.random", problems);
      s.particles.random.emplace();
      read_random(rr, *s.particles.random);
      rr.finish();
      ++ways;
    }
    if (r.has("list")) ++ways;
    if (r.has("csv")) ++ways;
    read_particle_list(r, s.particles, origins);
    read_particle_csv(r, base_dir, s.particles, origins);
    if (ways > 1)
      problems.add(t->source(), "particles",
                   "give only one of [particles.random], [[particles.list]] and particles.csv");
    r.finish();
  } else {
    top.missing("particles");
  }

  if (const toml::table* t = top.subtable("collision")) {
    TableReader r(*t, "collision", problems);
    s.particle_collision = read_collision(r, s.particle_collision);
    s.remedy.model = r.choice("collapse_model", s.remedy.model, kCollapseModels);
    s.remedy.tc_s = *r.real("tc", s.remedy.tc_s, kPositive);
    s.remedy.min_normal_speed_m_s =
        *r.real("min_normal_speed", s.remedy.min_normal_speed_m_s, kPositive);
    if (const toml::table* w = r.subtable("wall")) {
      TableReader rw(*w, "collision.wall", problems);
      s.wall_collision = read_collision(rw, s.particle_collision);
      rw.finish();
    } else {
      s.wall_collision = s.particle_collision;
    }
    r.finish();
  }

  std::optional<toml::source_region> dt_source;
  if (const toml::table* t = top.subtable("time")) {
    TableReader r(*t, "time", problems);
    if (const toml::node* dt = t->get("dt")) dt_source = dt->source();
    s.dt_s = r.real("dt", std::nullopt, kPositive).value_or(1e-4);
    s.end_time_s = r.real("end", std::nullopt, kPositive).value_or(1.0);
    if (s.dt_s > s.end_time_s && r.has("dt") && r.has("end"))
      problems.add(t->get("dt")->source(), "time.dt",
                   fmt::format("{:g} s is longer than time.end = {:g} s", s.dt_s, s.end_time_s));
    r.finish();
  } else {
    top.missing("time");
  }

  if (const toml::table* t = top.subtable("output")) {
    TableReader r(*t, "output", problems);
    s.output.interval_s = *r.real("interval", 0.0, kNonNegative);
    s.output.particles_interval_s = *r.real("particles_interval", 0.0, kNonNegative);
    s.output.gas_interval_s = *r.real("gas_interval", 0.0, kNonNegative);
    s.output.checkpoint_interval_s = *r.real("checkpoint_interval", 0.0, kNonNegative);
    s.output.paraview_interval_s = *r.real("paraview_interval", 0.0, kNonNegative);
    if (auto probes = r.numbers<2>("pressure_probes")) {
      if ((*probes)[0] >= (*probes)[1] || (*probes)[0] < 0.0)
        problems.add(t->get("pressure_probes")->source(), "output.pressure_probes",
                     "expected [y_low, y_high] with 0 <= y_low < y_high");
      else
        s.output.pressure_probes = *probes;
    }
    if (auto dir = r.string("dir", std::string{}); dir && !dir->empty()) {
      s.output.dir = *dir;
      if (s.output.dir.is_relative()) s.output.dir = base_dir / s.output.dir;
    }
    for (const char* k : {"interval", "particles_interval", "gas_interval", "checkpoint_interval", "paraview_interval"}) {
      const std::string_view key(k);
      const double v = key == "interval"              ? s.output.interval_s
                       : key == "particles_interval"  ? s.output.particles_interval_s
                       : key == "gas_interval"        ? s.output.gas_interval_s
                       : key == "checkpoint_interval" ? s.output.checkpoint_interval_s
                                                      : s.output.paraview_interval_s;
      if (v > 0.0 && v < s.dt_s * (1.0 - 1e-9))
        problems.add(t->get(k)->source(), r.full(k),
                     fmt::format("{:g} s is shorter than time.dt = {:g} s", v, s.dt_s));
    }
    r.finish();
  }

  if (const toml::table* t = top.subtable("engine")) {
    TableReader r(*t, "engine", problems);
    s.engine.cell_size_m = *r.real("cell_size", 0.0, kNonNegative);
    s.engine.max_events_per_step =
        static_cast<std::uint64_t>(*r.integer("max_events_per_step", 0, 0));
    s.engine.threads = static_cast<int>(*r.integer("threads", 0, 0, 256));
    if (s.engine.cell_size_m > 0.0 && s.engine.cell_size_m < s.particles.diameter_m)
      problems.add(t->get("cell_size")->source(), "engine.cell_size",
                   fmt::format("{:g} m is smaller than particles.diameter = {:g} m",
                               s.engine.cell_size_m, s.particles.diameter_m));
    r.finish();
  }
  if (const toml::table* t = top.subtable("gas")) {
    TableReader r(*t, "gas", problems);
    GasSpec& g = s.gas;
    g.enabled = r.flag("enabled", true);
    g.properties.pressure_pa = *r.real("pressure", g.properties.pressure_pa, kPositive);
    g.properties.temperature_k = *r.real("temperature", g.properties.temperature_k, kPositive);
    g.properties.molar_mass_kg_mol = *r.real("molar_mass", g.properties.molar_mass_kg_mol, kPositive);
    g.properties.viscosity_pa_s = *r.real("viscosity", g.properties.viscosity_pa_s, kPositive);
    g.inflow_velocity_m_s = *r.real("inflow_velocity", 0.0, Range{});
    g.cells_x = static_cast<int>(*r.integer("cells_x", g.cells_x, 1));
    g.cells_y = static_cast<int>(*r.integer("cells_y", g.cells_y, 1));
    g.solver.tolerance = *r.real("tolerance", g.solver.tolerance, Range{0.0, 1e-2, true, false});
    g.walls = r.choice("walls", GasBoundaryKind::no_slip,
                       {{"no_slip", GasBoundaryKind::no_slip}, {"free_slip", GasBoundaryKind::free_slip}});
    g.solver.convection = r.choice("convection", ConvectionScheme::van_leer,
                                   {{"van_leer", ConvectionScheme::van_leer},
                                    {"upwind", ConvectionScheme::upwind}});
    r.finish();
  }
  if (const toml::table* t = top.subtable("forces")) {
    TableReader r(*t, "forces", problems);
    s.forces.drag = r.flag("drag", true);
    s.forces.two_way = r.flag("two_way", true);
    s.forces.shear_lift = r.flag("shear_lift", false);
    s.forces.magnus_lift = r.flag("magnus_lift", false);
    s.forces.fluid_torque = r.flag("fluid_torque", false);
    s.forces.porosity = r.choice("porosity_model", PorosityModel::hoomans3d,
                                 {{"hoomans3d", PorosityModel::hoomans3d}, {"two_d", PorosityModel::two_d}});
    s.forces.wall_interpolation =
        r.choice("wall_interpolation", WallInterpolation::ghost_nodes,
                 {{"ghost_nodes", WallInterpolation::ghost_nodes}, {"nearest_node", WallInterpolation::nearest_node}});
    r.finish();
  }
  if (const toml::table* t = top.subtable("feed")) {
    TableReader r(*t, "feed", problems);
    s.feed.mass_flux_kg_m2_s = *r.real("mass_flux", 0.0, kNonNegative);
    if (r.has("velocity")) s.feed.velocity_m_s = r.real("velocity", 0.0, Range{});
    s.feed.band_height_m = *r.real("band_height", 0.0, kNonNegative);
    r.finish();
  }
  if (const toml::table* t = top.subtable("statistics")) {
    TableReader r(*t, "statistics", problems);
    StatisticsSpec& st = s.statistics;
    st.enabled = true;
    if (const toml::node* n = r.node("profile_heights")) {
      const toml::array* a = n->as_array();
      st.profile_heights_m.clear();
      bool ok = a && !a->empty();
      for (std::size_t k = 0; ok && k < a->size(); ++k) {
        ok = (*a)[k].is_number() && *(*a)[k].value<double>() >= 0.0;
        if (ok) st.profile_heights_m.push_back(*(*a)[k].value<double>());
      }
      if (!ok) problems.add(n->source(), "statistics.profile_heights", "expected a list of heights >= 0 in m");
    }
    if (r.has("average_from")) st.average_from_s = r.real("average_from", 0.0, kNonNegative);
    st.interval_s = *r.real("interval", st.interval_s, kPositive);
    st.batches = static_cast<int>(*r.integer("batches", st.batches, 2));
    st.cluster_threshold = *r.real("cluster_threshold", st.cluster_threshold, Range{0.0, 1.0, true, true});
    st.bin_width_m = *r.real("bin_width", st.bin_width_m, kPositive);
    st.band_height_m = *r.real("band_height", st.band_height_m, kPositive);
    r.finish();
  }
  top.finish();

  // Cross-table checks, once the parts are known to be sound.
  if (problems.empty()) {
    const double d = s.particles.diameter_m;
    const double cell = std::max(d, s.engine.cell_size_m);
    if (s.domain.periodic_x() && s.domain.width < 3.0 * cell)
      problems.add_plain(fmt::format(
          "domain.width: a periodic axis needs at least 3 neighbour cells: width {:g} m < 3 x {:g} m",
          s.domain.width, cell));
    if (s.domain.periodic_y() && s.domain.height < 3.0 * cell)
      problems.add_plain(fmt::format(
          "domain.height: a periodic axis needs at least 3 neighbour cells: height {:g} m < 3 x {:g} m",
          s.domain.height, cell));
    if (!s.particles.random && s.particles.list.empty() && !root["particles"]["csv"] &&
        s.feed.mass_flux_kg_m2_s <= 0.0)
      problems.add_plain("particles: give [particles.random], [[particles.list]] or particles.csv "
                         "(or a [feed] to start empty)");
    if (s.particles.random && s.particles.random->region) {
      const auto& g = *s.particles.random->region;
      if (g[0] < 0 || g[1] < 0 || g[2] > s.domain.width || g[3] > s.domain.height ||
          g[2] - g[0] < d || g[3] - g[1] < d)
        problems.add_plain(fmt::format(
            "particles.random.region: [{:g}, {:g}, {:g}, {:g}] must lie inside the domain and be "
            "at least one diameter wide and high",
            g[0], g[1], g[2], g[3]));
    }
    check_explicit_particles(s, origins, problems);
    if (s.feed.mass_flux_kg_m2_s > 0.0 && !s.feed.velocity_m_s && !s.gas.enabled)
      problems.add_plain("feed.velocity: give the initial velocity of fed particles; without a gas "
                         "there is no u_gas - u_t to default to");
    if (s.feed.mass_flux_kg_m2_s > 0.0 && !s.domain.reflects(Side::bottom))
      problems.add_plain("feed.mass_flux: particles are fed at the bottom, which must be a wall or an inflow");
    if (s.statistics.enabled && !s.gas.enabled)
      problems.add_plain("statistics: the profiles are of the gas cells' solids fraction: add a [gas] table");
    for (double h : s.statistics.profile_heights_m)
      if (s.statistics.enabled && h > s.domain.height)
        problems.add_plain(fmt::format("statistics.profile_heights: {:g} m is above the domain (height {:g} m)", h,
                                       s.domain.height));
    // A dt no state of the run could be stable with (engine/stability.hpp).
    for (const std::string& why : dt_limit_violations(s)) {
      if (dt_source) problems.add(*dt_source, "time.dt", why);
      else problems.add_plain("time.dt: " + why);
    }
    if (s.output.pressure_probes && (*s.output.pressure_probes)[1] > s.domain.height)
      problems.add_plain(fmt::format("output.pressure_probes: {:g} m is above the domain (height {:g} m)",
                                     (*s.output.pressure_probes)[1], s.domain.height));
  }
  if (!problems.empty()) throw SceneError(problems.take());
  return s;
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& source_name,
                  const std::filesystem::path& base_dir, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    throw SceneError({fmt::format("{}: syntax error: {}", where(e.source(), source_name),
                                  e.description())});
  }
  return build_scene(root, source_name, base_dir, overrides);
}

std::string scene_text_with_overrides(std::string_view text, const std::string& source_name,
                                      const std::filesystem::path& base_dir,
                                      const std::vector<std::string>& overrides) {
  // Validate first: the result must load.
  (void)parse_scene(text, source_name, base_dir, overrides);
  toml::table root = toml::parse(text, std::string_view(source_name));
  Problems problems(source_name);
  for (const auto& o : overrides) apply_override(root, o, problems);
  std::stringstream out;
  out << toml::toml_formatter(root) << "\n";
  return out.str();
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError({fmt::format("{}: cannot open the scene file", file.string())});
  std::stringstream buf;
  buf << in.rdbuf();
  Scene s = parse_scene(buf.str(), file.string(), file.parent_path(), overrides);
  return s;
}

}  // namespace riser
