// Tests of the HDF5 particle file: bit-for-bit round trip, atomic writes, and rejection of
// missing, truncated, corrupt, newer-schema and non-finite files with clear messages.
#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/fileutil.hpp"
#include "common/io/h5file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph;

namespace {

class TempDir {
public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("sph_io_" + std::to_string(::getpid()) + "_" +
                                         info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

private:
  fs::path path_;
};

/// A store with every column type, awkward values and non-sequential ids.
ParticleStore sample_store(std::uint64_t n = 2000) {
  ParticleStore ps;
  for (const char* c : {col::x, col::y, col::z})
    ps.add(c, ColumnType::f64, kPersist, "m");
  ps.add(col::vx, ColumnType::f64, kPersist, "m/s");
  ps.add(col::mass, ColumnType::f64, kPersist, "kg");
  ps.add(col::body, ColumnType::i32, kPersist, "1");
  ps.add(col::failed, ColumnType::u8, kPersist, "1");
  ps.add("tag", ColumnType::u64, kWrite, "1");
  ps.add("ckpt_only", ColumnType::f64, kCheckpoint, "J");
  ps.add(col::p, ColumnType::f64, kScratch, "Pa");
  ps.resize(n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double* x = ps.f64(col::x);
  double* y = ps.f64(col::y);
  double* z = ps.f64(col::z);
  double* vx = ps.f64(col::vx);
  double* m = ps.f64(col::mass);
  auto* b = ps.i32(col::body);
  auto* f = ps.u8(col::failed);
  auto* t = ps.u64("tag");
  double* ck = ps.f64("ckpt_only");
  for (std::uint64_t i = 0; i < n; ++i) {
    x[i] = u(rng) * 1e-2;
    y[i] = u(rng) * 1e300;
    z[i] = std::ldexp(u(rng), -1070); // subnormal
    vx[i] = (i % 7 == 0) ? -0.0 : u(rng) * 3900.0;
    m[i] = std::abs(u(rng)) * 1e-9 + std::numeric_limits<double>::denorm_min();
    b[i] = static_cast<std::int32_t>(rng());
    f[i] = static_cast<std::uint8_t>(i % 256);
    t[i] = rng() | (1ull << 63);
    ck[i] = u(rng);
  }
  // Non-sequential ids, as after sorting.
  std::vector<std::uint64_t> perm(n);
  for (std::uint64_t i = 0; i < n; ++i)
    perm[i] = (i * 7919) % n;
  ps.permute(perm);
  ps.set_next_id(n + 12345);
  ps.meta.time = 1.2345678901234567e-6;
  ps.meta.step = 9876543210LL;
  ps.meta.body_names = {"projectile", "bumper1", "", "backwall with spaces"};
  ps.meta.material_names = {"Al2017-T4", "Al2024-T3"};
  ps.meta.scene_toml = "[scene]\nname = \"bumper-hole\"  # é ü \n[run]\nend_time = \"20 us\"\n";
  ps.meta.producer = "foamgen 0.1.0";
  return ps;
}

template <class E, class F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no exception";
  return "";
}

void expect_same(const ParticleStore& a, const ParticleStore& b, unsigned mask) {
  std::vector<const ParticleStore::Column*> want;
  for (const auto& c : a.columns())
    if ((c.flags & mask) || c.name == col::id) want.push_back(&c);
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(b.columns().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    const auto& ca = *want[i];
    const auto& cb = b.columns()[i];
    EXPECT_EQ(cb.name, ca.name);
    EXPECT_EQ(cb.type, ca.type) << ca.name;
    EXPECT_EQ(cb.flags, ca.flags) << ca.name;
    EXPECT_EQ(cb.unit, ca.unit) << ca.name;
    bool same = std::visit(
        [&](const auto& va) {
          using V = std::decay_t<decltype(va)>;
          const auto& vb = std::get<V>(cb.data);
          return va.size() == vb.size() &&
                 (va.empty() || std::memcmp(va.data(), vb.data(), va.size() * sizeof(va[0])) == 0);
        },
        ca.data);
    EXPECT_TRUE(same) << "column " << ca.name << " differs";
  }
  EXPECT_EQ(b.next_id(), a.next_id());
  EXPECT_EQ(std::memcmp(&b.meta.time, &a.meta.time, sizeof(double)), 0);
  EXPECT_EQ(b.meta.step, a.meta.step);
  EXPECT_EQ(b.meta.body_names, a.meta.body_names);
  EXPECT_EQ(b.meta.material_names, a.meta.material_names);
  EXPECT_EQ(b.meta.scene_toml, a.meta.scene_toml);
  EXPECT_EQ(b.meta.producer, a.meta.producer);
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void spit(const std::string& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

/// Byte offset of a contiguous dataset's raw data in the file.
haddr_t data_offset(const std::string& file, const char* ds) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  haddr_t off = H5Dget_offset(d);
  H5Dclose(d);
  H5Fclose(f);
  return off;
}

/// Opens a written file read-write to tamper with it; closes on destruction.
struct Tamper {
  hid_t f;
  explicit Tamper(const std::string& file) {
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    f = H5Fopen(file.c_str(), H5F_ACC_RDWR, fapl);
    H5Pclose(fapl);
    EXPECT_GE(f, 0);
  }
  ~Tamper() { H5Fclose(f); }
  void set_int_attr(const char* name, int v) {
    hid_t a = H5Aopen(f, name, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT, &v);
    H5Aclose(a);
  }
  void add_dataset(const char* path, hid_t type, int rank, const hsize_t* dims) {
    hid_t sp = H5Screate_simple(rank, dims, nullptr);
    hid_t d = H5Dcreate2(f, path, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(d);
    H5Sclose(sp);
  }
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

} // namespace

TEST(H5File, RoundTripBitForBit) {
  TempDir dir;
  ParticleStore ps = sample_store();
  std::string f = dir.file("p.h5");
  write_particles(f, ps);
  ParticleStore back = read_particles(f);
  expect_same(ps, back, kWrite);
  // ids preserved in order
  for (std::uint64_t i = 0; i < ps.size(); ++i)
    ASSERT_EQ(back.u64(col::id)[i], ps.u64(col::id)[i]);
  EXPECT_FALSE(back.has("ckpt_only"));
  EXPECT_FALSE(back.has(col::p));
  // A second round trip is identical too (flags and units carried).
  write_particles(f, back);
  expect_same(back, read_particles(f), kWrite);
  // No temporary left behind.
  int files = 0;
  for (auto& e : fs::directory_iterator(dir.path()))
    (void)e, ++files;
  EXPECT_EQ(files, 1);
}

TEST(H5File, CheckpointMaskSelectsColumns) {
  TempDir dir;
  ParticleStore ps = sample_store(100);
  std::string f = dir.file("c.h5");
  write_particles(f, ps, kCheckpoint);
  ParticleStore back = read_particles(f);
  expect_same(ps, back, kCheckpoint);
  EXPECT_TRUE(back.has("ckpt_only"));
  EXPECT_FALSE(back.has("tag"));
}

TEST(H5File, EmptyStoreAndEmptyStrings) {
  TempDir dir;
  ParticleStore ps;
  for (const char* c : {col::x, col::y, col::z, col::mass})
    ps.add(c, ColumnType::f64, kPersist, "m");
  std::string f = dir.file("e.h5");
  write_particles(f, ps);
  ParticleStore back = read_particles(f);
  expect_same(ps, back, kWrite);
  EXPECT_EQ(back.size(), 0u);
}

TEST(H5File, RequiredColumnsOnWrite) {
  TempDir dir;
  ParticleStore ps;
  ps.add(col::x, ColumnType::f64, kPersist);
  std::string f = dir.file("r.h5");
  auto msg = error_of<RuntimeFailure>([&] { write_particles(f, ps); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "'y'")) << msg;
  EXPECT_FALSE(fs::exists(f));
}

TEST(H5File, WriteIntoMissingDirectoryLeavesNothing) {
  TempDir dir;
  std::string f = dir.file("no/such/dir/p.h5");
  auto msg = error_of<RuntimeFailure>([&] { write_particles(f, sample_store(10)); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_FALSE(fs::exists(f));
  EXPECT_FALSE(fs::exists(temp_name(f)));
}

TEST(H5File, FailedWriteKeepsOldFile) {
  TempDir dir;
  std::string f = dir.file("p.h5");
  ParticleStore old = sample_store(50);
  write_particles(f, old);
  std::string before = slurp(f);
  // Block the temporary name with a directory: HDF5 cannot create the file.
  fs::create_directories(temp_name(f));
  ParticleStore other = sample_store(70);
  auto msg = error_of<RuntimeFailure>([&] { write_particles(f, other); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_EQ(slurp(f), before);
  expect_same(old, read_particles(f), kWrite);
}

TEST(H5File, MissingFile) {
  TempDir dir;
  std::string f = dir.file("missing.h5");
  auto msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "does not exist")) << msg;
}

TEST(H5File, NotHdf5) {
  TempDir dir;
  std::string f = dir.file("text.h5");
  spit(f, "this is not an HDF5 file\n");
  auto msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "not an HDF5 file")) << msg;
  spit(f, "");
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
}

TEST(H5File, TruncatedFile) {
  TempDir dir;
  std::string f = dir.file("p.h5");
  write_particles(f, sample_store());
  std::string all = slurp(f);
  for (std::size_t len :
       {all.size() / 2, all.size() - 1, std::size_t(600), std::size_t(100), std::size_t(9)}) {
    spit(f, all.substr(0, len));
    auto msg = error_of<InputError>([&] { read_particles(f); });
    EXPECT_TRUE(contains(msg, f)) << len << ": " << msg;
  }
}

TEST(H5File, CorruptDataDetectedByChecksum) {
  TempDir dir;
  std::string f = dir.file("p.h5");
  write_particles(f, sample_store());
  std::string all = slurp(f);
  haddr_t off = data_offset(f, "/particles/x");
  ASSERT_NE(off, HADDR_UNDEF);
  std::string bad = all;
  bad[off + 8 * 100 + 3] ^= 0x5a;
  spit(f, bad);
  auto msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "/particles/x")) << msg;
  EXPECT_TRUE(contains(msg, "checksum")) << msg;

  // Bytes flipped in the middle of the file.
  bad = all;
  for (std::size_t i = all.size() / 2; i < all.size() / 2 + 16; ++i)
    bad[i] ^= 0xff;
  spit(f, bad);
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "checksum")) << msg;
}

