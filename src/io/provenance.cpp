#include "io/provenance.hpp"

#include <CGAL/version.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <spdlog/version.h>

#include "polyshear/version.hpp"

namespace polyshear {
namespace {

std::string shell_quoted(const std::string& argument) {
  if (!argument.empty() && argument.find_first_of(" \t\n'\"\\$`{}") == std::string::npos) return argument;
  std::string quoted(1, '\'');
  for (char c : argument) {
    if (c == '\'')
      quoted.append("'\\''");
    else
      quoted.push_back(c);
  }
  quoted.push_back('\'');
  return quoted;
}

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

}  // namespace

std::string build_description_json() {
  nlohmann::ordered_json libraries = {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"cgal", CGAL_VERSION_STR},
      {"hdf5", h5::library_version()},
      {"spdlog", std::to_string(SPDLOG_VER_MAJOR) + "." + std::to_string(SPDLOG_VER_MINOR) + "." +
                     std::to_string(SPDLOG_VER_PATCH)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
      {"compiler", build_info::compiler},
      {"build_type", build_info::build_type}};
  nlohmann::ordered_json description = {{"program_version", build_info::program_version},
                                        {"git_commit", build_info::git_commit},
                                        {"physics_version", build_info::physics_version},
                                        {"libraries", libraries}};
  return description.dump();
}

void write_provenance(const h5::Group& root, const Provenance& provenance) {
  auto group = root.create_group("provenance");
  group.set_attribute("command", provenance.command);
  group.set_attribute("config", provenance.config);
  group.set_attribute("seed", static_cast<std::int64_t>(provenance.seed));
  group.set_attribute("program_version", std::string(build_info::program_version));
  group.set_attribute("git_commit", std::string(build_info::git_commit));
  group.set_attribute("physics_version", std::string(build_info::physics_version));
  group.set_attribute("libraries", nlohmann::json::parse(build_description_json())["libraries"].dump());
}

std::string provenance_comment(const Provenance& provenance) {
  return "# polyshear " + std::string(build_info::program_version) + " (git " + build_info::git_commit + ", physics " +
         build_info::physics_version + ")\n" +
         "# command: " + one_line(provenance.command) + "\n" + "# seed: " + std::to_string(provenance.seed) + "\n" +
         "# config: " + one_line(provenance.config) + "\n";
}

std::string command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += shell_quoted(argv[i]);
  }
  return line;
}

}  // namespace polyshear
