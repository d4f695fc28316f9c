// Particles as a structure of arrays with a field registry. Every field has a name, a unit
// and the names of its components; the H5Part writer, the checkpoint and `sphimpact check`
// all read this one list, so output never drifts from state.
//
// Fields live in deques so that references returned by add_real() stay valid.
// Fields are flat std::vector<double> (or int64) of size n * components, particle-major:
// component k of particle i is data[i * components + k]. A D-component position can be
// viewed as Eigen columns without a copy.
//
// Ghosts (reflections across the RZ axis or symmetry planes; later MPI halos) are ordinary
// particles in the index range [n_owned, size()) and are flagged in the "kind" field.
#pragma once

#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sphimpact::sph {

// What a particle is, stored in the integer field "kind".
enum class ParticleKind : std::int64_t {
  kOwned = 0,  // an ordinary particle, integrated
  kFixed = 1,  // part of a body but held at its prescribed velocity (clamps, drivers)
  kGhost = 2,  // a copy refreshed every step from an owned particle (axis, symmetry, halo)
};

struct FieldDesc {
  std::string name;                     // registry name, e.g. "position", "rho"
  std::vector<std::string> components;  // output dataset names, e.g. {"x", "y"}; one for scalars
  std::string unit;                     // SI unit string, written as the dataset's "unit"
  bool output = true;                   // written to particles.h5part
  bool checkpoint = true;               // written to checkpoint.h5 (state, not derived)
};

template <class T>
struct Field {
  FieldDesc desc;
  std::vector<T> data;
  std::size_t components() const { return desc.components.size(); }
};

class Particles {
 public:
  std::size_t size() const { return n_; }
  std::size_t owned() const { return n_owned_; }  // particles [0, owned()) are not ghosts
  void set_owned(std::size_t n_owned) { n_owned_ = n_owned; }

  // Resizes every field; new entries are zero. Growth reserves n plus kGrowthHeadroom, not
  // what std::vector::resize would take (twice the old size): the ghost rows added to a full
  // set of particles once doubled every field's capacity, ~190 B per particle of a 2D run.
  void resize(std::size_t n) {
    n_ = n;
    for (auto& f : reals_)
      resize_field(f.data, n * f.components(), 0.0);
    for (auto& f : ints_)
      resize_field(f.data, n * f.components(), std::int64_t{0});
    if (n_owned_ > n) n_owned_ = n;
  }

  // Registers a field (idempotent for an identical description) and returns its storage.
  std::vector<double>& add_real(const FieldDesc& desc) { return add(reals_, desc).data; }
  std::vector<std::int64_t>& add_int(const FieldDesc& desc) { return add(ints_, desc).data; }

  bool has(std::string_view name) const {
    return find(reals_, name) != nullptr || find(ints_, name) != nullptr;
  }
  std::vector<double>& real(std::string_view name) { return require(reals_, name).data; }
  const std::vector<double>& real(std::string_view name) const {
    return require(reals_, name).data;
  }
  std::vector<std::int64_t>& integer(std::string_view name) { return require(ints_, name).data; }
  const std::vector<std::int64_t>& integer(std::string_view name) const {
    return require(ints_, name).data;
  }

  const std::deque<Field<double>>& real_fields() const { return reals_; }
  const std::deque<Field<std::int64_t>>& int_fields() const { return ints_; }
  std::deque<Field<double>>& real_fields() { return reals_; }
  std::deque<Field<std::int64_t>>& int_fields() { return ints_; }

  // Bytes of particle state per particle (for the memory report).
  std::size_t bytes_per_particle() const {
    std::size_t b = 0;
    for (const auto& f : reals_)
      b += f.components() * sizeof(double);
    for (const auto& f : ints_)
      b += f.components() * sizeof(std::int64_t);
    return b;
  }

 private:
  static constexpr double kGrowthHeadroom = 1.0 / 16.0;  // ghosts come and go by a few rows
  template <class T>
  static void resize_field(std::vector<T>& data, std::size_t size, T zero) {
    if (size > data.capacity()) data.reserve(size + std::size_t(double(size) * kGrowthHeadroom));
    data.resize(size, zero);
  }
  template <class T>
  Field<T>& add(std::deque<Field<T>>& list, const FieldDesc& desc) {
    if (auto* f = find(list, desc.name)) {
      if (f->desc.components != desc.components || f->desc.unit != desc.unit)
        throw std::logic_error("field '" + desc.name + "' registered twice, differently");
      return *f;
    }
    list.push_back(Field<T>{desc, std::vector<T>(n_ * desc.components.size(), T{})});
    return list.back();
  }
  template <class T>
  static Field<T>* find(std::deque<Field<T>>& list, std::string_view name) {
    for (auto& f : list)
      if (f.desc.name == name) return &f;
    return nullptr;
  }
  template <class T>
  static const Field<T>* find(const std::deque<Field<T>>& list, std::string_view name) {
    for (const auto& f : list)
      if (f.desc.name == name) return &f;
    return nullptr;
  }
  template <class T>
  static Field<T>& require(std::deque<Field<T>>& list, std::string_view name) {
    if (auto* f = find(list, name)) return *f;
    throw std::logic_error("no particle field '" + std::string(name) + "'");
  }
  template <class T>
  static const Field<T>& require(const std::deque<Field<T>>& list, std::string_view name) {
    if (auto* f = find(list, name)) return *f;
    throw std::logic_error("no particle field '" + std::string(name) + "'");
  }

  std::size_t n_ = 0;
  std::size_t n_owned_ = 0;
  std::deque<Field<double>> reals_;
  std::deque<Field<std::int64_t>> ints_;
};

}  // namespace sphimpact::sph
