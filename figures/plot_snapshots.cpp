// Fig. 6: rendered snapshots composed into a grid with their labels.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "base/png_header.hpp"
#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;
namespace fs = std::filesystem;

bool compose_snapshots(const std::vector<Snapshot>& snapshots, const std::string& out_png,
                       const std::string& out_vector, std::string& error) {
  if (snapshots.empty()) {
    error = "compose_snapshots: no snapshots";
    return false;
  }
  std::vector<std::pair<int, int>> sizes;
  for (const auto& s : snapshots) {
    PngHeader png;
    if (!read_png_header(s.png_path, png, error) || !gnuplot_path_ok(s.png_path, error)) {
      return false;
    }
    sizes.emplace_back(png.width, png.height);
  }
  const std::string ext = fs::path(out_vector).extension().string();
  if (ext != ".pdf" && ext != ".svg") {
    error = out_vector + ": the vector output must end in .pdf or .svg";
    return false;
  }
  for (const auto* p : {&out_png, &out_vector}) {
    const fs::path parent = fs::path(*p).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec)) {
      fs::create_directories(parent, ec);
      if (ec) {
        error = parent.string() + ": cannot create the output folder: " + ec.message();
        return false;
      }
    }
    if (!gnuplot_path_ok(*p, error)) return false;
  }
  if (!need_gnuplot(error)) return false;

  OutputSet out;
  const std::string png_tmp = out.add(out_png);
  const std::string vec_tmp = out.add(out_vector);

  // Layout in pixels: cells of the first image's size with a label band under each image,
  // a gap around and between the cells.
  const int n = static_cast<int>(snapshots.size());
  bool axes = false;
  for (const auto& s : snapshots) axes = axes || s.has_extent;
  // With axes the snapshots stand in one column (a figure one paper column wide), else in a
  // grid.
  const int cols = axes ? 1 : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  const int w = sizes[0].first, h = sizes[0].second;
  const int gap = std::max(8, w / 100);
  // With axes the font is 2.8 % of the figure's width (7 pt when it is printed 8.5 cm wide),
  // and the margins for the tick labels follow it.
  const int font_px = axes ? std::max(12, int(0.028 * (w + 2 * gap))) : 0;
  const int lm = axes ? int(5.0 * font_px) : 0;         // y tick labels and "y [m]" [px]
  const int tick_band = axes ? int(3.4 * font_px) : 0;  // x tick labels and "x [m]"
  const int band = std::max(std::max(44, h / 9), int(1.8 * font_px)) + tick_band;
  const int width = cols * (lm + w) + (cols + 1) * gap;
  const int height = rows * (h + band) + (rows + 1) * gap;
  const int label_px = axes ? font_px : std::max(12, band * 2 / 5);

  std::string b;
  b += "reset\nset multiplot\nunset border\nunset tics\nunset key\n";
  for (int k = 0; k < n; ++k) {
    const int c = k % cols, r = k / cols;
    const double left = gap + c * (lm + w + gap) + lm;
    const double top = gap + r * (h + band + gap);  // from the top edge [px]
    auto sx = [&](double px) { return num(px / width); };
    auto sy = [&](double px_from_top) { return num(1.0 - px_from_top / height); };
    b += "set lmargin at screen " + sx(left) + "\nset rmargin at screen " + sx(left + w) +
         "\nset tmargin at screen " + sy(top) + "\nset bmargin at screen " + sy(top + h) + "\n";
    const Snapshot& sn = snapshots[k];
    b += "set label 1 " + q(sn.label) + " at screen " + sx(left + 0.5 * w) + ", screen " +
         sy(top + h + tick_band + 0.5 * (band - tick_band)) + " center font ',@FONT@'\n";
    if (sn.has_extent) {  // metres on both axes, the image stretched over its rectangle
      const double x0 = sn.extent[0], x1 = sn.extent[1], y0 = sn.extent[2], y1 = sn.extent[3];
      b += "set border 15 lw 1\nset tics out nomirror scale 0.6 font ',@FONT@'\n";
      // (y's name as a label left of its tick labels: with the margins set by hand, gnuplot's
      // ylabel lands on them)
      b += "set xlabel 'x [m]' font ',@FONT@' offset 0,-1.1\nset label 2 'y [m]' at graph -0.11, "
           "graph 0.5 center rotate font ',@FONT@'\nset xtics offset 0,0.2\n";
      b += "set xrange [" + num(x0) + ":" + num(x1) + "]\nset yrange [" + num(y0) + ":" + num(y1) +
           "]\n";
      b += "plot " + q(sn.png_path) + " binary filetype=png dx=" + num((x1 - x0) / sizes[k].first) +
           " dy=" + num((y1 - y0) / sizes[k].second) + " origin=(" + num(x0) + "," + num(y0) +
           ") with rgbimage notitle\n";
      b += "unset border\nunset tics\nunset xlabel\nunset label 2\n";
    } else {
      b += "set xrange [-0.5:" + num(sizes[k].first - 0.5) +
           "]\nset yrange [-0.5:" + num(sizes[k].second - 0.5) + "]\n";
      b += "plot " + q(sn.png_path) + " binary filetype=png with rgbimage notitle\n";
    }
    b += "unset label 1\n";
  }
  b += "unset multiplot\n";
  auto with_font = [&](double size) {
    std::string s = b;
    const std::string f = num(std::round(size * 10) / 10);
    for (std::size_t at; (at = s.find("@FONT@")) != std::string::npos;) s.replace(at, 6, f);
    return s;
  };

  const std::string size = std::to_string(width) + "," + std::to_string(height);
  std::string script;
  script += "set terminal pngcairo size " + size + " noenhanced font '" + kFont + "'\n";
  script += "set output " + q(png_tmp) + "\n" + with_font(label_px) + "set output\n";
  if (ext == ".pdf") {
    // 16 cm wide (a two-column paper figure); fonts scale with the page, as in the PNG.
    const double width_cm = 16.0, height_cm = width_cm * height / width;
    const double points_per_px = width_cm / 2.54 * 72.0 / width;
    script += "set terminal pdfcairo size " + num(width_cm) + "cm," + num(height_cm) +
              "cm noenhanced font 'Sans,8'\n";
    script +=
        "set output " + q(vec_tmp) + "\n" + with_font(label_px * points_per_px) + "set output\n";
  } else {
    script += "set terminal svg size " + size + " noenhanced font '" + kFont +
              "' background rgb 'white'\n";
    script += "set output " + q(vec_tmp) + "\n" + with_font(label_px) + "set output\n";
  }
  std::string gp_error;
  if (!run_gnuplot(script, gp_error)) {
    error = out_png + ": " + gp_error;
    return false;
  }
  return out.commit(error);
}

}  // namespace snake::io
