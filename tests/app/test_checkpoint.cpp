// checkpoint.h5: a round trip of particles (every checkpointed field, bit for bit, with its
// description), Solver::Clock, driver counters, totals and scene text; bad files are refused
// with an InputError. Then the real thing: a run stopped half-way and continued with
// --restart ends bit-identical to an uninterrupted run with the same thread count.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "app/checkpoint.hpp"
#include "app/hdf5_util.hpp"
#include "app/run_driver.hpp"
#include "app_test_support.hpp"
#include "material/errors.hpp"
#include "sph/fields.hpp"
#include "tests/support/sph_fixtures.hpp"

namespace {

using namespace sphimpact;
namespace st = sphimpact::testing;

// Bitwise equality of two particle sets, field by field.
void require_identical(const sph::Particles& a, const sph::Particles& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.owned() == b.owned());
  for (const auto& f : a.real_fields()) {
    if (!f.desc.checkpoint) continue;
    INFO("field " << f.desc.name);
    REQUIRE(b.has(f.desc.name));
    const auto& other = b.real(f.desc.name);
    REQUIRE(other.size() == f.data.size());
    CHECK(std::memcmp(other.data(), f.data.data(), f.data.size() * sizeof(double)) == 0);
  }
  for (const auto& f : a.int_fields()) {
    if (!f.desc.checkpoint) continue;
    INFO("field " << f.desc.name);
    REQUIRE(b.has(f.desc.name));
    CHECK(b.integer(f.desc.name) == f.data);
  }
}

std::string fmt_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

TEST_CASE("checkpoint round trip is bit-exact", "[app][checkpoint]") {
  const auto dir = st::scratch_dir("checkpoint_roundtrip");
  sph::Particles p = st::make_block(sph::Geometry::kAxisymmetric2D, {0, 0, 0}, {0.01, 0.02, 0},
                                    1e-3, 2230.0, 1.3, 1, 0);
  // Values that do not survive a decimal round trip, and a field not to checkpoint.
  auto& s = p.add_real(sph::fields::deviator(sph::Geometry::kAxisymmetric2D));
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = std::nextafter(1.0 / 3.0 * double(i), 1e9);
  sph::FieldDesc derived = sph::fields::sound_speed();
  derived.checkpoint = false;
  p.add_real(derived);
  p.set_owned(p.size() - 3);  // the last three play ghosts
  const sph::Solver::Clock clock{1.2345678901234567e-5, 4242, 3.3e-9, -0.125};
  const app::DriverCounters counters{7, 6, 12.5};
  sph::Totals t0;
  t0.mass = 0.1;
  t0.momentum = {0, -53.6, 0};
  t0.kinetic_energy = 1e3;
  const app::CheckpointScene scene{"setups/x.toml",
                                   "name = \"x\"\n# \xc3\xa9 unicode\n",
                                   {"numerics.dx=1e-3", "bodies.0.rho=2"},
                                   ""};
  const sph::Solver::Carried carried = {{"dormant", {1.0, 0.0}},
                                        {"dvdt", {std::nextafter(0.1, 1.0), -3e-300}}};
  app::write_checkpoint(dir / "checkpoint.h5", p, clock, counters, t0, scene, carried);
  CHECK_FALSE(std::filesystem::exists(dir / "checkpoint.h5.tmp"));

  const app::Checkpoint cp = app::read_checkpoint(dir / "checkpoint.h5");
  require_identical(p, cp.particles);
  CHECK_FALSE(cp.particles.has("cs"));
  for (const auto& f : p.real_fields()) {
    if (!f.desc.checkpoint) continue;
    INFO(f.desc.name);
    const auto& g =
        *std::find_if(cp.particles.real_fields().begin(), cp.particles.real_fields().end(),
                      [&](const auto& h) { return h.desc.name == f.desc.name; });
    CHECK(g.desc.components == f.desc.components);
    CHECK(g.desc.unit == f.desc.unit);
    CHECK(g.desc.output == f.desc.output);
  }
  CHECK(cp.carried == carried);  // read back in name order, as written here
  CHECK(cp.clock.time == clock.time);
  CHECK(cp.clock.steps == clock.steps);
  CHECK(cp.clock.last_dt == clock.last_dt);
  CHECK(cp.clock.boundary_work == clock.boundary_work);
  CHECK(cp.driver.next_output == 7);
  CHECK(cp.driver.steps_written == 6);
  CHECK(cp.driver.wall_seconds == 12.5);
  CHECK(cp.totals_start.momentum[1] == -53.6);
  CHECK(cp.scene.text == scene.text);
  CHECK(cp.scene.overrides == scene.overrides);
  CHECK(cp.scene.file == scene.file);
}

