#include "common/analysis/plot_csv.hpp"

#include "common/analysis/image.hpp"
#include "common/analysis/pictures.hpp"
#include "common/core/error.hpp"
#include "common/core/fileutil.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <vector>

namespace sph {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ','))
    out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back(); // a trailing empty cell
  return out;
}
} // namespace

void plot_csv(const std::string& csv, const std::string& png, const CsvPlotOptions& opt) {
  std::stringstream in(read_text(csv));
  std::string line;
  if (!std::getline(in, line)) throw InputError(csv + ": empty CSV file");
  auto head = split(line);
  auto col = [&](const std::string& name) {
    auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw InputError(csv + ": no column '" + name + "'");
    return std::size_t(it - head.begin());
  };
  const std::size_t cx = col(opt.x), cy = col(opt.y);
  const bool with_err = !opt.err.empty();
  if (with_err && opt.logy) throw InputError(csv + ": error bars need a linear y axis");
  const std::size_t ce = with_err ? col(opt.err) : cy;
  std::vector<std::array<double, 3>> pts;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    auto cells = split(line);
    if (cells.size() <= std::max({cx, cy, ce}))
      throw InputError(csv + ": row " + std::to_string(row) + " is short");
    char* e1 = nullptr;
    char* e2 = nullptr;
    double x = std::strtod(cells[cx].c_str(), &e1), y = std::strtod(cells[cy].c_str(), &e2);
    if (e1 == cells[cx].c_str() || e2 == cells[cy].c_str() || !std::isfinite(x) ||
        !std::isfinite(y))
      throw InputError(csv + ": row " + std::to_string(row) + ": non-numeric value");
    if ((opt.logx && x <= 0) || (opt.logy && y <= 0))
      throw InputError(csv + ": row " + std::to_string(row) + ": value <= 0 on a log axis");
    double err = std::numeric_limits<double>::quiet_NaN();
    if (with_err && !cells[ce].empty()) {
      char* e3 = nullptr;
      err = std::strtod(cells[ce].c_str(), &e3);
      if (e3 == cells[ce].c_str() || err < 0)
        throw InputError(csv + ": row " + std::to_string(row) + ": column '" + opt.err +
                         "' is not a non-negative number: '" + cells[ce] + "'");
    }
    pts.push_back({opt.logx ? std::log10(x) : x, opt.logy ? std::log10(y) : y, err});
  }
  if (pts.empty()) throw InputError(csv + ": no data rows");
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
  });
  Series s;
  s.name = opt.y;
  for (auto& [x, y, e] : pts) {
    s.x.push_back(x), s.y.push_back(y);
    if (with_err) s.err.push_back(e);
  }
  PlotOptions po;
  po.title = opt.title;
  po.xlabel = opt.logx ? "log10 " + opt.xlabel : opt.xlabel;
  po.ylabel = opt.logy ? "log10 " + opt.ylabel : opt.ylabel;
  write_png(png, line_plot({s}, po));
}

} // namespace sph
