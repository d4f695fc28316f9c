// checkpoint.h5 writer and reader; see checkpoint.hpp.
#include "app/checkpoint.hpp"

#include <sstream>
#include <stdexcept>

#include "app/atomic_file.hpp"
#include "app/hdf5_util.hpp"
#include "material/errors.hpp"

namespace sphimpact::app {
namespace {

constexpr std::int64_t kFormatVersion = 1;

std::string join(const std::vector<std::string>& parts, char sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i)
    out += (i ? std::string(1, sep) : "") + parts[i];
  return out;
}
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

void write_desc(hid_t ds_parent, const std::string& name, const sph::FieldDesc& d, bool integer) {
  h5::Handle ds(H5Dopen2(ds_parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
  h5::write_attr(ds, "components", join(d.components, ','));
  h5::write_attr(ds, "output", std::int64_t(d.output));
  h5::write_attr(ds, "integer", std::int64_t(integer));
}

void write_totals(hid_t g, const sph::Totals& t) {
  h5::write_attr(g, "mass", t.mass);
  for (int k = 0; k < 3; ++k)
    h5::write_attr(g, "momentum" + std::to_string(k), t.momentum[k]);
  h5::write_attr(g, "kinetic_energy", t.kinetic_energy);
  h5::write_attr(g, "internal_energy", t.internal_energy);
  h5::write_attr(g, "boundary_work", t.boundary_work);
  h5::write_attr(g, "damaged_volume", t.damaged_volume);
}
sph::Totals read_totals(hid_t g) {
  sph::Totals t;
  t.mass = h5::read_attr_double(g, "mass");
  for (int k = 0; k < 3; ++k)
    t.momentum[k] = h5::read_attr_double(g, "momentum" + std::to_string(k));
  t.kinetic_energy = h5::read_attr_double(g, "kinetic_energy");
  t.internal_energy = h5::read_attr_double(g, "internal_energy");
  t.boundary_work = h5::read_attr_double(g, "boundary_work");
  t.damaged_volume = h5::read_attr_double(g, "damaged_volume");
  return t;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const sph::Particles& particles,
                      const sph::Solver::Clock& clock, const DriverCounters& driver,
                      const sph::Totals& totals_start, const CheckpointScene& scene,
                      const sph::Solver::Carried& carried) {
  replace_atomically(path, [&](const std::filesystem::path& tmp) {
    h5::Handle file = h5::create_file(tmp.string());
    h5::write_attr(file, "sphimpact_checkpoint_version", kFormatVersion);
    h5::Handle fields = h5::create_group(file, "fields");
    h5::write_attr(fields, "n", std::int64_t(particles.size()));
    h5::write_attr(fields, "n_owned", std::int64_t(particles.owned()));
    for (const auto& f : particles.real_fields()) {
      if (!f.desc.checkpoint) continue;
      h5::write_doubles(fields, f.desc.name, f.data, f.desc.unit);
      write_desc(fields, f.desc.name, f.desc, false);
    }
    for (const auto& f : particles.int_fields()) {
      if (!f.desc.checkpoint) continue;
      h5::write_int64s(fields, f.desc.name, f.data, f.desc.unit);
      write_desc(fields, f.desc.name, f.desc, true);
    }
    h5::Handle c = h5::create_group(file, "clock");
    h5::write_attr(c, "time", clock.time);
    h5::write_attr(c, "steps", std::int64_t(clock.steps));
    h5::write_attr(c, "last_dt", clock.last_dt);
    h5::write_attr(c, "boundary_work", clock.boundary_work);
    if (!carried.empty()) {
      h5::Handle g = h5::create_group(file, "carried");
      for (const auto& [name, data] : carried)
        h5::write_doubles(g, name, data, "");
    }
    h5::Handle d = h5::create_group(file, "driver");
    h5::write_attr(d, "next_output", std::int64_t(driver.next_output));
    h5::write_attr(d, "steps_written", std::int64_t(driver.steps_written));
    h5::write_attr(d, "wall_seconds", driver.wall_seconds);
    h5::Handle t = h5::create_group(file, "totals_start");
    write_totals(t, totals_start);
    h5::Handle s = h5::create_group(file, "scene");
    h5::write_string(s, "file", scene.file);
    h5::write_string(s, "text", scene.text);
    h5::write_string(s, "overrides", join(scene.overrides, '\n'));
    h5::write_string(s, "materials_file", scene.materials_file);
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), 0, "--restart", "no such checkpoint file");
  Checkpoint cp;
  try {
    h5::Handle file = h5::open_file_readonly(path.string());
    if (!h5::has_attr(file, "sphimpact_checkpoint_version") ||
        h5::read_attr_int(file, "sphimpact_checkpoint_version") != kFormatVersion)
      throw InputError(path.string(), 0, "--restart",
                       "not a sphimpact checkpoint (or of another format version)");
    h5::Handle fields = h5::open_group(file, "fields");
    const auto n = std::size_t(h5::read_attr_int(fields, "n"));
    cp.particles.resize(n);
    for (const auto& name : h5::list_links(fields)) {
      h5::Handle ds(H5Dopen2(fields, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
      sph::FieldDesc desc{name, split(h5::read_attr_string(ds, "components"), ','),
                          h5::read_attr_string(ds, "unit"), h5::read_attr_int(ds, "output") != 0,
                          true};
      if (h5::read_attr_int(ds, "integer")) {
        auto& data = cp.particles.add_int(desc);
        data = h5::read_int64s(fields, name);
        if (data.size() != n * desc.components.size())
          throw std::runtime_error("field " + name + " has the wrong size");
      } else {
        auto& data = cp.particles.add_real(desc);
        data = h5::read_doubles(fields, name);
        if (data.size() != n * desc.components.size())
          throw std::runtime_error("field " + name + " has the wrong size");
      }
    }
    cp.particles.set_owned(std::size_t(h5::read_attr_int(fields, "n_owned")));
    h5::Handle c = h5::open_group(file, "clock");
    cp.clock.time = h5::read_attr_double(c, "time");
    cp.clock.steps = long(h5::read_attr_int(c, "steps"));
    cp.clock.last_dt = h5::read_attr_double(c, "last_dt");
    cp.clock.boundary_work = h5::read_attr_double(c, "boundary_work");
    if (H5Lexists(file, "carried", H5P_DEFAULT) > 0) {
      h5::Handle g = h5::open_group(file, "carried");
      for (const auto& name : h5::list_links(g))
        cp.carried.emplace_back(name, h5::read_doubles(g, name));
    }
    h5::Handle d = h5::open_group(file, "driver");
    cp.driver.next_output = long(h5::read_attr_int(d, "next_output"));
    cp.driver.steps_written = int(h5::read_attr_int(d, "steps_written"));
    cp.driver.wall_seconds = h5::read_attr_double(d, "wall_seconds");
    h5::Handle t = h5::open_group(file, "totals_start");
    cp.totals_start = read_totals(t);
    h5::Handle s = h5::open_group(file, "scene");
    cp.scene.file = h5::read_string(s, "file");
    cp.scene.text = h5::read_string(s, "text");
    cp.scene.overrides = split(h5::read_string(s, "overrides"), '\n');
    cp.scene.materials_file = h5::read_string(s, "materials_file");
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(path.string(), 0, "--restart",
                     std::string("unreadable checkpoint: ") + e.what());
  }
  return cp;
}

}  // namespace sphimpact::app
