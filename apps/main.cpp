// snakesim: the command line front end. Subcommands: run, validate, sweep, figures, plot,
// plot-sweep, view.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <iostream>

#include "apps/app_common.hpp"
#include "apps/commands.hpp"

namespace {

// Started with stdin, stdout or stderr closed (`2>&-`), the first file we open would get that
// descriptor and progress lines or messages would land in an output file: give each closed one
// /dev/null before anything else is opened.
void make_standard_fds_safe() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int nfd = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (nfd < 0) ::_exit(3);  // no /dev/null: nothing safe can be done
    if (nfd != fd) {          // the lower ones are open, so this cannot happen; but be sure
      ::dup2(nfd, fd);
      ::close(nfd);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  snake::app::set_command_line(argc, argv);
  make_standard_fds_safe();
  // A file size limit (ulimit -f) makes a write fail with EFBIG, reported as write_failed,
  // instead of killing the process with SIGXFSZ and its outputs unrenamed.
  ::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"snakesim: non-smooth 3D snake robot among obstacles (Transeth et al.)"};
  app.require_subcommand(1);
  snake::app::add_run_command(app);
  snake::app::add_validate_command(app);
  snake::app::add_figures_command(app);
  snake::app::add_plot_command(app);
  snake::app::add_sweep_command(app);
  snake::app::add_plot_sweep_command(app);
  snake::app::add_view_command(app);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == argv[1];
    if (!known) {
      std::cerr << "snakesim: unknown command \"" << argv[1]
                << "\" (expected run, validate, sweep, figures, plot, plot-sweep or view; see "
                   "snakesim --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints the message (or the help, exit 0). Every command-line error is bad
    // input: exit 2 (contract), not CLI11's own codes (105 validation, 106 required, 109 extras).
    return app.exit(e) == 0 ? 0 : 2;
  }
  return snake::app::exit_code();
}
