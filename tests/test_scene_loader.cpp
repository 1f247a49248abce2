// Scene files: every kind of bad input is refused before the run with a message that names
// the file, the key and its line; good files and --set overrides load as written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/scene_loader.hpp"

namespace riser {
namespace {

// Line numbers below refer to this text (line 1 is `title`).
const char* kGood = R"(title = "Test scene"
description = "For the loader tests"
seed = 3
gravity = [0.0, -9.81]
[domain]
width = 0.01
height = 0.02
left = "wall"
right = "wall"
[particles]
diameter = 5.0e-4
density = 2620.0
[particles.random]
area_fraction = 0.1
temperature = 0.1
[collision]
e = 0.9
mu = 0.3
[collision.wall]
e = 0.8
[time]
dt = 1.0e-4
end = 0.1
[output]
interval = 0.01
)";

std::string replace_line(std::string text, int line, const std::string& with) {
  std::size_t pos = 0;
  for (int k = 1; k < line; ++k) pos = text.find('\n', pos) + 1;
  const std::size_t end = text.find('\n', pos);
  return text.replace(pos, end - pos, with);
}

std::string problems_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "scene.toml", ".", overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneLoader, GoodSceneLoadsWithItsValues) {
  const Scene s = parse_scene(kGood, "scene.toml", ".");
  EXPECT_EQ(s.title, "Test scene");
  EXPECT_EQ(s.seed, 3u);
  EXPECT_DOUBLE_EQ(s.gravity_m_s2.y, -9.81);
  EXPECT_DOUBLE_EQ(s.domain.width, 0.01);
  EXPECT_DOUBLE_EQ(s.particle_collision.e, 0.9);
  EXPECT_DOUBLE_EQ(s.wall_collision.e, 0.8);
  EXPECT_DOUBLE_EQ(s.wall_collision.mu, 0.3);  // unset wall keys inherit particle values
  EXPECT_DOUBLE_EQ(s.dt_s, 1e-4);
  ASSERT_TRUE(s.particles.random.has_value());
  EXPECT_DOUBLE_EQ(s.particles.random->area_fraction, 0.1);
}

