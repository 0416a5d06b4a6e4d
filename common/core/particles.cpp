#include "common/core/particles.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <tuple>
#include <vector>

namespace sph {

const char* type_name(ColumnType t) {
  switch (t) {
  case ColumnType::f64:
    return "f64";
  case ColumnType::i32:
    return "i32";
  case ColumnType::u64:
    return "u64";
  case ColumnType::u8:
    return "u8";
  }
  return "?";
}

ParticleStore::ParticleStore() {
  add(col::id, ColumnType::u64, kPersist, "1");
}

void add_particle_file_columns(ParticleStore& ps) {
  for (const char* c : {col::x, col::y, col::z, col::x0, col::y0, col::z0})
    ps.add(c, ColumnType::f64, kPersist, "m");
  for (const char* c : {col::vx, col::vy, col::vz})
    ps.add(c, ColumnType::f64, kPersist, "m/s");
  ps.add(col::mass, ColumnType::f64, kPersist, "kg");
  ps.add(col::rho, ColumnType::f64, kPersist, "kg/m^3");
  ps.add(col::e, ColumnType::f64, kPersist, "J/kg");
  ps.add(col::h, ColumnType::f64, kPersist, "m");
  ps.add(col::vol0, ColumnType::f64, kPersist, "m^3");
  ps.add(col::spacing, ColumnType::f64, kPersist, "m");
  ps.add(col::body, ColumnType::i32, kPersist, "1");
  ps.add(col::material, ColumnType::i32, kPersist, "1");
  ps.add(col::temperature, ColumnType::f64, kPersist, "K");
}

void ParticleStore::resize(std::uint64_t n) {
  std::uint64_t old = n_;
  for (auto& c : cols_)
    std::visit([n](auto& v) { v.resize(n); }, c.data);
  n_ = n;
  if (n > old) {
    auto* ids = u64(col::id);
    for (std::uint64_t i = old; i < n; ++i)
      ids[i] = next_id_++;
  }
}

void ParticleStore::add(const std::string& name, ColumnType type, unsigned flags,
                        const std::string& unit) {
  auto it = index_.find(name);
  if (it != index_.end()) {
    if (cols_[it->second].type != type)
      throw RuntimeFailure("column '" + name + "' exists with type " +
                           type_name(cols_[it->second].type) + ", not " + type_name(type));
    cols_[it->second].flags |= flags;
    return;
  }
  Column c{name, type, flags, unit, {}};
  switch (type) {
  case ColumnType::f64:
    c.data = ColumnVec<double>(n_, 0.0);
    break;
  case ColumnType::i32:
    c.data = ColumnVec<std::int32_t>(n_, 0);
    break;
  case ColumnType::u64:
    c.data = ColumnVec<std::uint64_t>(n_, 0);
    break;
  case ColumnType::u8:
    c.data = ColumnVec<std::uint8_t>(n_, 0);
    break;
  }
  cols_.push_back(std::move(c));
  index_[name] = cols_.size() - 1;
}

void ParticleStore::remove(const std::string& name) {
  if (name == col::id) throw RuntimeFailure("the id column cannot be removed");
  auto it = index_.find(name);
  if (it == index_.end()) return;
  cols_.erase(cols_.begin() + static_cast<std::ptrdiff_t>(it->second));
  reindex();
}

void ParticleStore::reindex() {
  index_.clear();
  for (std::size_t i = 0; i < cols_.size(); ++i)
    index_[cols_[i].name] = i;
}

const ParticleStore::Column& ParticleStore::column(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) throw RuntimeFailure("no particle column '" + name + "'");
  return cols_[it->second];
}
ParticleStore::Column& ParticleStore::column(const std::string& name) {
  auto it = index_.find(name);
  if (it == index_.end()) throw RuntimeFailure("no particle column '" + name + "'");
  return cols_[it->second];
}

template <class T> T* ParticleStore::get(const std::string& name, ColumnType t) {
  Column& c = column(name);
  if (c.type != t)
    throw RuntimeFailure("column '" + name + "' has type " + type_name(c.type) + ", not " +
                         type_name(t));
  return std::get<ColumnVec<T>>(c.data).data();
}
template <class T> const T* ParticleStore::get(const std::string& name, ColumnType t) const {
  const Column& c = column(name);
  if (c.type != t)
    throw RuntimeFailure("column '" + name + "' has type " + type_name(c.type) + ", not " +
                         type_name(t));
  return std::get<ColumnVec<T>>(c.data).data();
}

