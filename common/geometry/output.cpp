#include "common/geometry/output.hpp"
#include "common/core/text.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/fileutil.hpp"
#include "common/geometry/section_image.hpp"
#include "common/io/h5file.hpp"
#include "common/io/vtk_writer.hpp"
#include "common/scene/geometry_record.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>

namespace sph::geom {

namespace {

std::string jnum(double v, int prec = 10) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
std::string jstr(const std::string& s) {
  return quote_escaped(s);
}
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

} // namespace

OutputPaths output_paths(const std::string& particle_file) {
  std::filesystem::path p(particle_file);
  std::filesystem::path stem = p.parent_path() / p.stem();
  std::string s = stem.string();
  return {particle_file, s + ".scene.toml", s + ".foam.json", s + ".vtu", s + ".section.png"};
}

std::string foam_report_json(const Scene& scene, const Generation& g) {
  std::ostringstream o;
  o << "{\n  \"scene\": " << jstr(scene.name) << ",\n";
  o << "  \"particles\": " << g.count << ",\n";
  if (g.streamed) o << "  \"streamed\": true,\n";
  o << "  \"time_s\": " << jnum(g.seconds, 4) << ",\n";
  o << "  \"bodies\": [";
  for (std::size_t i = 0; i < g.bodies.size(); ++i) {
    const BodyResult& R = g.bodies[i];
    o << (i ? "," : "") << "\n    {\"name\": " << jstr(R.name)
      << ", \"material\": " << jstr(R.material)
      << ", \"lattice\": " << jstr(lattice_name(R.lattice.kind))
      << ", \"lattice_rotation_deg\": " << jnum(R.lattice.rotation * 180.0 / M_PI)
      << ", \"spacing_m\": " << jnum(R.spacing)
      << ", \"spacing_nominal_m\": " << jnum(R.spacing_nominal)
      << ", \"smoothing_length_m\": " << jnum(R.smoothing_length)
      << ", \"lattice_sites\": " << R.lattice_sites << ", \"particles\": " << R.particles
      << ", \"removed_by_cuts\": " << R.removed_by_cuts << ", \"mass_kg\": " << jnum(R.mass)
      << ", \"volume_m3\": " << jnum(R.volume)
      << ", \"particle_volume_m3\": " << jnum(double(R.lattice_sites) * R.lattice.vol_per_site)
      << ", \"foam\": " << (R.foam ? "true" : "false") << "}";
  }
  o << "\n  ],\n  \"foams\": [";
  bool first = true;
  for (const BodyResult& R : g.bodies) {
    if (!R.foam || !R.cut) continue;
    const FoamParams& f = *R.foam;
    const FoamCut& c = *R.cut;
    o << (first ? "" : ",") << "\n    {\n";
    first = false;
    o << "      \"body\": " << jstr(R.name) << ",\n";
    o << "      \"pore_diameter_m\": " << jnum(f.d) << ",\n";
    o << "      \"size_distribution\": " << jstr(distribution_name(f.dist)) << ",\n";
    o << "      \"size_spread\": " << jnum(f.spread) << ",\n";
    o << "      \"row_offset\": " << jstr(f.staggered ? "staggered" : "none") << ",\n";
    o << "      \"jitter\": " << jnum(f.jitter) << ",\n";
    o << "      \"seed\": " << f.seed << ",\n";
    o << "      \"alpha\": " << jnum(c.alpha, 17) << ",\n";
    o << "      \"alpha_solved\": " << (c.solved ? "true" : "false") << ",\n";
    o << "      \"mean_sphere_diameter_m\": " << jnum(f.d / c.alpha) << ",\n";
    o << "      \"target_relative_density\": " << (c.target ? jnum(*c.target) : "null") << ",\n";
    o << "      \"relative_density_count\": " << jnum(c.density_count) << ",\n";
    o << "      \"lattice_sites\": " << c.total << ",\n";
    o << "      \"particles\": " << c.kept << ",\n";
    o << "      \"kd_tree_passes\": " << c.tree_passes << ",\n";
    if (R.stats) {
      const FoamStats& s = *R.stats;
      o << "      \"relative_density_void_mc\": " << jnum(s.density_mc) << ",\n";
      o << "      \"relative_density_void_mc_stderr\": " << jnum(s.density_mc_stderr, 4) << ",\n";
      o << "      \"mc_samples\": " << s.mc_samples << ",\n";
      o << "      \"pores_in_body\": " << s.pores_in_body << ",\n";
      o << "      \"pores_cut_by_surface\": " << s.pores_cut_surface << ",\n";
      o << "      \"pore_diameter_mean_m\": " << jnum(s.pore_d_mean) << ",\n";
      o << "      \"pore_diameter_std_m\": " << jnum(s.pore_d_std) << ",\n";
      o << "      \"pore_diameter_min_m\": " << jnum(s.pore_d_min) << ",\n";
      o << "      \"pore_diameter_max_m\": " << jnum(s.pore_d_max) << ",\n";
      o << "      \"pore_size_histogram\": {\"edges_m\": [";
      for (std::size_t k = 0; k < s.hist_edges.size(); ++k)
        o << (k ? ", " : "") << jnum(s.hist_edges[k], 6);
      o << "], \"counts\": [";
      for (std::size_t k = 0; k < s.hist_counts.size(); ++k)
        o << (k ? ", " : "") << s.hist_counts[k];
      o << "]},\n";
      // The lattice's fields are null where they were not computed (a streamed generation).
      const bool ls = s.lattice_stats;
      auto lat = [&](const std::string& v) { return ls ? v : std::string("null"); };
      if (!ls)
        o << "      \"lattice_statistics\": \"not computed: the foam was generated in slabs "
             "(foamgen --stream)\",\n";
      o << "      \"void_sites\": " << lat(std::to_string(s.void_sites)) << ",\n";
      o << "      \"open_share\": " << lat(jnum(s.open_share, 6)) << ",\n";
      o << "      \"closed_void_regions\": " << lat(std::to_string(s.closed_voids)) << ",\n";
      o << "      \"open_share_pore_graph\": " << jnum(s.open_share_pores, 6) << ",\n";
      o << "      \"solid_pieces\": " << lat(std::to_string(s.solid_pieces)) << ",\n";
      o << "      \"largest_piece_share\": " << lat(jnum(s.largest_piece_share, 8)) << ",\n";
      o << "      \"holds_together\": " << lat(s.holds_together ? "true" : "false") << ",\n";
      o << "      \"wall_particles_median\": " << lat(jnum(s.wall_particles_median)) << ",\n";
      o << "      \"thin_wall_share\": " << lat(jnum(s.thin_wall_share, 6)) << ",\n";
      o << "      \"irregularity\": {\"nearest_neighbour_over_d\": {\"mean\": "
        << jnum(s.nn_mean, 4) << ", \"cv\": " << jnum(s.nn_cv, 4)
        << ", \"p05\": " << jnum(s.nn_p05, 4) << ", \"p50\": " << jnum(s.nn_p50, 4)
        << ", \"p95\": " << jnum(s.nn_p95, 4) << "}, \"windows\": " << s.windows
        << ", \"windows_per_pore\": " << jnum(s.windows_per_pore, 4)
        << ", \"window_diameter_over_d\": {\"mean\": " << jnum(s.window_mean, 4)
        << ", \"cv\": " << jnum(s.window_cv, 4) << ", \"p05\": " << jnum(s.window_p05, 4)
        << ", \"p95\": " << jnum(s.window_p95, 4) << "}, \"void_autocorrelation_at_pitch_uvw\": ["
        << jnum(s.void_corr_pitch[0], 4) << ", " << jnum(s.void_corr_pitch[1], 4) << ", "
        << jnum(s.void_corr_pitch[2], 4) << "], \"void_autocorrelation_at_two_pitches_uvw\": ["
        << jnum(s.void_corr_two_pitches[0], 4) << ", " << jnum(s.void_corr_two_pitches[1], 4)
        << ", " << jnum(s.void_corr_two_pitches[2], 4) << "]},\n";
      o << "      \"warnings\": [";
      for (std::size_t k = 0; k < s.warnings.size(); ++k)
        o << (k ? ", " : "") << jstr(s.warnings[k]);
      o << "],\n";
    }
    o << "      \"time_s\": {\"lattice\": " << jnum(R.seconds_lattice, 4)
      << ", \"pores\": " << jnum(R.seconds_foam, 4) << ", \"report\": " << jnum(R.seconds_stats, 4)
      << "}\n    }";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

std::string foam_summary(const Generation& g) {
  std::ostringstream o;
  for (const BodyResult& R : g.bodies) {
    o << "  body '" << R.name << "' (" << R.material << "): " << R.particles << " particles, "
      << fmt("%.4g", R.mass * 1e3) << " g, " << lattice_name(R.lattice.kind) << " "
      << fmt("%.4g", R.spacing * 1e3) << " mm";
    if (R.removed_by_cuts) o << ", " << R.removed_by_cuts << " cut away";
    o << "\n";
    if (!R.cut) continue;
    const FoamCut& c = *R.cut;
    o << "    foam: alpha " << fmt("%.5f", c.alpha) << (c.solved ? " (solved)" : " (given)")
      << ", relative density " << fmt("%.4f", c.density_count) << " by count";
    if (c.target) o << " (target " << fmt("%.4f", *c.target) << ")";
    if (R.stats) {
      const FoamStats& s = *R.stats;
      o << ", " << fmt("%.4f", s.density_mc) << " +- " << fmt("%.4f", s.density_mc_stderr)
        << " by void volume\n";
      o << "    pores: " << s.pores_in_body << " (" << s.pores_cut_surface
        << " cut by the surface), "
        << "diameter " << fmt("%.4g", s.pore_d_mean * 1e3) << " +- "
        << fmt("%.3g", s.pore_d_std * 1e3) << " mm";
      if (s.lattice_stats)
        o << "; open share " << fmt("%.3f", s.open_share) << "; largest solid piece "
          << fmt("%.4f", s.largest_piece_share) << " ("
          << (s.holds_together ? "holds together" : "DOES NOT hold together") << "); walls "
          << fmt("%.0f", s.wall_particles_median) << " particles across\n";
      else
        o << "; open share by the pore graph " << fmt("%.3f", s.open_share_pores)
          << " (lattice connectivity and walls not computed in slabs)\n";
      o << "    arrangement: nearest pore " << fmt("%.3f", s.nn_mean) << " d (cv "
        << fmt("%.3f", s.nn_cv) << "), " << fmt("%.2f", s.windows_per_pore)
        << " windows per pore of " << fmt("%.3f", s.window_mean) << " d (cv "
        << fmt("%.3f", s.window_cv) << "); void correlation at one pitch u/v/w "
        << fmt("%.2f", s.void_corr_pitch[0]) << "/" << fmt("%.2f", s.void_corr_pitch[1]) << "/"
        << fmt("%.2f", s.void_corr_pitch[2]) << ", at two "
        << fmt("%.2f", s.void_corr_two_pitches[0]) << "/" << fmt("%.2f", s.void_corr_two_pitches[1])
        << "/" << fmt("%.2f", s.void_corr_two_pitches[2]) << "\n";
    } else {
      o << "\n";
    }
  }
  o << "  " << g.count << " particles in " << fmt("%.2f", g.seconds) << " s"
    << (g.streamed ? " (in slabs)" : "") << "\n";
  return o.str();
}

std::optional<Image> section_picture(const Generation& g) {
  const Rgb black = colours::black;
  std::vector<std::vector<Image>> rows;
  double m_per_px = 0; // of the first row, for the scale bar
  std::vector<std::string> names;
  for (const BodyResult& R : g.bodies) {
    if (!R.cut || R.lattice.size() == 0) continue;
    const std::vector<std::uint8_t>& cls = R.stats ? R.stats->site_class : R.cut->removed;
    int px = section_scale(R.lattice, 640);
    if (rows.empty()) m_per_px = R.lattice.dx / px;
    names.push_back(R.name);
    // Through the body's centre (a layer of pore centres, the pore lattice being centred on the
    // body) and half a pore pitch off it (between pore layers, where an open foam's struts
    // run), normal to the body's 3rd frame axis; and half a pitch off centre normal to its 2nd.
    double half = 0.5 * R.foam->d;
    const std::string d2 = fmt("%.3g", half * 1e3) + " mm";
    rows.push_back(
        {captioned(section_image(R.lattice, cls, 2, px, 0.0), R.name + ": x-y, z = centre"),
         captioned(section_image(R.lattice, cls, 2, px, half), "x-y, z = centre + " + d2),
         captioned(section_image(R.lattice, cls, 1, px, half), "x-z, y = centre + " + d2)});
  }
  if (rows.empty()) return std::nullopt;
  Image panels = compose(rows, 12);
  // Title above, legend and scale bar below.
  Image head(panels.width(), 36);
  std::string title = "foam sections (the body's frame axes, right and up): ";
  for (std::size_t k = 0; k < names.size(); ++k)
    title += (k ? ", " : "") + names[k];
  head.text(12, 12, title, black, 2);
  Image foot(panels.width(), 40);
  int x = 12;
  const std::pair<Rgb, const char*> keys[3] = {{kSolidRGB, "solid"},
                                               {kOpenVoidRGB, "void open to the outside"},
                                               {kClosedVoidRGB, "closed void"}};
  for (const auto& [rgb, label] : keys) {
    foot.fill_rect(x, 10, x + 20, 28, rgb);
    foot.text(x + 26, 12, label, black, 2);
    x += 26 + 12 * static_cast<int>(std::string(label).size()) + 24;
  }
  // Scale bar: the largest of 1, 2, 5 x 10^k mm up to a fifth of the width.
  const double max_m = 0.2 * panels.width() * m_per_px;
  double bar = 1e-6;
  for (double dec = 1e-6; dec < 1; dec *= 10)
    for (double f : {1.0, 2.0, 5.0})
      if (f * dec <= max_m) bar = f * dec;
  const int bar_px = static_cast<int>(std::lround(bar / m_per_px));
  foot.fill_rect(x, 16, x + bar_px, 22, black);
  foot.fill_rect(x, 10, x + 2, 28, black);
  foot.fill_rect(x + bar_px - 2, 10, x + bar_px, 28, black);
  foot.text(x + bar_px + 8, 12, fmt("%g", bar * 1e3) + " mm", black, 2);
  return compose({{head}, {panels}, {foot}}, 0);
}

bool write_section_picture(const std::string& path, const Generation& g) {
  const std::optional<Image> img = section_picture(g);
  if (!img) return false;
  write_png(path, *img);
  return true;
}

OutputPaths write_outputs(const Scene& scene, Generation& g, const std::string& particle_file,
                          const std::string& producer) {
  OutputPaths P = output_paths(particle_file);
  std::filesystem::path dir = std::filesystem::path(particle_file).parent_path();
  if (!dir.empty()) make_dirs(dir.string());
  g.store.meta.scene_toml = scene.resolved_toml();
  g.store.meta.geometry = geometry_record(scene);
  g.store.meta.producer = producer;
  // Stage every file under its temporary name; rename them all only when all are written.
  std::vector<std::pair<std::string, std::string>> staged; // (tmp, final)
  auto stage = [&](const std::string& final_path) {
    std::string t = temp_name(final_path);
    staged.emplace_back(t, final_path);
    return t;
  };
  try {
    write_particles(stage(P.particles), g.store);
    write_text_atomic(stage(P.scene), g.store.meta.scene_toml);
    write_text_atomic(stage(P.report), foam_report_json(scene, g));
    write_vtu(stage(P.vtu), g.store);
    std::string png_tmp = stage(P.png);
    if (!write_section_picture(png_tmp, g)) {
      staged.pop_back();
      P.png.clear();
    }
    for (const auto& [t, f] : staged)
      commit_temp(t, f);
  } catch (...) {
    std::error_code ec;
    for (const auto& [t, f] : staged)
      std::filesystem::remove(t, ec);
    throw;
  }
  return P;
}

OutputPaths write_outputs_streamed(const Scene& scene, Generation& g,
                                   const std::string& particle_file, const std::string& producer,
                                   const StreamOptions& so, const GenerateOptions& opt) {
  const Comm& comm = so.comm;
  const bool lead = comm.rank() == 0;
  OutputPaths P = output_paths(particle_file);
  P.vtu.clear();
  P.png.clear();
  std::vector<std::pair<std::string, std::string>> staged; // (tmp, final), on rank 0
  auto stage = [&](const std::string& final_path) {
    std::string t = temp_name(final_path);
    staged.emplace_back(t, final_path);
    return t;
  };
  // One process: the rows go to the file slab by slab. Several ranks: each keeps its share
  // and they write it in turn (write_particles_parts), as sphsolve's ranks do.
  std::unique_ptr<ParticleFileWriter> file;
  ParticleStore part;
  std::uint64_t total = 0;
  StreamSink sink;
  sink.begin = [&](const ParticleStore& layout, std::uint64_t n) {
    std::filesystem::path dir = std::filesystem::path(particle_file).parent_path();
    if (lead && !dir.empty()) make_dirs(dir.string());
    comm.barrier();
    ParticleStore meta = layout;
    meta.meta.scene_toml = scene.resolved_toml();
    meta.meta.geometry = geometry_record(scene);
    meta.meta.producer = producer;
    total = n;
    if (!comm.distributed()) {
      file = std::make_unique<ParticleFileWriter>(stage(P.particles), meta, total);
    } else {
      part = std::move(meta);
      part.set_next_id(0);
    }
  };
  sink.rows = [&](const ParticleStore& rows) {
    if (file)
      file->append(rows);
    else
      part.append(rows);
  };
  try {
    g = generate_streamed(scene, sink, so, opt);
    g.store.meta.scene_toml = scene.resolved_toml();
    g.store.meta.geometry = geometry_record(scene);
    g.store.meta.producer = producer;
    if (file) {
      file->commit();
    } else {
      // This rank's rows follow those of the ranks before it; ids are the file's row numbers.
      std::uint64_t first = 0;
      const std::uint64_t mine = part.size();
      std::vector<char> b(sizeof mine);
      std::memcpy(b.data(), &mine, sizeof mine);
      const auto all = comm.allgather(b);
      for (int r = 0; r < comm.rank(); ++r) {
        std::uint64_t n = 0;
        std::memcpy(&n, all[std::size_t(r)].data(), sizeof n);
        first += n;
      }
      std::uint64_t* id = part.u64(col::id);
      for (std::uint64_t i = 0; i < mine; ++i)
        id[i] = first + i;
      part.set_next_id(total);
      // Every rank writes to rank 0's staged name.
      std::string tmp = lead ? stage(P.particles) : std::string();
      std::uint64_t len = tmp.size();
      comm.broadcast(&len, sizeof len);
      tmp.resize(len);
      comm.broadcast(tmp.data(), len);
      write_particles_parts(tmp, part, first, total, comm);
    }
    if (lead) {
      write_text_atomic(stage(P.scene), g.store.meta.scene_toml);
      write_text_atomic(stage(P.report), foam_report_json(scene, g));
      for (const auto& [t, f] : staged)
        commit_temp(t, f);
    }
    comm.barrier();
  } catch (...) {
    file.reset();
    std::error_code ec;
    for (const auto& [t, f] : staged)
      std::filesystem::remove(t, ec);
    throw;
  }
  return P;
}

} // namespace sph::geom
