// Faults and foreign files (issue #7):
//  - restart files that are not whole checkpoints (truncated to half, a field deleted, the
//    H5Part output, a step file, a text file) are bad input: exit 2, a message naming the file
//    and --restart, never a signal;
//  - a run killed by SIGKILL at seeded random moments while it writes output leaves every
//    published file readable (each step the particles.h5part index lists opens through its
//    external link; checkpoint.h5 reads back), and --restart from the checkpoint ends bit for
//    bit like the uninterrupted run;
//  - a full disk (a 200 kB tmpfs where mounting is permitted, and `ulimit -f` always) gives a
//    clear error naming the file that could not be written, exit 1, no signal.
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "app/checkpoint.hpp"
#include "app/hdf5_util.hpp"
#include "app_test_support.hpp"

namespace {

using namespace sphimpact;
namespace st = sphimpact::testing;
namespace fs = std::filesystem;

// The scene of the fault tests: the glass block at dx 2 mm with an output every 0.1 us, i.e.
// 40 outputs and checkpoints over ~1-2 s of wall time (output-bound, which is the point).
const std::vector<std::string> kFaultScene = {"--set numerics.dx=2e-3", "--set run.end_time=4e-6",
                                              "--set run.output_interval=1e-7", "--threads 1",
                                              "--quiet"};

std::string cli(const std::string& args) {
  return st::quoted(st::sphimpact_exe()) + " " + args;
}

std::string fault_run_args(const fs::path& out) {
  std::string a = "run " + st::quoted(st::source_dir() / "setups/glass_block.toml") + " --out " +
                  st::quoted(out);
  for (const auto& s : kFaultScene)
    a += " " + s;
  return a;
}

// Every published file of a run directory is readable: the checkpoint reads back, and each
// step of particles.h5part opens through its link with a position dataset of the listed size.
// Temporaries (*.tmp) are what a kill leaves mid-write and are skipped. Returns the steps seen.
int check_run_directory_readable(const fs::path& out) {
  if (fs::exists(out / "checkpoint.h5")) CHECK_NOTHROW(app::read_checkpoint(out / "checkpoint.h5"));
  int steps = 0;
  if (fs::exists(out / "particles.h5part")) {
    namespace h5 = app::h5;
    h5::Handle f = h5::open_file_readonly((out / "particles.h5part").string());
    for (const auto& name : h5::list_links(f)) {
      if (name.rfind("Step#", 0) != 0) continue;
      INFO(out.string() << ": " << name);
      CHECK_NOTHROW([&] {
        h5::Handle g = h5::open_group(f, name);
        h5::read_attr_double(g, "TimeValue");
        const auto x = h5::read_doubles(g, "x");
        if (x.empty()) throw std::runtime_error("no particles");
      }());
      ++steps;
    }
  }
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (e.path().extension() != ".h5" || e.path().string().find(".tmp") != std::string::npos)
      continue;
    INFO(e.path());
    CHECK_NOTHROW(app::h5::open_file_readonly(e.path().string()));
  }
  return steps;
}

// Starts the CLI with `args` (split on spaces, no quoting needed here) as a child process.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

std::vector<std::string> fault_argv(const fs::path& out) {
  std::vector<std::string> a = {st::sphimpact_exe().string(), "run",
                                (st::source_dir() / "setups/glass_block.toml").string(), "--out",
                                out.string()};
  for (const auto& s : kFaultScene) {
    const auto sp = s.find(' ');
    a.push_back(s.substr(0, sp));
    if (sp != std::string::npos) a.push_back(s.substr(sp + 1));
  }
  return a;
}

}  // namespace

