#include <nlohmann/json.hpp>

#include "apps/commands.hpp"

namespace polyshear::apps {

void add_provenance_config_option(CLI::App& command, std::string& config_json) {
  command
      .add_option("--provenance-config", config_json,
                  "the study configuration (JSON) to record in the output's provenance")
      ->check([](const std::string& text) {
        return nlohmann::json::accept(text) ? std::string() : std::string("--provenance-config is not valid JSON");
      });
}

}  // namespace polyshear::apps
