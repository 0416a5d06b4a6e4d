// Particle files: a ParticleStore in HDF5 (schema "sphfoam-particles", version 1), one 1-D
// dataset per column under /particles, run metadata as attributes, a 64-bit FNV-1a checksum
// on every dataset. Layout, dtypes and units: docs/file-format.md.
#pragma once
#include "common/core/particles.hpp"
#include "common/parallel/comm.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sph {

/// Schema name and version written to (and required by) every particle file.
inline constexpr const char* kParticleSchema = "sphfoam-particles";
inline constexpr int kParticleSchemaVersion = 1;

/// Writes every column whose flags & flag_mask is nonzero (and always `id`) to `path`,
/// atomically: to temp_name(path), then commit_temp. The columns id (u64) and x, y, z, mass
/// (f64) must be present. Throws RuntimeFailure naming the path on any error (the temporary
/// is removed and an old file at `path` stays intact). Non-finite values are written as they
/// are (read_particles rejects them).
void write_particles(const std::string& path, const ParticleStore& ps, unsigned flag_mask = kWrite);

/// Reads a particle file written by write_particles. Checks the schema name and version, that
/// every dataset is 1-D with `count` entries of a known dtype, every checksum, that f64 values
/// are finite and that id, x, y, z, mass are present. Every failure is an InputError naming
/// the file and the dataset; truncated or corrupt files never crash.
ParticleStore read_particles(const std::string& path);

/// Collective over `comm` (docs/mpi.md, "Files"): each rank reads only its share of the file's
/// rows, rows [r * count / P, (r + 1) * count / P) on rank r of P (`first`, if given, gets the
/// first of them), with the file's metadata; next_id is the whole file's. The same checks as
/// read_particles; the checksums run over the ranks' rows in rank order (every rank checks them).
/// On one rank the same as read_particles.
ParticleStore read_particles_share(const std::string& path, const Comm& comm,
                                   std::uint64_t* first = nullptr);

/// Collective over `comm`: writes one particle file whose rows [first, first + part.size()) are
/// this rank's `part`; the ranks' parts follow each other in rank order and make up all `total`
/// rows. Every rank's part has the same columns (names, types, flags, units, order); rank 0's
/// metadata and next_id are written. The file is dataset-identical to write_particles of the
/// parts put together (h5diff finds no difference), and atomic: rank 0 creates it under a
/// temporary name with every dataset at its final size; then, built with HDF5's MPI build
/// (writes_through_mpiio()), all ranks open it together and write their rows (HDF5 hyperslabs)
/// at the same time through MPI-IO, else each rank in turn opens it and writes its rows; the
/// checksums are chained from rank to rank; rank 0 stores them and renames. No rank holds more
/// than its part. Throws RuntimeFailure as write_particles.
void write_particles_parts(const std::string& path, const ParticleStore& part, std::uint64_t first,
                           std::uint64_t total, const Comm& comm, unsigned flag_mask = kWrite);

/// Whether write_particles_parts writes the ranks' rows at the same time through MPI-IO (HDF5's
/// MPI build, CMake's SPH_PARALLEL_HDF5) rather than one rank after the other.
bool writes_through_mpiio();

/// A particle file written in parts by one process (foamgen --stream): the constructor creates
/// the file under a temporary name with `layout`'s metadata and columns (no rows needed; its
/// next_id is written) and every dataset at its final size `total`; append() writes the next
/// rows (a store with the same columns) as hyperslabs, continuing each column's checksum;
/// commit() checks that all `total` rows came, stores the checksums and renames the file onto
/// `path`. Dataset-identical to write_particles of all rows at once (h5diff: no difference).
/// Destroyed before commit() (an error), it removes the temporary: no half-written file.
/// RuntimeFailure naming the path on any error.
class ParticleFileWriter {
public:
  ParticleFileWriter(const std::string& path, const ParticleStore& layout, std::uint64_t total,
                     unsigned flag_mask = kWrite);
  ~ParticleFileWriter();
  ParticleFileWriter(const ParticleFileWriter&) = delete;
  ParticleFileWriter& operator=(const ParticleFileWriter&) = delete;
  void append(const ParticleStore& rows);
  void commit();
  std::uint64_t rows_written() const { return written_; }

private:
  std::string path_, tmp_;
  ParticleStore layout_;
  std::uint64_t total_ = 0, written_ = 0;
  unsigned mask_ = kWrite;
  std::vector<std::uint64_t> hash_;
  bool done_ = false;
};

/// 64-bit FNV-1a over `n` bytes, continuing from `h` (start with kFnvOffset).
inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = kFnvOffset);

} // namespace sph
