#include "common/io/h5file.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/fileutil.hpp"
#include "common/parallel/comm.hpp"

#include <hdf5.h>
#if defined(SPH_PARALLEL_HDF5)
#include <mpi.h>
#endif

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <vector>

namespace sph {

static_assert(std::endian::native == std::endian::little,
              "checksums are defined over little-endian bytes; port fnv over values first");

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

/// An HDF5 failure inside this file; turned into RuntimeFailure / InputError at the API.
struct H5Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Turns HDF5's automatic error printing off for the calling thread, for good: every HDF5
/// error becomes an exception here. Not restored afterwards on purpose: HDF5 1.10 leaks a
/// little internal memory on the error paths of corrupt files and, while printing is on,
/// reports that at exit as "HDF5: infinite loop closing library" followed by garbage.
void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

/// Silences the main thread at start-up too (HDF5 checks its setting at exit). And keeps HDF5's
/// exit handler from closing what is left open: every file here is closed explicitly, and a file
/// whose close failed (its flush hit a full disk) stays in HDF5 1.10's table half torn down, so
/// that H5_term_library crashed on it at exit (a segfault after the clear error message).
[[maybe_unused]] const bool kSilencedAtStart = (H5dont_atexit(), silence_hdf5_errors(), true);

/// The innermost message of HDF5's current error stack ("" if none).
std::string h5_message() {
  std::string deepest;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e && e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &deepest);
  return deepest;
}

[[noreturn]] void fail(const std::string& what) {
  std::string m = h5_message();
  // A failed low-level write carries the OS error deep inside a long, multi-line description
  // ("file write failed: time = ..., errno = 28, error message = 'No space left on device', ...");
  // the OS error is what the user needs.
  if (auto k = m.find("error message = '"); k != std::string::npos)
    if (auto e = m.find('\'', k + 17); e != std::string::npos) m = m.substr(k + 17, e - k - 17);
  throw H5Failure(m.empty() ? what : what + " (HDF5: " + m + ")");
}

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer c) : id_(id), close_(c) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Hid() { reset(); }
  operator hid_t() const { return id_; }
  /// Closes now and reports whether closing succeeded (a file close flushes).
  bool close() {
    if (id_ < 0) return true;
    herr_t r = close_(id_);
    id_ = -1;
    return r >= 0;
  }

private:
  void reset() {
    if (id_ >= 0) close_(id_);
    id_ = -1;
  }
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

Hid checked(hid_t id, Hid::Closer c, const std::string& what) {
  if (id < 0) fail(what);
  return Hid(id, c);
}
void checked(herr_t r, const std::string& what) {
  if (r < 0) fail(what);
}

Hid file_access() {
  Hid fapl = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create file access list");
  // Version-2 object headers and superblock: HDF5 checksums all metadata itself.
  checked(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST), "set format bounds");
  checked(H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG), "set close degree");
  return fapl;
}

// ----------------------------------------------------------------------------- dtypes

