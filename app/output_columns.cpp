// Registry fields -> named output columns; see output_columns.hpp.
#include "app/output_columns.hpp"

#include <algorithm>
#include <map>

namespace sphimpact::app {
namespace {

// Output names of registry fields whose component names differ from the list.
const std::map<std::string, std::vector<std::string>>& renamed_fields() {
  static const std::map<std::string, std::vector<std::string>> m = {
      {"position", {"x", "y", "z"}},
      {"velocity", {"vx", "vy", "vz"}},
      {"s", {"sxx", "syy", "szz", "sxy", "sxz", "syz"}},  // registry order 00 11 22 01 02 12
      {"c", {"damage"}},
  };
  return m;
}

}  // namespace

const std::vector<StandardColumn>& standard_columns() {
  static const std::vector<StandardColumn> cols = {
      {"x", "m", false},        {"y", "m", false},    {"z", "m", false},
      {"vx", "m/s", false},     {"vy", "m/s", false}, {"vz", "m/s", false},
      {"rho", "kg/m^3", false}, {"p", "Pa", false},   {"e", "J/kg", false},
      {"S", "J/(kg K)", false}, {"T", "K", false},    {"damage", "1", false},
      {"mass", "kg", false},    {"h", "m", false},    {"sxx", "Pa", false},
      {"syy", "Pa", false},     {"szz", "Pa", false}, {"sxy", "Pa", false},
      {"syz", "Pa", false},     {"sxz", "Pa", false}, {"material", "1", true},
      {"body", "1", true},      {"id", "1", true},
  };
  return cols;
}

void for_each_output_column(const sph::Particles& particles, sph::Geometry,
                            const std::function<void(const Column&)>& sink) {
  const std::size_t n = particles.owned();
  std::vector<std::string> written;
  Column c;  // the one buffer
  auto hand_out = [&](std::string name, const std::string& unit, bool integer) {
    c.name = std::move(name);
    c.unit = unit;
    c.integer = integer;
    sink(c);
    written.push_back(c.name);
  };
  auto names_of = [](const sph::FieldDesc& d) {
    const auto it = renamed_fields().find(d.name);
    return it != renamed_fields().end() ? it->second : d.components;
  };
  for (const auto& f : particles.real_fields()) {
    if (!f.desc.output) continue;
    const auto names = names_of(f.desc);
    const std::size_t nc = f.components();
    for (std::size_t k = 0; k < nc; ++k) {
      c.ints.clear();
      c.reals.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        c.reals[i] = f.data[i * nc + k];
      hand_out(k < names.size() ? names[k] : f.desc.components[k], f.desc.unit, false);
    }
  }
  for (const auto& f : particles.int_fields()) {
    if (!f.desc.output) continue;
    const auto names = names_of(f.desc);
    const std::size_t nc = f.components();
    for (std::size_t k = 0; k < nc; ++k) {
      c.reals.clear();
      c.ints.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        c.ints[i] = f.data[i * nc + k];
      hand_out(k < names.size() ? names[k] : f.desc.components[k], f.desc.unit, true);
    }
  }
  // Pad the standard list with zeros.
  for (const auto& s : standard_columns()) {
    if (std::find(written.begin(), written.end(), s.name) != written.end()) continue;
    c.reals.clear();
    c.ints.clear();
    if (s.integer)
      c.ints.assign(n, 0);
    else
      c.reals.assign(n, 0.0);
    hand_out(s.name, s.unit, s.integer);
  }
}

std::vector<Column> output_columns(const sph::Particles& particles, sph::Geometry g) {
  std::vector<Column> cols;
  for_each_output_column(particles, g, [&](const Column& c) { cols.push_back(c); });
  return cols;
}

}  // namespace sphimpact::app
