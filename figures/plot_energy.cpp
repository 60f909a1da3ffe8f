// The energy ledger against t.
#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

bool plot_energy(const std::string& energy_csv, const std::string& out_dir,
                 const std::string& basename, const std::string& title, std::string& error) {
  CsvTable t;
  if (!read_csv_table(energy_csv, t, error)) return false;
  const char* names[] = {"t",
                         "kinetic",
                         "potential",
                         "actuator_work",
                         "actuator_energy",
                         "friction_loss",
                         "impact_loss",
                         "balance_error"};
  int c[8];
  for (int k = 0; k < 8; ++k)
    if (!need_column(t, energy_csv, names[k], c[k], error)) return false;
  if (t.rows.empty()) {
    error = energy_csv + ": no rows";
    return false;
  }
  OutputSet out;
  FigureFiles f;
  if (!start_figure(out_dir, basename, out, f, error)) return false;
  std::string csv =
      "t,mechanical_change,actuator_work,actuator_energy,friction_loss,impact_loss,balance_error\n";
  double E0 = 0.0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    double v[8];
    for (int k = 0; k < 8; ++k)
      if (!number_at(t, energy_csv, r, c[k], v[k], error)) return false;
    if (r == 0) E0 = v[1] + v[2];
    csv += num(v[0]) + "," + num(v[1] + v[2] - E0) + "," + num(v[3]) + "," + num(v[4]) + "," +
           num(v[5]) + "," + num(v[6]) + "," + num(v[7]) + "\n";
  }
  if (!write_text(f.csv, csv, error)) return false;
  // Two panels when the run is long enough: the whole run, and from t = 1 s on, so that the
  // start transient (the snake settling and the gait ramping up) does not set the scale.
  double t_end = 0.0;
  number_at(t, energy_csv, t.rows.size() - 1, c[0], t_end, error);
  const bool second = t_end > 2.0;
  const std::string curves =
      q(f.csv) +
      " skip 1 using 1:3 with lines lw 2 lc rgb '#1f4e99' title 'work of the joint torques "
      "(actuator_work)', \\\n"
      "  '' skip 1 using 1:4 with lines dt 2 lw 1.5 lc rgb '#1f4e99' title 'energy the actuators "
      "spent, integral of sum |tau rate| (actuator_energy)', \\\n"
      "  '' skip 1 using 1:5 with lines lw 2 lc rgb '#ff7f0e' title 'lost to friction "
      "(friction_loss)', \\\n"
      "  '' skip 1 using 1:6 with lines lw 2 lc rgb '#9467bd' title 'lost in impacts "
      "(impact_loss)', \\\n"
      "  '' skip 1 using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'kinetic + potential, change "
      "since t = 0', \\\n"
      "  '' skip 1 using 1:7 with lines lw 2 lc rgb '#d62728' title 'balance error (ideally 0)'\n";
  std::string b = "reset\nset datafile separator ','\n";
  b += "set grid back lt 1 lw 1 lc rgb '#dcdcdc'\nset xlabel 't [s]'\nset ylabel 'energy [J]'\n";
  if (second) {
    b += "set multiplot layout 2,1" +
         (title.empty() ? std::string() : " title " + q(title) + " font ',14'") + "\n";
    b += "set key below maxrows 2 samplen 2 font ',9'\nset title 'whole run' font ',10'\n";
    b += "plot " + curves;
    b += "unset key\nset title 'from t = 1 s (after the start transient)' font ',10'\n";
    b += "set xrange [1:" + num(t_end) + "]\nplot " + curves + "unset multiplot\n";
  } else {
    b += title_line(title) + "set key top left box opaque samplen 2 font ',9'\nplot " + curves;
  }
  return draw_and_commit(b, f.png, f.svg, f.png_final, out, error);
}

}  // namespace snake::io
