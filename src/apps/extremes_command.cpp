// polyshear extremes: the stability table (issue 7), one row per extreme scene, as
// CSV and optionally Markdown. The scenes and the measures are defined in
// protocol/extremes.hpp; the CSV's comment head repeats the definitions.
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "apps/step_options.hpp"
#include "io/h5.hpp"
#include "io/provenance.hpp"
#include "protocol/extremes.hpp"
#include "solve/nlgs.hpp"

namespace polyshear::apps {
namespace {

struct ExtremesOptions {
  std::string output;
  std::string markdown;
  double steps_scale = 1;
  std::vector<std::string> only;
  int threads = 1;
  std::uint64_t seed = extremes_seed;
  SweepChoice sweeps;
  std::string config = "{}";
};

constexpr const char* definitions =
    "# max_overlap_over_d: largest contact overlap over the run / smallest particle size d\n"
    "# settled_overlap_over_d: the same over the last quarter of the steps (impacts of the compaction left behind)\n"
    "# resting_overlap_over_d: the median over that quarter: the overlap between impacts, held at the allowance\n"
    "# energy_drift: largest rise of E above its running minimum / energy scale; confined: E = kinetic + sigma0 V,\n"
    "#   scale N sigma0 d_mean^3; rest: E = kinetic + sum m g z, scale M g d_mean (e = 0: E may only decrease)\n"
    "# stress_residual: last quarter of the steps; confined: max over the 6 walls and the 3 internal normal\n"
    "#   stresses of |mean - sigma0| / sigma0; rest: |floor force - weight| / weight\n"
    "# sweeps_median, sweeps_max, unconverged_fraction: NLGS sweeps per step (cap 1000), steps at the cap\n"
    "# finished = false: the run stopped (note says why) and its measures are absent\n";

// A measure as CSV text: absent (empty) when not measured.
std::string number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

// Notes are free text: quoted, inner quotes doubled.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> fields(const ExtremeRow& row) {
  return {row.scene,
          row.parameter,
          number(row.value),
          std::to_string(row.bodies),
          std::to_string(row.steps),
          row.finished ? "true" : "false",
          row.nan ? "true" : "false",
          number(row.max_overlap_over_d),
          number(row.settled_overlap_over_d),
          number(row.resting_overlap_over_d),
          number(row.energy_drift),
          number(row.stress_residual),
          number(row.sweeps_median),
          row.finished ? std::to_string(row.sweeps_max) : "",
          number(row.unconverged_fraction),
          number(row.wall_seconds)};
}

const std::vector<std::string> header = {"scene",         "parameter",          "value",           "bodies",
                                         "steps",         "finished",           "nan",             "max_overlap_over_d",
                                         "settled_overlap_over_d", "resting_overlap_over_d", "energy_drift", "stress_residual", "sweeps_median",
                                         "sweeps_max",    "unconverged_fraction", "wall_s",        "note"};

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string line;
  for (std::size_t k = 0; k < items.size(); ++k) line += (k ? separator : "") + items[k];
  return line;
}

std::string extremes_csv(const std::vector<ExtremeRow>& rows, const std::string& head) {
  std::string text = head + definitions + joined(header, ",") + "\n";
  for (const ExtremeRow& row : rows) text += joined(fields(row), ",") + "," + quoted(row.note) + "\n";
  return text;
}

std::string extremes_markdown(const std::vector<ExtremeRow>& rows, const ExtremesOptions& options) {
  std::string text = "# Stability at the extremes\n\nSteps scale " + number(options.steps_scale) +
                     ". Definitions of the measures (from the CSV head):\n\n```\n" + definitions + "```\n\n| " +
                     joined(header, " | ") + " |\n|" + joined(std::vector<std::string>(header.size(), "---"), "|") +
                     "|\n";
  for (const ExtremeRow& row : rows) {
    std::string note = row.note;
    std::replace(note.begin(), note.end(), '|', '/');
    text += "| " + joined(fields(row), " | ") + " | " + note + " |\n";
  }
  return text;
}

std::vector<ExtremeCase> selected_cases(const ExtremesOptions& options) {
  std::vector<ExtremeCase> cases = extreme_cases(options.steps_scale, options.seed);
  if (options.only.empty()) return cases;
  for (const std::string& name : options.only)
    if (std::none_of(cases.begin(), cases.end(), [&](const ExtremeCase& c) { return c.scene == name; }))
      throw std::invalid_argument("extremes: no scene named '" + name + "' (--only takes scene names of the table)");
  std::erase_if(cases, [&](const ExtremeCase& c) {
    return std::find(options.only.begin(), options.only.end(), c.scene) == options.only.end();
  });
  return cases;
}

void run_extremes(const ExtremesOptions& options, const Invocation& invocation) {
  omp_set_num_threads(options.threads);
  const std::vector<ExtremeCase> cases = selected_cases(options);
  Progress progress("extremes", 0);
  std::vector<ExtremeRow> rows;
  for (const ExtremeCase& extreme : cases) {
    const double done = double(rows.size()) / double(cases.size());
    progress.report(extreme.scene + " " + extreme.parameter + " = " + number(extreme.value), done, true);
    rows.push_back(run_extreme_case(extreme, options.sweeps));
    const ExtremeRow& row = rows.back();
    if (!row.finished) spdlog::warn("{} {} = {}: did not finish: {}", row.scene, row.parameter, row.value, row.note);
  }
  progress.finish();
  const Provenance provenance{invocation.command_line, options.config, options.seed};
  h5::write_text_atomically(options.output, extremes_csv(rows, provenance_comment(provenance)));
  if (!options.markdown.empty()) h5::write_text_atomically(options.markdown, extremes_markdown(rows, options));
  spdlog::info("wrote {} rows to {} in {:.1f} s", rows.size(), options.output, progress.elapsed());
}

}  // namespace

void add_extremes_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<ExtremesOptions>();
  auto* command = app.add_subcommand(
      "extremes", "stability at the extremes: small scenes at extreme friction, size ratio, confinement, time step, "
                  "shape and order, and long rests, one table row each");
  command->add_option("--output,-o", options->output, "table (CSV)")->required();
  command->add_option("--markdown", options->markdown, "the same table as Markdown");
  command->add_option("--steps-scale", options->steps_scale, "factor on every scene's step count")
      ->check(in_range(1e-4, 100.0))
      ->capture_default_str();
  command->add_option("--only", options->only, "run only these scenes (names of the scene column)");
  command->add_option("--seed", options->seed,
                      "seed of the scenes' deposits: another seed runs the same scenes on another trajectory")
      ->capture_default_str();
  command->add_option("--threads,-j", options->threads, "threads")->check(in_range(1, 256))->capture_default_str();
  add_sweep_method_option(*command, options->sweeps.method, "how the NLGS combines its sweeps (as in shear)");
  add_subspace_options(*command, options->sweeps.subspace_every, options->sweeps.subspace_iterations,
                       "a subspace step every this many sweeps, 0: never (as in shear)");
  add_newton_option(*command, options->sweeps.newton_points);
  add_provenance_config_option(*command, options->config);
  command->callback([options, &invocation] { run_extremes(*options, invocation); });
}

}  // namespace polyshear::apps
