// Scene files: top level, run, numerics, materials, domain, boundaries, bodies.
#include "app/scene.hpp"

#include "app/scene_sanity.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "app/overrides.hpp"
#include "app/scene_shapes.hpp"
#include "app/toml_reader.hpp"
#include "material/library.hpp"
#include "material/toml_text.hpp"

namespace sphimpact::app {
namespace {

using setups::Vec3;

// Bounds on numerical options outside which a run is certainly a mistake.
constexpr double kMaxCfl = 1.0;
constexpr double kMinHOverDx = 0.5, kMaxHOverDx = 4.0;
// Default number of particle outputs over a run when output_interval is not given.
constexpr int kDefaultOutputs = 20;
// First bending mode of a clamped-free beam (Gray, Monaghan and Swift 2001).
constexpr double kCantileverMode1KL = 1.875;

sph::Geometry parse_geometry(TableReader& r) {
  const std::string g = r.choice("geometry", {"1d", "2d-plane", "2d-axisymmetric", "3d"});
  if (g == "1d") return sph::Geometry::kLine1D;
  if (g == "2d-plane") return sph::Geometry::kPlane2D;
  if (g == "2d-axisymmetric") return sph::Geometry::kAxisymmetric2D;
  return sph::Geometry::kCartesian3D;
}

void parse_run(Scene& s, const toml::value& v) {
  TableReader r(v, "run");
  s.end_time = r.positive("end_time", r.number("end_time"));
  s.output_interval =
      r.positive("output_interval", r.number("output_interval", s.end_time / kDefaultOutputs));
  s.max_steps = long(r.non_negative("max_steps", double(r.integer("max_steps", 0))));
  r.finish();
}

// numerics.dx and numerics.lattice are defaults for the bodies; returned separately.
struct Spacing {
  double dx = 0;
  setups::Lattice lattice = setups::Lattice::kCubic;
};

setups::Lattice parse_lattice(TableReader& r, setups::Lattice fallback) {
  if (!r.has("lattice")) {
    r.find("lattice");
    return fallback;
  }
  return r.choice("lattice", {"cubic", "hexagonal"}) == "cubic" ? setups::Lattice::kCubic
                                                                : setups::Lattice::kHexagonal;
}

Spacing parse_numerics(sph::Numerics& n, const toml::value& v) {
  TableReader r(v, "numerics");
  Spacing sp;
  sp.dx = r.positive("dx", r.number("dx"));
  sp.lattice = parse_lattice(r, setups::Lattice::kCubic);
  const std::string kernel =
      r.choice("kernel", {"cubic-spline", "wendland-c2", "wendland-c4"}, "wendland-c2");
  n.kernel = kernel == "cubic-spline"  ? sph::KernelKind::kCubicSpline
             : kernel == "wendland-c2" ? sph::KernelKind::kWendlandC2
                                       : sph::KernelKind::kWendlandC4;
  n.h_over_dx =
      r.in_range("h_over_dx", r.number("h_over_dx", n.h_over_dx), kMinHOverDx, kMaxHOverDx);
  n.cfl = r.number("cfl", n.cfl);
  if (!(n.cfl > 0 && n.cfl <= kMaxCfl)) throw r.error("cfl", "must be in (0, 1]");
  n.av_alpha = r.non_negative("av_alpha", r.number("av_alpha", n.av_alpha));
  n.av_beta = r.non_negative("av_beta", r.number("av_beta", n.av_beta));
  n.balsara = r.boolean("balsara", n.balsara);
  n.viscosity_compression_switch =
      r.boolean("viscosity_compression_switch", n.viscosity_compression_switch);
  n.artificial_stress =
      r.in_range("artificial_stress", r.number("artificial_stress", n.artificial_stress), 0, 1);
  n.artificial_stress_n =
      r.positive("artificial_stress_n", r.number("artificial_stress_n", n.artificial_stress_n));
  n.xsph = r.in_range("xsph", r.number("xsph", n.xsph), 0, 1);
  n.hourglass_stiffness = r.in_range("hourglass_stiffness",
                                     r.number("hourglass_stiffness", n.hourglass_stiffness), 0, 1);
  n.kernel_gradient_correction =
      r.boolean("kernel_gradient_correction", n.kernel_gradient_correction);
  n.gradient_order = r.choice("gradient_correction", {"linear", "quadratic"}, "linear") == "linear"
                         ? sph::GradientOrder::kLinear
                         : sph::GradientOrder::kQuadratic;
  if (n.gradient_order == sph::GradientOrder::kQuadratic && !n.kernel_gradient_correction)
    throw r.error("gradient_correction",
                  "\"quadratic\" needs numerics.kernel_gradient_correction = true");
  n.density = r.choice("density", {"continuity", "summation"}, "continuity") == "continuity"
                  ? sph::DensityMode::kContinuity
                  : sph::DensityMode::kSummation;
  const std::string integrator =
      r.choice("integrator", {"midpoint", "lagged-midpoint", "leapfrog"}, "leapfrog");
  n.integrator = integrator == "midpoint"          ? sph::Integrator::kMidpoint
                 : integrator == "lagged-midpoint" ? sph::Integrator::kLaggedMidpoint
                                                   : sph::Integrator::kLeapfrog;
  n.adaptive_h = r.boolean("adaptive_h", n.adaptive_h);
  n.corrected_momentum = r.boolean("corrected_momentum", n.corrected_momentum);
  n.neighbour_skin =
      r.in_range("neighbour_skin", r.number("neighbour_skin", n.neighbour_skin), 0, 1);
  n.dt_max = r.positive("dt_max", r.number("dt_max", n.dt_max));
  n.dt_min = r.positive("dt_min", r.number("dt_min", n.dt_min));
  if (!(n.dt_min < n.dt_max)) throw r.error("dt_min", "must be below numerics.dt_max");
  n.dormant_particles = r.boolean("dormant_particles", n.dormant_particles);
  r.finish();
  return sp;
}

void parse_domain(sph::SolverSetup& setup, const toml::value& v) {
  TableReader r(v, "domain");
  const int dim = sph::dimension(setup.geometry);
  const Vec3 lo = r.vector("lo", dim), hi = r.vector("hi", dim);
  for (int k = 0; k < dim; ++k) {
    if (!(hi[k] > lo[k])) throw r.error("hi", "every component must exceed domain.lo");
    setup.domain_lo[k] = lo[k];
    setup.domain_hi[k] = hi[k];
  }
  r.finish();
}

void parse_boundaries(sph::SolverSetup& setup, const toml::value& v) {
  if (!v.is_array()) {
    const Where w = where_of(v);
    throw InputError(w.file, w.line, "boundaries", "expected an array of tables [[boundaries]]");
  }
  const int dim = sph::dimension(setup.geometry);
  for (std::size_t i = 0; i < v.as_array().size(); ++i) {
    TableReader r(v.as_array()[i], fmt::format("boundaries[{}]", i));
    sph::BoundarySpec b;
    b.kind = r.choice("kind", {"rigid-wall", "symmetry-plane"}) == "rigid-wall"
                 ? sph::BoundaryKind::kRigidWall
                 : sph::BoundaryKind::kSymmetryPlane;
    const Vec3 point = r.vector("point", dim);
    const Vec3 normal = r.vector("normal", dim);
    if (normal.norm() == 0.0) throw r.error("normal", "must be non-zero");
    const Vec3 unit = normal.normalized();
    for (int k = 0; k < 3; ++k)
      b.point[k] = point[k], b.normal[k] = unit[k];
    b.name = r.string("name", fmt::format("boundary {}", i));
    r.finish();
    setup.boundaries.push_back(b);
  }
}

// Material library: built-ins, then --materials FILE, then materials.library, then the scene's
// inline [materials.NAME] tables (later entries override earlier ones).
material::MaterialLibrary load_materials(const SceneSource& src, const toml::value* v) {
  material::MaterialLibrary lib;
  if (!src.materials_file.empty()) lib.load_file(src.materials_file);
  if (!v) return lib;
  TableReader r(*v, "materials");
  if (r.has("library")) {
    std::filesystem::path p = r.string("library");
    if (p.is_relative()) p = std::filesystem::path(src.file).parent_path() / p;
    if (!std::filesystem::exists(p)) throw r.error("library", "no such file: " + p.string());
    lib.load_file(p.string());
  }
  for (const auto& [name, table] : v->as_table()) {
    if (name == "library") continue;
    r.find(name);
    if (!table.is_table())
      throw r.error(name, "expected a material table [materials." + name + "]");
    material::material_from_toml(table, name);  // validates, with locations
    lib.add(name, table);
  }
  r.finish();
  return lib;
}

std::function<Vec3(const Vec3&)> parse_velocity_profile(const toml::value& v,
                                                        const std::string& path) {
  TableReader r(v, path);
  r.choice("kind", {"cantilever-mode1"});
  // Transverse (y) velocity of the first bending mode of a beam clamped at x = clamp_x and
  // free at clamp_x + length, scaled so that the free end moves at tip_velocity.
  const double x0 = r.number("clamp_x");
  const double length = r.positive("length", r.number("length"));
  const double tip = r.number("tip_velocity");
  const double kl = r.positive("kL", r.number("kL", kCantileverMode1KL));
  r.finish();
  const double k = kl / length;
  const double m = std::sin(kl) + std::sinh(kl), n = std::cos(kl) + std::cosh(kl);
  auto shape = [=](double xi) {
    return m * (std::cos(k * xi) - std::cosh(k * xi)) - n * (std::sin(k * xi) - std::sinh(k * xi));
  };
  const double at_tip = shape(length);
  return [=](const Vec3& p) {
    const double xi = p.x() - x0;
    return Vec3(0.0, xi <= 0 ? 0.0 : tip * shape(xi) / at_tip, 0.0);
  };
}

BodySpec parse_body(const toml::value& v, std::size_t index, const Scene& s, const Spacing& sp,
                    const material::MaterialLibrary& lib,
                    std::map<std::string, int>& material_index,
                    std::vector<material::Material>& materials) {
  const std::string path = fmt::format("bodies[{}]", index);
  TableReader r(v, path);
  BodySpec b;
  // Body-level problems found later (empty shape, overlaps) are about its shape: point there.
  const Where w = where_of(r.has("shape") ? v.as_table().at("shape") : v);
  b.file = w.file;
  b.line = w.line;
  b.name = r.string("name", fmt::format("body{}", index));
  const sph::Geometry g = s.setup.geometry;
  const int dim = sph::dimension(g);

  b.material = r.string("material");
  const Where mw = where_of(r.value("material"));
  const material::Material& mat = lib.get(b.material, mw.file, mw.line, r.key_path("material"));
  if (!material_index.count(b.material)) {
    material_index[b.material] = int(materials.size());
    materials.push_back(mat);
  }

  auto& f = b.fill;
  f.shape = parse_shape(r.value("shape"), r.key_path("shape"), g);
  f.material = material_index[b.material];
  f.body = int(index);
  f.dx = r.positive("dx", r.number("dx", sp.dx));
  f.lattice = parse_lattice(r, sp.lattice);
  f.h_over_dx = s.setup.numerics.h_over_dx;
  f.rho = r.positive("rho", r.number("rho", mat.reference_density()));
  if (r.has("p")) f.p = r.number("p");
  f.damage = r.in_range("damage", r.number("damage", 0.0), 0.0, 1.0);
  if (r.has("velocity") && r.has("velocity_profile"))
    throw r.error("velocity_profile", "give either velocity or velocity_profile, not both");
  if (const auto* prof = r.find("velocity_profile")) {
    f.velocity = parse_velocity_profile(*prof, r.key_path("velocity_profile"));
  } else {
    const Vec3 vel = r.vector("velocity", dim, Vec3::Zero());
    f.velocity = [vel](const Vec3&) { return vel; };
  }
  f.all_fixed = r.boolean("fixed", false);
  if (const auto* fr = r.find("fixed_region"))
    f.fixed_region = parse_shape(*fr, r.key_path("fixed_region"), g);
  r.finish();
  return b;
}

}  // namespace

std::string geometry_name(sph::Geometry g) {
  switch (g) {
    case sph::Geometry::kLine1D:
      return "1d";
    case sph::Geometry::kPlane2D:
      return "2d-plane";
    case sph::Geometry::kAxisymmetric2D:
      return "2d-axisymmetric";
    case sph::Geometry::kCartesian3D:
      return "3d";
  }
  return "?";
}

std::string kernel_name(sph::KernelKind k) {
  switch (k) {
    case sph::KernelKind::kCubicSpline:
      return "cubic-spline";
    case sph::KernelKind::kWendlandC2:
      return "wendland-c2";
    case sph::KernelKind::kWendlandC4:
      return "wendland-c4";
  }
  return "?";
}

SceneSource read_scene_source(const std::string& path, std::vector<std::string> overrides,
                              std::string materials_file) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return SceneSource{path, text.str(), std::move(overrides), std::move(materials_file)};
}

