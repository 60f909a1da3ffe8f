// Running gnuplot: a script goes in on stdin, exit status and messages come back.
// gnuplot exits with status 1 on the first error when its input is not a terminal
// (measured with gnuplot 5.4.4); warnings alone leave the status at 0.
#pragma once

#include <string>

namespace snake::io {

/// True when an executable `gnuplot` is on PATH.
bool gnuplot_available();

/// Runs `gnuplot` (found on PATH) with `script` on its stdin and waits for it.
/// Returns false and sets `error` when gnuplot is not installed ("gnuplot is not installed
/// ..."), cannot be started, is killed by a signal, or exits non-zero; the message then
/// quotes what gnuplot printed (its stdout and stderr, last 4 KB).
bool run_gnuplot(const std::string& script, std::string& error);

/// The same with an explicit program (a name looked up on PATH, or a path).
bool run_gnuplot_program(const std::string& program, const std::string& script, std::string& error);

/// A gnuplot single-quoted string literal of `text`: inside single quotes gnuplot's only
/// escape is '' for ', so backslashes, $ and @ stay literal. Newlines and NULs (which would
/// end the command) become spaces; use gnuplot_path_ok() first for file names.
std::string gnuplot_quote(const std::string& text);

/// False (with `error` naming the path) if `path` is empty or holds a newline, carriage
/// return or NUL: such a name cannot be passed through a gnuplot script unchanged.
bool gnuplot_path_ok(const std::string& path, std::string& error);

}  // namespace snake::io
