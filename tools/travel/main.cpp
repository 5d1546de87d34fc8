// travel: the command-line front door (run, demo, submit, eval, report, retrieve, navigate, serve, caption, keygen).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "caption_command.hpp"
#include "data_command.hpp"
#include "eval_command.hpp"
#include "fit_ranking_command.hpp"
#include "report_command.hpp"
#include "retrieve_command.hpp"
#include "keygen_command.hpp"
#include "navigate_command.hpp"
#include "serve_command.hpp"
#include "run_command.hpp"
#include "submit_command.hpp"

int main(int argc, char** argv) {
  using namespace travel::cli;
  using travel::resolve_project_file;
  CLI::App app{"TRAVEL: training-free retrieval and alignment for vision-and-language navigation"};
  app.require_subcommand(1);

  RunArguments run_args;
  CLI::App* run = app.add_subcommand("run", "evaluate TRAVEL on R2R episodes: episodes.jsonl, summary.json, summary.md (--report: the HTML report)");
  add_run_options(*run, run_args);

  FitRankingArguments fit_args;
  CLI::App* fit = app.add_subcommand("fit-ranking", "fit the combined ranking's weights on a training split and write the config with them");
  add_fit_ranking_options(*fit, fit_args);

  RunArguments demo_args;
  demo_args.data = resolve_project_file("data/demo");
  demo_args.out = "out/demo";
  demo_args.report_by_default = true;
  CLI::App* demo = app.add_subcommand("demo", "run the same on the bundled demo world (data/demo) and write its HTML report");
  add_run_options(*demo, demo_args);

  SubmitArguments submit_args;
  CLI::App* submit = app.add_subcommand("submit", "stream R2R episodes to a running coordinator (see travel-launch)");
  add_submit_options(*submit, submit_args);

  EvalArguments eval_args;
  CLI::App* eval = app.add_subcommand("eval", "score any agent's trajectories (R2R results format or episodes.jsonl) on a split");
  add_eval_options(*eval, eval_args);

  CLI::App* data = app.add_subcommand("data", "tools that build and check a data root");
  data->require_subcommand(1);
  ImportReverieArguments import_reverie_args;
  CLI::App* import_reverie = data->add_subcommand(
      "import-reverie", "regroup REVERIE's BBox annotations into observations/objects/<scan>.json");
  add_import_reverie_options(*import_reverie, import_reverie_args);
  DataCheckArguments data_check_args;
  CLI::App* data_check = data->add_subcommand(
      "check", "check that a data root has every part a run on a split reads (exit 0 only then)");
  add_data_check_options(*data_check, data_check_args);
  MakeR4rArguments make_r4r_args;
  CLI::App* make_r4r = data->add_subcommand(
      "make-r4r", "join a split's R2R paths into R4R's (Jain et al. 2019): A's end within --distance of B's start");
  add_make_r4r_options(*make_r4r, make_r4r_args);

  ReportArguments report_args;
  CLI::App* report = app.add_subcommand("report", "write the HTML report and bird's-eye-view plots of an existing run");
  add_report_options(*report, report_args);

  RetrieveArguments retrieve_args;
  CLI::App* retrieve = app.add_subcommand("retrieve", "list (and draw) the top-k nodes of a scan's map for one landmark");
  add_retrieve_options(*retrieve, retrieve_args);
  NavigateArguments navigate_args;
  CLI::App* navigate = app.add_subcommand("navigate", "a path for a new instruction: travel navigate --scan S --start V \"...\"");
  add_navigate_options(*navigate, navigate_args);
  ServeArguments serve_args;
  CLI::App* serve = app.add_subcommand("serve", "navigation over HTTP/JSON: POST /v1/navigate, GET /v1/scans, GET /healthz");
  add_serve_options(*serve, serve_args);
  CaptionArguments caption_args;
  CLI::App* caption = app.add_subcommand(
      "caption", "describe every map node once with a VLM (backends.captioning): an observations overlay for travel run");
  add_caption_options(*caption, caption_args);
  KeygenArguments keygen_args;
  CLI::App* keygen = app.add_subcommand("keygen", "write a CURVE key pair for services.security (PREFIX.key, PREFIX.pub)");
  add_keygen_options(*keygen, keygen_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors exit 2, like bad input
  }
  try {
    if (run->parsed()) return run_command(run_args);
    if (demo->parsed()) return run_command(demo_args);
    if (submit->parsed()) return submit_command(submit_args);
    if (eval->parsed()) return eval_command(eval_args);
    if (fit->parsed()) return fit_ranking_command(fit_args);
    if (import_reverie->parsed()) return import_reverie_command(import_reverie_args);
    if (data_check->parsed()) return data_check_command(data_check_args);
    if (make_r4r->parsed()) return make_r4r_command(make_r4r_args);
    if (report->parsed()) return report_command(report_args);
    if (retrieve->parsed()) return retrieve_command(retrieve_args);
    if (keygen->parsed()) return keygen_command(keygen_args);
    if (caption->parsed()) return caption_command(caption_args);
    if (navigate->parsed()) return navigate_command(navigate_args);
    if (serve->parsed()) return serve_command(serve_args);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
