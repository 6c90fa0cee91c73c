// coupler — runs a blastsim scene: validates it, starts the participants it needs,
// synchronises their time windows over shared memory, supervises them and writes the
// histories and the run report.
//
// Sample runs:
//   coupler configs/demo/linear-ode.json
//   coupler --print-config configs/demo/linear-ode.json
//   coupler --restart results/linear-ode     (resume a killed run, docs/COUPLING.md "Restart")
//   coupler --list-keys --describe-executable gas=gas_solver --describe-executable solid=solid_solver
//   (scripts/update-scene-keys.sh writes that to docs/SCENE-KEYS.md)
//
// Description: docs/DESIGN.md §1–3. Exit status 0 when the run completed with every target
// of its summary held; 1 when the scene is wrong (the message names the file and JSON path)
// or the run failed (it names the participant and how it ended); 2 on bad command-line
// options; 3 when the run completed but its summary misses a target (the last line names it
// and the key to change, docs/COUPLING.md §6; 0 with --accept-missed-targets); 128 + the signal when
// SIGHUP, SIGINT or SIGTERM ended the run (cleanly: participants stopped, segment removed,
// run.json "interrupted" with the signal, the last window and where each participant was).
#include "common/config/scene.hpp"
#include "common/version.hpp"
#include "coupler/describe.hpp"
#include "coupler/run.hpp"
#include "coupler/supervisor.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <filesystem>
#include <iostream>

namespace {

void on_signal(int sig) { blast::coupler::Supervisor::interrupted = sig; }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  // A full disk or RLIMIT_FSIZE: writes fail with EFBIG and are reported naming the file.
  std::signal(SIGXFSZ, SIG_IGN);
}

std::filesystem::path own_directory() {
  return std::filesystem::canonical("/proc/self/exe").parent_path();
}

/// --list-keys: the core keys, the generic participant keys and, per SECTION=EXE given,
/// that section's keys as EXE describes them.
int list_keys(const std::vector<std::string>& described, const blast::config::Describer& describer) {
  std::vector<blast::config::DescribedSection> sections;
  for (const std::string& spec : described) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
      std::cerr << "coupler: --describe-executable takes SECTION=EXE, got '" << spec << "'\n";
      return 2;
    }
    const std::string section = spec.substr(0, eq), exe = spec.substr(eq + 1);
    sections.push_back({section, exe, describer.describe(section, exe, {})});
  }
  std::cout << "| key | type | default | unit | allowed | description |\n"
            << "|---|---|---|---|---|---|\n";
  blast::config::document_scene(std::cout, sections);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"blastsim coupler: runs a coupled gas-solid blasting scene"};
  std::string scene_file;
  std::string results;
  std::string restart_folder;
  std::vector<std::string> described;
  bool print_config = false, keys = false, quiet = false, accept_missed = false, fail_on_missed = false;
  app.add_option("scene", scene_file, "scene file (JSON)");
  app.add_flag("--print-config", print_config, "print the resolved scene and exit");
  app.add_flag("--list-keys", keys, "print the scene keys (Markdown table) and exit");
  app.add_option("--describe-executable", described,
                 "with --list-keys: also the keys of participant SECTION as program EXE describes "
                 "them (SECTION=EXE, repeatable)");
  auto* results_opt =
      app.add_option("--results", results, "results folder (default: scene.output.folder)");
  app.add_option("--restart", restart_folder,
                 "resume the run of this results folder from its latest restart set (its "
                 "scene.resolved.json and restart/latest; docs/COUPLING.md, \"Restart\")")
      ->excludes(results_opt);
  app.add_flag("-q,--quiet", quiet, "no progress lines");
  auto* accept = app.add_flag(
      "--accept-missed-targets", accept_missed,
      "exit with status 0 when the run completes but a figure of its end summary misses its "
      "target (coupling.targets, the participants' balance targets); without it such a run "
      "exits 3 (docs/COUPLING.md §8)");
  app.add_flag("--fail-on-missed-target", fail_on_missed,
               "exit 3 when a figure of the end summary misses its target: the default (kept "
               "for scripts that name it)")
      ->excludes(accept);
  app.set_version_flag("--version", std::string(blast::kVersion) + " (" + blast::kGitDescribe + ")");
  CLI11_PARSE(app, argc, argv);

  spdlog::set_default_logger(spdlog::stderr_color_mt("coupler"));
  spdlog::set_pattern("[%H:%M:%S] [coupler] %^%v%$");
  try {
    // 1. Documentation of the scene format needs no scene.
    const blast::coupler::ProcessDescriber describer(own_directory());
    if (keys) return list_keys(described, describer);
    if (!restart_folder.empty()) {
      if (!scene_file.empty() || print_config) {
        std::cerr << "coupler: --restart takes the results folder only (no scene file, no "
                     "--print-config)\n";
        return 2;
      }
      const nlohmann::json scene = blast::coupler::resumed_scene(restart_folder);
      install_signal_handlers();
      return blast::coupler::run_scene(
          scene, {own_directory(), restart_folder, quiet, true, !accept_missed});
    }
    if (scene_file.empty()) {
      std::cerr << "coupler: give a scene file (coupler SCENE.json); see --help\n";
      return 2;
    }
    // 2. Read and validate the scene; echo it.
    const nlohmann::json scene = blast::config::load_scene(scene_file, describer);
    if (print_config) {
      std::cout << scene.dump(2) << "\n";
      return 0;
    }
    spdlog::info("blastsim {} ({}): scene '{}' from {}", blast::kVersion, blast::kGitDescribe,
                 scene.at("scene").at("name").get<std::string>(), scene_file);
    // 3. Run it.
    install_signal_handlers();
    return blast::coupler::run_scene(scene, {own_directory(), results, quiet, false, !accept_missed});
  } catch (const blast::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
