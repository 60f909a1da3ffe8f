// The contact timeline: one row per link, three lanes (rear ground, front ground, obstacles).
#include <algorithm>
#include <map>

#include "figures/plot.hpp"
#include "figures/plot_common.hpp"

namespace snake::io {
using namespace plot_detail;

namespace {

// Timeline colours (colour-blind safe "tab10" subset).
constexpr const char* kStickColour = "#1f77b4";
constexpr const char* kSlipColour = "#ff7f0e";
constexpr const char* kClosedColour = "#a0a0a0";
constexpr const char* kObstacleColour = "#2ca02c";

}  // namespace

bool plot_contact_timeline(const std::string& events_csv, int n_links, int n_obstacles,
                           double t_end, const std::string& out_dir, const std::string& basename,
                           std::string& error) {
  std::vector<ContactEvent> events;
  if (!read_events(events_csv, events, error)) return false;
  int max_link = 0;
  for (const auto& e : events) {
    max_link = std::max(max_link, e.link);
    const int j = obstacle_number(e.target);
    if (n_links > 0 && e.link > n_links) {
      error = events_csv + ": an event on link " + std::to_string(e.link) + " but the snake has " +
              std::to_string(n_links) + " links";
      return false;
    }
    if (n_obstacles >= 0 && j > n_obstacles) {
      error = events_csv + ": an event on " + e.target + " but the scene has " +
              std::to_string(n_obstacles) + " obstacles";
      return false;
    }
  }
  const int n = n_links > 0 ? n_links : std::max(max_link, 1);
  const auto intervals = contact_intervals(events, t_end);
  double t_max = t_end;
  for (const auto& iv : intervals) t_max = std::max(t_max, iv.t_end);
  if (!(t_max > 0)) t_max = 1.0;
  if (!prepare_dir(out_dir, basename, error) || !need_gnuplot(error)) return false;

  OutputSet out;
  const std::string csv_tmp = out.add(join(out_dir, basename + ".csv"));
  const std::string png_tmp = out.add(join(out_dir, basename + ".png"));
  const std::string svg_tmp = out.add(join(out_dir, basename + ".svg"));

  std::string csv = "link,target,state,t_begin,t_end\n";
  for (const auto& iv : intervals) {
    csv += std::to_string(iv.link) + "," + iv.target + "," + iv.state + "," + num(iv.t_begin) +
           "," + num(iv.t_end) + "\n";
  }
  if (!write_text(csv_tmp, csv, error)) return false;

  // Lanes inside the row of link i (row height 1): centre offsets and half heights.
  auto lane = [](const std::string& target) {
    if (target == "ground_rear") return -0.27;
    if (target == "ground_front") return 0.0;
    return 0.27;
  };
  constexpr double kHalf = 0.11;
  // One datablock per colour: x_mid,y,x_lo,x_hi,y_lo,y_hi for boxxyerror.
  std::map<std::string, std::string> blocks;  // "stick", "slip", "contact", "obstacle"
  std::string impacts, labels;
  for (const auto& iv : intervals) {
    const double y = iv.link + lane(iv.target);
    if (iv.state == "impact") {
      impacts += num(iv.t_begin) + "," + num(y) + "\n";
      continue;
    }
    const bool obstacle = obstacle_number(iv.target) > 0;
    const std::string key = obstacle ? "obstacle" : iv.state;
    blocks[key] += num(0.5 * (iv.t_begin + iv.t_end)) + "," + num(y) + "," + num(iv.t_begin) + "," +
                   num(iv.t_end) + "," + num(y - kHalf) + "," + num(y + kHalf) + "\n";
    if (obstacle && iv.t_end - iv.t_begin >= 0.012 * t_max) {
      labels += num(0.5 * (iv.t_begin + iv.t_end)) + "," + num(y) + "," +
                std::to_string(obstacle_number(iv.target)) + "\n";
    }
  }

  std::string b;
  b += "reset\nset datafile separator ','\n";
  for (const auto& [key, rows] : blocks) b += "$" + key + " << EOD\n" + rows + "EOD\n";
  if (!impacts.empty()) b += "$impacts << EOD\n" + impacts + "EOD\n";
  if (!labels.empty()) b += "$labels << EOD\n" + labels + "EOD\n";
  b += "set title 'Contacts per link (lanes, bottom to top: rear sphere on the ground, "
       "front sphere on the ground, obstacles)'\n";
  b += "set xlabel 't [s]'\nset ylabel 'link'\n";
  b += "set xrange [0:" + num(t_max) + "]\n";
  b += "set yrange [0.5:" + num(n + 0.5) + "]\n";
  b += n <= 24 ? "set ytics 1 nomirror\n" : "set ytics nomirror\n";
  b += "set grid back xtics noytics lt 1 lw 1 lc rgb '#dcdcdc'\n";
  for (int i = 1; i < n; ++i) {  // a line between the rows of two links
    b += "set arrow from graph 0, first " + num(i + 0.5) + " to graph 1, first " + num(i + 0.5) +
         " nohead back lt 1 lw 1 lc rgb '#b4b4b4'\n";
  }
  b += "set bmargin 6\nset key at screen 0.5, screen 0.012 center bottom horizontal maxrows 1 "
       "samplen 1.5 width 2\n";
  b += "set style fill solid 1.0 noborder\n";
  if (intervals.empty()) {
    b += "set label 1 'no contact events' at graph 0.5, graph 0.5 center front tc rgb "
         "'#808080' font ',16'\n";
  }
  b += "plot NaN notitle";
  struct Layer {
    const char* key;
    const char* colour;
    const char* title;
  };
  const Layer layers[] = {{"stick", kStickColour, "ground: stick"},
                          {"slip", kSlipColour, "ground: slip"},
                          {"contact", kClosedColour, "ground: closed (no stick/slip event)"},
                          {"obstacle", kObstacleColour, "obstacle (label: its number)"}};
  for (const auto& layer : layers) {
    if (blocks.count(layer.key) == 0) continue;
    b += ", \\\n  $" + std::string(layer.key) + " using 1:2:3:4:5:6 with boxxyerror fc rgb '" +
         layer.colour + "' title '" + layer.title + "'";
  }
  if (!labels.empty()) {
    b += ", \\\n  $labels using 1:2:3 with labels tc rgb 'white' font ',9' notitle";
  }
  if (!impacts.empty()) {
    b += ", \\\n  $impacts using 1:2 with points pt 7 ps 0.6 lc rgb 'black' title 'impact'";
  }
  b += "\n";

  return draw_and_commit(b, png_tmp, svg_tmp, join(out_dir, basename) + ".png", out, error);
}

}  // namespace snake::io
