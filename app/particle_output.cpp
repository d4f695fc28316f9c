// particles.h5part (external links to per-step files) and particles.xdmf.
#include "app/particle_output.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "app/atomic_file.hpp"
#include "app/hdf5_util.hpp"
#include "app/output_columns.hpp"
#include "app/scene.hpp"
#include "material/errors.hpp"

namespace sphimpact::app {
namespace {

constexpr const char* kStepsDir = "steps";
constexpr const char* kConnectivity = "connectivity";

std::string group_name(int index) {
  return fmt::format("Step#{}", index);
}

}  // namespace

ParticleOutput::ParticleOutput(std::filesystem::path dir, sph::Geometry g, sph::KernelKind k)
    : dir_(std::move(dir)), geometry_(g), kernel_(k) {
  std::filesystem::create_directories(dir_ / kStepsDir);
}

std::string ParticleOutput::step_file(int index) const {
  return fmt::format("{}/step_{:06d}.h5", kStepsDir, index);
}

void ParticleOutput::write(const sph::Particles& particles, double time) {
  const int index = steps_written();
  StepInfo info;
  info.time = time;
  info.n = particles.owned();
  replace_atomically(dir_ / step_file(index), [&](const std::filesystem::path& tmp) {
    h5::Handle file = h5::create_file(tmp.string());
    h5::Handle group = h5::create_group(file, group_name(index));
    h5::write_attr(group, "TimeValue", time);
    // For readers that must know how to interpret x, y (RZ: x = r, y = z).
    h5::write_attr(group, "geometry", geometry_name(geometry_));
    h5::write_attr(group, "kernel", kernel_name(kernel_));
    info.columns.clear();  // a retried write starts its list afresh
    for_each_output_column(particles, geometry_, [&](const Column& c) {
      if (c.integer)
        h5::write_int64s(group, c.name, c.ints, c.unit);
      else
        h5::write_doubles(group, c.name, c.reals, c.unit);
      info.columns.emplace_back(c.name, c.integer);
    });
    std::vector<std::int64_t> conn(info.n);
    for (std::size_t i = 0; i < info.n; ++i)
      conn[i] = std::int64_t(i);
    h5::write_int64s(file, kConnectivity, conn);
  });
  steps_.push_back(std::move(info));
  write_index();
}

void ParticleOutput::resume(int steps) {
  steps_.clear();
  for (int index = 0; index < steps; ++index) {
    const auto path = dir_ / step_file(index);
    if (!std::filesystem::exists(path))
      throw InputError(path.string(), 0, "--out",
                       "restart: this output step of the interrupted run is missing; restart in "
                       "the run's own directory (the default) or copy it whole");
    h5::Handle file = h5::open_file_readonly(path.string());
    h5::Handle group = h5::open_group(file, group_name(index));
    StepInfo info;
    info.time = h5::read_attr_double(group, "TimeValue");
    for (const auto& name : h5::list_links(group))
      info.columns.emplace_back(name, !h5::is_float_dataset(group, name));
    info.n = h5::read_int64s(file, kConnectivity).size();
    steps_.push_back(std::move(info));
  }
  // Step files beyond the checkpoint belong to the abandoned continuation.
  for (int index = steps;; ++index) {
    const auto path = dir_ / step_file(index);
    if (!std::filesystem::exists(path)) break;
    std::filesystem::remove(path);
  }
  write_index();
}

void ParticleOutput::write_index() const {
  replace_atomically(h5part_path(), [&](const std::filesystem::path& tmp) {
    h5::Handle file = h5::create_file(tmp.string());
    h5::write_attr(file, "geometry", geometry_name(geometry_));
    h5::write_attr(file, "kernel", kernel_name(kernel_));
    for (int index = 0; index < steps_written(); ++index) {
      const std::string g = group_name(index);
      if (H5Lcreate_external(step_file(index).c_str(), ("/" + g).c_str(), file, g.c_str(),
                             H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw std::runtime_error("HDF5: cannot link " + g);
    }
  });
  write_text_atomically(xdmf_path(), xdmf_text());
}

std::string ParticleOutput::xdmf_text() const {
  std::string x;
  x += "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
  x += "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n <Domain>\n";
  x += "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (int index = 0; index < steps_written(); ++index) {
    const StepInfo& s = steps_[std::size_t(index)];
    const std::string file = step_file(index);
    const std::string g = fmt::format("/{}", group_name(index));
    auto item = [&](const std::string& path, bool integer) {
      return fmt::format(
          "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}:{}"
          "</DataItem>",
          s.n, integer ? "Int" : "Float", file, path);
    };
    x += fmt::format("   <Grid Name=\"step{}\" GridType=\"Uniform\">\n", index);
    x += fmt::format("    <Time Value=\"{:.17g}\"/>\n", s.time);
    x += fmt::format(
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\">\n     {}\n    </Topology>\n",
        s.n, item(std::string("/") + kConnectivity, true));
    x += "    <Geometry GeometryType=\"X_Y_Z\">\n";
    for (const char* c : {"x", "y", "z"})
      x += fmt::format("     {}\n", item(g + "/" + c, false));
    x += "    </Geometry>\n";
    for (const auto& [name, integer] : s.columns) {
      if (name == "x" || name == "y" || name == "z") continue;
      x += fmt::format(
          "    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">\n     {}\n"
          "    </Attribute>\n",
          name, item(g + "/" + name, integer));
    }
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace sphimpact::app
