#include "submit_command.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include <cstring>
#include <iostream>
#include <optional>
#include <set>
#include <unordered_map>

#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/task.hpp"
#include "common/core/progress.hpp"
#include "common/env/data_root.hpp"
#include "common/eval/observations_missing.hpp"
#include "common/eval/summary.hpp"
#include "common/eval/timing.hpp"
#include "common/net/mdp.hpp"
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
  command.add_option("--task", args.task,
                     "r2r | reverie: the task of the episodes (default: --data reads R2R; an --episodes file's "
                     "fields tell: entries with objId are REVERIE's)")
      ->check(CLI::IsMember({"r2r", "reverie"}));
  command.add_option("--scans", args.scans, travel::option_text::kScans)->delimiter(',');
  command.add_option("--out", args.out, "where the evaluator writes episodes.jsonl, summary.json, summary.md")
      ->capture_default_str();
  command.add_option("--run-id", args.run_id, "name of the run at the coordinator (default: host-pid-time)");
  command.add_option("--timeout-s", args.timeout_s, "fail when the coordinator stays silent this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  net::add_security_flags(command, args.security, {.connects = true});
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

using Clock = std::chrono::steady_clock;

// The DEALER socket to the coordinator, and a monitor of its connection: a coordinator that is
// restarted shows as a disconnect followed by a connect (ZeroMQ reconnects by itself; ZMTP
// heartbeats notice a peer that vanished without closing the connection).
class CoordinatorConnection {
 public:
  struct Event {
    std::optional<v1::CoordinatorMessage> message;
    bool reconnected = false;  // connected again after a disconnect
    Clock::time_point lost_at{};  // with reconnected: when the connection was lost
  };

  CoordinatorConnection(const std::string& endpoint, std::chrono::milliseconds timeout, const net::CurveSecurity& security)
      : endpoint_(endpoint), timeout_(timeout), security_(security), socket_(context_, zmq::socket_type::dealer),
        monitor_(context_, zmq::socket_type::pair) {
    socket_.set(zmq::sockopt::linger, 0);
    net::secure_client_socket(socket_, security, endpoint, "travel submit");
    socket_.set(zmq::sockopt::sndtimeo, static_cast<int>(timeout.count()));
    socket_.set(zmq::sockopt::maxmsgsize, net::mdp::kDefaultMaxMessageSize);  // the coordinator's own limit
    socket_.set(zmq::sockopt::heartbeat_ivl, 1000);
    socket_.set(zmq::sockopt::heartbeat_timeout, 5000);
    const std::string monitor_endpoint = fmt::format("inproc://travel-submit-monitor-{}", static_cast<void*>(this));
    if (zmq_socket_monitor(socket_.handle(), monitor_endpoint.c_str(),
                           ZMQ_EVENT_CONNECTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                               ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) != 0)
      throw Error(std::string("cannot monitor the connection to the coordinator: ") + zmq_strerror(zmq_errno()));
    monitor_.connect(monitor_endpoint);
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

  // The next message or reconnection; throws when neither comes within the timeout.
  Event next() {
    const auto deadline = Clock::now() + timeout_;
    while (true) {
      zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}, {monitor_.handle(), 0, ZMQ_POLLIN, 0}};
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) throw silent("sent nothing");
      try {
        zmq::poll(items, 2, left);
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) continue;
        throw;
      }
      if (items[1].revents & ZMQ_POLLIN) {
        if (connection_changed()) return Event{std::nullopt, true, disconnected_at_};
        continue;
      }
      if (!(items[0].revents & ZMQ_POLLIN)) continue;
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(socket_, std::back_inserter(frames), zmq::recv_flags::dontwait)) continue;
      v1::CoordinatorMessage message;
      if (frames.size() != 1 || !message.ParseFromArray(frames[0].data(), static_cast<int>(frames[0].size()))) {
        spdlog::warn("coordinator at {} sent a message of {} frame(s) that is no travel.v1.CoordinatorMessage: ignored",
                     endpoint_, frames.size());
        continue;
      }
      return Event{std::move(message), false, {}};
    }
  }

  const std::string& endpoint() const { return endpoint_; }

 private:
  // Reads one monitor event; true on a connect that follows a disconnect. A handshake the
  // coordinator refused (CURVE against plain, or a key not on its allow-list) throws at once:
  // waiting would only end in the silence error, which names neither.
  bool connection_changed() {
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(monitor_, std::back_inserter(frames), zmq::recv_flags::dontwait) || frames.empty() ||
        frames[0].size() < sizeof(uint16_t))
      return false;
    uint16_t event = 0;
    std::memcpy(&event, frames[0].data(), sizeof event);
    uint32_t value = 0;
    if (frames[0].size() >= sizeof event + sizeof value) std::memcpy(&value, frames[0].data<char>() + sizeof event, sizeof value);
    if (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) {
      throw Error(fmt::format("the coordinator at {} refused this client's CURVE key {} (status {}): is that public key "
                              "on the coordinator's services.security.allow_list?",
                              endpoint_, security_.keys ? security_.keys->public_key : std::string("(none)"), value));
    }
    if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL && value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
      throw Error(fmt::format(
          "the coordinator at {} uses another security mechanism than this client ({}): give both or neither "
          "services.security (--secret-key and --server-public-key for a CURVE coordinator)",
          endpoint_, security_.enabled() ? "CURVE" : "plain, without keys"));
    }
    if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) {
      spdlog::warn("handshake with the coordinator at {} failed (ZMTP protocol error {:#x}); retrying", endpoint_, value);
      return false;
    }
    if (event == ZMQ_EVENT_DISCONNECTED) {
      if (!disconnected_) {
        spdlog::warn("lost the coordinator at {}; waiting for it to come back", endpoint_);
        disconnected_at_ = Clock::now();
      }
      disconnected_ = true;
      return false;
    }
    if (event == ZMQ_EVENT_CONNECTED && disconnected_) {
      disconnected_ = false;
      return true;
    }
    return false;
  }

  Error silent(const std::string& what) const {
    return Error(fmt::format("the coordinator at {} {} for {} s: is it running (travel-launch prints "
                             "'ready coordinator=ENDPOINT'), and is the endpoint right?",
                             endpoint_, what, std::chrono::duration<double>(timeout_).count()));
  }

  std::string endpoint_;
  std::chrono::milliseconds timeout_;
  net::CurveSecurity security_;
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  zmq::socket_t monitor_;
  bool disconnected_ = false;
  Clock::time_point disconnected_at_{};
};

