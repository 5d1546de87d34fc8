// travel: the command-line front door (run, demo, fit-ranking, submit, eval, data, report, retrieve,
// navigate, serve, caption, keygen).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "common/config/config.hpp"

int main(int argc, char** argv) {
  using namespace travel::cli;
  CLI::App app{"TRAVEL: training-free retrieval and alignment for vision-and-language navigation"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, CommandAction>> commands;
  const auto add = [&commands](CLI::App& parent, const char* name, const char* description, const auto& registration) {
    CLI::App* command = parent.add_subcommand(name, description);
    commands.emplace_back(command, registration(*command));
  };

  add(app, "run", "evaluate TRAVEL on R2R episodes: episodes.jsonl, summary.json, summary.md (--report: the HTML report)",
      [](CLI::App& command) { return add_run_command(command); });
  add(app, "fit-ranking", "fit the combined ranking's weights on a training split and write the config with them",
      add_fit_ranking_command);
  add(app, "demo", "run the same on the bundled demo world (data/demo) and write its HTML report", [](CLI::App& command) {
    return add_run_command(command, {.data = travel::resolve_project_file("data/demo"), .out = "out/demo", .report = true});
  });
  add(app, "submit", "stream R2R episodes to a running coordinator (see travel-launch)", add_submit_command);
  add(app, "eval", "score any agent's trajectories (R2R results format or episodes.jsonl) on a split", add_eval_command);
  CLI::App* data = app.add_subcommand("data", "tools that build and check a data root");
  data->require_subcommand(1);
  add(*data, "import-reverie", "regroup REVERIE's BBox annotations into observations/objects/<scan>.json",
      add_import_reverie_command);
  add(*data, "check", "check that a data root has every part a run on a split reads (exit 0 only then)",
      add_data_check_command);
  add(*data, "make-r4r", "join a split's R2R paths into R4R's (Jain et al. 2019): A's end within --distance of B's start",
      add_make_r4r_command);
  add(app, "report", "write the HTML report and bird's-eye-view plots of an existing run", add_report_command);
  add(app, "retrieve", "list (and draw) the top-k nodes of a scan's map for one landmark", add_retrieve_command);
  add(app, "navigate", "a path for a new instruction: travel navigate --scan S --start V \"...\"", add_navigate_command);
  add(app, "serve", "navigation over HTTP/JSON: POST /v1/navigate, GET /v1/scans, GET /healthz", add_serve_command);
  add(app, "caption", "describe every map node once with a VLM (backends.captioning): an observations overlay for travel run",
      add_caption_command);
  add(app, "keygen", "write a CURVE key pair for services.security (PREFIX.key, PREFIX.pub)", add_keygen_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors exit 2, like bad input
  }
  try {
    for (const auto& [command, action] : commands)
      if (command->parsed()) return action();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
