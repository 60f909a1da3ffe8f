// Each source's propulsive impulse along the direction of travel, as bars.
#include <fstream>
#include <nlohmann/json.hpp>

#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

bool plot_propulsion_impulse(const std::string& summary_json, const std::string& out_dir,
                             const std::string& basename, const std::string& title,
                             std::string& error) {
  std::ifstream in(summary_json, std::ios::binary);
  if (!in) {
    error = summary_json + ": no such file or cannot open it";
    return false;
  }
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    error = summary_json + ": invalid JSON: " + e.what();
    return false;
  }
  const nlohmann::json* src = nullptr;
  if (s.contains("propulsion") && s["propulsion"].contains("sources") &&
      s["propulsion"]["sources"].is_array())
    src = &s["propulsion"]["sources"];
  if (src == nullptr) {
    error = summary_json + ": no propulsion.sources";
    return false;
  }
  OutputSet out;
  FigureFiles f;
  if (!start_figure(out_dir, basename, out, f, error)) return false;
  std::string csv = "source,impulse_along_travel,share\n";
  std::string labels;
  int k = 0;
  for (const auto& e : *src) {
    const std::string name = e.value("source", std::string("?"));
    csv += name + "," + num(e.value("impulse_along_travel", 0.0)) + "," +
           num(e.value("share", 0.0)) + "\n";
    labels += (k ? ", " : "") + q(name == "ground" ? "ground" : name.substr(name.find('_') + 1)) +
              " " + std::to_string(k);
    ++k;
  }
  if (!write_text(f.csv, csv, error)) return false;
  std::string b = "reset\nset datafile separator ','\n" + title_line(title);
  b += "set grid back ytics lt 1 lw 1 lc rgb '#dcdcdc'\n";
  b += "set xlabel 'source (ground, obstacle number)'\nset ylabel 'impulse along the direction of "
       "travel [N s]'\n";
  b += "set xtics (" + labels + ")\nset xrange [-0.6:" + num(k - 0.4) + "]\n";
  b += "set style fill solid 0.9 border lc rgb '#404040'\nset boxwidth 0.7\nunset key\n";
  b += "set xzeroaxis lt 1 lc rgb 'black'\n";
  b += "plot " + q(f.csv) +
       " skip 1 using 0:2:($2 >= 0 ? 0x2ca02c : 0xd62728) with boxes lc rgb variable\n";
  return draw_and_commit(b, f.png, f.svg, f.png_final, out, error);
}

}  // namespace snake::io
