#pragma once
// Each stage of the study is one subcommand of `polyshear`; this header lets main()
// register them. A command reports failure by throwing; main() prints one line.
#include <CLI/CLI.hpp>
#include <string>

#include "apps/cli_checks.hpp"

namespace polyshear::apps {

// What every command needs from the process: its command line, for provenance.
struct Invocation {
  std::string command_line;
};

void add_shapes_command(CLI::App& app, const Invocation& invocation);
void add_inspect_command(CLI::App& app);
void add_fclib_command(CLI::App& app);
void add_deposit_command(CLI::App& app, const Invocation& invocation);
void add_compress_command(CLI::App& app, const Invocation& invocation);
void add_shear_command(CLI::App& app, const Invocation& invocation);
void add_analyze_command(CLI::App& app, const Invocation& invocation);
void add_import_command(CLI::App& app, const Invocation& invocation);
void add_export_command(CLI::App& app, const Invocation& invocation);
void add_contacts_command(CLI::App& app, const Invocation& invocation);
void add_vtk_command(CLI::App& app);
void add_extremes_command(CLI::App& app, const Invocation& invocation);

// --provenance-config: validated JSON text (the study config the stage runs under)
void add_provenance_config_option(CLI::App& command, std::string& config_json);

}  // namespace polyshear::apps