struct BadCase {
  const char* name;
  int line;
  const char* replacement;
  std::vector<std::string> expect;  // substrings of the message
};

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, IsRefusedNamingKeyAndLine) {
  const BadCase& c = GetParam();
  const std::string msg = problems_of(replace_line(kGood, c.line, c.replacement));
  ASSERT_FALSE(msg.empty()) << "accepted: " << c.replacement;
  for (const auto& want : c.expect) EXPECT_NE(msg.find(want), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScene,
    ::testing::Values(
        BadCase{"restitution_above_one", 17, "e = 1.5", {"scene.toml:17:", "collision.e", "[0, 1]"}},
        BadCase{"restitution_negative", 20, "e = -0.1", {"scene.toml:20:", "collision.wall.e"}},
        BadCase{"negative_friction", 18, "mu = -1", {"scene.toml:18:", "collision.mu", ">= 0"}},
        BadCase{"zero_diameter", 11, "diameter = 0.0", {"scene.toml:11:", "particles.diameter", "> 0"}},
        BadCase{"negative_dt", 22, "dt = -1e-4", {"scene.toml:22:", "time.dt", "> 0"}},
        BadCase{"zero_dt", 22, "dt = 0", {"scene.toml:22:", "time.dt"}},
        BadCase{"string_for_number", 6, "width = \"wide\"", {"scene.toml:6:", "domain.width", "expected a number"}},
        BadCase{"unknown_key", 18, "muu = 0.3", {"scene.toml:18:", "collision.muu", "unknown key", "did you mean 'collision.mu'"}},
        BadCase{"unknown_table", 24, "[outputs]", {"scene.toml:24:", "outputs", "unknown key"}},
        BadCase{"bad_boundary", 8, "left = \"sticky\"", {"scene.toml:8:", "domain.left", "wall, periodic, inflow, outflow"}},
        BadCase{"half_periodic", 8, "left = \"periodic\"", {"domain.right", "must be \"periodic\""}},
        BadCase{"area_fraction_too_high", 14, "area_fraction = 0.95", {"scene.toml:14:", "particles.random.area_fraction"}},
        BadCase{"syntax_error", 17, "e = = 0.9", {"scene.toml:17:", "syntax error"}},
        BadCase{"missing_title", 1, "", {"title", "required key is missing"}},
        BadCase{"output_shorter_than_dt", 25, "interval = 1e-6", {"scene.toml:25:", "output.interval", "shorter than time.dt"}}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(SceneLoader, ReportsAllProblemsAtOnce) {
  std::string text = replace_line(kGood, 17, "e = 2.0");
  text = replace_line(text, 22, "dt = -1.0");
  const std::string msg = problems_of(text);
  EXPECT_NE(msg.find("collision.e"), std::string::npos) << msg;
  EXPECT_NE(msg.find("time.dt"), std::string::npos) << msg;
}

const char* kListHead = R"(title = "List"
[domain]
width = 0.01
height = 0.01
[time]
dt = 1.0e-4
end = 0.1
[particles]
diameter = 5.0e-4
density = 2620.0
)";

TEST(SceneLoader, OverlappingExplicitParticlesAreRefused) {
  // Lines 11-16: two entries 0.2 mm apart, closer than one diameter.
  const std::string text = std::string(kListHead) +
                           "[[particles.list]]\nx = 0.005\ny = 0.005\n"
                           "[[particles.list]]\nx = 0.0052\ny = 0.005\n";
  const std::string msg = problems_of(text);
  EXPECT_NE(msg.find("overlaps particle 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("scene.toml:14:"), std::string::npos) << msg;  // the second entry
}

TEST(SceneLoader, ParticleOverlappingAWallIsRefused) {
  const std::string text = std::string(kListHead) + "[[particles.list]]\nx = 0.0001\ny = 0.005\n";
  const std::string msg = problems_of(text);
  EXPECT_NE(msg.find("overlaps the left wall"), std::string::npos) << msg;
  EXPECT_NE(msg.find("scene.toml:11:"), std::string::npos) << msg;
}

TEST(SceneLoader, ListEntriesAreCheckedKeyByKey) {
  const std::string text =
      std::string(kListHead) + "[[particles.list]]\nx = 0.005\ny = 0.005\nvz = 1.0\n";
  const std::string msg = problems_of(text);
  EXPECT_NE(msg.find("scene.toml:14:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particles.list[0].vz: unknown key"), std::string::npos) << msg;
}

TEST(SceneLoader, CsvParticlesLoadAndBadRowsAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "riser_csv_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "good.csv") << "x,y,vx,vy,omega\n0.002,0.002,1,0,5\n0.005,0.004,0,-1,0\n";
    std::ofstream(dir / "bad.csv") << "x,y\n0.002,0.002\n0.005,oops\n";
  }
  const std::string text = std::string(kListHead) + "csv = \"good.csv\"\n";
  const Scene s = parse_scene(text, "scene.toml", dir);
  ASSERT_EQ(s.particles.list.size(), 2u);
  EXPECT_DOUBLE_EQ(s.particles.list[0].omega, 5.0);
  EXPECT_DOUBLE_EQ(s.particles.list[1].vy, -1.0);
  const std::string msg = [&] {
    try {
      parse_scene(std::string(kListHead) + "csv = \"bad.csv\"\n", "scene.toml", dir);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(msg.find("bad.csv:3"), std::string::npos) << msg;
}

TEST(SceneLoader, OverridesApplyAndAreValidatedLikeTheFile) {
  const Scene s = parse_scene(kGood, "scene.toml", ".", {"collision.e=0.5", "domain.left=periodic",
                                                         "domain.right=periodic", "time.end=2"});
  EXPECT_DOUBLE_EQ(s.particle_collision.e, 0.5);
  EXPECT_EQ(s.domain.side(Side::left), BoundaryKind::periodic);
  EXPECT_DOUBLE_EQ(s.end_time_s, 2.0);

  std::string msg = problems_of(kGood, {"collision.e=1.5"});
  EXPECT_NE(msg.find("--set collision.e=1.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 1]"), std::string::npos) << msg;
  msg = problems_of(kGood, {"collision.ee=0.5"});
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  msg = problems_of(kGood, {"collision.e=abc"});
  EXPECT_NE(msg.find("expected a number, got a string"), std::string::npos) << msg;
  msg = problems_of(kGood, {"noequals"});
  EXPECT_NE(msg.find("expected key=value"), std::string::npos) << msg;
  msg = problems_of(kGood, {"collision.e.x=1"});
  EXPECT_NE(msg.find("'collision.e' is not a table"), std::string::npos) << msg;
}

TEST(SceneLoader, GasAndForcesTables) {
  const std::string gas = std::string(kGood) +
                          "[gas]\ninflow_velocity = 5.0\ncells_x = 8\ncells_y = 20\nwalls = \"free_slip\"\n"
                          "[forces]\ntwo_way = false\nporosity_model = \"two_d\"\n";
  const Scene s = parse_scene(gas, "scene.toml", ".");
  EXPECT_TRUE(s.gas.enabled);
  EXPECT_DOUBLE_EQ(s.gas.inflow_velocity_m_s, 5.0);
  EXPECT_EQ(s.gas.cells_x, 8);
  EXPECT_EQ(s.gas.walls, GasBoundaryKind::free_slip);
  EXPECT_FALSE(s.forces.two_way);
  EXPECT_EQ(s.forces.porosity, PorosityModel::two_d);
  EXPECT_NEAR(s.gas.properties.density(), 1.426, 0.002);

  std::string msg = problems_of(std::string(kGood) + "[gas]\ncells_x = 0\n");
  EXPECT_NE(msg.find("scene.toml:27:"), std::string::npos) << msg;  // the cells_x line
  EXPECT_NE(msg.find("gas.cells_x"), std::string::npos) << msg;
  msg = problems_of(std::string(kGood) + "[forces]\ndrag = \"yes\"\n");
  EXPECT_NE(msg.find("forces.drag: expected true or false"), std::string::npos) << msg;
  msg = problems_of(std::string(kGood) + "[forces]\nshear_lift = 1\n");
  EXPECT_NE(msg.find("forces.shear_lift: expected true or false"), std::string::npos) << msg;
  const Scene lifted = parse_scene(std::string(kGood) + "[gas]\ncells_y = 40\n[forces]\nshear_lift = true\nmagnus_lift = true\n",
                                   "scene.toml", ".");
  EXPECT_TRUE(lifted.forces.shear_lift && lifted.forces.magnus_lift && !lifted.forces.fluid_torque);
  msg = problems_of(std::string(kGood) + "[gas]\ntolerance = 0.0\n");
  EXPECT_NE(msg.find("gas.tolerance"), std::string::npos) << msg;
}

TEST(SceneLoader, AllPresetsLoad) {
  for (const auto& entry : std::filesystem::directory_iterator(RISER_PRESETS_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW({
      const Scene s = load_scene(entry.path());
      EXPECT_FALSE(s.title.empty()) << entry.path();
      EXPECT_FALSE(s.description.empty()) << entry.path();
    }) << entry.path();
  }
}

}  // namespace
}  // namespace riser