TEST(H5File, SingleByteFlipsNeverCrashOrLie) {
  // Flip one byte at many places (metadata included): each read must either fail with an
  // InputError or return exactly the original data (the byte was unused).
  TempDir dir;
  std::string f = dir.file("p.h5");
  ParticleStore ps = sample_store(64);
  write_particles(f, ps);
  std::string all = slurp(f);
  int failed = 0, same = 0;
  for (std::size_t pos = 0; pos < all.size(); pos += (pos < 4096 ? 7 : 97)) {
    std::string bad = all;
    bad[pos] = static_cast<char>(bad[pos] ^ 0x10);
    spit(f, bad);
    try {
      ParticleStore back = read_particles(f);
      expect_same(ps, back, kWrite);
      if (::testing::Test::HasFailure()) {
        ADD_FAILURE() << "flip at byte " << pos << " was read back as different data";
        return;
      }
      ++same;
    } catch (const InputError& e) {
      ++failed;
      ASSERT_TRUE(contains(e.what(), f)) << e.what();
    }
  }
  EXPECT_GT(failed, 0);
  std::printf("byte flips: %d rejected, %d harmless\n", failed, same);
}

TEST(H5File, NonFiniteValueNamed) {
  TempDir dir;
  std::string f = dir.file("nan.h5");
  ParticleStore ps = sample_store(100);
  ps.f64(col::vx)[17] = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t id = ps.u64(col::id)[17];
  write_particles(f, ps);
  auto msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "vx")) << msg;
  EXPECT_TRUE(contains(msg, "index 17")) << msg;
  EXPECT_TRUE(contains(msg, "id " + std::to_string(id))) << msg;
  EXPECT_TRUE(contains(msg, "nan")) << msg;

  ps.f64(col::vx)[17] = 0.0;
  ps.f64(col::mass)[3] = -std::numeric_limits<double>::infinity();
  write_particles(f, ps);
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, "mass")) << msg;
  EXPECT_TRUE(contains(msg, "index 3")) << msg;
  EXPECT_TRUE(contains(msg, "inf")) << msg;
}

