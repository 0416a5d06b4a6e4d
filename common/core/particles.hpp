// Particle store: structure of arrays of named, typed columns with 64-bit counts and a
// stable 64-bit id per particle that survives reordering. Flags say which columns are
// written to snapshots and to checkpoints. No per-particle neighbour storage lives here.
#pragma once
#include "common/core/column_alloc.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace sph {

/// The attribute (meta.attrs) with a run's initial kinetic energy, J, over all its particles
/// (Solver::start_fresh): what the run.stop probes measure the debris against, whatever has left
/// the run since (particles out of the domain, retired bodies).
inline constexpr const char* kInitialKineticEnergy = "run.initial_e_kin";

enum class ColumnType { f64, i32, u64, u8 };

enum ColumnFlags : unsigned {
  kWrite = 1u,      ///< written to snapshots (and the particle file)
  kCheckpoint = 2u, ///< needed to restart bit for bit
  kPersist = kWrite | kCheckpoint,
  kScratch = 0u, ///< derived per step, never written
};

/// Run metadata carried with a particle set and written into every file.
struct ParticleMeta {
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<std::string> body_names;     ///< index = value of column "body"
  std::vector<std::string> material_names; ///< index = value of column "material"
  std::string scene_toml;                  ///< the resolved scene that produced the set
  std::string producer;                    ///< tool and version
  /// What a particle file was made from (common/scene/geometry_record.hpp); foamgen's files only.
  std::string geometry;
  std::map<std::string, double> attrs; ///< run scalars a restart needs (dt, counters, ...)
};

class ParticleStore {
public:
  using Data = std::variant<ColumnVec<double>, ColumnVec<std::int32_t>, ColumnVec<std::uint64_t>,
                            ColumnVec<std::uint8_t>>;
  struct Column {
    std::string name;
    ColumnType type;
    unsigned flags;
    std::string unit; ///< SI unit string for documentation and files ("m", "kg/m^3", "1")
    Data data;
  };

  ParticleStore();

  std::uint64_t size() const { return n_; }
  /// Grows or shrinks every column; new entries are zero. New ids continue the sequence.
  void resize(std::uint64_t n);

  /// Adds a column (no-op if it exists with the same type; error if the type differs).
  void add(const std::string& name, ColumnType type, unsigned flags, const std::string& unit = "1");
  bool has(const std::string& name) const { return index_.count(name) != 0; }
  void remove(const std::string& name);

  double* f64(const std::string& name);
  const double* f64(const std::string& name) const;
  std::int32_t* i32(const std::string& name);
  const std::int32_t* i32(const std::string& name) const;
  std::uint64_t* u64(const std::string& name);
  const std::uint64_t* u64(const std::string& name) const;
  std::uint8_t* u8(const std::string& name);
  const std::uint8_t* u8(const std::string& name) const;

  const std::vector<Column>& columns() const { return cols_; }
  std::vector<Column>& columns() { return cols_; }
  const Column& column(const std::string& name) const;
  Column& column(const std::string& name);

  /// Reorders every column: new[i] = old[perm[i]]. perm must be a permutation.
  void permute(const std::vector<std::uint64_t>& perm);
  /// Keeps the particles whose mask entry is nonzero, in order.
  void keep(const std::vector<std::uint8_t>& mask);
  /// Appends all particles of `other` (same columns required); their ids are renumbered.
  void append(const ParticleStore& other);

  /// The next id that resize() will hand out.
  std::uint64_t next_id() const { return next_id_; }
  void set_next_id(std::uint64_t v) { next_id_ = v; }

  ParticleMeta meta;

private:
  template <class T> T* get(const std::string& name, ColumnType t);
  template <class T> const T* get(const std::string& name, ColumnType t) const;
  void reindex();

  std::uint64_t n_ = 0;
  std::uint64_t next_id_ = 0;
  std::vector<Column> cols_;
  std::map<std::string, std::size_t> index_;
};

const char* type_name(ColumnType t);
/// Bytes of one value of a column type.
std::size_t type_size(ColumnType t);

/// Adds the columns of a particle file as foamgen writes it (common/core/columns.hpp; units in
/// docs/file-format.md): positions and initial positions, velocity, mass, density, specific
/// internal energy, smoothing length, lattice volume and spacing, body, material, temperature.
void add_particle_file_columns(ParticleStore& ps);

} // namespace sph
