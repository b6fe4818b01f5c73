#pragma once
// What the command line says when a value or a flag is wrong, in the project's words.
#include <CLI/CLI.hpp>
#include <string>

namespace polyshear::apps {

// A closed range check that states its bounds as a person writes them ("[1e-09, 1]",
// not CLI11's "0.000000 to 1.000000").
CLI::Validator in_range(double lowest, double highest);

// For arguments the parser did not expect: each unknown flag with the closest flag of
// its command ("--frction: no such flag of polyshear shear; did you mean --friction?"),
// or an empty string when none of the extras looks like a flag.
std::string unknown_flag_hint(const CLI::App& app);

}  // namespace polyshear::apps