[[noreturn]] void rejected(const std::string& endpoint, const v1::Status& status) {
  throw Error("the coordinator at " + endpoint + " rejected the run: " + status.message());
}

// One run's client side: the episodes go out in order while fewer than `window` are
// unfinished; each sequence number counts once, whatever the coordinator repeats. After the
// coordinator comes back from a restart the run is opened again, and the episodes without an
// EpisodeDone and the close are sent again (the coordinator's journal has the rest).
class Submission {
 public:
  Submission(CoordinatorConnection& connection, const std::vector<Episode>& episodes, const SubmitOptions& options,
             std::string run_id)
      : connection_(connection), episodes_(episodes), options_(options), run_id_(std::move(run_id)),
        done_(episodes.size(), false), sent_at_(episodes.size()), progress_(options.progress_label, episodes.size()) {
    result_.latency_seconds.reserve(episodes.size());
  }

  SubmitResult run() {
    const auto started = Clock::now();
    open();
    while (true) {
      if (accepted_) stream();
      auto event = connection_.next();
      if (event.reconnected) {
        lost_at_ = lost_at_.value_or(event.lost_at);
        ++result_.reconnects;
        spdlog::warn("the coordinator at {} is back: opening run {} again", connection_.endpoint(), run_id_);
        accepted_ = false;
        open();
        continue;
      }
      const auto& message = *event.message;
      if (message.has_rejected()) {
        // While the run is opened again, what the new coordinator got from before is refused.
        if (!accepted_ && result_.reconnects > 0) {
          spdlog::info("while reopening: the coordinator refused: {}", message.rejected().message());
          continue;
        }
        rejected(connection_.endpoint(), message.rejected());
      }
      if (message.has_run_accepted() && message.run_accepted().run_id() == run_id_) {
        on_accepted(message.run_accepted());
      } else if (message.has_episode_done() && message.episode_done().run_id() == run_id_) {
        on_done(message.episode_done());
      } else if (message.has_run_finished() && message.run_finished().run_id() == run_id_) {
        on_finished(message.run_finished());
        result_.run_seconds = std::chrono::duration<double>(Clock::now() - started).count();
        return result_;
      }
    }
  }