namespace {

// A good checkpoint of a two-output run in dir/good, and broken copies of it in dir.
struct BadRestarts {
  fs::path good, half, no_field, text, empty;
};

BadRestarts make_bad_restarts(const fs::path& dir) {
  BadRestarts b;
  b.good = dir / "good";
  const auto r = st::run_command(cli(fault_run_args(b.good) + " --set run.end_time=2e-7"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const fs::path cp = b.good / "checkpoint.h5";
  REQUIRE(fs::exists(cp));
  b.half = dir / "half.h5";  // truncated to half its size
  fs::copy_file(cp, b.half);
  fs::resize_file(b.half, fs::file_size(cp) / 2);
  b.no_field = dir / "no_velocity.h5";  // the velocity dataset deleted (HDF5 C API)
  fs::copy_file(cp, b.no_field);
  {
    const hid_t f = H5Fopen(b.no_field.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t g = H5Gopen2(f, "fields", H5P_DEFAULT);
    REQUIRE(g >= 0);
    CHECK(H5Ldelete(g, "velocity", H5P_DEFAULT) >= 0);
    H5Gclose(g);
    H5Fclose(f);
  }
  b.text = dir / "notes.h5";
  std::ofstream(b.text) << "a text file, not HDF5\n";
  b.empty = dir / "empty.h5";
  std::ofstream(b.empty).flush();
  return b;
}

void check_refused_restart(const fs::path& bad, const fs::path& dir) {
  const auto r = st::run_command(
      cli("run --quiet --restart " + st::quoted(bad) + " --out " + st::quoted(dir / "restarted")));
  INFO(bad << ":\n" << r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains(bad.string()));
  CHECK_THAT(r.output, Catch::Contains("--restart"));
}

}  // namespace

TEST_CASE("restart files that are not whole checkpoints are bad input", "[app][faults]") {
  const auto dir = st::scratch_dir("faults_bad_restart");
  const BadRestarts b = make_bad_restarts(dir);
  for (const fs::path& bad :
       {b.half, b.good / "particles.h5part", b.good / "steps/step_000000.h5", b.text, b.empty, dir})
    check_refused_restart(bad, dir);
}

// A checkpoint without the velocity field: Solver::restore's InputError is re-located at the
// checkpoint file and --restart by app/run_driver.cpp prepare().
TEST_CASE("a checkpoint with a field deleted is bad input naming the file", "[app][faults]") {
  const auto dir = st::scratch_dir("faults_bad_restart_field");
  check_refused_restart(make_bad_restarts(dir).no_field, dir);
}

TEST_CASE("a run killed by SIGKILL leaves readable files and restarts bit for bit",
          "[app][faults][slow]") {
  const auto dir = st::scratch_dir("faults_sigkill");
  // The uninterrupted run, timed: the kill moments are fractions of its wall time.
  const auto t0 = std::chrono::steady_clock::now();
  const auto full = st::run_command(cli(fault_run_args(dir / "full")));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(full.output);
  REQUIRE(full.exit_code == 0);
  const app::Checkpoint want = app::read_checkpoint(dir / "full/checkpoint.h5");

  constexpr unsigned kSeed = 20261215;
  constexpr int kKills = 4;
  // Kill once the first checkpoint is written (~15% into the run), then after up to 70% of the
  // timed run's wall time (before the end). Counted from the checkpoint, not from the start: a
  // run that starts slowly (another test on the other core) was killed before it had made its
  // output directory (0.07 s of a 0.32 s run, under ctest -j2).
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> moment(0.0, 0.7);
  int restarted = 0;
  for (int k = 0; k < kKills; ++k) {
    const fs::path out = dir / ("killed" + std::to_string(k));
    const double at = moment(rng) * wall;
    const pid_t pid = spawn(fault_argv(out));
    REQUIRE(pid > 0);
    int status = 0;
    bool exited = false;  // reaped while waiting for the checkpoint
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(out / "checkpoint.h5") && std::chrono::steady_clock::now() < give_up) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!exited) {
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    INFO("kill " << k << " " << at << " s after the first checkpoint, of a " << wall << " s run");
    if (!WIFSIGNALED(status)) {  // finished before the kill: nothing to test on this one
      WARN("run " << k << " finished before SIGKILL");
      continue;
    }
    const int steps = check_run_directory_readable(out);
    INFO(steps << " output steps readable");
    if (!fs::exists(out / "checkpoint.h5")) continue;
    const auto r = st::run_command(
        cli("run --quiet --threads 1 --restart " + st::quoted(out / "checkpoint.h5")));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    ++restarted;
    check_run_directory_readable(out);
    const app::Checkpoint got = app::read_checkpoint(out / "checkpoint.h5");
    CHECK(got.clock.steps == want.clock.steps);
    CHECK(got.clock.time == want.clock.time);
    for (const auto& f : want.particles.real_fields()) {
      INFO("field " << f.desc.name);
      REQUIRE(got.particles.has(f.desc.name));
      const auto& g = got.particles.real(f.desc.name);
      REQUIRE(g.size() == f.data.size());
      CHECK(std::memcmp(g.data(), f.data.data(), g.size() * sizeof(double)) == 0);
    }
  }
  CHECK(restarted >= kKills / 2);
  WARN("SIGKILL: " << restarted << " of " << kKills << " killed runs restarted bit for bit (run "
                   << wall << " s)");
}

namespace {

// Runs the fault scene with its output in `out` where writing fails after ~200 kB; checks the
// message and exit code.
void check_full_disk_run(const std::string& prefix, const fs::path& out) {
  const auto r = st::run_command(prefix + cli(fault_run_args(out)));
  INFO(r.output);
  CHECK(r.exit_code == 1);  // the run failed (its environment), not its input
  // The message names a file in the output directory.
  CHECK_THAT(r.output, Catch::Contains(out.string()));
  CHECK_THAT(r.output, Catch::Contains("cannot write") || Catch::Contains("No space") ||
                           Catch::Contains("too large"));
}

}  // namespace

// Both ways (tmpfs, ulimit -f) a write fails: the run prints "sphimpact: run failed: ..." naming
// the file and the system error, and exits 1 (the run failed; its input was fine) via _Exit, so
// that HDF5's exit handler never closes the file whose write failed (it crashed, exit 139).
TEST_CASE("a full disk gives a clear error naming the file", "[app][faults]") {
  const auto dir = st::scratch_dir("faults_full_disk");
  const fs::path mnt = dir / "tiny";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=200k") == 0) {
    check_full_disk_run("", mnt / "out");
    ::umount(mnt.c_str());
  } else {
    WARN("cannot mount a tmpfs here (" << std::strerror(errno) << "): the tmpfs case is skipped");
  }
  // Everywhere: a file size limit of 200 kB in the child, SIGXFSZ ignored so that writes fail
  // with EFBIG instead of killing the process.
  check_full_disk_run("trap '' XFSZ; ulimit -f 200; ", dir / "ulimit");
}
