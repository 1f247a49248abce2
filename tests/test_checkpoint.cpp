// Checkpoints: a run saved and restored continues bit for bit; damaged files are refused.
#include <gtest/gtest.h>

#include <cstring>

#include <filesystem>
#include <fstream>

#include "engine/batch_means.hpp"
#include "engine/checkpoint.hpp"
#include "engine/random.hpp"
#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;

// Runs `scene` for `steps` in one go, and for half of them, through a checkpoint into a
// fresh Simulation, then the rest; the two final states must be identical.
void expect_exact_restart(const Scene& scene, std::uint64_t steps) {
  Simulation straight(scene);
  for (std::uint64_t k = 0; k < steps; ++k) straight.step();

  Simulation first(scene);
  for (std::uint64_t k = 0; k < steps / 2; ++k) first.step();
  ByteWriter w;
  first.save(w);
  ByteReader r(w.bytes());
  Simulation resumed(scene, r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(resumed.steps(), steps / 2);
  for (std::uint64_t k = steps / 2; k < steps; ++k) resumed.step();

  EXPECT_EQ(particles_csv(straight.particles()), particles_csv(resumed.particles()));
  EXPECT_EQ(straight.event_counters().collisions_pp, resumed.event_counters().collisions_pp);
  EXPECT_EQ(straight.particles_fed(), resumed.particles_fed());
  if (straight.gas()) {
    EXPECT_EQ(gas_fields_csv(*straight.gas()), gas_fields_csv(*resumed.gas()));
  }
}

TEST(Checkpoint, GranularGasWithoutForcesRestartsExactly) {
  // No force between steps: the event predictions live across steps, so the flight state
  // itself is part of the checkpoint.
  Scene s = test::periodic_box(0.02, 0.02);
  test::random_gas(s, 0.3, 0.01);
  s.particle_collision = {0.9, 0.1, 0.0};
  expect_exact_restart(s, 40);
}

TEST(Checkpoint, GasRiserWithFeedRestartsExactly) {
  const Scene s = load_scene(fs::path(RISER_TEST_DATA_DIR) / "mini-riser.toml", {"feed.mass_flux=25"});
  expect_exact_restart(s, 100);
}

// The automatic event cap follows from the count at the start (10^6 + 2000 N), which the
// feed changes: a resumed run keeps the saved one. A scene that names a cap (a caller
// lowering it, as the checkpoint fuzzer does) is taken at its word.
TEST(Checkpoint, TheEventCapContinuesUnlessTheSceneNamesOne) {
  const Scene riser = load_scene(fs::path(RISER_TEST_DATA_DIR) / "mini-riser.toml", {"feed.mass_flux=25"});
  Simulation first(riser);
  const std::uint64_t cap = first.driver().settings().max_events_per_step;
  for (int k = 0; k < 40; ++k) first.step();
  ASSERT_NE(first.particles().size(), 300u);  // the feed changed the count
  ByteWriter w;
  first.save(w);
  ByteReader r(w.bytes());
  const Simulation resumed(riser, r);
  EXPECT_EQ(resumed.driver().settings().max_events_per_step, cap);
  Scene lowered = riser;
  lowered.engine.max_events_per_step = 1234;
  ByteReader again(w.bytes());
  const Simulation capped(lowered, again);
  EXPECT_EQ(capped.driver().settings().max_events_per_step, 1234u);
}

TEST(Checkpoint, ParticleArraysMustAgreeInLength) {
  // The x array saved one element short, everything after it intact: the reader names the
  // arrays instead of pairing one bead's x with another's velocity.
  Scene s = test::periodic_box(0.01, 0.01);
  test::random_gas(s, 0.1, 0.01);
  Simulation sim(s);
  ByteWriter w;
  sim.save(w);
  std::string bytes = w.bytes();
  const std::string tag = std::string("\x0a\0\0\0\0\0\0\0", 8) + "simulation";  // put_string: length, then text
  const std::size_t at = bytes.find(tag);
  ASSERT_NE(at, std::string::npos);
  const std::size_t count_at = at + tag.size() + 8 + 8;  // after the cell size and the event cap
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data() + count_at, 8);
  ASSERT_EQ(n, sim.particles().size());
  const std::uint64_t shorter = n - 1;
  std::memcpy(bytes.data() + count_at, &shorter, 8);
  bytes.erase(count_at + 8 + 8 * shorter, 8);
  ByteReader r(bytes);
  try {
    Simulation resumed(s, r);
    FAIL() << "a checkpoint with arrays of different lengths was accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("differ in length"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, ATruncatedCheckpointIsRefusedWhereverItIsCut) {
  Scene s = test::periodic_box(0.01, 0.01);
  test::random_gas(s, 0.1, 0.01);
  Simulation sim(s);
  ByteWriter w;
  sim.save(w);
  // Cut the payload anywhere: the reader stops with a CheckpointError, never reads past it.
  for (std::size_t cut : {std::size_t{3}, std::size_t{40}, w.bytes().size() / 2, w.bytes().size() - 1}) {
    ByteReader r(std::string_view(w.bytes()).substr(0, cut));
    EXPECT_THROW(Simulation(s, r), CheckpointError) << cut;
  }
}

TEST(Checkpoint, ACheckpointOfOneSceneDoesNotLoadIntoAnother) {
  const Scene riser = load_scene(fs::path(RISER_TEST_DATA_DIR) / "mini-riser.toml");
  Simulation sim(riser);
  ByteWriter w;
  sim.save(w);
  Scene other = riser;
  other.gas.cells_x = 8;  // another gas grid
  ByteReader r(w.bytes());
  EXPECT_THROW(Simulation(other, r), CheckpointError);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CheckpointFile, RoundTripAndEveryKindOfDamage) {
  const fs::path dir = fs::temp_directory_path() / "riser_checkpoint_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string payload = "some bytes\0 of a run"s;
  const fs::path good = dir / "good.rck";
  write_checkpoint_file(good, payload);
  EXPECT_EQ(read_checkpoint_file(good), payload);
  const std::string bytes = slurp(good);

  auto expect_refused = [&](const std::string& content, const std::string& words) {
    const fs::path bad = dir / "bad.rck";
    std::ofstream(bad, std::ios::binary) << content;
    try {
      read_checkpoint_file(bad);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const CheckpointError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(words), std::string::npos) << what;
      EXPECT_NE(what.find("bad.rck"), std::string::npos) << what;
    }
  };
  expect_refused(bytes.substr(0, bytes.size() - 3), "truncated");
  expect_refused(bytes.substr(0, 12), "truncated");
  std::string flipped = bytes;
  flipped[bytes.size() - 2] ^= 0x10;
  expect_refused(flipped, "checksum");
  std::string version = bytes;
  version[8] = 9;
  expect_refused(version, "version 9");
  expect_refused("title = \"a scene, not a checkpoint\"\n", "not a RiserLab checkpoint");
  expect_refused("", "not a RiserLab checkpoint");
  EXPECT_THROW(read_checkpoint_file(dir / "missing.rck"), CheckpointError);
}