 private:
  void open() {
    v1::ClientMessage open;
    open.mutable_open_run()->set_run_id(run_id_);
    open.mutable_open_run()->set_out_dir(options_.out_dir.string());
    open.mutable_open_run()->set_split(options_.split);
    connection_.send(open);
  }

  void on_accepted(const v1::RunAccepted& accepted) {
    window_ = std::max<uint64_t>(1, accepted.window());
    const bool again = std::exchange(accepted_once_, true);
    accepted_ = true;
    if (!again) {
      spdlog::debug("run {} accepted by {} (window {})", run_id_, connection_.endpoint(), window_);
      return;
    }
    // Everything sent and not done goes again, in runs of consecutive sequence numbers.
    uint64_t again_sent = 0;
    for (size_t first = 0; first < sent_;) {
      if (done_[first]) {
        ++first;
        continue;
      }
      size_t end = first;
      while (end < sent_ && !done_[end] && end - first < options_.batch) ++end;
      send_batch(first, end, /*first_time=*/false);
      again_sent += end - first;
      first = end;
    }
    if (close_sent_) send_close();
    result_.resubmitted += again_sent;
    const double recovery = lost_at_ ? std::chrono::duration<double>(Clock::now() - *lost_at_).count() : 0.0;
    result_.recovery_seconds.push_back(recovery);
    lost_at_.reset();
    spdlog::warn("run {} resumed: the coordinator had {} episodes finished, {} sent again, {:.2f} s after the "
                 "connection came back",
                 run_id_, accepted.finished_before(), again_sent, recovery);
  }

  void stream() {
    while (sent_ < episodes_.size() && sent_ - finished_ < window_) {
      const size_t room = window_ - (sent_ - finished_);
      const size_t count = std::min({options_.batch, room, episodes_.size() - sent_});
      send_batch(sent_, sent_ + count, /*first_time=*/true);
      sent_ += count;
    }
    if (sent_ == episodes_.size() && !close_sent_) {
      send_close();
      close_sent_ = true;
    }
  }

  void send_batch(size_t first, size_t end, bool first_time) {
    v1::ClientMessage batch;
    batch.mutable_episodes()->set_run_id(run_id_);
    batch.mutable_episodes()->set_first_sequence(first);
    for (size_t i = first; i < end; ++i) *batch.mutable_episodes()->add_episodes() = services::to_proto(episodes_[i]);
    if (first_time) {
      const auto now = Clock::now();
      for (size_t i = first; i < end; ++i) sent_at_[i] = now;
    }
    connection_.send(batch);
  }

  void send_close() {
    v1::ClientMessage close;
    close.mutable_close_run()->set_run_id(run_id_);
    close.mutable_close_run()->set_episodes(episodes_.size());
    connection_.send(close);
  }

  void on_done(const v1::EpisodeDone& done) {
    const uint64_t sequence = done.sequence();
    if (sequence >= episodes_.size() || sequence >= sent_ || done_[sequence]) return;  // a repeat, or not ours
    done_[sequence] = true;
    ++finished_;
    result_.latency_seconds.push_back(std::chrono::duration<double>(Clock::now() - sent_at_[sequence]).count());
    if (!done.error().empty()) result_.failed.emplace_back(done.episode_id(), done.error());
    progress_.update(finished_, result_.failed.size());
  }

  void on_finished(const v1::RunFinished& run) {
    progress_.finish();
    result_.episodes = run.episodes();
    result_.errors = run.errors();
    result_.summary_json = run.summary_json();
    result_.out_dir = run.out_dir();
    result_.report_written = run.status().code() == v1::STATUS_CODE_OK;
    result_.report_error = run.status().message();
    result_.stage_requests = run.stage_requests();
    if (result_.episodes != episodes_.size())
      spdlog::warn("the coordinator finished {} episodes of the {} submitted", result_.episodes, episodes_.size());
  }

