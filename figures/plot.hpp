// Figures of a run, drawn with gnuplot (figures/gnuplot.hpp): the paper's Fig. 7 (x_CG and y_CG
// against t), the CG path in the plane, a contact timeline, and Fig. 6 (four snapshots in a
// 2x2 grid). Every figure is written as PNG (pngcairo, 1280x720 unless said otherwise) and
// as a vector file, with the plotted data beside it as CSV.
//
// All functions return false with `error` set (naming the file at fault) on failure. Outputs
// are written under temporary names and renamed into place only when every file of the
// figure is complete: a failure never leaves a half-written file under a final name.
// `out_dir` is created when missing. `basename` is the file name without extension
// ("fig7" -> fig7.png, fig7.svg, fig7.csv) and must not contain '/'.
//
// One source file per figure (figures/plot_cg.cpp, plot_cg_paths.cpp, plot_contacts.cpp,
// plot_snapshots.cpp, plot_joint_angles.cpp, plot_propulsion.cpp, plot_propulsion_impulse.cpp,
// plot_energy.cpp), plot_run.cpp for a run folder, the shared plumbing in figures/plot_common.hpp.
#pragma once

#include <string>
#include <vector>

namespace snake::io {

/// Fig. 7: two panels above each other, (a) x_CG [m] and (b) y_CG [m] against t [s], from a
/// trajectory.csv. Writes <basename>.png, <basename>.svg and <basename>.csv (t,x_cg,y_cg).
/// `title` heads the figure ("" for none).
bool plot_cg(const std::string& trajectory_csv, const std::string& out_dir,
             const std::string& basename, const std::string& title, std::string& error);

/// One run in plot_cg_paths.
struct CgPathRun {
  std::string label;           // key entry, e.g. "with obstacles"
  std::string trajectory_csv;  // its trajectory.csv
};

/// An obstacle's footprint drawn in the plane: a circle, or (when `polygon` is not empty) the
/// polygon of its real outline (boxes: the rotated rectangle; meshes: the convex hull of the
/// vertices projected on the ground).
struct PlotCircle {
  double x = 0.0, y = 0.0;      // centre [m] in I (the label sits above it)
  double r = 0.0;               // radius [m]; for a polygon, the largest distance of a vertex
  std::vector<double> polygon;  // x0, y0, x1, y1, ... [m] in I, counter-clockwise; empty: circle
};

/// Terrain under the CG paths, as height colours: a regular grid of heights (a heightfield:
/// sample (c, r) at (x0 + c cell, y0 + r cell)) and/or filled polygons of one height each (box
/// tops, upward mesh triangles).
struct PlotTerrain {
  double x0 = 0.0, y0 = 0.0, cell = 0.0;  // [m]
  int rows = 0, cols = 0;
  std::vector<double> heights;                                   // rows x cols, row-major [m]
  std::vector<std::vector<std::pair<double, double>>> polygons;  // corners (x, y) [m]
  std::vector<double> polygon_heights;                           // one per polygon [m]
};

/// The CG paths of several runs in the (x, y) plane, equal scale on both axes, one line per
/// run (open circle at its start, filled dot at its end), with the `obstacles` drawn as grey
/// discs numbered 1, 2, ... Writes <basename>.png, .svg and .csv (run,label,t,x_cg,y_cg; run
/// is 1-based in the order given).
bool plot_cg_paths(const std::vector<CgPathRun>& runs, const std::string& out_dir,
                   const std::string& basename, std::string& error,
                   const std::vector<PlotCircle>& obstacles = {}, const std::string& title = "",
                   const std::vector<PlotTerrain>& terrain = {});

/// Contact timeline from an events.csv: one row per link (1 at the bottom), in it three lanes
/// (bottom to top): rear sphere on the ground, front sphere on the ground, obstacles. Ground
/// bars are blue while sticking, orange while slipping, grey when closed with no stick/slip
/// event yet; obstacle bars are green and carry the obstacle number; impacts are black dots.
/// `n_links` <= 0 takes the largest link in the events; `n_obstacles` < 0 means unknown,
/// otherwise an event on a higher obstacle number is an error, as is a link above n_links.
/// Contacts still closed at the end run to `t_end` [s] (t_end <= 0: the last event).
/// Writes <basename>.png, .svg and .csv (link,target,state,t_begin,t_end; see
/// contact_intervals() in figures/plot_data.hpp).
bool plot_contact_timeline(const std::string& events_csv, int n_links, int n_obstacles,
                           double t_end, const std::string& out_dir, const std::string& basename,
                           std::string& error);

/// One image of compose_snapshots.
struct Snapshot {
  std::string png_path;  // a rendered frame
  std::string label;     // printed under it, e.g. "t = 5.0 s"
  // The ground rectangle the image shows (a top view), x_min, x_max, y_min, y_max [m]: when
  // set, the image gets axes with tick labels in metres in the figure's own font.
  bool has_extent = false;
  double extent[4] = {0.0, 0.0, 0.0, 0.0};
};

/// Fig. 6: the snapshots in a grid (2x2 for four; in general ceil(sqrt(n)) columns), each
/// at its native size with its label centred under it, left to right then top to bottom.
/// The cell size is that of the first image (others are scaled into it). Snapshots with an
/// extent stand in one column with axes in metres, the font (labels and ticks) 2.8 % of the
/// figure's width: about 7 pt when the figure is printed 8.5 cm wide (one column of a paper).
/// Writes `out_png`
/// and `out_vector`, whose extension picks the format: .pdf (pdfcairo, 16 cm wide) or .svg;
/// both embed the raster images.
bool compose_snapshots(const std::vector<Snapshot>& snapshots, const std::string& out_png,
                       const std::string& out_vector, std::string& error);

/// What plot_run draws and where the numbers come from.
struct RunPlotOptions {
  int n_links = 0;                    // 0: from the trajectory header
  int n_obstacles = -1;               // < 0: unknown (obstacles.size() if that is given)
  std::vector<PlotCircle> obstacles;  // drawn in the CG path figure when given
  std::vector<PlotTerrain> terrain;   // drawn as height colours in the CG path figure
  std::string title;                  // "" : the run folder's name
};

/// The standard figures of one run folder (trajectory.csv and events.csv, as `snakesim run`
/// writes them), for `snakesim plot DIR`:
///   cg.{png,svg,csv}        Fig. 7 style, x_CG and y_CG against t
///   cg_path.{png,svg,csv}   the CG path in the plane (with the obstacles when given)
///   contacts.{png,svg,csv}  the contact timeline, up to the trajectory's last time
///   joint_angles.*          with joints.csv: the joint angles against their references
///   propulsion.*            with contacts.csv and summary.json: per-obstacle propulsive force
///   propulsion_impulse.*    with summary.json: the propulsive impulse of each obstacle
///   energy.*                with energy.csv: the energy ledger
/// Every figure as .png, .svg and .pdf, with its data as .csv. A figure whose input file is
/// not in the folder is skipped and named in `skipped` (when given).
/// `written`, when given, receives the paths of the files made.
/// `tool_failed`, when given, says whether a failure was gnuplot's (missing, failing: exit 3)
/// rather than the folder's (a missing column, text in a number, a ragged row, no rows, NaN:
/// exit 2).
bool plot_run(const std::string& run_dir, const std::string& out_dir, const RunPlotOptions& options,
              std::string& error, std::vector<std::string>* written = nullptr,
              std::vector<std::string>* skipped = nullptr, bool* tool_failed = nullptr);

/// joint_angles.{png,svg,pdf,csv} from joints.csv: alpha_h and alpha_v of every joint against
/// their references, in degrees, one panel per joint. The CSV holds the plotted columns in deg.
bool plot_joint_angles(const std::string& joints_csv, const std::string& out_dir,
                       const std::string& basename, const std::string& title, std::string& error);

/// propulsion.{png,svg,pdf,csv} from contacts.csv: every obstacle's force along the unit
/// direction `dir` (x, y) against t, (fn n + ft) . dir summed over the obstacle's contacts in
/// each sample interval [N]; the CSV has t and one column per obstacle that is ever touched.
bool plot_propulsion(const std::string& contacts_csv, double dir_x, double dir_y,
                     const std::string& out_dir, const std::string& basename,
                     const std::string& title, std::string& error);

/// propulsion_impulse.{png,svg,pdf,csv} from summary.json's `propulsion`: each source's total
/// impulse along the direction of travel [N s] as bars (ground, obstacle_1, ...).
bool plot_propulsion_impulse(const std::string& summary_json, const std::string& out_dir,
                             const std::string& basename, const std::string& title,
                             std::string& error);

/// energy.{png,svg,pdf,csv} from energy.csv: the ledger against t: kinetic + potential
/// (relative to t = 0), actuator work, friction loss, impact loss and the balance error [J].
bool plot_energy(const std::string& energy_csv, const std::string& out_dir,
                 const std::string& basename, const std::string& title, std::string& error);

/// The same with only the counts (n_links 0 / n_obstacles < 0: as in RunPlotOptions).
bool plot_run(const std::string& run_dir, const std::string& out_dir, int n_links, int n_obstacles,
              std::string& error);

}  // namespace snake::io