TEST(CheckpointParts, RandomStateRoundTripsAndRejectsGarbage) {
  Random a(42);
  for (int k = 0; k < 7; ++k) a.normal();  // leaves a spare normal behind
  Random b(1);
  ASSERT_TRUE(b.set_state(a.state()));
  for (int k = 0; k < 100; ++k) EXPECT_EQ(a.normal(), b.normal());
  Random c(5);
  const double before = Random(5).uniform();
  EXPECT_FALSE(c.set_state("not a state"));
  EXPECT_EQ(c.uniform(), before);  // unchanged
}

TEST(CheckpointParts, BatchMeansContinueAsIfUninterrupted) {
  BatchMeans whole(2, 3), part(2, 3);
  for (int k = 0; k < 14; ++k) {
    whole.add({double(k), double(k * k)});
    if (k < 8) part.add({double(k), double(k * k)});
  }
  ByteWriter w;
  part.save(w);
  ByteReader r(w.bytes());
  BatchMeans resumed = BatchMeans::restore(r);
  for (int k = 8; k < 14; ++k) resumed.add({double(k), double(k * k)});
  EXPECT_EQ(resumed.mean(2), whole.mean(2));
  EXPECT_EQ(resumed.standard_error(2), whole.standard_error(2));
}

}  // namespace
}  // namespace riser