  CoordinatorConnection& connection_;
  const std::vector<Episode>& episodes_;
  const SubmitOptions& options_;
  std::string run_id_;
  std::vector<bool> done_;  // by sequence
  std::vector<Clock::time_point> sent_at_;
  Progress progress_;
  SubmitResult result_;
  uint64_t window_ = 0;
  size_t sent_ = 0;
  size_t finished_ = 0;
  bool accepted_ = false, accepted_once_ = false, close_sent_ = false;
  std::optional<Clock::time_point> lost_at_;
};

}  // namespace

SubmitResult submit_episodes(const std::string& coordinator, const std::vector<Episode>& episodes,
                             const SubmitOptions& options) {
  CoordinatorConnection connection(coordinator, options.silence_timeout, options.security);
  const std::string run_id = options.run_id.empty() ? default_run_id() : options.run_id;
  return Submission(connection, episodes, options, run_id).run();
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

// The summary line; when any episode failed, the line that says so and what it did to SR first.
std::string describe(const SubmitResult& result) {
  std::string metrics, failures;
  try {
    const auto summary = nlohmann::json::parse(result.summary_json);
    const auto& o = summary.at("overall");
    metrics = fmt::format(": nDTW {:.1f}, accuracy {:.1f}, SR {:.1f}, SPL {:.1f}", 100 * o.value("ndtw", 0.0),
                          100 * o.value("accuracy", 0.0), 100 * o.value("sr", 0.0), 100 * o.value("spl", 0.0));
    if (result.errors > 0 && summary.contains("overall_completed"))
      failures = failures_line(static_cast<int>(result.errors), static_cast<int>(result.episodes),
                               summary.value("unscored", 0) - summary.value("reference_free", 0), o.value("sr", 0.0),
                               summary["overall_completed"].value("sr", 0.0)) +
                 "\n";
    if (const auto missing = summary.value("observations_missing", ObservationsMissing{}); !missing.empty())
      failures += "observations missing: " + observations_missing_line(missing) + "\n";
  } catch (const std::exception&) {
    metrics = " (no summary)";
  }
  return failures + fmt::format("{} episodes ({} errors){} -> {}", result.episodes, result.errors, metrics, result.out_dir);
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
  std::optional<Task> task;
  if (args.task) task = parse_task(*args.task);
  const std::filesystem::path file =
      args.episodes ? *args.episodes : DataRoot(*args.data).split(args.split, task.value_or(Task::kR2R));
  const std::set<std::string> scans(args.scans.begin(), args.scans.end());
  const auto episodes = load_r2r_episodes(file, scans, task);
  if (episodes.empty()) throw Error("no episodes in " + file.string() + " for the selected scans");
  spdlog::info("submitting {} episodes from {} to {}", episodes.size(), file.string(), args.coordinator);
  SubmitOptions options;
  options.run_id = args.run_id;
  options.out_dir = std::filesystem::absolute(args.out);
  options.silence_timeout = std::chrono::seconds(args.timeout_s);
  options.security = net::resolve_security({}, args.security, {.connects = true});
  if (args.data) options.split = args.split;
  const SubmitResult result = submit_episodes(args.coordinator, episodes, options);
  const auto timing = submission_timing(result, result.run_seconds);
  spdlog::info("{:.1f} episodes/s, latency p50 {:.0f} ms, p99 {:.0f} ms, {:.2f} stage requests per episode",
               timing["episodes_per_second"].get<double>(), timing["latency_ms_p50"].get<double>(),
               timing["latency_ms_p99"].get<double>(), timing["requests_per_episode"]["stage"].get<double>());
  if (result.reconnects > 0) {
    double longest = 0;
    for (double r : result.recovery_seconds) longest = std::max(longest, r);
    spdlog::info("coordinator restarts survived: {} ({} episodes sent again, longest recovery {:.2f} s)",
                 result.reconnects, result.resubmitted, longest);
  }
  return report_submission(result, episodes.size());
}

}  // namespace travel::cli