hid_t file_type(ColumnType t) {
  switch (t) {
  case ColumnType::f64:
    return H5T_IEEE_F64LE;
  case ColumnType::i32:
    return H5T_STD_I32LE;
  case ColumnType::u64:
    return H5T_STD_U64LE;
  case ColumnType::u8:
    return H5T_STD_U8LE;
  }
  return H5T_IEEE_F64LE;
}
hid_t mem_type(ColumnType t) {
  switch (t) {
  case ColumnType::f64:
    return H5T_NATIVE_DOUBLE;
  case ColumnType::i32:
    return H5T_NATIVE_INT32;
  case ColumnType::u64:
    return H5T_NATIVE_UINT64;
  case ColumnType::u8:
    return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_DOUBLE;
}

const void* raw(const ParticleStore::Data& d) {
  return std::visit([](const auto& v) -> const void* { return v.data(); }, d);
}
void* raw(ParticleStore::Data& d) {
  return std::visit([](auto& v) -> void* { return v.data(); }, d);
}

/// Checksum of a list of strings: each string's bytes followed by one zero byte.
std::uint64_t strings_checksum(const std::vector<std::string>& v) {
  std::uint64_t h = kFnvOffset;
  const unsigned char zero = 0;
  for (const auto& s : v) {
    h = fnv1a64(s.data(), s.size(), h);
    h = fnv1a64(&zero, 1, h);
  }
  return h;
}

// ----------------------------------------------------------------------------- writing

Hid string_type(std::size_t len) {
  Hid t = checked(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  checked(H5Tset_size(t, len == 0 ? 1 : len), "set string size");
  checked(H5Tset_strpad(t, H5T_STR_NULLPAD), "set string padding");
  checked(H5Tset_cset(t, H5T_CSET_UTF8), "set string charset");
  return t;
}

void write_attr(hid_t obj, const char* name, hid_t ftype, hid_t mtype, const void* value) {
  Hid sp = checked(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
  Hid a = checked(H5Acreate2(obj, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  std::string("create attribute '") + name + "'");
  checked(H5Awrite(a, mtype, value), std::string("write attribute '") + name + "'");
}
void write_attr(hid_t obj, const char* name, const std::string& s) {
  Hid t = string_type(s.size());
  std::string buf = s.empty() ? std::string(1, '\0') : s;
  write_attr(obj, name, t, t, buf.data());
}
void write_attr_u64(hid_t obj, const char* name, std::uint64_t v) {
  write_attr(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &v);
}

/// Dataset creation properties without modification times, so equal contents give equal bytes.
Hid untimed_dcpl() {
  Hid p = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset property list");
  checked(H5Pset_obj_track_times(p, 0), "switch off object times");
  return p;
}

/// A string dataset: scalar (`scalar` true, one string) or 1-D, fixed-length, NULLPAD.
void write_strings(hid_t loc, const char* name, const std::vector<std::string>& v, bool scalar) {
  std::size_t w = 1;
  for (const auto& s : v)
    w = std::max(w, s.size());
  Hid t = string_type(w);
  hsize_t n = v.size();
  Hid sp = scalar ? checked(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space")
                  : checked(H5Screate_simple(1, &n, nullptr), H5Sclose, "create dataspace");
  Hid dcpl = untimed_dcpl();
  Hid ds = checked(H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
                   std::string("create dataset /") + name);
  std::vector<char> buf(v.size() * w, '\0');
  for (std::size_t i = 0; i < v.size(); ++i)
    std::copy(v[i].begin(), v[i].end(), buf.begin() + static_cast<std::ptrdiff_t>(i * w));
  if (!v.empty())
    checked(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()),
            std::string("write dataset /") + name);
  write_attr_u64(ds, "checksum", strings_checksum(v));
}

void write_column(hid_t grp, const ParticleStore::Column& c, std::uint64_t n) {
  hsize_t dims = n;
  Hid sp = checked(H5Screate_simple(1, &dims, nullptr), H5Sclose, "create dataspace");
  Hid ds = checked(H5Dcreate2(grp, c.name.c_str(), file_type(c.type), sp, H5P_DEFAULT,
                              untimed_dcpl(), H5P_DEFAULT),
                   H5Dclose, "create dataset /particles/" + c.name);
  if (n > 0)
    checked(H5Dwrite(ds, mem_type(c.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw(c.data)),
            "write dataset /particles/" + c.name);
  write_attr(ds, "unit", c.unit);
  unsigned flags = c.flags;
  write_attr(ds, "flags", H5T_STD_U32LE, H5T_NATIVE_UINT, &flags);
  write_attr_u64(ds, "checksum", fnv1a64(raw(c.data), n * type_size(c.type)));
}

/// The root attributes and metadata datasets of a particle file of `count` rows.
void write_meta(hid_t f, const ParticleStore& ps, std::uint64_t count) {
  write_attr(f, "schema", kParticleSchema);
  int ver = kParticleSchemaVersion;
  write_attr(f, "schema_version", H5T_STD_I32LE, H5T_NATIVE_INT, &ver);
  double time = ps.meta.time;
  write_attr(f, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time);
  std::int64_t step = ps.meta.step;
  write_attr(f, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step);
  write_attr_u64(f, "count", count);
  write_attr_u64(f, "next_id", ps.next_id());
  write_attr(f, "producer", ps.meta.producer);
  write_attr(f, "checksum_algorithm", "fnv1a-64");

  write_strings(f, "body_names", ps.meta.body_names, false);
  write_strings(f, "material_names", ps.meta.material_names, false);
  write_strings(f, "scene", {ps.meta.scene_toml}, true);
  if (!ps.meta.geometry.empty()) write_strings(f, "geometry", {ps.meta.geometry}, true);
  if (!ps.meta.attrs.empty()) {
    // Run scalars (solver state a restart needs): names and f64 values, same order.
    std::vector<std::string> names;
    ParticleStore::Column vals{"attr_values", ColumnType::f64, kCheckpoint, "1",
                               ColumnVec<double>{}};
    auto& v = std::get<ColumnVec<double>>(vals.data);
    for (const auto& [k, x] : ps.meta.attrs) {
      names.push_back(k);
      v.push_back(x);
    }
    write_strings(f, "attr_names", names, false);
    write_column(f, vals, v.size());
  }
}

Hid create_particles_group(hid_t f) {
  Hid gcpl = checked(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "create group property list");
  checked(H5Pset_obj_track_times(gcpl, 0), "switch off object times");
  checked(H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
          "track creation order");
  // Links stay in the (checksummed) object header however many columns there are: dense
  // storage would put them in a fractal heap whose blocks HDF5 does not checksum, and HDF5
  // 1.10 crashes on some corruptions there (found by fuzz_particles).
  checked(H5Pset_link_phase_change(gcpl, 65535, 65535), "keep links compact");
  return checked(H5Gcreate2(f, "particles", H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose,
                 "create group /particles");
}

Hid create_file(const std::string& file) {
  Hid fapl = file_access();
  Hid fcpl = checked(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "create file property list");
  checked(H5Pset_obj_track_times(fcpl, 0), "switch off object times");
  return checked(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose,
                 "cannot create file");
}

bool written(const ParticleStore::Column& c, unsigned mask) {
  return (c.flags & mask) || c.name == col::id;
}

void write_file(const std::string& file, const ParticleStore& ps, unsigned mask) {
  Hid f = create_file(file);
  {
    write_meta(f, ps, ps.size());
    Hid g = create_particles_group(f);
    for (const auto& c : ps.columns())
      if (written(c, mask)) write_column(g, c, ps.size());
  }
  if (!f.close()) fail("cannot close (flush) file");
}

// ------------------------------------------------------------------ writing in parts (MPI)

/// The file of write_particles_parts with every column's dataset at its final size `total`,
/// its unit and flags, and a checksum attribute that finish_parts fills in; no rows yet.
void create_parts_file(const std::string& file, const ParticleStore& ps, unsigned mask,
                       std::uint64_t total) {
  Hid f = create_file(file);
  {
    write_meta(f, ps, total);
    Hid g = create_particles_group(f);
    for (const auto& c : ps.columns()) {
      if (!written(c, mask)) continue;
      hsize_t dims = total;
      Hid sp = checked(H5Screate_simple(1, &dims, nullptr), H5Sclose, "create dataspace");
      Hid dcpl = untimed_dcpl();
#if defined(SPH_PARALLEL_HDF5)
      // The ranks write the rows at the same time (write_rows_mpio): the storage is allocated
      // here, once, without fill values (every row is written), so no write changes metadata.
      checked(H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY), "set allocation time");
      checked(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "set fill time");
#endif
      Hid ds = checked(
          H5Dcreate2(g, c.name.c_str(), file_type(c.type), sp, H5P_DEFAULT, dcpl, H5P_DEFAULT),
          H5Dclose, "create dataset /particles/" + c.name);
      write_attr(ds, "unit", c.unit);
      unsigned flags = c.flags;
      write_attr(ds, "flags", H5T_STD_U32LE, H5T_NATIVE_UINT, &flags);
      write_attr_u64(ds, "checksum", 0);
    }
  }
  if (!f.close()) fail("cannot close (flush) file");
}

/// Writes column c's n rows at rows [first, first + n) of its dataset (at its final size
/// `total`) in group g with the transfer properties xfer; with n = 0 the call selects no rows
/// (a rank without rows still takes part in an MPI-IO write).
void write_rows(hid_t g, const ParticleStore::Column& c, std::uint64_t first, std::uint64_t n,
                std::uint64_t total, hid_t xfer) {
  Hid ds = checked(H5Dopen2(g, c.name.c_str(), H5P_DEFAULT), H5Dclose,
                   "open dataset /particles/" + c.name);
  Hid fs = checked(H5Dget_space(ds), H5Sclose, "dataspace of /particles/" + c.name);
  hsize_t dims = 0;
  checked(H5Sget_simple_extent_dims(fs, &dims, nullptr), "dimensions of /particles/" + c.name);
  if (dims != total || first + n > total)
    throw H5Failure("internal: rows " + std::to_string(first) + "+" + std::to_string(n) +
                    " do not fit dataset /particles/" + c.name);
  hsize_t start = first, cnt = std::max<hsize_t>(n, 1);
  Hid ms = checked(H5Screate_simple(1, &cnt, nullptr), H5Sclose, "create dataspace");
  if (n > 0) {
    cnt = n;
    checked(H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, nullptr, &cnt, nullptr),
            "select rows of /particles/" + c.name);
  } else {
    checked(H5Sselect_none(fs), "select no rows of /particles/" + c.name);
    checked(H5Sselect_none(ms), "select no rows");
  }
  static const std::uint64_t none = 0;
  checked(H5Dwrite(ds, mem_type(c.type), ms, fs, xfer, n > 0 ? raw(c.data) : &none),
          "write dataset /particles/" + c.name);
}

/// Opens a file of create_parts_file for writing and writes `ps`'s rows at rows [first, ...),
/// continuing each written column's checksum in `hash` (one per written column, in order).
void write_part_rows(const std::string& file, const ParticleStore& ps, unsigned mask,
                     std::uint64_t first, std::uint64_t total, std::vector<std::uint64_t>& hash) {
  const std::uint64_t n = ps.size();
  std::size_t k = 0;
  if (n == 0) return;
  Hid fapl = file_access();
  Hid f = checked(H5Fopen(file.c_str(), H5F_ACC_RDWR, fapl), H5Fclose, "cannot reopen file");
  {
    Hid g = checked(H5Gopen2(f, "particles", H5P_DEFAULT), H5Gclose, "open group /particles");
    for (const auto& c : ps.columns()) {
      if (!written(c, mask)) continue;
      write_rows(g, c, first, n, total, H5P_DEFAULT);
      hash[k] = fnv1a64(raw(c.data), n * type_size(c.type), hash[k]);
      ++k;
    }
  }
  if (!f.close()) fail("cannot close (flush) file");
}

#if defined(SPH_PARALLEL_HDF5)
/// Collective over `comm`: every rank writes `ps`'s rows at rows [first, ...) of a file of
/// create_parts_file at the same time, through MPI-IO (the file opened and closed by all ranks
/// together). A rank's rows are one contiguous block of each dataset, so the transfers are
/// independent: collective buffering (two-phase I/O) only shuffles such blocks between ranks
/// (0.40-0.44 s against 0.34 s a state on 2 ranks here; docs/mpi.md). A rank without rows
/// selects none. Every rank's store has the same written columns, in order.
void write_rows_mpio(const std::string& file, const ParticleStore& ps, unsigned mask,
                     std::uint64_t first, std::uint64_t total, const Comm& comm) {
  MPI_Comm mc;
  const std::intptr_t h = comm.native_handle();
  static_assert(sizeof mc <= sizeof h);
  std::memcpy(&mc, &h, sizeof mc);
  Hid fapl = file_access();
  checked(H5Pset_fapl_mpio(fapl, mc, MPI_INFO_NULL), "set the MPI-IO file driver");
  Hid f = checked(H5Fopen(file.c_str(), H5F_ACC_RDWR, fapl), H5Fclose, "cannot reopen file");
  {
    Hid xfer = checked(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "create transfer property list");
    checked(H5Pset_dxpl_mpio(xfer, H5FD_MPIO_INDEPENDENT), "set independent transfers");
    Hid g = checked(H5Gopen2(f, "particles", H5P_DEFAULT), H5Gclose, "open group /particles");
    for (const auto& c : ps.columns())
      if (written(c, mask)) write_rows(g, c, first, ps.size(), total, xfer);
  }
  if (!f.close()) fail("cannot close (flush) file");
}
#endif

/// Stores the finished checksums (one per written column, in order).
void finish_parts(const std::string& file, const ParticleStore& ps, unsigned mask,
                  const std::vector<std::uint64_t>& hash) {
  Hid fapl = file_access();
  Hid f = checked(H5Fopen(file.c_str(), H5F_ACC_RDWR, fapl), H5Fclose, "cannot reopen file");
  {
    Hid g = checked(H5Gopen2(f, "particles", H5P_DEFAULT), H5Gclose, "open group /particles");
    std::size_t k = 0;
    for (const auto& c : ps.columns()) {
      if (!written(c, mask)) continue;
      Hid ds = checked(H5Dopen2(g, c.name.c_str(), H5P_DEFAULT), H5Dclose,
                       "open dataset /particles/" + c.name);
      Hid a = checked(H5Aopen(ds, "checksum", H5P_DEFAULT), H5Aclose,
                      "open checksum of /particles/" + c.name);
      checked(H5Awrite(a, H5T_NATIVE_UINT64, &hash[k]), "write checksum of /particles/" + c.name);
      ++k;
    }
  }
  if (!f.close()) fail("cannot close (flush) file");
}

// ----------------------------------------------------------------------------- reading

/// Reads the strings of a string dataset or attribute (fixed or variable length).
/// `is_attr` selects H5A vs H5D calls; `npoints` elements.
std::vector<std::string> read_string_obj(hid_t obj, bool is_attr, const std::string& what) {
  Hid t = is_attr ? checked(H5Aget_type(obj), H5Tclose, "type of " + what)
                  : checked(H5Dget_type(obj), H5Tclose, "type of " + what);
  if (H5Tget_class(t) != H5T_STRING) throw H5Failure(what + " is not a string");
  Hid sp = is_attr ? checked(H5Aget_space(obj), H5Sclose, "dataspace of " + what)
                   : checked(H5Dget_space(obj), H5Sclose, "dataspace of " + what);
  int rank = H5Sget_simple_extent_ndims(sp);
  if (rank < 0 || rank > 1) throw H5Failure(what + " is not a scalar or 1-D string");
  hssize_t np = H5Sget_simple_extent_npoints(sp);
  if (np < 0) fail("size of " + what);
  auto n = static_cast<std::size_t>(np);
  std::vector<std::string> out;
  if (n == 0) return out;
  htri_t var = H5Tis_variable_str(t);
  if (var < 0) fail("string kind of " + what);
  H5T_cset_t cset = H5Tget_cset(t);
  if (cset < 0) fail("character set of " + what);
  if (var) {
    Hid mt = checked(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
    checked(H5Tset_size(mt, H5T_VARIABLE), "set string size");
    checked(H5Tset_cset(mt, cset), "set string charset");
    std::vector<char*> ptr(n, nullptr);
    herr_t r = is_attr ? H5Aread(obj, mt, ptr.data())
                       : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptr.data());
    if (r < 0) fail("cannot read " + what);
    for (char* p : ptr) {
      out.emplace_back(p ? p : "");
      if (p) H5free_memory(p);
    }
    return out;
  }
  std::size_t w = H5Tget_size(t);
  if (w == 0) fail("string size of " + what);
  Hid mt = checked(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  checked(H5Tset_size(mt, w), "set string size");
  checked(H5Tset_strpad(mt, H5T_STR_NULLPAD), "set string padding");
  checked(H5Tset_cset(mt, cset), "set string charset");
  std::vector<char> buf(n * w, '\0');
  herr_t r = is_attr ? H5Aread(obj, mt, buf.data())
                     : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  if (r < 0) fail("cannot read " + what);
  for (std::size_t i = 0; i < n; ++i) {
    const char* s = buf.data() + i * w;
    std::size_t len = 0;
    while (len < w && s[len] != '\0')
      ++len;
    out.emplace_back(s, len);
  }
  return out;
}

bool has_attr(hid_t obj, const char* name, const std::string& where) {
  htri_t e = H5Aexists(obj, name);
  if (e < 0) fail("cannot look up attribute '" + std::string(name) + "' of " + where);
  return e > 0;
}

Hid open_attr(hid_t obj, const char* name, const std::string& where) {
  if (!has_attr(obj, name, where)) throw H5Failure(where + " has no attribute '" + name + "'");
  return checked(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose,
                 "cannot open attribute '" + std::string(name) + "' of " + where);
}

std::string read_attr_string(hid_t obj, const char* name, const std::string& where) {
  Hid a = open_attr(obj, name, where);
  auto v = read_string_obj(a, true, "attribute '" + std::string(name) + "' of " + where);
  if (v.size() != 1)
    throw H5Failure("attribute '" + std::string(name) + "' of " + where +
                    " is not a single string");
  return v[0];
}

/// Reads a scalar numeric attribute converted to the memory type `mt`; the stored class must
/// be `cls` (integer or float).
template <class T>
T read_attr_num(hid_t obj, const char* name, hid_t mt, H5T_class_t cls, const std::string& where) {
  Hid a = open_attr(obj, name, where);
  std::string what = "attribute '" + std::string(name) + "' of " + where;
  Hid t = checked(H5Aget_type(a), H5Tclose, "type of " + what);
  if (H5Tget_class(t) != cls)
    throw H5Failure(what + " has the wrong type (expected " +
                    (cls == H5T_FLOAT ? "a float" : "an integer") + ")");
  Hid sp = checked(H5Aget_space(a), H5Sclose, "dataspace of " + what);
  if (H5Sget_simple_extent_npoints(sp) != 1) throw H5Failure(what + " is not a scalar");
  T v{};
  checked(H5Aread(a, mt, &v), "cannot read " + what);
  return v;
}

std::uint64_t read_checksum(hid_t obj, const std::string& where) {
  return read_attr_num<std::uint64_t>(obj, "checksum", H5T_NATIVE_UINT64, H5T_INTEGER, where);
}

std::string hex(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::vector<std::string> read_strings(hid_t f, const char* name, bool scalar) {
  std::string where = std::string("dataset /") + name;
  htri_t e = H5Lexists(f, name, H5P_DEFAULT);
  if (e < 0) fail("cannot look up " + where);
  if (e == 0) throw H5Failure(where + " is missing");
  Hid ds = checked(H5Dopen2(f, name, H5P_DEFAULT), H5Dclose, "cannot open " + where);
  auto v = read_string_obj(ds, false, where);
  if (scalar && v.size() != 1) throw H5Failure(where + " is not a single string");
  std::uint64_t want = read_checksum(ds, where);
  std::uint64_t got = strings_checksum(v);
  if (want != got)
    throw H5Failure(where + ": checksum mismatch (stored " + hex(want) + ", computed " + hex(got) +
                    "): the file is corrupt");
  return v;
}

bool column_type_of(hid_t t, ColumnType& out) {
  struct {
    hid_t le, be;
    ColumnType ct;
  } known[] = {{H5T_IEEE_F64LE, H5T_IEEE_F64BE, ColumnType::f64},
               {H5T_STD_I32LE, H5T_STD_I32BE, ColumnType::i32},
               {H5T_STD_U64LE, H5T_STD_U64BE, ColumnType::u64},
               {H5T_STD_U8LE, H5T_STD_U8BE, ColumnType::u8}};
  for (const auto& k : known)
    if (H5Tequal(t, k.le) > 0 || H5Tequal(t, k.be) > 0) {
      out = k.ct;
      return true;
    }
  return false;
}

std::string describe_type(hid_t t) {
  std::string cls;
  switch (H5Tget_class(t)) {
  case H5T_INTEGER:
    cls = H5Tget_sign(t) == H5T_SGN_NONE ? "unsigned integer" : "integer";
    break;
  case H5T_FLOAT:
    cls = "float";
    break;
  case H5T_STRING:
    cls = "string";
    break;
  case H5T_COMPOUND:
    cls = "compound";
    break;
  default:
    cls = "other";
    break;
  }
  return cls + " of " + std::to_string(H5Tget_size(t)) + " bytes";
}

/// Reads rows [first, first + ps.size()) of the column `name` (a dataset of `total` rows) into
/// `ps` (adding the column) and returns its stored checksum, unchecked.
std::uint64_t read_column_rows(hid_t grp, const std::string& name, ParticleStore& ps,
                               std::uint64_t first, std::uint64_t total) {
  std::string where = "dataset /particles/" + name;
  H5O_info_t info;
  checked(H5Oget_info_by_name2(grp, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT),
          "cannot inspect " + where);
  if (info.type != H5O_TYPE_DATASET) throw H5Failure("/particles/" + name + " is not a dataset");
  Hid ds = checked(H5Dopen2(grp, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open " + where);
  Hid sp = checked(H5Dget_space(ds), H5Sclose, "dataspace of " + where);
  int rank = H5Sget_simple_extent_ndims(sp);
  if (rank != 1)
    throw H5Failure(where + " has rank " + std::to_string(rank) + ", expected a 1-D dataset");
  hsize_t dims = 0;
  checked(H5Sget_simple_extent_dims(sp, &dims, nullptr), "dimensions of " + where);
  if (dims != total)
    throw H5Failure(where + " has " + std::to_string(dims) + " entries but the file's count is " +
                    std::to_string(total));
  Hid t = checked(H5Dget_type(ds), H5Tclose, "type of " + where);
  ColumnType ct;
  if (!column_type_of(t, ct))
    throw H5Failure(where + " has an unsupported dtype (" + describe_type(t) +
                    "); supported: f64, i32, u64, u8");
  std::string unit = has_attr(ds, "unit", where) ? read_attr_string(ds, "unit", where) : "1";
  unsigned flags = has_attr(ds, "flags", where)
                       ? read_attr_num<unsigned>(ds, "flags", H5T_NATIVE_UINT, H5T_INTEGER, where)
                       : static_cast<unsigned>(kPersist);
  std::uint64_t want = read_checksum(ds, where);

  if (ps.has(name) && ps.column(name).type != ct)
    throw H5Failure(where + " has dtype " + type_name(ct) + ", expected " +
                    type_name(ps.column(name).type));
  ps.add(name, ct, flags, unit);
  auto& c = ps.column(name);
  c.flags = flags;
  c.unit = unit;
  const std::uint64_t n = ps.size();
  if (n == total && n > 0) {
    checked(H5Dread(ds, mem_type(ct), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw(c.data)),
            "cannot read " + where);
  } else if (n > 0) {
    hsize_t start = first, cnt = n;
    checked(H5Sselect_hyperslab(sp, H5S_SELECT_SET, &start, nullptr, &cnt, nullptr),
            "select rows of " + where);
    Hid ms = checked(H5Screate_simple(1, &cnt, nullptr), H5Sclose, "create dataspace");
    checked(H5Dread(ds, mem_type(ct), ms, sp, H5P_DEFAULT, raw(c.data)), "cannot read " + where);
  }
  return want;
}

[[noreturn]] void checksum_mismatch(const std::string& name, std::uint64_t want,
                                    std::uint64_t got) {
  throw H5Failure("dataset /particles/" + name + ": checksum mismatch (stored " + hex(want) +
                  ", computed " + hex(got) + "): the file is corrupt");
}

void read_column(hid_t grp, const std::string& name, ParticleStore& ps) {
  std::uint64_t want = read_column_rows(grp, name, ps, 0, ps.size());
  const auto& c = ps.column(name);
  std::uint64_t got = fnv1a64(raw(c.data), ps.size() * type_size(c.type));
  if (got != want) checksum_mismatch(name, want, got);
}

/// The group's link names in creation order (where tracked, else by name). Iterates the name
/// index in native order and sorts afterwards: for dense link storage that is HDF5's walk of the
/// B-tree, while any other order builds a table whose release crashes HDF5 1.10 on a corrupt
/// (unchecksummed) link heap (found by fuzz_particles).
std::vector<std::string> list_links(hid_t grp) {
  std::vector<std::pair<std::int64_t, std::string>> links;
  auto cb = [](hid_t, const char* name, const H5L_info_t* info, void* op) -> herr_t {
    const std::int64_t order = info && info->corder_valid ? info->corder : -1;
    static_cast<std::vector<std::pair<std::int64_t, std::string>>*>(op)->emplace_back(order, name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(grp, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, cb, &links) < 0)
    fail("cannot list group /particles");
  std::stable_sort(links.begin(), links.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> names;
  for (auto& l : links)
    names.push_back(std::move(l.second));
  return names;
}

/// Reads a particle file: all of it (`comm` null), or, collectively over `comm`, this rank's
/// share of its rows, rows [r * count / P, (r + 1) * count / P) on rank r of P (`first` gets r's
/// first row). The checksums of a share are chained from rank to rank (FNV-1a runs over the
/// bytes in order), and every rank checks the finished ones.
ParticleStore read_file(const std::string& path, const Comm* comm, std::uint64_t* first_out) {
  Hid fapl = file_access();
  Hid f =
      checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose, "cannot open the HDF5 file");
  if (!has_attr(f, "schema", "the file"))
    throw H5Failure("not a sphfoam particle file (no 'schema' attribute on the root group)");
  std::string schema = read_attr_string(f, "schema", "the root group");
  if (schema != kParticleSchema)
    throw H5Failure("not a sphfoam particle file (schema '" + schema + "', expected '" +
                    kParticleSchema + "')");
  int ver = read_attr_num<int>(f, "schema_version", H5T_NATIVE_INT, H5T_INTEGER, "the root group");
  if (ver > kParticleSchemaVersion)
    throw H5Failure("schema_version " + std::to_string(ver) + " is newer than this build reads (" +
                    std::to_string(kParticleSchemaVersion) + "): use a newer sphfoam");
  if (ver < 1)
    throw H5Failure("unknown schema_version " + std::to_string(ver) + " (this build reads " +
                    std::to_string(kParticleSchemaVersion) + ")");

  ParticleStore ps;
  auto count =
      read_attr_num<std::uint64_t>(f, "count", H5T_NATIVE_UINT64, H5T_INTEGER, "the root group");
  auto next_id =
      read_attr_num<std::uint64_t>(f, "next_id", H5T_NATIVE_UINT64, H5T_INTEGER, "the root group");
  // Every particle takes at least its 8-byte id: a larger count is a corrupt attribute.
  std::error_code ec;
  auto fsize = std::filesystem::file_size(path, ec);
  if (!ec && count > fsize / 8)
    throw H5Failure("root attribute 'count' (" + std::to_string(count) +
                    ") is larger than the file can hold");
  ps.meta.time = read_attr_num<double>(f, "time", H5T_NATIVE_DOUBLE, H5T_FLOAT, "the root group");
  if (!std::isfinite(ps.meta.time)) throw H5Failure("root attribute 'time' is not finite");
  ps.meta.step =
      read_attr_num<std::int64_t>(f, "step", H5T_NATIVE_INT64, H5T_INTEGER, "the root group");
  ps.meta.producer = has_attr(f, "producer", "the root group")
                         ? read_attr_string(f, "producer", "the root group")
                         : std::string();
  ps.meta.body_names = read_strings(f, "body_names", false);
  ps.meta.material_names = read_strings(f, "material_names", false);
  ps.meta.scene_toml = read_strings(f, "scene", true)[0];
  if (H5Lexists(f, "geometry", H5P_DEFAULT) > 0)
    ps.meta.geometry = read_strings(f, "geometry", true)[0];
  if (H5Lexists(f, "attr_names", H5P_DEFAULT) > 0) {
    std::vector<std::string> an = read_strings(f, "attr_names", false);
    ParticleStore tmp;
    tmp.resize(an.size());
    read_column(f, "attr_values", tmp);
    if (tmp.column("attr_values").type != ColumnType::f64)
      throw H5Failure("dataset /attr_values must be f64");
    const double* av = tmp.f64("attr_values");
    for (std::size_t k = 0; k < an.size(); ++k)
      ps.meta.attrs[an[k]] = av[k];
  }

  htri_t e = H5Lexists(f, "particles", H5P_DEFAULT);
  if (e < 0) fail("cannot look up group /particles");
  if (e == 0) throw H5Failure("group /particles is missing");
  Hid g = checked(H5Gopen2(f, "particles", H5P_DEFAULT), H5Gclose, "cannot open group /particles");
  std::vector<std::string> names = list_links(g);

  // This rank's rows; every column must be sized before data is read into it.
  const std::uint64_t P = comm ? std::uint64_t(comm->size()) : 1;
  const std::uint64_t r = comm ? std::uint64_t(comm->rank()) : 0;
  const auto row_of = [&](std::uint64_t k) {
    return std::uint64_t((unsigned __int128)count * k / P);
  };
  const std::uint64_t first = row_of(r), n = row_of(r + 1) - first;
  if (first_out) *first_out = first;
  ps.resize(n);
  bool seen_id = false;
  std::vector<std::uint64_t> want(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (comm)
      want[k] = read_column_rows(g, names[k], ps, first, count);
    else
      read_column(g, names[k], ps);
    seen_id = seen_id || names[k] == col::id;
  }
  if (!seen_id) throw H5Failure("required dataset /particles/id is missing");
  for (const char* req : {col::x, col::y, col::z, col::mass}) {
    if (!ps.has(req))
      throw H5Failure(std::string("required dataset /particles/") + req + " is missing");
    if (ps.column(req).type != ColumnType::f64)
      throw H5Failure(std::string("dataset /particles/") + req + " must be f64, not " +
                      type_name(ps.column(req).type));
  }
  if (!f.close()) fail("cannot close the file");
  // Ids handed out later must not collide with stored ones.
  const std::uint64_t* ids = ps.u64(col::id);
  for (std::uint64_t i = 0; i < n; ++i)
    if (ids[i] >= next_id && ids[i] != UINT64_MAX) next_id = ids[i] + 1;
  if (comm) {
    comm->allreduce(&next_id, 1, Comm::Op::max);
    // The checksums: rank 0 starts each column's hash over its rows, every next rank goes on.
    std::vector<std::uint64_t> hash(names.size(), kFnvOffset);
    for (int q = 0; q < comm->size(); ++q) {
      if (q == comm->rank())
        for (std::size_t k = 0; k < names.size(); ++k) {
          const auto& c = ps.column(names[k]);
          hash[k] = fnv1a64(raw(c.data), n * type_size(c.type), hash[k]);
        }
      comm->broadcast(hash.data(), hash.size() * sizeof(std::uint64_t), q);
    }
    for (std::size_t k = 0; k < names.size(); ++k)
      if (hash[k] != want[k]) checksum_mismatch(names[k], want[k], hash[k]);
  }
  ps.set_next_id(next_id);
  return ps;
}

/// Rejects NaN and infinity in any f64 column, naming column, index and id.
void check_finite(const std::string& path, const ParticleStore& ps, std::uint64_t first = 0) {
  const std::uint64_t* ids = ps.u64(col::id);
  for (const auto& c : ps.columns()) {
    if (c.type != ColumnType::f64) continue;
    const auto& v = std::get<ColumnVec<double>>(c.data);
    for (std::uint64_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        throw InputError("particle file '" + path + "': dataset /particles/" + c.name +
                         " holds a non-finite value (" + (std::isnan(v[i]) ? "nan" : "inf") +
                         ") at particle index " + std::to_string(first + i) + " (id " +
                         std::to_string(ids[i]) + ")");
  }
}

} // namespace

namespace {
void check_writable(const std::string& path, const ParticleStore& ps, unsigned flag_mask) {
  auto need = [&](const char* n, ColumnType t) {
    if (!ps.has(n))
      throw RuntimeFailure("cannot write particle file '" + path + "': required column '" + n +
                           "' is missing");
    if (ps.column(n).type != t)
      throw RuntimeFailure("cannot write particle file '" + path + "': column '" + n +
                           "' must be " + type_name(t));
    if (!(ps.column(n).flags & flag_mask) && std::string(n) != col::id)
      throw RuntimeFailure("cannot write particle file '" + path + "': required column '" + n +
                           "' is not selected by the flag mask");
  };
  need(col::id, ColumnType::u64);
  for (const char* n : {col::x, col::y, col::z, col::mass})
    need(n, ColumnType::f64);
  for (const auto& c : ps.columns())
    if (c.name.empty() || c.name.find('/') != std::string::npos || c.name == ".")
      throw RuntimeFailure("cannot write particle file '" + path + "': bad column name '" + c.name +
                           "'");
}
} // namespace

void write_particles(const std::string& path, const ParticleStore& ps, unsigned flag_mask) {
  check_writable(path, ps, flag_mask);
  silence_hdf5_errors();
  std::string tmp = temp_name(path);
  try {
    write_file(tmp, ps, flag_mask);
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw RuntimeFailure("cannot write particle file '" + path + "': " + e.what());
  }
  commit_temp(tmp, path);
}

namespace {
void check_path(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError("particle file '" + path + "' does not exist");
  if (std::filesystem::is_directory(path, ec))
    throw InputError("particle file '" + path + "' is a directory");
  silence_hdf5_errors();
  htri_t is = H5Fis_hdf5(path.c_str());
  if (is <= 0)
    throw InputError("particle file '" + path + "' is not an HDF5 file" +
                     (is < 0 ? " (or cannot be read)" : ""));
}

ParticleStore read_checked(const std::string& path, const Comm* comm, std::uint64_t* first) {
  check_path(path);
  ParticleStore ps;
  try {
    ps = read_file(path, comm, first);
  } catch (const H5Failure& e) {
    throw InputError("particle file '" + path + "': " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError("particle file '" + path +
                     "': too large to read into memory (corrupt count?)");
  } catch (const RuntimeFailure& e) {
    throw InputError("particle file '" + path + "': " + e.what());
  }
  check_finite(path, ps, first ? *first : 0);
  return ps;
}
} // namespace

ParticleStore read_particles(const std::string& path) {
  return read_checked(path, nullptr, nullptr);
}

ParticleStore read_particles_share(const std::string& path, const Comm& comm,
                                   std::uint64_t* first) {
  std::uint64_t f0 = 0;
  ParticleStore ps = read_checked(path, &comm, &f0);
  if (first) *first = f0;
  return ps;
}

bool writes_through_mpiio() {
#if defined(SPH_PARALLEL_HDF5)
  return true;
#else
  return false;
#endif
}

void write_particles_parts(const std::string& path, const ParticleStore& part, std::uint64_t first,
                           std::uint64_t total, const Comm& comm, unsigned flag_mask) {
  check_writable(path, part, flag_mask);
  silence_hdf5_errors();
  // The temporary's name is rank 0's (it carries rank 0's process id).
  std::string tmp = temp_name(path);
  std::uint64_t len = tmp.size();
  comm.broadcast(&len, sizeof len);
  tmp.resize(len);
  comm.broadcast(tmp.data(), len);
  std::size_t ncols = 0;
  for (const auto& c : part.columns())
    ncols += written(c, flag_mask) ? 1 : 0;
  // Rank 0 creates the file; then the ranks write their rows (all at once through MPI-IO with
  // HDF5's MPI build, else each in turn) and hand the checksums on; rank 0 stores them and
  // renames. A rank that fails removes the temporary and throws (sphsolve then ends every rank).
  auto attempt = [&](auto&& step) {
    try {
      step();
    } catch (const std::exception& e) {
      std::remove(tmp.c_str());
      throw RuntimeFailure("cannot write particle file '" + path + "': " + e.what());
    }
  };
  if (comm.rank() == 0) attempt([&] { create_parts_file(tmp, part, flag_mask, total); });
  std::vector<std::uint64_t> hash(ncols, kFnvOffset);
#if defined(SPH_PARALLEL_HDF5)
  // HDF5's MPI build: every rank writes its rows at the same time (MPI-IO); the checksums,
  // which run over the rows in order, are then chained from rank to rank without I/O. (One
  // rank, MPI perhaps not even started, writes as below.)
  if (comm.distributed()) {
    comm.barrier(); // the file exists
    attempt([&] { write_rows_mpio(tmp, part, flag_mask, first, total, comm); });
  }
  for (int q = 0; comm.distributed() && q < comm.size(); ++q) {
    if (q == comm.rank()) {
      std::size_t k = 0;
      for (const auto& c : part.columns())
        if (written(c, flag_mask)) {
          hash[k] = fnv1a64(raw(c.data), part.size() * type_size(c.type), hash[k]);
          ++k;
        }
    }
    comm.broadcast(hash.data(), hash.size() * sizeof(std::uint64_t), q);
  }
  if (!comm.distributed())
    attempt([&] { write_part_rows(tmp, part, flag_mask, first, total, hash); });
#else
  for (int q = 0; q < comm.size(); ++q) {
    if (q == comm.rank())
      attempt([&] { write_part_rows(tmp, part, flag_mask, first, total, hash); });
    comm.broadcast(hash.data(), hash.size() * sizeof(std::uint64_t), q);
  }
#endif
  if (comm.rank() == 0) {
    attempt([&] { finish_parts(tmp, part, flag_mask, hash); });
    commit_temp(tmp, path);
  }
  comm.barrier(); // every rank returns with the file in place
}

ParticleFileWriter::ParticleFileWriter(const std::string& path, const ParticleStore& layout,
                                       std::uint64_t total, unsigned flag_mask)
    : path_(path), tmp_(temp_name(path)), total_(total), mask_(flag_mask) {
  check_writable(path, layout, flag_mask);
  silence_hdf5_errors();
  // The metadata and columns only: the rows come with append().
  for (const auto& c : layout.columns())
    layout_.add(c.name, c.type, c.flags, c.unit);
  layout_.meta = layout.meta;
  layout_.set_next_id(layout.next_id());
  for (const auto& c : layout_.columns())
    if (written(c, mask_)) hash_.push_back(kFnvOffset);
  try {
    create_parts_file(tmp_, layout_, mask_, total_);
  } catch (const std::exception& e) {
    std::remove(tmp_.c_str());
    throw RuntimeFailure("cannot write particle file '" + path_ + "': " + e.what());
  }
}

ParticleFileWriter::~ParticleFileWriter() {
  if (!done_) std::remove(tmp_.c_str());
}

void ParticleFileWriter::append(const ParticleStore& rows) {
  auto same = rows.columns().size() == layout_.columns().size();
  for (std::size_t k = 0; same && k < rows.columns().size(); ++k)
    same = rows.columns()[k].name == layout_.columns()[k].name &&
           rows.columns()[k].type == layout_.columns()[k].type &&
           rows.columns()[k].flags == layout_.columns()[k].flags;
  if (!same || done_ || written_ + rows.size() > total_)
    throw RuntimeFailure("cannot write particle file '" + path_ +
                         "': internal: rows that do not fit the file (columns or count)");
  try {
    write_part_rows(tmp_, rows, mask_, written_, total_, hash_);
  } catch (const std::exception& e) {
    throw RuntimeFailure("cannot write particle file '" + path_ + "': " + e.what());
  }
  written_ += rows.size();
}

void ParticleFileWriter::commit() {
  if (done_ || written_ != total_)
    throw RuntimeFailure("cannot write particle file '" + path_ +
                         "': internal: " + std::to_string(written_) + " of " +
                         std::to_string(total_) + " rows written");
  try {
    finish_parts(tmp_, layout_, mask_, hash_);
  } catch (const std::exception& e) {
    throw RuntimeFailure("cannot write particle file '" + path_ + "': " + e.what());
  }
  done_ = true;
  commit_temp(tmp_, path_);
}

} // namespace sph
