// Every obstacle's force along the direction of travel against t, as 0.1 s interval means,
// one panel per obstacle.
#include <algorithm>
#include <map>

#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

bool plot_propulsion(const std::string& contacts_csv, double dir_x, double dir_y,
                     const std::string& out_dir, const std::string& basename,
                     const std::string& title, std::string& error) {
  CsvTable t;
  if (!read_csv_table(contacts_csv, t, error)) return false;
  int it, itg, inx, iny, ifn, ifx, ify;
  if (!need_column(t, contacts_csv, "t", it, error) ||
      !need_column(t, contacts_csv, "target", itg, error) ||
      !need_column(t, contacts_csv, "nx", inx, error) ||
      !need_column(t, contacts_csv, "ny", iny, error) ||
      !need_column(t, contacts_csv, "fn", ifn, error) ||
      !need_column(t, contacts_csv, "ft_x", ifx, error) ||
      !need_column(t, contacts_csv, "ft_y", ify, error))
    return false;
  // Force along dir per (t, obstacle); rows of one t are consecutive.
  std::vector<double> times;
  std::map<int, std::map<std::size_t, double>> force;  // obstacle -> time index -> N
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    double tv, nx, ny, fn, fx, fy;
    if (!number_at(t, contacts_csv, r, it, tv, error) ||
        !number_at(t, contacts_csv, r, inx, nx, error) ||
        !number_at(t, contacts_csv, r, iny, ny, error) ||
        !number_at(t, contacts_csv, r, ifn, fn, error) ||
        !number_at(t, contacts_csv, r, ifx, fx, error) ||
        !number_at(t, contacts_csv, r, ify, fy, error))
      return false;
    if (times.empty() || tv != times.back()) times.push_back(tv);
    const int j = obstacle_number(t.rows[r][static_cast<std::size_t>(itg)]);
    if (j <= 0) continue;
    force[j][times.size() - 1] += (fn * nx + fx) * dir_x + (fn * ny + fy) * dir_y;
  }
  // Interval means over kInterval: the sampled forces are spiky (impacts, stick-slip), their
  // means over 0.1 s show the propulsion; each obstacle gets its own panel and colour.
  constexpr double kInterval = 0.1;  // [s]
  const double t0 = times.empty() ? 0.0 : times.front();
  const std::size_t n_bins =
      times.empty() ? 0 : std::size_t((times.back() - t0) / kInterval + 1e-9) + 1;
  std::vector<int> samples(n_bins, 0);
  for (double tv : times)
    ++samples[std::min(n_bins - 1, std::size_t((tv - t0) / kInterval + 1e-9))];
  std::map<int, std::vector<double>> mean;  // obstacle -> bin -> mean N
  for (const auto& [j, m] : force) {
    std::vector<double>& v = mean[j];
    v.assign(n_bins, 0.0);
    for (const auto& [k, F] : m)
      v[std::min(n_bins - 1, std::size_t((times[k] - t0) / kInterval + 1e-9))] += F;
    for (std::size_t b = 0; b < n_bins; ++b) v[b] /= std::max(samples[b], 1);
  }
  OutputSet out;
  FigureFiles f;
  if (!start_figure(out_dir, basename, out, f, error)) return false;
  std::string csv = "t";  // the interval's centre [s], then each obstacle's mean force [N]
  for (const auto& [j, m] : force) csv += ",obstacle_" + std::to_string(j);
  csv += "\n";
  for (std::size_t b = 0; b < n_bins; ++b) {
    csv += num(t0 + (double(b) + 0.5) * kInterval);
    for (const auto& [j, v] : mean) csv += "," + num(v[b]);
    csv += "\n";
  }
  if (!write_text(f.csv, csv, error)) return false;
  // Ten distinct colours (matplotlib's tab10), one per obstacle.
  static const char* kColours[10] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                     "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  std::string b = "reset\nset datafile separator ','\n";
  if (force.empty()) {
    b += title_line(title) + "set grid back lt 1 lw 1 lc rgb '#dcdcdc'\nset xlabel 't [s]'\n";
    b += "set ylabel 'force along the direction of travel [N]'\n";
    b += "set label 1 'no obstacle contacts' at graph 0.5, graph 0.5 center front tc rgb '#808080' "
         "font ',16'\n";
    b += "plot [" + num(times.empty() ? 0.0 : times.front()) + ":" +
         num(times.empty() ? 1.0 : std::max(times.back(), times.front() + 1e-3)) +
         "] 0 notitle lc rgb '#dcdcdc'\n";
  } else {
    const int n = int(force.size()), cols = n > 5 ? 2 : 1, rows = (n + cols - 1) / cols;
    b += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) +
         " columnsfirst" + (title.empty() ? std::string() : " title " + q(title) + " font ',14'") +
         " margins 0.08,0.98,0.08,0.9 spacing 0.07,0.045\n";
    b += "set grid back lt 1 lw 1 lc rgb '#dcdcdc'\nset ytics font ',9'\nset xtics font ',9'\n";
    b += "set label 99 'mean force along the direction of travel over " + num(kInterval) +
         " s intervals [N]' at screen 0.5, screen 0.935 center font ',11'\n";
    b += "set xrange [" + num(t0) + ":" + num(t0 + double(n_bins) * kInterval) + "]\n";
    b += "set style fill solid 0.6 noborder\nset boxwidth " + num(kInterval) + " absolute\n";
    int k = 0;
    for (const auto& [j, m] : force) {
      const bool bottom = (k % rows) == rows - 1 || k == n - 1;
      b += bottom ? "set xlabel 't [s]' font ',10' offset 0,0.5\nset format x '%g'\n"
                  : "unset xlabel\nset format x ''\n";
      b += "set title 'obstacle " + std::to_string(j) + "' font ',10' offset 0,-0.7\n";
      b += "plot " + q(f.csv) + " skip 1 using 1:" + std::to_string(k + 2) +
           " with boxes lc rgb '" + kColours[k % 10] +
           "' notitle, 0 with lines lc rgb '#404040' "
           "notitle\n";
      if (k == 0) b += "unset label 99\n";
      ++k;
    }
    b += "unset multiplot\n";
  }
  return draw_and_commit(b, f.png, f.svg, f.png_final, out, error);
}

}  // namespace snake::io