Scene parse_scene(const SceneSource& src) {
  toml::value doc = parse_toml_text(src.text, src.file);
  apply_overrides(doc, src.overrides);

  Scene s;
  s.file = src.file;
  s.text = src.text;
  s.overrides = src.overrides;
  s.materials_file = src.materials_file;
  TableReader r(doc, "");
  s.name = r.string("name", std::filesystem::path(src.file).stem().string());
  s.description = r.string("description", "");
  s.setup.geometry = parse_geometry(r);
  parse_run(s, r.value("run"));
  const Spacing sp = parse_numerics(s.setup.numerics, r.value("numerics"));
  if (const auto* d = r.find("domain")) parse_domain(s.setup, *d);
  if (const auto* b = r.find("boundaries")) parse_boundaries(s.setup, *b);
  const material::MaterialLibrary lib = load_materials(src, r.find("materials"));

  const auto& bodies = r.value("bodies");
  if (!bodies.is_array() || bodies.as_array().empty())
    throw r.error("bodies", "expected at least one [[bodies]] table");
  std::map<std::string, int> material_index;
  for (std::size_t i = 0; i < bodies.as_array().size(); ++i) {
    s.bodies.push_back(
        parse_body(bodies.as_array()[i], i, s, sp, lib, material_index, s.setup.materials));
    for (std::size_t j = 0; j < i; ++j)
      if (s.bodies[j].name == s.bodies[i].name)
        throw InputError(s.bodies[i].file, s.bodies[i].line, fmt::format("bodies[{}].name", i),
                         "two bodies are named '" + s.bodies[i].name + "'");
  }
  r.finish();
  return s;
}