TEST(H5File, SchemaChecks) {
  TempDir dir;
  std::string f = dir.file("s.h5");
  write_particles(f, sample_store(10));
  { Tamper(f).set_int_attr("schema_version", 2); }
  auto msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "schema_version 2")) << msg;
  EXPECT_TRUE(contains(msg, "newer")) << msg;

  { Tamper(f).set_int_attr("schema_version", 0); }
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, "unknown schema_version 0")) << msg;

  // An HDF5 file of another kind.
  std::string g = dir.file("other.h5");
  hid_t h = H5Fcreate(g.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(h);
  msg = error_of<InputError>([&] { read_particles(g); });
  EXPECT_TRUE(contains(msg, g)) << msg;
  EXPECT_TRUE(contains(msg, "not a sphfoam particle file")) << msg;
}

TEST(H5File, DatasetShapeTypeAndPresence) {
  TempDir dir;
  std::string f = dir.file("d.h5");
  auto fresh = [&] { write_particles(f, sample_store(10)); };

  fresh();
  {
    hsize_t d = 11;
    Tamper(f).add_dataset("/particles/extra", H5T_IEEE_F64LE, 1, &d);
  }
  auto msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, "/particles/extra")) << msg;
  EXPECT_TRUE(contains(msg, "11 entries")) << msg;

  fresh();
  {
    hsize_t d = 10;
    Tamper(f).add_dataset("/particles/single", H5T_IEEE_F32LE, 1, &d);
  }
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, "/particles/single")) << msg;
  EXPECT_TRUE(contains(msg, "unsupported dtype")) << msg;

  fresh();
  {
    hsize_t d[2] = {10, 3};
    Tamper(f).add_dataset("/particles/matrix", H5T_IEEE_F64LE, 2, d);
  }
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, "/particles/matrix")) << msg;
  EXPECT_TRUE(contains(msg, "1-D")) << msg;

  fresh();
  {
    hsize_t d = 10;
    Tamper(f).add_dataset("/particles/nosum", H5T_IEEE_F64LE, 1, &d);
  }
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, "/particles/nosum")) << msg;
  EXPECT_TRUE(contains(msg, "checksum")) << msg;

  fresh();
  { H5Ldelete(Tamper(f).f, "/particles/mass", H5P_DEFAULT); }
  msg = error_of<InputError>([&] { read_particles(f); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "/particles/mass is missing")) << msg;
}

