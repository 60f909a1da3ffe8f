// Shared plumbing of the figures (figures/plot_*.cpp, internal to the figures): the house style,
// the files of one figure written under temporary names and renamed together, and the gnuplot
// script that draws one body into PNG, SVG and PDF.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "figures/gnuplot.hpp"
#include "figures/plot_data.hpp"

namespace snake::io::plot_detail {

inline constexpr int kWidth = 1280;  // PNG and SVG size of the plots [px]
inline constexpr int kHeight = 720;
inline constexpr const char* kFont = "Sans,13";
inline constexpr const char* kLineColour = "#1f4e99";

inline std::string num(double v) { return format_number(v); }
inline std::string q(const std::string& s) { return gnuplot_quote(s); }

/// Whether the last failure of a figure on this thread was gnuplot's (not installed, failed,
/// wrote nothing) rather than its input's: `plot` exits 3 for the one, 2 for the other.
/// plot_run resets it; need_gnuplot, draw_and_commit and OutputSet::check set it.
bool& gnuplot_failed();

/// Colour of run (or series) k of a figure, cycling through a colour-blind safe set.
const char* run_colour(std::size_t k);

/// The files of one figure: each is written under a temporary name beside its final one and
/// renamed by commit(); whatever is not committed is removed when the set goes away.
class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();
  /// The temporary name for `final_path` (reserve_temp_name, output/output_file.hpp: O_EXCL |
  /// O_NOFOLLOW), so gnuplot never writes through a planted symlink or into another run's
  /// file. When no name can be reserved the set remembers why (check() and commit() report it)
  /// and the output goes to /dev/null.
  std::string add(const std::string& final_path);
  /// False (naming the file) when a name could not be reserved or a file is missing or empty.
  bool check(std::string& error) const;
  /// check(), then renames every file into place (rename_into_place).
  bool commit(std::string& error);

 private:
  struct File {
    std::string final_path, tmp;
  };
  std::vector<File> files_;
  std::string reserve_error_;  // the first add() that could not reserve a name
};

/// Writes `text` to `path`; false with `error` naming it.
bool write_text(const std::string& path, const std::string& text, std::string& error);
/// Checks `basename` (no '/'), creates `out_dir` when missing, and checks that gnuplot can
/// take the path.
bool prepare_dir(const std::string& out_dir, const std::string& basename, std::string& error);
/// dir + "/" + name ("." for an empty dir).
std::string join(const std::string& dir, const std::string& name);
/// Checks that gnuplot is there before any work is done.
bool need_gnuplot(std::string& error);

/// A script that draws `body` three times: into a PNG (pngcairo), an SVG and a PDF (pdfcairo,
/// 16 cm wide with the PNG's aspect ratio; left out when `pdf_tmp` is empty). The body starts
/// from `reset`, which keeps datablocks and variables but not settings.
std::string png_and_svg(const std::string& body, const std::string& png_tmp,
                        const std::string& svg_tmp, const std::string& pdf_tmp, int width = kWidth,
                        int height = kHeight);
/// Draws `body` into the PNG, SVG and PDF temporaries and, when gnuplot succeeds, renames every
/// file of the figure into place; a failure names `png_final`.
bool draw_and_commit(const std::string& body, const std::string& png_tmp,
                     const std::string& svg_tmp, const std::string& png_final, OutputSet& out,
                     std::string& error);

/// The files of a figure <basename>.{csv,png,svg} (the PDF is added by draw_and_commit).
struct FigureFiles {
  std::string csv, png, svg, png_final;
};
/// prepare_dir, need_gnuplot, then the temporaries of `basename`'s files.
bool start_figure(const std::string& out_dir, const std::string& basename, OutputSet& out,
                  FigureFiles& f, std::string& error);

/// The index of column `name` of `t`; false with "<path>: no column <name>".
bool need_column(const CsvTable& t, const std::string& path, const std::string& name, int& col,
                 std::string& error);
/// The number in row r, column col; false naming the file, line and column.
bool number_at(const CsvTable& t, const std::string& path, std::size_t r, int col, double& v,
               std::string& error);
/// "set title ..." for a non-empty title, else "".
std::string title_line(const std::string& title);

}  // namespace snake::io::plot_detail
