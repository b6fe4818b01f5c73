#include "apps/cli_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace polyshear::apps {

CLI::Validator in_range(double lowest, double highest) {
  const std::string bounds = fmt::format("[{:g}, {:g}]", lowest, highest);
  return CLI::Validator(
      [lowest, highest, bounds](std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return text + " is not a number";
        if (value >= lowest && value <= highest) return {};
        return text + " is outside the valid range " + bounds;
      },
      "in " + bounds);
}

namespace {

// edits (insert, delete, substitute) from one word to the other
std::size_t edit_distance(const std::string& from, const std::string& to) {
  std::vector<std::size_t> row(to.size() + 1);
  for (std::size_t j = 0; j <= to.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= from.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= to.size(); ++j) {
      const std::size_t substitute = diagonal + (from[i - 1] == to[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[to.size()];
}

std::string closest_flag(const CLI::App& command, const std::string& flag) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) {
      const std::size_t distance = edit_distance(flag, "--" + name);
      if (distance < best_distance) best_distance = distance, best = "--" + name;
    }
  }
  // a guess further than a third of the word is no help
  return best_distance <= std::max<std::size_t>(2, flag.size() / 3) ? best : std::string();
}

// the deepest command the user named: its options are the ones a typo came from
const CLI::App* command_used(const CLI::App& app) {
  const CLI::App* command = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : command->get_subcommands())
      if (sub->parsed()) command = sub, deeper = true;
  }
  return command;
}

}  // namespace

std::string unknown_flag_hint(const CLI::App& app) {
  const CLI::App* command = command_used(app);
  std::string hint;
  const std::string name = command == &app ? std::string("polyshear") : "polyshear " + command->get_name();
  for (const std::string& extra : app.remaining(true)) {
    if (extra.rfind("--", 0) != 0) continue;
    const std::string flag = extra.substr(0, extra.find('='));
    const std::string guess = closest_flag(*command, flag);
    hint += fmt::format("{}: no such flag of {}{}\n", flag, name,
                        guess.empty() ? "" : "; did you mean " + guess + "?");
  }
  return hint;
}

}  // namespace polyshear::apps
