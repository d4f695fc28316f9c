// checkpoint.h5: everything `sphimpact run --restart` needs to continue a run bit for bit,
// with no other input: every particle field flagged checkpoint=true (exact doubles / int64 with
// their registry descriptions), the solver's Clock, the driver's output counters, the initial
// conserved totals, and the scene file text with its --set overrides.
//
// Layout: /fields/<name> (flat n*components data; attributes components "a,b,c", unit,
// output, integer), attributes n and n_owned on /fields; /clock, /driver and /totals_start
// attributes; /carried/<name> (flat doubles, only if the integrator carries any); /scene/file,
// /scene/text, /scene/overrides (newline-separated), /scene/materials_file string datasets. Written
// by write-temporary + fsync + rename.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sph/particles.hpp"
#include "sph/solver.hpp"

namespace sphimpact::app {

struct DriverCounters {
  long next_output = 0;     // index k of the next output time k * output_interval
  int steps_written = 0;    // particle output steps on disk
  double wall_seconds = 0;  // wall time spent before this checkpoint (all segments), s
};

struct CheckpointScene {
  std::string file;
  std::string text;
  std::vector<std::string> overrides;
  std::string materials_file;
};

struct Checkpoint {
  sph::Particles particles;
  sph::Solver::Clock clock;
  sph::Solver::Carried carried;  // /carried: the integrator's arrays (Solver::carried())
  DriverCounters driver;
  sph::Totals totals_start;
  CheckpointScene scene;
};

void write_checkpoint(const std::filesystem::path& path, const sph::Particles& particles,
                      const sph::Solver::Clock& clock, const DriverCounters& driver,
                      const sph::Totals& totals_start, const CheckpointScene& scene,
                      const sph::Solver::Carried& carried = {});

// Throws InputError (naming the file) if it is missing or not a sphimpact checkpoint.
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace sphimpact::app
