// The run loop; see run_driver.hpp.
#include "app/run_driver.hpp"

#include <omp.h>

#include <fmt/format.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>

#include "app/checkpoint.hpp"
#include "app/particle_output.hpp"
#include "app/progress.hpp"
#include "app/run_log.hpp"
#include "app/scene.hpp"
#include "app/summary.hpp"
#include "material/errors.hpp"
#include "sph/float_environment.hpp"
#include "sph/solver.hpp"

namespace sphimpact::app {
namespace {

// An output time counts as reached within this fraction of the output interval (the solver
// lands on it up to rounding).
constexpr double kOutputTimeTolerance = 1e-9;

std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

struct Prepared {
  Scene scene;
  sph::Solver solver;
  DriverCounters counters;
  sph::Totals totals_start;
  bool restarted;
};

Prepared prepare(const RunOptions& o) {
  if (o.restart.empty()) {
    if (o.scene_file.empty()) throw InputError("", 0, "SCENE", "no scene file given");
    Scene scene = parse_scene(read_scene_source(o.scene_file, o.overrides, o.materials_file));
    sph::Solver solver(scene.setup, build_particles(scene));
    const sph::Totals t0 = solver.totals();
    return Prepared{std::move(scene), std::move(solver), DriverCounters{}, t0, false};
  }
  Checkpoint cp = read_checkpoint(o.restart);
  SceneSource src{cp.scene.file, cp.scene.text, cp.scene.overrides,
                  o.materials_file.empty() ? cp.scene.materials_file : o.materials_file};
  if (!o.scene_file.empty()) {
    const SceneSource given = read_scene_source(o.scene_file);
    src.file = given.file;
    src.text = given.text;
  }
  src.overrides.insert(src.overrides.end(), o.overrides.begin(), o.overrides.end());
  Scene scene = parse_scene(src);
  sph::Solver solver = [&] {
    try {
      return sph::Solver::restore(scene.setup, std::move(cp.particles), cp.clock,
                                  std::move(cp.carried));
    } catch (const InputError& e) {  // a field missing or malformed in the checkpoint
      throw InputError(o.restart, 0, "--restart",
                       "the checkpoint holds no state the solver can continue: " + e.message());
    }
  }();
  return Prepared{std::move(scene), std::move(solver), cp.driver, cp.totals_start, true};
}

}  // namespace

int run_scene(const RunOptions& o) {
  using WallClock = std::chrono::steady_clock;
  const auto wall_start = WallClock::now();
  if (o.threads > 0) omp_set_num_threads(o.threads);
  sph::flush_subnormals_to_zero();  // the pool's threads as well (sph/float_environment.hpp)
  Prepared p = prepare(o);
  Scene& scene = p.scene;
  sph::Solver& solver = p.solver;
  // Read-only access to the particles: the non-const one tells the solver that the caller may
  // change them, which drops the rates a lagged-midpoint run carries to its next step.
  const sph::Solver& view = p.solver;
  DriverCounters& counters = p.counters;
  const double wall_before = counters.wall_seconds;
  const long steps_before = solver.steps();

  // A restart continues in the checkpoint's own directory unless told otherwise.
  std::filesystem::path out = o.out_dir;
  if (out.empty())
    out = p.restarted ? std::filesystem::path(o.restart).parent_path()
                      : std::filesystem::path("out") / scene.name;
  if (out.empty()) out = ".";
  std::filesystem::create_directories(out);
  ParticleOutput output(out, scene.setup.geometry, scene.setup.numerics.kernel);
  RunLog log(out / "run.log", p.restarted ? solver.steps() : -1);
  const CheckpointScene cp_scene{scene.file, scene.text, scene.overrides, scene.materials_file};
  Progress progress(solver.time(), scene.end_time, o.quiet);

  RunSummary summary;
  summary.scene = scene.name;
  summary.scene_file = scene.file;
  summary.geometry = geometry_name(scene.setup.geometry);
  summary.particles = view.particles().owned();
  summary.end_time = scene.end_time;
  summary.threads = omp_get_max_threads();
  summary.start = p.totals_start;

  auto wall_now = [&] {
    return std::chrono::duration<double>(WallClock::now() - wall_start).count();
  };
  auto write_summary_now = [&](const std::string& status) {
    summary.status = status;
    summary.steps = solver.steps();
    summary.steps_this_run = solver.steps() - steps_before;
    summary.simulated_time = solver.time();
    summary.wall_time_this_run = wall_now();
    summary.wall_time = wall_before + summary.wall_time_this_run;
    summary.end = solver.totals();
    summary.stage_seconds = solver.stage_seconds();
    write_summary(out / "summary.json", summary);
  };
  // The solver's between-step scratch is freed first: the peak memory is then the step's.
  auto write_particles_now = [&] {
    solver.release_scratch();
    output.write(view.particles(), solver.time());
  };
  auto write_checkpoint_now = [&] {
    solver.release_scratch();
    counters.steps_written = output.steps_written();
    counters.wall_seconds = wall_before + wall_now();
    write_checkpoint(out / "checkpoint.h5", view.particles(), solver.clock(), counters,
                     p.totals_start, cp_scene, solver.carried());
  };

  if (p.restarted) {
    output.resume(counters.steps_written);
    log.event(fmt::format("restart from {} at t = {:.9e} s, step {}", o.restart, solver.time(),
                          solver.steps()));
  } else {
    log.event(
        fmt::format("start {} ({}), {} particles", scene.name, scene.file, summary.particles));
    write_particles_now();
    counters.next_output = 1;
    write_checkpoint_now();
  }
  progress.message(fmt::format("{}: {} particles, {} geometry, to t = {:g} s, output in {}",
                               scene.name, summary.particles, summary.geometry, scene.end_time,
                               out.string()));

  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const double tol = kOutputTimeTolerance * scene.output_interval;
  try {
    while (solver.time() < scene.end_time - tol) {
      if (scene.max_steps > 0 && solver.steps() >= scene.max_steps) {
        log.event(fmt::format("stopped at run.max_steps = {}", scene.max_steps));
        break;
      }
      if (g_stop_signal) {
        log.event(fmt::format("interrupted by signal {}", int(g_stop_signal)));
        write_checkpoint_now();
        log.flush();
        write_summary_now("interrupted");
        progress.finish();
        return 130;
      }
      const double t_out =
          std::min(double(counters.next_output) * scene.output_interval, scene.end_time);
      const sph::StepReport r = solver.step(std::max(t_out - solver.time(), tol));
      log.step(solver.steps(), solver.time(), r);
      progress.update(solver.time(), solver.steps(), r.dt, r.limiting.reason);
      if (solver.time() >= t_out - tol) {
        write_particles_now();
        ++counters.next_output;
        write_checkpoint_now();
        log.flush();
        write_summary_now("running");
      }
    }
  } catch (const RunError& e) {
    // The solver left the last good state in place: keep it, then report.
    progress.finish();
    log.event(std::string("run failed: ") + e.what());
    write_particles_now();
    write_checkpoint_now();
    log.flush();
    write_summary_now(std::string("failed: ") + e.what());
    fmt::print(stderr, "sphimpact: run failed: {}\n  last good state written to {}\n", e.what(),
               out.string());
    return 1;
  }
  progress.finish();
  log.event(fmt::format("finished at t = {:.9e} s after {} steps", solver.time(), solver.steps()));
  // The last output coincides with end_time unless max_steps stopped the run early.
  if (output.steps_written() == 0 || solver.time() < scene.end_time - tol) {
    write_particles_now();
    write_checkpoint_now();
  }
  log.flush();
  write_summary_now("finished");
  progress.message(fmt::format("{}: done, {} steps to t = {:.6g} s in {:.1f} s wall; see {}",
                               scene.name, solver.steps(), solver.time(), wall_now(),
                               (out / "summary.json").string()));
  return 0;
}

}  // namespace sphimpact::app
