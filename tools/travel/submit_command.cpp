#include "submit_command.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include <iostream>
#include <set>
#include <unordered_map>

#include "common/core/error.hpp"
#include "common/core/progress.hpp"
#include "common/env/data_root.hpp"
#include "common/eval/timing.hpp"
#include "common/services/codec.hpp"
#include "travel/v1/run.pb.h"
#include "common/core/option_text.hpp"

namespace travel::cli {

void add_submit_options(CLI::App& command, SubmitArguments& args) {
  command.add_option("--coordinator", args.coordinator, "coordinator endpoint, e.g. tcp://127.0.0.1:5556 (see travel-launch's 'ready' line)")
      ->required();
  auto* episodes = command.add_option("--episodes", args.episodes, "R2R JSON file of the episodes to run");
  auto* data = command.add_option("--data", args.data, "data root with r2r/R2R_<split>.json (instead of --episodes)");
  episodes->excludes(data);
  command.add_option("--split", args.split, travel::option_text::kSplit)->capture_default_str();
  command.add_option("--scans", args.scans, travel::option_text::kScans)->delimiter(',');
  command.add_option("--out", args.out, "where the evaluator writes episodes.jsonl, summary.json, summary.md")
      ->capture_default_str();
  command.add_option("--run-id", args.run_id, "name of the run at the coordinator (default: host-pid-time)");
  command.add_option("--timeout-s", args.timeout_s, "fail when the coordinator stays silent this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  services::add_security_flags(command, args.security, {.connects = true});
}

std::string default_run_id() {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return fmt::format("{}-{}-{}", host, ::getpid(), ms);
}

namespace {

class CoordinatorConnection {
 public:
  CoordinatorConnection(const std::string& endpoint, std::chrono::milliseconds timeout, const net::CurveSecurity& security)
      : endpoint_(endpoint), timeout_(timeout), socket_(context_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    net::secure_client_socket(socket_, security, endpoint, "travel submit");
    socket_.set(zmq::sockopt::sndtimeo, static_cast<int>(timeout.count()));
    try {
      socket_.connect(endpoint);
    } catch (const zmq::error_t& e) {
      throw Error("cannot connect to the coordinator at '" + endpoint + "': " + e.what() +
                  " (an endpoint looks like tcp://HOST:PORT or ipc:///PATH)");
    }
  }

  void send(const v1::ClientMessage& message) {
    const std::string body = message.SerializeAsString();
    bool sent = false;
    try {
      sent = socket_.send(zmq::buffer(body), zmq::send_flags::none).has_value();
    } catch (const zmq::error_t& e) {
      throw Error("sending to the coordinator at " + endpoint_ + " failed: " + e.what());
    }
    if (!sent) throw silent("accepted nothing");
  }

  // The next message; throws when none comes within the timeout.
  v1::CoordinatorMessage receive() {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    while (true) {
      int ready = 0;
      try {
        ready = zmq::poll(&item, 1, timeout_);
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) continue;
        throw;
      }
      if (ready == 0) throw silent("sent nothing");
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(socket_, std::back_inserter(frames), zmq::recv_flags::dontwait)) continue;
      v1::CoordinatorMessage message;
      if (frames.size() != 1 || !message.ParseFromArray(frames[0].data(), static_cast<int>(frames[0].size()))) {
        spdlog::warn("coordinator at {} sent a message of {} frame(s) that is no travel.v1.CoordinatorMessage: ignored",
                     endpoint_, frames.size());
        continue;
      }
      return message;
    }
  }

 private:
  Error silent(const std::string& what) const {
    return Error(fmt::format("the coordinator at {} {} for {} s: is it running (travel-launch prints "
                             "'ready coordinator=ENDPOINT'), and is the endpoint right?",
                             endpoint_, what, std::chrono::duration<double>(timeout_).count()));
  }

  std::string endpoint_;
  std::chrono::milliseconds timeout_;
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

[[noreturn]] void rejected(const std::string& endpoint, const v1::Status& status) {
  throw Error("the coordinator at " + endpoint + " rejected the run: " + status.message());
}

}  // namespace

SubmitResult submit_episodes(const std::string& coordinator, const std::vector<Episode>& episodes,
                             const SubmitOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  CoordinatorConnection connection(coordinator, options.silence_timeout, options.security);
  const std::string run_id = options.run_id.empty() ? default_run_id() : options.run_id;

  v1::ClientMessage open;
  open.mutable_open_run()->set_run_id(run_id);
  open.mutable_open_run()->set_out_dir(options.out_dir.string());
  open.mutable_open_run()->set_split(options.split);
  connection.send(open);
  uint64_t window = 0;
  while (window == 0) {
    const auto message = connection.receive();
    if (message.has_rejected()) rejected(coordinator, message.rejected());
    if (message.has_run_accepted() && message.run_accepted().run_id() == run_id)
      window = std::max<uint64_t>(1, message.run_accepted().window());
  }
  spdlog::debug("run {} accepted by {} (window {})", run_id, coordinator, window);

  SubmitResult result;
  Progress progress(options.progress_label, episodes.size());
  std::set<std::string> finished;
  std::unordered_map<std::string, Clock::time_point> sent_at;  // by episode id
  result.latency_seconds.reserve(episodes.size());
  size_t sent = 0;
  bool close_sent = false;
  while (true) {
    while (sent < episodes.size() && sent - finished.size() < window) {
      v1::ClientMessage batch;
      batch.mutable_episodes()->set_run_id(run_id);
      const size_t room = window - (sent - finished.size());
      const size_t count = std::min({options.batch, room, episodes.size() - sent});
      for (size_t i = 0; i < count; ++i) *batch.mutable_episodes()->add_episodes() = services::to_proto(episodes[sent + i]);
      const auto now = Clock::now();
      for (size_t i = 0; i < count; ++i) sent_at.emplace(episodes[sent + i].id, now);
      connection.send(batch);
      sent += count;
    }
    if (sent == episodes.size() && !close_sent) {
      v1::ClientMessage close;
      close.mutable_close_run()->set_run_id(run_id);
      close.mutable_close_run()->set_episodes(episodes.size());
      connection.send(close);
      close_sent = true;
    }
    const auto message = connection.receive();
    if (message.has_rejected()) rejected(coordinator, message.rejected());
    if (message.has_episode_done() && message.episode_done().run_id() == run_id) {
      const auto& done = message.episode_done();
      if (!finished.insert(done.episode_id()).second) continue;  // a duplicate
      if (const auto at = sent_at.find(done.episode_id()); at != sent_at.end())
        result.latency_seconds.push_back(std::chrono::duration<double>(Clock::now() - at->second).count());
      if (!done.error().empty()) result.failed.emplace_back(done.episode_id(), done.error());
      progress.update(finished.size(), result.failed.size());
    } else if (message.has_run_finished() && message.run_finished().run_id() == run_id) {
      const auto& run = message.run_finished();
      progress.finish();
      result.episodes = run.episodes();
      result.errors = run.errors();
      result.summary_json = run.summary_json();
      result.out_dir = run.out_dir();
      result.report_written = run.status().code() == v1::STATUS_CODE_OK;
      result.report_error = run.status().message();
      result.stage_requests = run.stage_requests();
      result.run_seconds = std::chrono::duration<double>(Clock::now() - started).count();
      if (result.episodes != episodes.size())
        spdlog::warn("the coordinator finished {} episodes of the {} submitted", result.episodes, episodes.size());
      return result;
    }
  }
}

nlohmann::json submission_timing(const SubmitResult& result, double wall_seconds) {
  nlohmann::json timing = timing_json(wall_seconds, result.episodes, result.latency_seconds);
  timing["run_seconds"] = result.run_seconds;
  const double episodes = static_cast<double>(std::max<uint64_t>(1, result.episodes));
  timing["requests_per_episode"] = {{"stage", static_cast<double>(result.stage_requests) / episodes},
                                    {"evaluator", result.episodes ? 1.0 : 0.0},
                                    {"total", static_cast<double>(result.stage_requests) / episodes +
                                                  (result.episodes ? 1.0 : 0.0)}};
  return timing;
}

std::string describe(const SubmitResult& result) {
  std::string metrics;
  try {
    const auto summary = nlohmann::json::parse(result.summary_json);
    const auto& o = summary.at("overall");
    metrics = fmt::format(": nDTW {:.1f}, accuracy {:.1f}, SR {:.1f}, SPL {:.1f}", 100 * o.value("ndtw", 0.0),
                          100 * o.value("accuracy", 0.0), 100 * o.value("sr", 0.0), 100 * o.value("spl", 0.0));
  } catch (const std::exception&) {
    metrics = " (no summary)";
  }
  return fmt::format("{} episodes ({} errors){} -> {}", result.episodes, result.errors, metrics, result.out_dir);
}

int report_submission(const SubmitResult& result, size_t submitted) {
  for (size_t i = 0; i < result.failed.size() && i < 20; ++i)
    spdlog::warn("episode {}: {}", result.failed[i].first, result.failed[i].second);
  if (result.failed.size() > 20) spdlog::warn("... and {} more episodes with errors", result.failed.size() - 20);
  if (!result.report_written) spdlog::error("{}", result.report_error);
  std::cout << describe(result) << std::endl;
  const bool all_ok = result.report_written && result.errors == 0 && result.failed.empty() && result.episodes == submitted;
  return all_ok ? 0 : 1;
}

int submit_command(const SubmitArguments& args) {
  if (!args.episodes && !args.data) throw Error("travel submit needs --episodes FILE or --data DIR (with --split NAME)");
  const std::filesystem::path file = args.episodes ? *args.episodes : DataRoot(*args.data).split(args.split);
  const std::set<std::string> scans(args.scans.begin(), args.scans.end());
  const auto episodes = load_r2r_episodes(file, scans);
  if (episodes.empty()) throw Error("no episodes in " + file.string() + " for the selected scans");
  spdlog::info("submitting {} episodes from {} to {}", episodes.size(), file.string(), args.coordinator);
  SubmitOptions options;
  options.run_id = args.run_id;
  options.out_dir = std::filesystem::absolute(args.out);
  options.silence_timeout = std::chrono::seconds(args.timeout_s);
  options.security = services::resolve_security({}, args.security, {.connects = true});
  if (args.data) options.split = args.split;
  const SubmitResult result = submit_episodes(args.coordinator, episodes, options);
  const auto timing = submission_timing(result, result.run_seconds);
  spdlog::info("{:.1f} episodes/s, latency p50 {:.0f} ms, p99 {:.0f} ms, {:.2f} stage requests per episode",
               timing["episodes_per_second"].get<double>(), timing["latency_ms_p50"].get<double>(),
               timing["latency_ms_p99"].get<double>(), timing["requests_per_episode"]["stage"].get<double>());
  return report_submission(result, episodes.size());
}

}  // namespace travel::cli
