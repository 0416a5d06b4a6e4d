#include "common/analysis/unfold.hpp"

#include "common/core/columns.hpp"
#include "common/io/h5file.hpp"

#include <array>
#include <cstdint>

namespace sph {

namespace {
// Column triples along x, y, z; `mirror` ones are positions (2 p - v), the others vectors (-v).
struct Triple {
  const char* c[3];
  bool mirror;
};
const Triple kTriples[] = {{{col::x, col::y, col::z}, true},
                           {{col::x0, col::y0, col::z0}, true},
                           {{col::xr, col::yr, col::zr}, true},
                           {{col::vx, col::vy, col::vz}, false}};
// Off-diagonal stress components and the two axes each mixes.
struct Shear {
  const char* name;
  int a, b;
};
const Shear kShear[] = {{col::sxy, 0, 1}, {col::sxz, 0, 2}, {col::syz, 1, 2}};
} // namespace

ParticleStore unfold_symmetry(const ParticleStore& ps, const RunSpec& run) {
  const int sm = run.symmetry_mask();
  ParticleStore out = ps;
  if (!sm || ps.size() == 0) return out;
  const std::uint64_t n = ps.size();
  for (int m = 1; m < 8; ++m) {
    if (m & ~sm) continue;
    ParticleStore img = ps;
    for (const Triple& t : kTriples)
      for (int a = 0; a < 3; ++a) {
        if (!(m >> a & 1) || !img.has(t.c[a]) || img.column(t.c[a]).type != ColumnType::f64)
          continue;
        double* v = img.f64(t.c[a]);
        const double p2 = 2.0 * run.symmetry_point[a];
        for (std::uint64_t i = 0; i < n; ++i)
          v[i] = t.mirror ? p2 - v[i] : -v[i];
      }
    for (const Shear& s : kShear) {
      if (!(((m >> s.a) ^ (m >> s.b)) & 1) || !img.has(s.name)) continue;
      double* v = img.f64(s.name);
      for (std::uint64_t i = 0; i < n; ++i)
        v[i] = -v[i];
    }
    const std::uint64_t n0 = out.size();
    out.append(img);
    if (out.has(col::id)) {
      std::uint64_t* id = out.u64(col::id);
      const std::uint64_t* src = ps.u64(col::id);
      for (std::uint64_t i = 0; i < n; ++i)
        id[n0 + i] = src[i] | std::uint64_t(m) << 61;
    }
  }
  return out;
}

bool stored_symmetry(const ParticleStore& ps, RunSpec& run) {
  if (ps.meta.scene_toml.empty()) return false;
  try {
    Scene sc = parse_scene(ps.meta.scene_toml, "scene stored in the state");
    run = sc.run;
    return run.any_symmetry();
  } catch (const std::exception&) {
    return false; // an old or foreign scene: taken as it is
  }
}

ParticleStore read_state(const std::string& path) {
  ParticleStore ps = read_particles(path);
  RunSpec run;
  if (!stored_symmetry(ps, run)) return ps;
  return unfold_symmetry(ps, run);
}

} // namespace sph