TEST_CASE("a missing or foreign checkpoint is bad input", "[app][checkpoint]") {
  const auto dir = st::scratch_dir("checkpoint_bad");
  CHECK_THROWS_AS(app::read_checkpoint(dir / "none.h5"), InputError);
  {
    std::ofstream junk(dir / "junk.h5");
    junk << "not hdf5";
  }
  CHECK_THROWS_AS(app::read_checkpoint(dir / "junk.h5"), InputError);
}

namespace {

// Runs `scene` to `end` in one go and in two halves (stopped at the first output `end / 2`,
// then --restart), and requires the final states to be bitwise identical.
void check_restart_identity(const std::string& name, const std::string& scene, double end,
                            const std::vector<std::string>& numerics = {}) {
  const auto dir = st::scratch_dir("restart_identity_" + name);
  constexpr int kThreads = 2;
  std::vector<std::string> schedule = {"run.output_interval=" + fmt_double(end / 2)};
  schedule.insert(schedule.end(), numerics.begin(), numerics.end());
  app::RunOptions full;
  full.scene_file = (st::source_dir() / scene).string();
  full.out_dir = dir / "full";
  full.threads = kThreads;
  full.quiet = true;
  full.overrides = schedule;
  full.overrides.push_back("run.end_time=" + fmt_double(end));
  REQUIRE(app::run_scene(full) == 0);
  app::RunOptions first = full;
  first.out_dir = dir / "split";
  first.overrides = schedule;
  first.overrides.push_back("run.end_time=" + fmt_double(end / 2));
  REQUIRE(app::run_scene(first) == 0);
  const app::Checkpoint half = app::read_checkpoint(dir / "split/checkpoint.h5");
  REQUIRE(half.clock.time == Approx(end / 2));
  app::RunOptions rest;
  rest.restart = (dir / "split/checkpoint.h5").string();
  rest.overrides = {"run.end_time=" + fmt_double(end)};
  rest.threads = kThreads;
  rest.quiet = true;
  // No --out: a restart continues in the checkpoint's directory.
  REQUIRE(app::run_scene(rest) == 0);

  const app::Checkpoint a = app::read_checkpoint(dir / "full/checkpoint.h5");
  const app::Checkpoint b = app::read_checkpoint(dir / "split/checkpoint.h5");
  INFO(name << ": " << a.clock.steps << " steps, " << half.clock.steps << " before the restart");
  CHECK(a.clock.steps > half.clock.steps);
  CHECK(a.clock.steps == b.clock.steps);
  CHECK(a.clock.time == b.clock.time);
  CHECK(a.clock.last_dt == b.clock.last_dt);
  require_identical(a.particles, b.particles);
  CHECK(a.driver.steps_written == b.driver.steps_written);
  // The last particle output holds the same numbers, bit for bit (the files themselves differ
  // in HDF5's object time stamps).
  namespace h5 = app::h5;
  h5::Handle fa = h5::open_file_readonly((dir / "full/steps/step_000002.h5").string());
  h5::Handle fb = h5::open_file_readonly((dir / "split/steps/step_000002.h5").string());
  h5::Handle ga = h5::open_group(fa, "Step#2"), gb = h5::open_group(fb, "Step#2");
  const auto names = h5::list_links(ga);
  CHECK(names == h5::list_links(gb));
  CHECK(h5::read_attr_double(ga, "TimeValue") == h5::read_attr_double(gb, "TimeValue"));
  for (const auto& name : names) {
    INFO(name);
    if (h5::is_float_dataset(ga, name)) {
      const auto a = h5::read_doubles(ga, name), b = h5::read_doubles(gb, name);
      REQUIRE(a.size() == b.size());
      CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    } else {
      CHECK(h5::read_int64s(ga, name) == h5::read_int64s(gb, name));
    }
  }
}

}  // namespace

TEST_CASE("restart continues bit for bit like an uninterrupted run", "[app][checkpoint][slow]") {
  // A 1D gas (two states, a wall) and an axisymmetric elastic body (stress deviator, axis).
  check_restart_identity("gas_1d", "tests/app/good_scenes/tiny_gas.toml", 0.01);
  check_restart_identity("rubber_rz", "tests/app/good_scenes/tiny_rz.toml", 4e-6);
  // The lagged-midpoint integrator carries the last half step's rates through the checkpoint.
  const std::vector<std::string> lagged = {"numerics.integrator=\"lagged-midpoint\""};
  check_restart_identity("gas_1d_lagged", "tests/app/good_scenes/tiny_gas.toml", 0.01, lagged);
  check_restart_identity("rubber_rz_lagged", "tests/app/good_scenes/tiny_rz.toml", 4e-6, lagged);
  // The leapfrog carries the last evaluation's acceleration, energy rate and boundary power.
  const std::vector<std::string> leapfrog = {"numerics.integrator=\"leapfrog\"",
                                             "numerics.dormant_particles=false"};
  check_restart_identity("rubber_rz_leapfrog", "tests/app/good_scenes/tiny_rz.toml", 4e-6,
                         leapfrog);
}