double* ParticleStore::f64(const std::string& n) {
  return get<double>(n, ColumnType::f64);
}
const double* ParticleStore::f64(const std::string& n) const {
  return get<double>(n, ColumnType::f64);
}
std::int32_t* ParticleStore::i32(const std::string& n) {
  return get<std::int32_t>(n, ColumnType::i32);
}
const std::int32_t* ParticleStore::i32(const std::string& n) const {
  return get<std::int32_t>(n, ColumnType::i32);
}
std::uint64_t* ParticleStore::u64(const std::string& n) {
  return get<std::uint64_t>(n, ColumnType::u64);
}
const std::uint64_t* ParticleStore::u64(const std::string& n) const {
  return get<std::uint64_t>(n, ColumnType::u64);
}
std::uint8_t* ParticleStore::u8(const std::string& n) {
  return get<std::uint8_t>(n, ColumnType::u8);
}
const std::uint8_t* ParticleStore::u8(const std::string& n) const {
  return get<std::uint8_t>(n, ColumnType::u8);
}

void ParticleStore::permute(const std::vector<std::uint64_t>& perm) {
  if (perm.size() != n_) throw RuntimeFailure("permutation size does not match particle count");
  // Only the rows between the first and the last that move are touched (the solver re-sorts a
  // mostly sorted store at each list rebuild), column by column in parallel, through one
  // scratch buffer per thread, freed at the end (it would otherwise stay with the threads, some
  // 40 bytes per particle on 2 threads).
  std::uint64_t lo = 0, hi = n_;
  while (lo < n_ && perm[lo] == lo)
    ++lo;
  while (hi > lo && perm[hi - 1] == hi - 1)
    --hi;
  if (lo >= hi) return;
  const std::int64_t nc = std::int64_t(cols_.size());
#pragma omp parallel
  {
    std::tuple<std::vector<double>, std::vector<std::int32_t>, std::vector<std::uint64_t>,
               std::vector<std::uint8_t>>
        bufs; // one per column type
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t c = 0; c < nc; ++c) {
      std::visit(
          [&](auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            std::vector<T>& tmp = std::get<std::vector<T>>(bufs);
            tmp.resize(hi - lo);
            for (std::uint64_t i = lo; i < hi; ++i)
              tmp[i - lo] = v[perm[i]];
            std::copy(tmp.begin(), tmp.end(), v.begin() + std::ptrdiff_t(lo));
          },
          cols_[std::size_t(c)].data);
    }
  }
}

void ParticleStore::keep(const std::vector<std::uint8_t>& mask) {
  if (mask.size() != n_) throw RuntimeFailure("mask size does not match particle count");
  std::uint64_t m = 0;
  for (auto k : mask)
    m += k ? 1 : 0;
  for (auto& c : cols_) {
    std::visit(
        [&](auto& v) {
          std::uint64_t w = 0;
          for (std::uint64_t i = 0; i < n_; ++i)
            if (mask[i]) v[w++] = v[i];
          v.resize(w);
        },
        c.data);
  }
  n_ = m;
}

void ParticleStore::append(const ParticleStore& other) {
  std::uint64_t old = n_;
  for (const auto& oc : other.cols_)
    if (!has(oc.name)) add(oc.name, oc.type, oc.flags, oc.unit);
  for (auto& c : cols_) {
    if (!other.has(c.name)) {
      std::visit([&](auto& v) { v.resize(old + other.n_); }, c.data);
      continue;
    }
    const Column& oc = other.column(c.name);
    if (oc.type != c.type) throw RuntimeFailure("append: column '" + c.name + "' type differs");
    std::visit(
        [&](auto& v) {
          using V = std::decay_t<decltype(v)>;
          const V& ov = std::get<V>(oc.data);
          v.insert(v.end(), ov.begin(), ov.end());
        },
        c.data);
  }
  n_ = old + other.n_;
  auto* ids = u64(col::id);
  for (std::uint64_t i = old; i < n_; ++i)
    ids[i] = next_id_++;
}

std::size_t type_size(ColumnType t) {
  switch (t) {
  case ColumnType::f64:
    return 8;
  case ColumnType::i32:
    return 4;
  case ColumnType::u64:
    return 8;
  case ColumnType::u8:
    return 1;
  }
  return 8;
}

} // namespace sph
