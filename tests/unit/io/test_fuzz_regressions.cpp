// Inputs the particle-file fuzzer (tests/fuzz/fuzz_particles.cpp) once crashed on, kept in
// tests/fuzz/regressions/particles-*: reading each must succeed or fail with sph::InputError,
// never crash. And what the fix changed: the writer keeps /particles' links in the checksummed
// object header, so a flipped byte there is caught by HDF5's metadata checksum.
#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/io/h5file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph;

namespace {
fs::path regressions() {
  return fs::path(SPH_SOURCE_DIR) / "tests/fuzz/regressions";
}

std::string temp_copy(const fs::path& from, const std::string& tag) {
  fs::path to =
      fs::temp_directory_path() / ("sph_fuzzreg_" + std::to_string(::getpid()) + "_" + tag + ".h5");
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  return to.string();
}
} // namespace

TEST(IoFuzzRegressions, EveryStoredInputReadsOrIsAnInputError) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(regressions())) {
    if (e.path().filename().string().rfind("particles-", 0) != 0) continue;
    ++n;
    const std::string p = temp_copy(e.path(), std::to_string(n));
    try {
      (void)read_particles(p);
    } catch (const InputError& x) {
      EXPECT_NE(std::string(x.what()).find(p), std::string::npos) << x.what();
    } catch (const std::exception& x) {
      ADD_FAILURE() << e.path() << ": escaped " << typeid(x).name() << ": " << x.what();
    }
    std::remove(p.c_str());
  }
  EXPECT_GE(n, 1);
}

// Found by fuzz_particles: a file with many columns (links in HDF5's dense storage, a fractal
// heap HDF5 does not checksum) whose link heap was zeroed crashed HDF5 1.10 inside H5Literate
// (iterating by creation order builds a link table whose release frees garbage). Now: an
// InputError naming the group.
TEST(IoFuzzRegressions, ZeroedDenseLinkHeapIsAnInputError) {
  const std::string p = temp_copy(regressions() / "particles-dense-link-heap-zeroed.h5", "dense");
  try {
    (void)read_particles(p);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/particles"), std::string::npos) << e.what();
  }
  std::remove(p.c_str());
}

// Files written now keep the links compact (in the object header): many columns still read back
// in creation order, and flipping any byte of the file never crashes and never reads silently
// different values.
TEST(IoFuzzRegressions, ManyColumnsStayCompactAndInOrder) {
  ParticleStore ps;
  for (const char* c : {col::x, col::y, col::z, col::mass})
    ps.add(c, ColumnType::f64, kWrite, "m");
  for (int k = 0; k < 40; ++k)
    ps.add("c" + std::to_string(39 - k), ColumnType::f64, kWrite, "1");
  ps.resize(3);
  for (auto& c : ps.columns())
    if (c.type == ColumnType::f64)
      for (auto& v : std::get<ColumnVec<double>>(c.data))
        v = 1.5;
  const std::string p =
      (fs::temp_directory_path() / ("sph_fuzzreg_" + std::to_string(::getpid()) + "_many.h5"))
          .string();
  write_particles(p, ps, kWrite);
  ParticleStore back = read_particles(p);
  ASSERT_EQ(back.columns().size(), ps.columns().size());
  for (std::size_t k = 0; k < ps.columns().size(); ++k)
    EXPECT_EQ(back.columns()[k].name, ps.columns()[k].name) << k;

  std::ifstream in(p, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  const std::string bytes = o.str();
  int rejected = 0;
  for (std::size_t at = 0; at < bytes.size(); at += 29) {
    std::string b = bytes;
    b[at] = char(b[at] ^ 0x5a);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
    try {
      ParticleStore r = read_particles(p);
      ASSERT_EQ(r.size(), ps.size()) << "byte " << at;
      for (const auto& c : ps.columns()) {
        if (c.type != ColumnType::f64) continue;
        EXPECT_EQ(std::get<ColumnVec<double>>(r.column(c.name).data),
                  std::get<ColumnVec<double>>(c.data))
            << "byte " << at << " changed column " << c.name << " silently";
      }
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 0);
  std::remove(p.c_str());
}
