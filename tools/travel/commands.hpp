#pragma once
// The travel subcommands, listed in main.cpp. Each add_<name>_command (in <name>_command.cpp)
// adds the subcommand's options to `command` and returns its action, which holds the arguments
// those options fill (in a shared_ptr), runs the command on them and returns its exit status.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

namespace travel::cli {

using CommandAction = std::function<int()>;

// What `travel demo` changes of `travel run`.
struct RunDefaults {
  std::optional<std::filesystem::path> data;  // unset: the config's data_root
  std::filesystem::path out = "out/run";
  bool report = false;  // write the HTML report into <out>/report unless --report says where
};

CommandAction add_run_command(CLI::App& command, const RunDefaults& defaults = {});
CommandAction add_fit_ranking_command(CLI::App& command);
CommandAction add_submit_command(CLI::App& command);
CommandAction add_eval_command(CLI::App& command);
CommandAction add_import_reverie_command(CLI::App& command);  // travel data import-reverie
CommandAction add_data_check_command(CLI::App& command);      // travel data check
CommandAction add_make_r4r_command(CLI::App& command);        // travel data make-r4r
CommandAction add_report_command(CLI::App& command);
CommandAction add_retrieve_command(CLI::App& command);
CommandAction add_navigate_command(CLI::App& command);
CommandAction add_serve_command(CLI::App& command);
CommandAction add_caption_command(CLI::App& command);
CommandAction add_keygen_command(CLI::App& command);

}  // namespace travel::cli
