#include "navigator.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>

#include "common/pipeline/prepare_method.hpp"
#include "common/eval/result_json.hpp"
#include "common/pipeline/in_process_pipeline.hpp"
#include "common/backends/backend_factory.hpp"
#include "submit_command.hpp"

namespace travel::cli {

struct Navigator::InProcess {
  explicit InProcess(const Config& config, const DataRoot& root)
      : world(root, parse_map_kind(config.map), {.cache_dir = config.cache_dir}), backends(make_backends(config)), method(config.method) {
    prepare_method(method, root, config.cache_dir);
    pipeline = std::make_unique<InProcessPipeline>(world, backends.view(), method);
  }
  World world;
  BackendSet backends;
  MethodOptions method;
  std::unique_ptr<InProcessPipeline> pipeline;
};

Navigator::Navigator(const Config& config)
    : root_(run_data_root(config)),
      graphs_(std::make_unique<World>(root_, parse_map_kind(config.map),
                                         WorldOptions{.with_observations = false, .cache_dir = config.cache_dir})),
      in_process_(std::make_unique<InProcess>(config, root_)) {}

Navigator::Navigator(const Config& config, std::string coordinator, net::CurveSecurity security)
    : root_(run_data_root(config)),
      graphs_(std::make_unique<World>(root_, parse_map_kind(config.map),
                                         WorldOptions{.with_observations = false, .cache_dir = config.cache_dir})),
      coordinator_(std::move(coordinator)),
      security_(std::move(security)) {}

Navigator::~Navigator() = default;

Episode Navigator::episode(const NavigationRequest& request) const {
  if (request.scan.empty() || request.scan.find('/') != std::string::npos ||
      !std::filesystem::exists(root_.connectivity(request.scan)))
    throw BadNavigation("scan", "no scan '" + request.scan + "' under " + root_.root().string());
  if (!graphs_->scene(request.scan)->full_graph().contains(request.start))
    throw BadNavigation("start", "'" + request.start + "' is not a viewpoint of scan " + request.scan);
  if (request.instruction.find_first_not_of(" \t\r\n") == std::string::npos)
    throw BadNavigation("instruction", "the instruction is empty");
  if (request.instruction.size() > kMaxInstructionBytes)
    throw BadNavigation("instruction", "the instruction is longer than " + std::to_string(kMaxInstructionBytes) + " bytes");
  Episode e;
  e.id = request.id;
  e.scan = request.scan;
  e.instruction = request.instruction;
  e.heading = request.heading;
  e.reference = {request.start};
  e.has_reference = false;
  return e;
}

nlohmann::json Navigator::navigate(const Episode& episode) const {
  if (in_process_) return result_to_json(in_process_->pipeline->run(episode));
  // A one-episode run whose evaluator writes into a directory of this host.
  static std::atomic<uint64_t> runs{0};
  std::string pattern = (std::filesystem::temp_directory_path() / "travel-navigate-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error("could not create a temporary directory in " + pattern);
  const std::filesystem::path dir = pattern;
  SubmitOptions options;
  options.run_id = "travel-navigate-" + std::to_string(::getpid()) + "-" + std::to_string(runs++);
  options.out_dir = dir;
  options.progress_label = "travel navigate";
  options.security = security_;
  std::error_code ignored;
  SubmitResult result;
  try {
    result = submit_episodes(coordinator_, {episode}, options);
  } catch (...) {
    std::filesystem::remove_all(dir, ignored);
    throw;
  }
  const auto file = dir / "episodes.jsonl";
  std::string line;
  if (result.report_written && std::filesystem::exists(file)) {
    std::ifstream in(file);
    std::getline(in, line);
  }
  std::filesystem::remove_all(dir, ignored);
  if (line.empty())
    throw Error("the services finished the episode but wrote no record into " + dir.string() +
                " (is their evaluator on another host? it writes the run where it runs)" +
                (result.report_error.empty() ? "" : ": " + result.report_error));
  return nlohmann::json::parse(line);
}

}  // namespace travel::cli
