// The joint angles against their references, one panel per joint.
#include <array>

#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

}  // namespace

bool plot_joint_angles(const std::string& joints_csv, const std::string& out_dir,
                       const std::string& basename, const std::string& title, std::string& error) {
  CsvTable t;
  if (!read_csv_table(joints_csv, t, error)) return false;
  int it = 0;
  if (!need_column(t, joints_csv, "t", it, error)) return false;
  int nj = 0;
  while (t.column("alpha_h_" + std::to_string(nj + 1)) >= 0) ++nj;
  if (nj == 0 || t.rows.empty()) {
    error = joints_csv + ": no joints or no rows";
    return false;
  }
  std::vector<std::array<int, 4>> cols(static_cast<std::size_t>(nj));
  for (int j = 0; j < nj; ++j) {
    const std::string k = std::to_string(j + 1);
    const char* names[4] = {"alpha_h_", "alpha_h_ref_", "alpha_v_", "alpha_v_ref_"};
    for (int c = 0; c < 4; ++c)
      if (!need_column(t, joints_csv, names[c] + k,
                       cols[static_cast<std::size_t>(j)][static_cast<std::size_t>(c)], error))
        return false;
  }
  OutputSet out;
  FigureFiles f;
  if (!start_figure(out_dir, basename, out, f, error)) return false;
  std::string csv = "t";
  for (int j = 1; j <= nj; ++j) {
    const std::string k = std::to_string(j);
    csv += ",alpha_h_" + k + "_deg,alpha_h_ref_" + k + "_deg,alpha_v_" + k + "_deg,alpha_v_ref_" +
           k + "_deg";
  }
  csv += "\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    double v = 0.0;
    if (!number_at(t, joints_csv, r, it, v, error)) return false;
    csv += num(v);
    for (const auto& c4 : cols)
      for (int c : c4) {
        if (!number_at(t, joints_csv, r, c, v, error)) return false;
        csv += "," + num(v * kRadToDeg);
      }
    csv += "\n";
  }
  if (!write_text(f.csv, csv, error)) return false;
  // Panels in a grid with room above them for the title and the one key (never over a curve);
  // each panel's name is its own title (above its frame, off the data); t [s] under the
  // bottom panels.
  const int n_cols = nj > 4 ? 2 : 1, n_rows = (nj + n_cols - 1) / n_cols;
  std::string b = "reset\nset datafile separator ','\n";
  b += "set multiplot layout " + std::to_string(n_rows) + "," + std::to_string(n_cols) +
       (title.empty() ? std::string() : " title " + q(title) + " font ',15'") +
       " margins 0.07,0.98,0.07,0.89 spacing 0.07," + (n_rows > 4 ? "0.035" : "0.06") + "\n";
  b += "set grid back lt 1 lw 1 lc rgb '#dcdcdc'\n";
  b += "set ytics font ',9'\nset xtics font ',9'\n";
  for (int j = 0; j < nj; ++j) {
    const int c = 2 + 4 * j;  // 1-based gnuplot column of alpha_h_j
    const int row = j / n_cols;
    b += "set title 'joint " + std::to_string(j + 1) + " [deg]' font ',10' offset 0,-0.6\n";
    b += row == n_rows - 1 || j + n_cols >= nj
             ? "set xlabel 't [s]' font ',10' offset 0,0.5\nset format x '%g'\n"
             : "unset xlabel\nset format x ''\n";
    b += j == 0 ? "set key at screen 0.5, screen 0.935 center center horizontal samplen 2.5 "
                  "font ',10' opaque\n"
                : "unset key\n";
    b += "plot " + q(f.csv) + " skip 1 using 1:" + std::to_string(c) + " with lines lw 2 lc rgb '" +
         kLineColour + "' title " + (j == 0 ? q("alpha_h") : "''") +
         ", '' skip 1 using 1:" + std::to_string(c + 1) +
         " with lines dt 2 lw 1.5 lc rgb 'black' title " +
         (j == 0 ? q("alpha_h reference") : "''") + ", '' skip 1 using 1:" + std::to_string(c + 2) +
         " with lines lw 1.5 lc rgb '#d62728' title " + (j == 0 ? q("alpha_v") : "''") +
         ", '' skip 1 using 1:" + std::to_string(c + 3) +
         " with lines dt 3 lw 1 lc rgb '#d62728' title " +
         (j == 0 ? q("alpha_v reference") : "''") + "\n";
  }
  b += "unset multiplot\n";
  return draw_and_commit(b, f.png, f.svg, f.png_final, out, error);
}

}  // namespace snake::io
