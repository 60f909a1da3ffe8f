// Fig. 7: x_CG and y_CG against t, two panels above each other.
#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

bool plot_cg(const std::string& trajectory_csv, const std::string& out_dir,
             const std::string& basename, const std::string& title, std::string& error) {
  CgSeries cg;
  if (!read_cg_series(trajectory_csv, cg, error)) return false;
  if (!prepare_dir(out_dir, basename, error) || !need_gnuplot(error)) return false;

  OutputSet out;
  const std::string csv_tmp = out.add(join(out_dir, basename + ".csv"));
  const std::string png_tmp = out.add(join(out_dir, basename + ".png"));
  const std::string svg_tmp = out.add(join(out_dir, basename + ".svg"));

  std::string csv = "t,x_cg,y_cg\n";
  for (std::size_t i = 0; i < cg.t.size(); ++i) {
    csv += num(cg.t[i]) + "," + num(cg.x_cg[i]) + "," + num(cg.y_cg[i]) + "\n";
  }
  if (!write_text(csv_tmp, csv, error)) return false;

  const double t0 = cg.t.front(), t1 = cg.t.back();
  std::string b;
  b += "reset\nset datafile separator ','\n";
  b += "set multiplot layout 2,1";
  if (!title.empty()) b += " title " + q(title) + " font ',15'";
  b += "\n";
  b += "set grid back lt 1 lw 1 lc rgb '#dcdcdc'\nunset key\n";
  b += "set lmargin 12\nset rmargin 4\n";
  if (t1 > t0) b += "set xrange [" + num(t0) + ":" + num(t1) + "]\n";
  b += "set xlabel 't [s]'\n";
  b += "set title '(a) x_CG'\nset ylabel 'x_CG [m]'\n";
  b += "plot " + q(csv_tmp) + " skip 1 using 1:2 with lines lw 2 lc rgb '" + kLineColour +
       "' notitle\n";
  b += "set title '(b) y_CG'\nset ylabel 'y_CG [m]'\n";
  b += "plot " + q(csv_tmp) + " skip 1 using 1:3 with lines lw 2 lc rgb '" + kLineColour +
       "' notitle\n";
  b += "unset multiplot\n";

  return draw_and_commit(b, png_tmp, svg_tmp, join(out_dir, basename) + ".png", out, error);
}

}  // namespace snake::io