TEST(H5File, ReadableByH5dump) {
  if (std::system("command -v h5dump >/dev/null 2>&1") != 0) GTEST_SKIP() << "no h5dump";
  TempDir dir;
  std::string f = dir.file("p.h5");
  write_particles(f, sample_store(5));
  std::string out = dir.file("dump.txt");
  ASSERT_EQ(std::system(("h5dump '" + f + "' > '" + out + "' 2>&1").c_str()), 0);
  std::string dump = slurp(out);
  EXPECT_TRUE(contains(dump, "sphfoam-particles"));
  EXPECT_TRUE(contains(dump, "DATASET \"x\""));
  EXPECT_TRUE(contains(dump, "H5T_IEEE_F64LE"));
  EXPECT_TRUE(contains(dump, "H5T_STD_U64LE"));
  EXPECT_TRUE(contains(dump, "H5T_STD_I32LE"));
  EXPECT_TRUE(contains(dump, "H5T_STD_U8LE"));
  EXPECT_TRUE(contains(dump, "bumper-hole"));
  EXPECT_TRUE(contains(dump, "projectile"));
}

TEST(H5File, Fnv1aKnownValues) {
  // Reference values of 64-bit FNV-1a.
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ull);
}

TEST(H5File, NextIdNeverBelowStoredIds) {
  TempDir dir;
  std::string f = dir.file("n.h5");
  ParticleStore ps = sample_store(10);
  ps.u64(col::id)[4] = 1000000;
  ps.set_next_id(20);
  write_particles(f, ps);
  ParticleStore back = read_particles(f);
  EXPECT_EQ(back.next_id(), 1000001u);
  EXPECT_EQ(back.u64(col::id)[4], 1000000u);
}

