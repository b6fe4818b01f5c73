#include <cstdlib>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"

namespace polyshear::apps {

// Under Snakemake the study config arrives in POLYSHEAR_PROVENANCE_CONFIG (the
// workflow sets it), so it is recorded without being a rule parameter.
void add_provenance_config_option(CLI::App& command, std::string& config_json) {
  if (const char* from_workflow = std::getenv("POLYSHEAR_PROVENANCE_CONFIG");
      from_workflow && nlohmann::json::accept(from_workflow))
    config_json = from_workflow;
  command
      .add_option("--provenance-config", config_json,
                  "the study configuration (JSON) to record in the output's provenance "
                  "[default: $POLYSHEAR_PROVENANCE_CONFIG, else {}]")
      ->check([](const std::string& text) {
        return nlohmann::json::accept(text) ? std::string() : std::string("--provenance-config is not valid JSON");
      });
}

}  // namespace polyshear::apps
