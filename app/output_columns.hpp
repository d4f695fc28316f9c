// The columns of particles.h5part: one 1-D dataset per scalar (or component), named and united
// as the issue fixes them, taken from the particle field registry.
//
// Registry -> output names: position -> x y z, velocity -> vx vy vz (in 2d-axisymmetric x = r,
// y = z and vx = v_r, vy = v_z), stress deviator s -> sxx syy szz sxy sxz syz (RZ: rr zz tt rz
// rt zt, i.e. szz is the hoop component), c -> damage; every other output field keeps its
// component names. Columns of the standard list missing from the registry (z in 2D, damage of
// a gas, ...) are written as zeros so that every run has the same layout.
// Only owned particles [0, owned()) are written; ghosts are not output.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sph/particles.hpp"
#include "sph/setup.hpp"

namespace sphimpact::app {

struct Column {
  std::string name;
  std::string unit;
  bool integer = false;
  std::vector<double> reals;       // when !integer
  std::vector<std::int64_t> ints;  // when integer
};

// The standard columns, in order, with their units.
struct StandardColumn {
  const char* name;
  const char* unit;
  bool integer;
};
const std::vector<StandardColumn>& standard_columns();

// Builds the columns one at a time into one buffer and hands each to `sink` (then reuses the
// buffer): a writer holds one column at a time, not all ~23 (8 B per particle each, which at the
// output's moment of peak memory was ~200 B per particle of a 2D run, measured with heaptrack).
void for_each_output_column(const sph::Particles& particles, sph::Geometry g,
                            const std::function<void(const Column&)>& sink);

// All columns at once (tests and small runs): copies of what for_each_output_column hands out.
std::vector<Column> output_columns(const sph::Particles& particles, sph::Geometry g);

}  // namespace sphimpact::app
