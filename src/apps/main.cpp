// polyshear: one program, one subcommand per stage of the study.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "io/h5.hpp"
#include "io/provenance.hpp"
#include "polyshear/version.hpp"

int main(int argc, char** argv) {
  // a write beyond the file-size limit (ulimit -f) fails with EFBIG, which the writer
  // reports and cleans up after, instead of the signal killing the program silently
  // with a temporary file left behind
  std::signal(SIGXFSZ, SIG_IGN);
  // logs go to stderr so that stdout stays machine-readable (--json outputs)
  spdlog::set_default_logger(spdlog::stderr_color_mt("polyshear"));
  spdlog::set_pattern("[%H:%M:%S] %v");

  polyshear::apps::Invocation invocation{polyshear::command_line(argc, argv)};
  CLI::App app{"polyshear: contact dynamics of polyhedral and spherical packings, and the study of\n"
               "Azema, Radjai & Saussine (2009). One subcommand per stage; `polyshear CMD --help`."};
  app.set_version_flag("--version", std::string(polyshear::build_info::program_version) + " (git " +
                                        polyshear::build_info::git_commit + ", physics " +
                                        polyshear::build_info::physics_version + ")");
  app.require_subcommand(1);
  polyshear::apps::add_shapes_command(app, invocation);
  polyshear::apps::add_deposit_command(app, invocation);
  polyshear::apps::add_compress_command(app, invocation);
  polyshear::apps::add_shear_command(app, invocation);
  polyshear::apps::add_analyze_command(app, invocation);
  polyshear::apps::add_import_command(app, invocation);
  polyshear::apps::add_export_command(app, invocation);
  polyshear::apps::add_contacts_command(app, invocation);
  polyshear::apps::add_vtk_command(app);
  polyshear::apps::add_extremes_command(app, invocation);
  polyshear::apps::add_inspect_command(app);
  polyshear::apps::add_fclib_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& error) {
    const std::string hint = polyshear::apps::unknown_flag_hint(app);
    if (hint.empty()) return app.exit(error);
    std::fprintf(stderr, "polyshear: error: %s(`--help` lists every flag)\n", hint.c_str());
    return error.get_exit_code();
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const polyshear::h5::Error& error) {
    // one line, with what to do when the file is damaged
    const std::string message = error.what();
    const bool damaged = message.find("damaged") != std::string::npos || message.find("truncated") != std::string::npos;
    std::fprintf(stderr, "polyshear: error: %s%s\n", message.c_str(),
                 damaged ? "; delete the damaged file and rerun: the workflow (or the command that wrote it) "
                           "rebuilds it from its inputs"
                         : "");
    // HDF5 1.10's exit handler crashes closing a file whose write failed (a full disk,
    // a file-size limit); every output is a temporary already removed, so nothing is
    // left to write: leave without it
    std::fflush(nullptr);
    std::_Exit(1);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "polyshear: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