sph::Particles build_particles(const Scene& scene) {
  sph::Particles particles;
  std::vector<std::size_t> first(scene.bodies.size() + 1, 0);
  const sph::Geometry g = scene.setup.geometry;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const BodySpec& body = scene.bodies[b];
    try {
      setups::append_body(particles, g, body.fill);
    } catch (const std::invalid_argument& e) {
      throw InputError(body.file, body.line, fmt::format("bodies[{}].shape", b), e.what());
    }
    first[b + 1] = particles.size();
  }
  // Overlapping bodies would put two particles in one place: refuse them.
  const int dim = sph::dimension(g);
  const auto& x = particles.real("position");
  for (std::size_t b = 1; b < scene.bodies.size(); ++b) {
    for (std::size_t a = 0; a < b; ++a) {
      std::size_t inside = 0;
      for (std::size_t i = first[b]; i < first[b + 1]; ++i) {
        Vec3 p = Vec3::Zero();
        for (int k = 0; k < dim; ++k)
          p[k] = x[i * dim + k];
        inside += scene.bodies[a].fill.shape->contains(p);
      }
      if (inside > 0)
        throw InputError(scene.bodies[b].file, scene.bodies[b].line,
                         fmt::format("bodies[{}].shape", b),
                         fmt::format("body '{}' overlaps body '{}' ({} of its particles lie "
                                     "inside it)",
                                     scene.bodies[b].name, scene.bodies[a].name, inside));
    }
  }
  check_scene_sanity(scene, particles);  // unit slips the per-key checks cannot see
  return particles;
}

}  // namespace sphimpact::app
