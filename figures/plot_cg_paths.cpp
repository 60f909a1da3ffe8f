// The CG paths of several runs in the plane, with obstacle footprints and terrain heights.
#include <algorithm>
#include <cmath>

#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

bool plot_cg_paths(const std::vector<CgPathRun>& runs, const std::string& out_dir,
                   const std::string& basename, std::string& error,
                   const std::vector<PlotCircle>& obstacles, const std::string& title,
                   const std::vector<PlotTerrain>& terrain) {
  if (runs.empty()) {
    error = "plot_cg_paths: no runs to plot";
    return false;
  }
  std::vector<CgSeries> series(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!read_cg_series(runs[k].trajectory_csv, series[k], error)) return false;
  }
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const auto& c = obstacles[j];
    bool finite = std::isfinite(c.x) && std::isfinite(c.y);
    for (double v : c.polygon) finite = finite && std::isfinite(v);
    if (!finite || c.polygon.size() % 2 != 0 ||
        (c.polygon.empty() && !(std::isfinite(c.r) && c.r > 0))) {
      error = "plot_cg_paths: obstacle " + std::to_string(j + 1) +
              ": centre and radius must be finite, radius > 0";
      return false;
    }
  }
  if (!prepare_dir(out_dir, basename, error) || !need_gnuplot(error)) return false;

  OutputSet out;
  const std::string csv_tmp = out.add(join(out_dir, basename + ".csv"));
  const std::string png_tmp = out.add(join(out_dir, basename + ".png"));
  const std::string svg_tmp = out.add(join(out_dir, basename + ".svg"));

  // The data, and the box that holds every path and every obstacle.
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  auto grow = [&](double x, double y, double r) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x - r), x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r), y1 = std::max(y1, y + r);
  };
  std::string csv = "run,label,t,x_cg,y_cg\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::string label = runs[k].label;
    if (label.find_first_of(",\"\n\r") != std::string::npos) {
      std::string quoted = "\"";
      for (char c : label) {
        if (c == '"') quoted += '"';
        quoted += (c == '\n' || c == '\r') ? ' ' : c;
      }
      label = quoted + "\"";
    }
    const CgSeries& s = series[k];
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      csv += std::to_string(k + 1) + "," + label + "," + num(s.t[i]) + "," + num(s.x_cg[i]) + "," +
             num(s.y_cg[i]) + "\n";
      grow(s.x_cg[i], s.y_cg[i], 0.0);
    }
  }
  for (const auto& c : obstacles) {
    if (c.polygon.empty()) grow(c.x, c.y, c.r);
    for (std::size_t k = 0; k + 1 < c.polygon.size(); k += 2)
      grow(c.polygon[k], c.polygon[k + 1], 0.0);
  }
  if (!(x1 >= x0)) x0 = -1, x1 = 1, y0 = -1, y1 = 1;  // nothing finite: any box
  // Pad by 8 % and widen the shorter side so the data box has about the aspect ratio of
  // the plot area: with equal scales ("size ratio -1") the plot then fills the canvas.
  const double pad = 0.08 * std::max({x1 - x0, y1 - y0, 0.1});
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  const double aspect = 1.85;  // (1280 - margins) / (720 - margins, key and title)
  if ((x1 - x0) < aspect * (y1 - y0)) {
    const double grow_x = 0.5 * (aspect * (y1 - y0) - (x1 - x0));
    x0 -= grow_x, x1 += grow_x;
  } else {
    const double grow_y = 0.5 * ((x1 - x0) / aspect - (y1 - y0));
    y0 -= grow_y, y1 += grow_y;
  }
  if (!write_text(csv_tmp, csv, error)) return false;

  std::string b;
  b += "reset\nset datafile separator ','\n";
  if (!title.empty()) b += "set title " + q(title) + " font ',15'\n";
  b += "set size ratio -1\n";
  b += "set xrange [" + num(x0) + ":" + num(x1) + "]\nset yrange [" + num(y0) + ":" + num(y1) +
       "]\n";
  b += "set grid back lt 1 lw 1 lc rgb '#dcdcdc'\n";
  b += "set xlabel 'x_CG [m]'\nset ylabel 'y_CG [m]'\n";
  b += "set key top right box opaque samplen 2\n";
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const auto& c = obstacles[j];
    const std::string id = std::to_string(j + 1);
    if (c.polygon.size() >= 6) {
      b += "set object " + id + " polygon from " + num(c.polygon[0]) + "," + num(c.polygon[1]);
      for (std::size_t k = 2; k + 1 < c.polygon.size(); k += 2)
        b += " to " + num(c.polygon[k]) + "," + num(c.polygon[k + 1]);
      b += " to " + num(c.polygon[0]) + "," + num(c.polygon[1]) +
           " fc rgb '#c8c8c8' fs solid 1.0 border lc rgb '#606060' behind\n";
    } else {
      b += "set object " + id + " circle at " + num(c.x) + "," + num(c.y) + " size " + num(c.r) +
           " fc rgb '#c8c8c8' fs solid 1.0 border lc rgb '#606060' behind\n";
    }
    double top = c.polygon.empty() ? c.y + c.r : -INFINITY;
    for (std::size_t k = 1; k < c.polygon.size(); k += 2) top = std::max(top, c.polygon[k]);
    b += "set label " + id + " '" + id + "' at " + num(c.x) + "," + num(top) +
         " center offset 0,0.7 front tc rgb '#404040' font ',10'\n";
  }
  // Terrain as height colours: heightfield grids as an image, polygons as filled objects.
  double h0 = INFINITY, h1 = -INFINITY;
  for (const PlotTerrain& t : terrain) {
    for (double h : t.heights) h0 = std::min(h0, h), h1 = std::max(h1, h);
    for (double h : t.polygon_heights) h0 = std::min(h0, h), h1 = std::max(h1, h);
  }
  const bool has_terrain = h1 >= h0;
  bool has_grid = false;
  if (has_terrain) {
    if (!(h1 > h0)) h1 = h0 + 1e-3;
    b += "set palette defined (0 '#f3eee2', 0.5 '#c9b48a', 1 '#7a5a32')\n";
    b += "set cbrange [" + num(h0) + ":" + num(h1) + "]\nset cblabel 'terrain height [m]'\n";
    int id = 100000;
    for (const PlotTerrain& t : terrain)
      for (std::size_t k = 0; k < t.polygons.size() && k < t.polygon_heights.size(); ++k) {
        if (t.polygons[k].size() < 3) continue;
        b += "set object " + std::to_string(++id) + " polygon from ";
        for (std::size_t c = 0; c <= t.polygons[k].size(); ++c) {
          const auto& v = t.polygons[k][c % t.polygons[k].size()];
          b += (c ? " to " : "") + num(v.first) + "," + num(v.second);
        }
        b += " fc palette cb " + num(t.polygon_heights[k]) + " fs solid 1.0 noborder behind\n";
      }
    b += "$terrain << EOD\n";
    for (const PlotTerrain& t : terrain) {
      if (t.rows < 2 || t.cols < 2 || t.heights.size() != std::size_t(t.rows) * t.cols) continue;
      const int step =
          std::max(1, static_cast<int>(std::ceil(std::sqrt(t.rows * double(t.cols) / 60000.0))));
      for (int r = 0; r < t.rows; r += step) {
        for (int c = 0; c < t.cols; c += step)
          b += num(t.x0 + c * t.cell) + "," + num(t.y0 + r * t.cell) + "," +
               num(t.heights[std::size_t(r) * t.cols + c]) + "\n";
        b += "\n";
      }
      has_grid = true;
      break;  // gnuplot's image takes one regular grid; further grids are left out
    }
    b += "EOD\n";
  }
  b += "$ends << EOD\n";  // start x,y and end x,y of each run
  for (const auto& s : series) {
    b += num(s.x_cg.front()) + "," + num(s.y_cg.front()) + "," + num(s.x_cg.back()) + "," +
         num(s.y_cg.back()) + "\n";
  }
  b += "EOD\n";
  b += "plot ";
  if (has_grid) b += "$terrain using 1:2:3 with image notitle, \\\n  ";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    b += q(csv_tmp) + " skip 1 using ($1==" + std::to_string(k + 1) +
         " ? $4 : NaN):5 with lines lw 2 lc rgb '" + run_colour(k) + "' title " + q(runs[k].label) +
         ", \\\n  ";
  }
  b += "$ends using 1:2 with points pt 6 ps 1.6 lw 1.5 lc rgb 'black' title 'start', \\\n  ";
  b += "$ends using 3:4 with points pt 7 ps 1.3 lc rgb 'black' title 'end'";
  if (!obstacles.empty()) {
    b += ", \\\n  keyentry with boxes fs solid 1.0 border lc rgb '#606060' fc rgb '#c8c8c8' "
         "title 'obstacle'";
  }
  b += "\n";

  return draw_and_commit(b, png_tmp, svg_tmp, join(out_dir, basename) + ".png", out, error);
}

}  // namespace snake::io