// The MPI writer and reader (docs/mpi.md, "Files") on one rank: the file made in parts (created at
// its final size, rows written into it, checksums stored afterwards) reads back as write_particles'
// does, with every checksum right; the share reader reads every row of it and checks as
// read_particles. Several ranks: tests/mpi/ranks.sh.
TEST(H5File, WrittenInPartsReadsAsAWholeWrite) {
  TempDir dir;
  const Comm one;
  for (unsigned mask : {unsigned(kWrite), unsigned(kWrite | kCheckpoint)}) {
    ParticleStore ps = sample_store(1500);
    std::string f = dir.file("parts.h5"), w = dir.file("whole.h5");
    write_particles_parts(f, ps, 0, ps.size(), one, mask);
    write_particles(w, ps, mask);
    ParticleStore back = read_particles(f);
    expect_same(ps, back, mask);
    expect_same(read_particles(w), back, mask);
    EXPECT_EQ(back.next_id(), ps.next_id());
    EXPECT_EQ(back.meta.body_names, ps.meta.body_names);
    EXPECT_EQ(back.meta.step, ps.meta.step);
    std::uint64_t first = 99;
    ParticleStore share = read_particles_share(f, one, &first);
    EXPECT_EQ(first, 0u);
    expect_same(back, share, mask);
    EXPECT_EQ(share.next_id(), back.next_id());
  }
  ParticleStore empty;
  for (const char* c : {col::x, col::y, col::z, col::mass})
    empty.add(c, ColumnType::f64, kPersist, "m");
  write_particles_parts(dir.file("e.h5"), empty, 0, 0, one, kWrite);
  EXPECT_EQ(read_particles_share(dir.file("e.h5"), one).size(), 0u);
  // No temporary left behind.
  for (auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

// foamgen --stream's writer: rows appended in slabs of uneven sizes give the file of one whole
// write (same values, checksums, metadata and next_id); an unfinished writer leaves nothing.
TEST(H5File, WriterInSlabsReadsAsAWholeWrite) {
  TempDir dir;
  ParticleStore ps = sample_store(1500);
  ps.meta.body_names = {"a", "b"};
  ps.meta.step = 7;
  auto rows = [&](std::uint64_t a, std::uint64_t b) {
    ParticleStore part = ps;
    std::vector<std::uint8_t> in(ps.size(), 0);
    for (std::uint64_t i = a; i < b; ++i)
      in[i] = 1;
    part.keep(in);
    return part;
  };
  const std::string f = dir.file("slabs.h5"), w = dir.file("whole.h5");
  {
    ParticleFileWriter out(f, rows(0, 0), ps.size());
    for (auto [a, b] : {std::pair<std::uint64_t, std::uint64_t>{0, 1},
                        {1, 700},
                        {700, 700},
                        {700, 1499},
                        {1499, 1500}})
      out.append(rows(a, b));
    EXPECT_FALSE(fs::exists(f)); // under its temporary name until commit
    out.commit();
  }
  write_particles(w, ps);
  ParticleStore back = read_particles(f);
  expect_same(ps, back, kWrite);
  expect_same(read_particles(w), back, kWrite);
  EXPECT_EQ(back.next_id(), ps.next_id());
  EXPECT_EQ(back.meta.body_names, ps.meta.body_names);
  EXPECT_EQ(back.meta.step, 7);
  // Too few rows: commit refuses; too many or other columns: append refuses; the writer then
  // removes its temporary and the old file stays.
  const std::string before = slurp(f);
  {
    ParticleFileWriter out(f, ps, ps.size());
    out.append(rows(0, 10));
    EXPECT_TRUE(contains(error_of<RuntimeFailure>([&] { out.commit(); }), "10 of 1500"));
  }
  {
    ParticleFileWriter out(f, ps, 5);
    EXPECT_TRUE(contains(error_of<RuntimeFailure>([&] { out.append(rows(0, 6)); }), f));
    ParticleStore other = rows(0, 2);
    other.add("extra", ColumnType::f64, kWrite);
    EXPECT_TRUE(contains(error_of<RuntimeFailure>([&] { out.append(other); }), "columns"));
  }
  EXPECT_EQ(slurp(f), before);
  for (auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(H5File, ShareReaderChecksTheChecksums) {
  TempDir dir;
  std::string f = dir.file("p.h5");
  write_particles(f, sample_store());
  std::string bad = slurp(f);
  haddr_t off = data_offset(f, "/particles/x");
  ASSERT_NE(off, HADDR_UNDEF);
  bad[off + 8 * 1900 + 2] ^= 0x01;
  spit(f, bad);
  auto msg = error_of<InputError>([&] { read_particles_share(f, Comm()); });
  EXPECT_TRUE(contains(msg, f)) << msg;
  EXPECT_TRUE(contains(msg, "/particles/x: checksum mismatch")) << msg;
}
