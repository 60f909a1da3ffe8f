// Shared plumbing of the figures: temporary files, output folders, the three terminals.
#include "figures/plot_common.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "output/output_file.hpp"

namespace snake::io::plot_detail {
namespace fs = std::filesystem;
namespace {

// Run colours of the path plot and the per-obstacle series (colour-blind safe "tab10" subset).
constexpr const char* kRunColours[] = {"#1f4e99", "#d62728", "#2ca02c",
                                       "#ff7f0e", "#9467bd", "#8c564b"};

}  // namespace

OutputSet::~OutputSet() {
  for (const auto& f : files_) std::remove(f.tmp.c_str());
}

std::string OutputSet::add(const std::string& final_path) {
  std::string tmp, error;
  if (!reserve_temp_name(final_path, "", tmp, error)) {
    if (reserve_error_.empty()) reserve_error_ = error;
    return "/dev/null";
  }
  files_.push_back({final_path, tmp});
  return files_.back().tmp;
}

bool& gnuplot_failed() {
  thread_local bool failed = false;
  return failed;
}

bool OutputSet::check(std::string& error) const {
  if (!reserve_error_.empty()) {
    error = reserve_error_;
    return false;
  }
  for (const auto& f : files_) {
    std::error_code ec;
    if (!fs::is_regular_file(f.tmp, ec) || fs::file_size(f.tmp, ec) == 0) {
      error = f.final_path + ": gnuplot did not write it";
      gnuplot_failed() = true;
      return false;
    }
  }
  return true;
}

bool OutputSet::commit(std::string& error) {
  if (!check(error)) return false;
  for (std::size_t k = 0; k < files_.size(); ++k) {
    if (!rename_into_place(files_[k].tmp, files_[k].final_path, error)) {
      files_.erase(files_.begin(), files_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      return false;
    }
  }
  files_.clear();
  return true;
}

bool write_text(const std::string& path, const std::string& text, std::string& error) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    error = path + ": cannot write";
    return false;
  }
  return true;
}

bool prepare_dir(const std::string& out_dir, const std::string& basename, std::string& error) {
  if (basename.empty() || basename.find('/') != std::string::npos) {
    error = "bad output name '" + basename + "': expected a file name without '/'";
    return false;
  }
  std::error_code ec;
  const std::string dir = out_dir.empty() ? "." : out_dir;
  if (!fs::is_directory(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
      error = dir + ": cannot create the output folder" + (ec ? ": " + ec.message() : "");
      return false;
    }
  }
  return gnuplot_path_ok(dir + "/" + basename, error);
}

std::string join(const std::string& dir, const std::string& name) {
  return (dir.empty() ? std::string(".") : dir) + "/" + name;
}

bool need_gnuplot(std::string& error) {
  if (gnuplot_available()) return true;
  run_gnuplot("", error);  // not found: sets the standard "gnuplot is not installed" message
  gnuplot_failed() = true;
  return false;
}

std::string png_and_svg(const std::string& body, const std::string& png_tmp,
                        const std::string& svg_tmp, const std::string& pdf_tmp, int width,
                        int height) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  std::string s;
  s += "set terminal pngcairo size " + size + " noenhanced font '" + kFont + "'\n";
  s += "set output " + q(png_tmp) + "\n";
  s += body;
  s += "unset multiplot\nset output\n";
  s +=
      "set terminal svg size " + size + " noenhanced font '" + kFont + "' background rgb 'white'\n";
  s += "set output " + q(svg_tmp) + "\n";
  s += body;
  s += "unset multiplot\nset output\n";
  if (!pdf_tmp.empty()) {
    s += "set terminal pdfcairo size 16cm," + num(16.0 * height / width) +
         "cm noenhanced font 'Sans,7'\n";
    s += "set output " + q(pdf_tmp) + "\n";
    s += body;
    s += "unset multiplot\nset output\n";
  }
  return s;
}

bool draw_and_commit(const std::string& body, const std::string& png_tmp,
                     const std::string& svg_tmp, const std::string& png_final, OutputSet& out,
                     std::string& error) {
  const std::string pdf_final = png_final.substr(0, png_final.size() - 4) + ".pdf";
  const std::string pdf_tmp = out.add(pdf_final);
  std::string gp_error;
  if (!run_gnuplot(png_and_svg(body, png_tmp, svg_tmp, pdf_tmp), gp_error)) {
    error = png_final + ": " + gp_error;
    gnuplot_failed() = true;
    return false;
  }
  return out.commit(error);
}

const char* run_colour(std::size_t k) {
  return kRunColours[k % (sizeof kRunColours / sizeof kRunColours[0])];
}

bool start_figure(const std::string& out_dir, const std::string& basename, OutputSet& out,
                  FigureFiles& f, std::string& error) {
  if (!prepare_dir(out_dir, basename, error) || !need_gnuplot(error)) return false;
  f.csv = out.add(join(out_dir, basename + ".csv"));
  f.png = out.add(join(out_dir, basename + ".png"));
  f.svg = out.add(join(out_dir, basename + ".svg"));
  f.png_final = join(out_dir, basename + ".png");
  return true;
}

bool need_column(const CsvTable& t, const std::string& path, const std::string& name, int& col,
                 std::string& error) {
  col = t.column(name);
  if (col < 0) error = path + ": no column " + name;
  return col >= 0;
}

bool number_at(const CsvTable& t, const std::string& path, std::size_t r, int col, double& v,
               std::string& error) {
  if (csv_number(t.rows[r], col, v)) return true;
  error = path + ": line " + std::to_string(r + 2) + ": " +
          t.header[static_cast<std::size_t>(col)] + ": not a number";
  return false;
}

std::string title_line(const std::string& title) {
  return title.empty() ? std::string() : "set title " + q(title) + " font ',15'\n";
}

}  // namespace snake::io::plot_detail
