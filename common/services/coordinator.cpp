#include "common/services/coordinator.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <zmq_addon.hpp>

#include "common/pipeline/episode_flow.hpp"
#include "common/net/status.hpp"
#include "common/net/zap_authenticator.hpp"
#include "common/services/codec.hpp"
#include "common/services/run_journal.hpp"
#include "common/services/stage_handlers.hpp"
#include "travel/v1/run.pb.h"

// Backpressure: requests outstanding per service stay within what its workers take at once;
// the rest wait in the coordinator.
//
// Faults: each finished episode goes into the run's journal (run_journal.hpp) before its
// EpisodeDone is sent, so a coordinator killed and started again resumes a run its client opens
// again and runs only what the journal does not list; an episode sent twice (by sequence
// number) runs once. A restarted evaluator (NOT_FOUND) gets the run opened again; an evaluator
// that does not answer is asked again until it does, since only it writes the record.
//
// Memory: at most `window` episodes in flight over all runs, and per run at most `window`
// unfinished episodes held (queued or in flight; a client that sends more is told so and the
// rest dropped), plus a bit per finished episode and the text of its error if it failed.

namespace travel::services {

namespace {

int64_t unix_ms_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

}  // namespace

class Coordinator::Impl {
 public:
  Impl(zmq::context_t& context, CoordinatorOptions options)
      : options_(std::move(options)),
        frontend_(context, zmq::socket_type::router),
        client_(context, net::ClientOptions{options_.broker, options_.retry, net::mdp::kDefaultMaxMessageSize, options_.security}) {
    frontend_.set(zmq::sockopt::maxmsgsize, net::mdp::kDefaultMaxMessageSize);
    frontend_.set(zmq::sockopt::linger, 0);
    net::secure_server_socket(frontend_, options_.security, options_.bind, "coordinator");
    if (options_.security.enabled()) zap_.emplace(context, options_.security.allow_list, "coordinator");
    frontend_.bind(options_.bind);
    for (const std::string& stage : kStageServices) {
      const OptionEntries entries = stage_options(options_.run_options, stage);
      stage_options_[stage] = {options_digest(entries), {entries.begin(), entries.end()}};
    }
  }

  std::string endpoint() const { return frontend_.get(zmq::sockopt::last_endpoint); }

  // One zmq::poll waits on the clients and the broker at once (until the next attempt of a
  // request times out, at most 100 ms so that stop() is seen), so neither side waits for the
  // other's poll to time out.
  void run(const std::atomic<bool>& stopping) {
    while (!stopping) {
      zmq::pollitem_t items[] = {{frontend_.handle(), 0, ZMQ_POLLIN, 0}, {client_.socket_handle(), 0, ZMQ_POLLIN, 0}};
      auto timeout = std::chrono::milliseconds(100);
      if (const auto due = client_.next_deadline())
        timeout = std::min(timeout, net::mdp::poll_timeout_until(*due, net::mdp::Clock::now()));
      try {
        zmq::poll(items, 2, timeout);
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
      }
      if (items[0].revents & ZMQ_POLLIN) drain_frontend();
      admit();
      // Also when nothing arrived: an attempt whose time is up is retried or failed here.
      if (client_.in_flight() > 0)
        for (auto& reply : client_.poll(std::chrono::milliseconds(0))) handle_reply(reply);
      announce_finished();
      ask_capacities();
      log_load();
    }
  }

 private:
  enum class Stage {
    kOpenRun,
    kReopenRun,  // the evaluator lost the run (it was restarted)
    kLandmarks,
    kRetrieval,
    kPaths,
    kGrounding,
    kAlignment,
    kRating,
    kEvaluate,
    kRecordOf,  // the record of an episode finished before, for a client that sent it again
    kCloseRun,
    kCapacity  // the broker's mmi.capacity answer for the service in run_id
  };

  struct Run {
    std::string id;
    std::string client;  // ROUTER identity of the client that last sent for this run
    v1::RunOptions options;
    std::unique_ptr<RunJournal> journal;
    std::deque<std::pair<uint64_t, Episode>> queued;  // sequence, episode
    std::unordered_set<uint64_t> unfinished;           // sequences queued or in flight
    std::vector<bool> done;                            // by sequence: finished (journaled)
    std::unordered_map<uint64_t, std::string> errors_of;  // finished in error, by sequence
    std::unordered_map<std::string, uint64_t> sequence_of_id;  // the episode ids taken, by their first sequence
    std::unordered_map<uint64_t, std::string> refused;  // queued to end as an error at once, and why
    uint64_t next_sequence = 0;  // for a batch without first_sequence
    uint64_t finished = 0;
    uint64_t errors = 0;
    uint64_t resumed = 0;  // finished episodes read back from the journal
    bool open = false;  // the evaluator has accepted it
    bool reopening = false;
    std::vector<uint64_t> awaiting_reopen;  // flights to evaluate once the evaluator has it again
    std::vector<uint64_t> records_awaiting_reopen;  // finished sequences whose record to ask for then
    bool closing = false;
    uint64_t expected = 0;
    bool close_sent = false;
    uint64_t stage_requests = 0;  // sent to the stage services, retries not counted

    [[nodiscard]] bool is_done(uint64_t sequence) const { return sequence < done.size() && done[sequence]; }
  };

  struct Flight {
    std::string run_id;
    uint64_t sequence = 0;
    EpisodeFlow flow;
    GroundingMatrix round_matrix;  // the grounding round in flight, gathered from its batches
    int batches_pending = 0;
  };

  struct Finished {
    std::string run_id;
    FinishedEpisode episode;
    std::string record, prediction;
  };

  struct Task {
    Stage stage;
    uint64_t flight = 0;
    size_t offset = 0;  // first node of a grounding batch
    std::string run_id;
    std::string service;
  };

  // A request waiting for room in its service's share of outstanding requests.
  struct Outgoing {
    Task task;
    std::string body;
    net::RetryPolicy policy;
  };

  // Backpressure: requests outstanding at the broker per service stay within `limit`, which
  // follows what the service's workers take at once (the broker's mmi.capacity); the rest wait
  // here, in order, and cost nothing at the broker or its workers.
  struct ServiceLoad {
    size_t outstanding = 0;
    size_t limit = kInitialOutstandingLimit;
    std::deque<Outgoing> waiting;
  };
  static constexpr size_t kInitialOutstandingLimit = 256;  // until the broker has answered
  static constexpr size_t kOutstandingPerCapacity = 8;
  static constexpr size_t kMinimumOutstandingLimit = 64;

  // ---- clients -------------------------------------------------------------------------
  void drain_frontend() {
    while (true) {
      std::vector<zmq::message_t> frames;
      const auto received = zmq::recv_multipart(frontend_, std::back_inserter(frames), zmq::recv_flags::dontwait);
      if (!received) return;
      if (frames.size() != 2) {
        spdlog::warn("client message with {} frames instead of identity + body: dropped", frames.size());
        continue;
      }
      const std::string client = frames[0].to_string();
      v1::ClientMessage message;
      if (!message.ParseFromArray(frames[1].data(), static_cast<int>(frames[1].size()))) {
        spdlog::warn("client {}: ClientMessage of {} bytes does not parse: rejected", hex(client), frames[1].size());
        reject(client, "travel.v1.ClientMessage does not parse");
        continue;
      }
      handle_client(client, message);
    }
  }

  void handle_client(const std::string& client, const v1::ClientMessage& message) {
    switch (message.kind_case()) {
      case v1::ClientMessage::kOpenRun: return open_run(client, message.open_run());
      case v1::ClientMessage::kEpisodes: {
        auto it = runs_.find(message.episodes().run_id());
        if (it == runs_.end()) {
          reject(client, "episodes for run '" + message.episodes().run_id() + "', which is not open");
          return;
        }
        for (const auto& e : message.episodes().episodes())
          if (e.reference().empty()) {  // reference[0] is the start every stage plans from
            reject(client, "episode '" + e.id() + "' of run '" + message.episodes().run_id() + "' has no reference path");
            return;
          }
        it->second.client = client;
        return receive_episodes(it->second, message.episodes());
      }
      case v1::ClientMessage::kCloseRun: {
        auto it = runs_.find(message.close_run().run_id());
        if (it == runs_.end()) {
          reject(client, "close for run '" + message.close_run().run_id() + "', which is not open");
          return;
        }
        it->second.client = client;
        it->second.closing = true;
        it->second.expected = message.close_run().episodes();
        maybe_close(it->second);
        return;
      }
      default:
        reject(client, "ClientMessage carries nothing");
    }
  }

  // A new run, a run this coordinator knows (a client that reconnected), or a run its journal
  // knows (this coordinator was restarted).
  void open_run(const std::string& client, const v1::RunOptions& options) {
    const std::string& id = options.run_id();
    if (id.empty()) return reject(client, "run id is empty");
    if (auto it = runs_.find(id); it != runs_.end()) {
      Run& run = it->second;
      if (run.options.out_dir() != options.out_dir())
        return reject(client, "run id '" + id + "' is already in use (with out_dir " + run.options.out_dir() + ")");
      run.client = client;
      spdlog::info("run {} opened again by client {} ({} episodes finished)", id, hex(client), run.finished);
      if (run.open) accept(run);  // else the evaluator's answer accepts it
      return;
    }
    Run run;
    run.id = id;
    run.client = client;
    run.options = options;
    try {
      run.journal = std::make_unique<RunJournal>(journal_file(options_.journal_dir, id, "coordinator"), options);
    } catch (const std::exception& e) {
      return reject(client, "run " + id + " cannot keep its journal: " + e.what() +
                                " (services.journal_dir names a writable directory for it)");
    }
    for (const auto& f : run.journal->finished()) {
      mark_done(run, f.sequence, f.error);
      run.sequence_of_id.emplace(f.episode_id, f.sequence);
    }
    run.resumed = run.finished;
    // What the evaluator writes into summary.json: this coordinator's options are the run's.
    run.options.mutable_method_options()->insert(options_.run_options.begin(), options_.run_options.end());
    if (run.journal->resumed())
      spdlog::info("run {} resumed from {}: {} episodes finished ({} in error)", id, run.journal->file().string(),
                   run.finished, run.errors);
    run.options.set_finished_before(run.finished);
    v1::EvaluatorMessage open;
    *open.mutable_open_run() = run.options;
    runs_[id] = std::move(run);
    send(Stage::kOpenRun, 0, kEvaluatorService, open.SerializeAsString(), id);
    spdlog::info("run {} opened by client {}", id, hex(client));
  }

  void accept(const Run& run) {
    v1::CoordinatorMessage out;
    out.mutable_run_accepted()->set_run_id(run.id);
    out.mutable_run_accepted()->set_window(static_cast<uint32_t>(options_.window));
    out.mutable_run_accepted()->set_finished_before(run.finished);
    reply_to(run.client, out);
  }

  // Queues the batch's episodes that are neither finished (those are answered again at once)
  // nor already queued or in flight, up to the run's window of unfinished episodes. One whose
  // id an earlier position of the run holds is queued to end as an error record saying so.
  void receive_episodes(Run& run, const v1::EpisodeBatch& batch) {
    const uint64_t first = batch.has_first_sequence() ? batch.first_sequence() : run.next_sequence;
    uint64_t dropped = 0;
    for (int i = 0; i < batch.episodes_size(); ++i) {
      const uint64_t sequence = first + static_cast<uint64_t>(i);
      if (run.is_done(sequence)) {  // its record is the evaluator's
        ask_record_of(run, sequence);
        continue;
      }
      if (run.unfinished.count(sequence)) continue;  // sent again while it runs
      if (static_cast<int>(run.unfinished.size()) >= options_.window) {
        ++dropped;
        continue;
      }
      run.unfinished.insert(sequence);
      const auto [taken, fresh] = run.options.repeated_ids()
                                      ? std::pair{run.sequence_of_id.end(), true}
                                      : run.sequence_of_id.emplace(batch.episodes(i).id(), sequence);
      if (!fresh && taken->second != sequence) {
        // The same id at another position: not run a second time, but an error record of its
        // own, so that the client's count and the evaluator's agree and nothing goes missing.
        const std::string why = "episode id '" + batch.episodes(i).id() + "' was already submitted to run " + run.id +
                                " (as episode #" + std::to_string(taken->second) + "); not run twice";
        spdlog::warn("run {}: episode #{}: {}", run.id, sequence, why);
        run.refused.emplace(sequence, why);
      }
      run.queued.emplace_back(sequence, from_proto(batch.episodes(i)));
    }
    run.next_sequence = std::max(run.next_sequence, first + static_cast<uint64_t>(batch.episodes_size()));
    if (dropped > 0) {
      spdlog::warn("run {}: {} episodes beyond its window of {} unfinished ones dropped", run.id, dropped,
                   options_.window);
      reject(run.client, "run " + run.id + ": " + std::to_string(dropped) + " episodes beyond the window of " +
                             std::to_string(options_.window) + " unfinished ones were dropped: send them again later");
    }
  }

  void mark_done(Run& run, uint64_t sequence, const std::string& error) {
    if (run.is_done(sequence)) return;
    if (sequence >= run.done.size()) run.done.resize(std::max<size_t>(sequence + 1, run.done.size() * 2), false);
    run.done[sequence] = true;
    run.finished++;
    if (!error.empty()) {
      run.errors++;
      run.errors_of[sequence] = error;
    }
  }

  void episode_done(const Run& run, const Finished& finished) {
    v1::CoordinatorMessage done;
    auto* episode = done.mutable_episode_done();
    episode->set_run_id(run.id);
    episode->set_episode_id(finished.episode.episode_id);
    episode->set_sequence(finished.episode.sequence);
    episode->set_error(finished.episode.error);
    episode->set_record(finished.record);
    episode->set_prediction(finished.prediction);
    reply_to(run.client, done);
  }

  void reply_to(const std::string& client, const v1::CoordinatorMessage& message) {
    const std::string body = message.SerializeAsString();  // must outlive the buffers
    std::array<zmq::const_buffer, 2> frames{zmq::buffer(client), zmq::buffer(body)};
    try {
      zmq::send_multipart(frontend_, frames, zmq::send_flags::dontwait);
    } catch (const zmq::error_t& e) {
      spdlog::warn("client {}: reply not delivered: {}", hex(client), e.what());
    }
  }

  void reject(const std::string& client, const std::string& why) {
    v1::CoordinatorMessage m;
    *m.mutable_rejected() = net::make_status(v1::STATUS_CODE_INVALID_ARGUMENT, why);
    reply_to(client, m);
  }

  // ---- episodes ------------------------------------------------------------------------
  void admit() {
    bool admitted = true;
    while (admitted && static_cast<int>(flights_.size()) < options_.window) {
      admitted = false;
      for (auto& [id, run] : runs_) {
        if (!run.open || run.queued.empty() || static_cast<int>(flights_.size()) >= options_.window) continue;
        auto [sequence, episode] = std::move(run.queued.front());
        run.queued.pop_front();
        start(run, sequence, std::move(episode));
        admitted = true;
      }
    }
  }

  void start(Run& run, uint64_t sequence, Episode episode) {
    const uint64_t id = next_flight_++;
    flights_.emplace(id, Flight{run.id, sequence, EpisodeFlow(std::move(episode), options_.method), {}, 0});
    if (const auto refused = run.refused.find(sequence); refused != run.refused.end()) {
      const std::string why = refused->second;
      run.refused.erase(refused);
      return fail(id, why);  // an error record, without asking any stage
    }
    request_next(id);
  }

  // What the episode's flow needs next, as a request to its stage service.
  void request_next(uint64_t id) {
    const EpisodeFlow& flow = flights_.at(id).flow;
    switch (flow.step()) {
      case EpisodeFlow::Step::kLandmarks: {
        v1::LandmarksRequest request;
        fill_header(request.mutable_header(), id, kLandmarksService);
        request.set_instruction(flow.episode().instruction);
        return send(Stage::kLandmarks, id, kLandmarksService, request.SerializeAsString());
      }
      case EpisodeFlow::Step::kRetrieval: {
        const RetrievalAsk ask = flow.retrieval_ask();
        v1::RetrievalRequest request;
        fill_header(request.mutable_header(), id, kRetrievalService);
        request.set_scan(flow.episode().scan);
        for (const auto& l : flow.landmarks()) request.add_landmarks(l);
        request.set_k(ask.k);
        request.set_node_scores(ask.node_scores);
        request.set_goal_room(ask.goal_room);
        request.set_goal_room_weight(ask.goal_room_weight);
        request.set_waypoints(ask.waypoints);
        request.set_target(ask.target);
        return send(Stage::kRetrieval, id, kRetrievalService, request.SerializeAsString());
      }
      case EpisodeFlow::Step::kPaths: {
        const PathsAsk& ask = flow.paths_ask();
        v1::PathsRequest request;
        fill_header(request.mutable_header(), id, kPathsService);
        request.set_scan(flow.episode().scan);
        request.set_start(ask.start);
        request.mutable_node_scores()->Add(ask.node_scores.begin(), ask.node_scores.end());
        to_proto(ask.goals, request.mutable_goals());
        request.set_landmark_count(static_cast<int>(ask.landmark_count));
        request.set_heading(ask.heading);
        for (const auto& w : ask.waypoints) request.add_waypoints(w);
        return send(Stage::kPaths, id, kPathsService, request.SerializeAsString());
      }
      case EpisodeFlow::Step::kGrounding: return request_grounding_round(id);
      case EpisodeFlow::Step::kRanking: {
        v1::AlignmentRequest request;
        fill_header(request.mutable_header(), id, kAlignmentService);
        to_proto(flow.schedule(), &request);
        request.set_repeats(options_.method.repeats);
        request.set_seed(options_.method.seed);
        if (options_.method.ranking == Ranking::kCombined) request.set_instruction(flow.episode().instruction);
        return send(Stage::kAlignment, id, kAlignmentService, request.SerializeAsString());
      }
      case EpisodeFlow::Step::kRating: {
        v1::RatingRequest request;
        fill_header(request.mutable_header(), id, kRatingService);
        request.set_scan(flow.episode().scan);
        request.set_instruction(flow.episode().instruction);
        for (const auto& l : flow.landmarks()) request.add_landmarks(l);
        to_proto(flow.hypotheses(), request.mutable_hypotheses());
        request.set_repeats(options_.method.repeats);
        request.set_seed(options_.method.seed);
        return send(Stage::kRating, id, kRatingService, request.SerializeAsString());
      }
      case EpisodeFlow::Step::kEvaluation: return evaluate(id);
    }
  }

  template <typename Header>
  void fill_header(Header* header, uint64_t flight, const std::string& what) {
    header->set_request_id(std::to_string(flight) + "/" + what + "/" + std::to_string(next_request_++));
    header->set_episode_id(flights_.at(flight).flow.episode().id);
    if (options_.retry.deadline.count() > 0) header->set_deadline_unix_ms(unix_ms_now() + options_.retry.deadline.count());
    if (const auto stage = stage_options_.find(what); stage != stage_options_.end()) {
      header->set_options_digest(stage->second.digest);
      *header->mutable_options() = stage->second.entries;
    }
  }

  void send(Stage stage, uint64_t flight, const std::string& service, std::string body, std::string run_id = {},
            size_t offset = 0) {
    if (service != kEvaluatorService) {
      const auto f = flights_.find(flight);
      const auto run = f == flights_.end() ? runs_.end() : runs_.find(f->second.run_id);
      if (run != runs_.end()) run->second.stage_requests++;
    }
    auto [found, first_use] = load_.try_emplace(service);
    ServiceLoad& load = found->second;
    if (first_use) ask_capacity(service);
    Outgoing outgoing{Task{stage, flight, offset, std::move(run_id), service}, std::move(body), options_.retry};
    if (load.outstanding < load.limit && load.waiting.empty()) return transmit(load, std::move(outgoing));
    load.waiting.push_back(std::move(outgoing));
  }

  void transmit(ServiceLoad& load, Outgoing outgoing) {
    const net::RequestId id = client_.send(outgoing.task.service, std::move(outgoing.body), outgoing.policy);
    ++load.outstanding;
    tasks_[id] = std::move(outgoing.task);
  }

  // A request of `service` is no longer outstanding: the next waiting ones go out.
  void release(const std::string& service) {
    ServiceLoad& load = load_[service];
    if (load.outstanding > 0) --load.outstanding;
    release_waiting(load);
  }

  // Once a second, each service in use is asked what its workers take at once.
  void ask_capacities() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_capacity_query_) return;
    next_capacity_query_ = now + std::chrono::milliseconds(1000);
    for (const auto& [service, load] : load_) ask_capacity(service);
  }

  void ask_capacity(const std::string& service) {
    if (!asking_capacity_.insert(service).second) return;
    const net::RequestId id = client_.send(std::string(net::mdp::kServiceCapacity), service, options_.retry);
    tasks_[id] = Task{Stage::kCapacity, 0, 0, service, {}};
  }

  // "<capacity> <queue limit>": the limit follows the capacity, within the broker's queue.
  void on_capacity(const std::string& service, const net::Reply& reply) {
    asking_capacity_.erase(service);
    std::istringstream text(reply.body);
    size_t capacity = 0, queue_limit = 0;
    if (!reply.ok() || !(text >> capacity >> queue_limit)) return;
    ServiceLoad& load = load_[service];
    const size_t ceiling = std::max<size_t>(1, queue_limit / 2);
    load.limit = std::min(ceiling, std::max(kMinimumOutstandingLimit, kOutstandingPerCapacity * capacity));
    release_waiting(load);
  }

  void release_waiting(ServiceLoad& load) {
    while (load.outstanding < load.limit && !load.waiting.empty()) {
      Outgoing next = std::move(load.waiting.front());
      load.waiting.pop_front();
      transmit(load, std::move(next));
    }
  }

  void handle_reply(net::Reply& reply) {
    auto it = tasks_.find(reply.id);
    if (it == tasks_.end()) return;
    const Task task = std::move(it->second);
    tasks_.erase(it);
    if (task.stage == Stage::kCapacity) return on_capacity(task.run_id, reply);
    release(task.service);
    if (task.stage == Stage::kOpenRun || task.stage == Stage::kCloseRun) return handle_run_reply(task, reply);
    if (task.stage == Stage::kReopenRun) return handle_reopened(task, reply);
    if (task.stage == Stage::kRecordOf) return handle_record_of(task.run_id, task.offset, reply);
    if (!flights_.count(task.flight)) return;
    if (task.stage == Stage::kEvaluate) return handle_evaluated(task.flight, reply);
    if (!reply.ok()) {
      return fail(task.flight, reply.service + " service failed: " + v1::StatusCode_Name(reply.status.code()) + ": " +
                                   reply.status.message());
    }
    try {
      switch (task.stage) {
        case Stage::kLandmarks: return on_landmarks(task.flight, parse_body<v1::LandmarksReply>(reply.body));
        case Stage::kRetrieval: return on_retrieval(task.flight, parse_body<v1::RetrievalReply>(reply.body));
        case Stage::kPaths: return on_paths(task.flight, parse_body<v1::PathsReply>(reply.body));
        case Stage::kGrounding:
          return on_grounding(task.flight, task.offset, parse_body<v1::GroundingReply>(reply.body));
        case Stage::kAlignment: return on_alignment(task.flight, parse_body<v1::AlignmentReply>(reply.body));
        case Stage::kRating: return on_rating(task.flight, parse_body<v1::RatingReply>(reply.body));
        default: return;
      }
    } catch (const std::exception& e) {
      fail(task.flight, reply.service + " service reply unusable: " + e.what());
    }
  }

  void on_landmarks(uint64_t id, const v1::LandmarksReply& reply) {
    EpisodeFlow& flow = flights_.at(id).flow;
    flow.add_usage(from_proto(reply.usage()));
    flow.take_landmarks(to_vector(reply.landmarks()));
    request_next(id);
  }

  void on_retrieval(uint64_t id, v1::RetrievalReply reply) {
    EpisodeFlow& flow = flights_.at(id).flow;
    flow.add_usage(from_proto(reply.usage()));
    std::vector<PointedObject> pointed;
    pointed.reserve(static_cast<size_t>(reply.pointed_size()));
    for (const auto& p : reply.pointed()) pointed.push_back({p.node(), p.object()});
    flow.take_retrieval(
        {from_proto(reply.goals()), to_vector(reply.node_scores()), to_vector(reply.waypoints()), std::move(pointed)});
    request_next(id);
  }

  void on_paths(uint64_t id, v1::PathsReply&& reply) {
    flights_.at(id).flow.take_paths(
        {from_proto(std::move(*reply.mutable_hypotheses())), reply.problem(), reply.kept_short()});
    request_next(id);
  }

  // A grounding round's nodes go out in batches across the grounding workers; the flow takes
  // the round when all have answered.
  void request_grounding_round(uint64_t id) {
    Flight& f = flights_.at(id);
    const auto& round = f.flow.grounding_round();
    const auto& landmarks = f.flow.landmarks();
    f.round_matrix.assign(landmarks.size(), std::vector<double>(round.size(), 0.0));
    const size_t batch = static_cast<size_t>(std::max(1, options_.grounding_batch_nodes));
    for (size_t offset = 0; offset < round.size(); offset += batch) {
      v1::GroundingRequest request;
      fill_header(request.mutable_header(), id, kGroundingService);
      request.set_scan(f.flow.episode().scan);
      for (const auto& l : landmarks) request.add_landmarks(l);
      for (size_t j = offset; j < std::min(round.size(), offset + batch); ++j) request.add_nodes(round[j]);
      ++f.batches_pending;
      send(Stage::kGrounding, id, kGroundingService, request.SerializeAsString(), {}, offset);
    }
  }

  void on_grounding(uint64_t id, size_t offset, const v1::GroundingReply& reply) {
    Flight& f = flights_.at(id);
    f.flow.add_usage(from_proto(reply.usage()));
    const GroundingMatrix part = from_proto(reply.matrix());
    const size_t landmarks = f.flow.landmarks().size();
    const size_t width =
        std::min(f.flow.grounding_round().size() - offset, static_cast<size_t>(std::max(1, options_.grounding_batch_nodes)));
    if (part.size() != landmarks)
      return fail(id, "grounding service replied with " + std::to_string(part.size()) + " rows for " +
                          std::to_string(landmarks) + " landmarks");
    for (size_t i = 0; i < part.size(); ++i) {
      if (part[i].size() != width) return fail(id, "grounding service replied with a row of the wrong width");
      for (size_t j = 0; j < width; ++j) f.round_matrix[i][offset + j] = part[i][j];
    }
    if (--f.batches_pending > 0) return;
    f.flow.take_grounding(f.round_matrix);
    request_next(id);
  }

  void on_alignment(uint64_t id, const v1::AlignmentReply& reply) {
    flights_.at(id).flow.take_ranking({to_vector(reply.scores()), to_vector(reply.chosen())});
    evaluate(id);
  }

  void on_rating(uint64_t id, const v1::RatingReply& reply) {
    EpisodeFlow& flow = flights_.at(id).flow;
    flow.add_usage(from_proto(reply.usage()));
    flow.take_ranking({to_vector(reply.scores()), to_vector(reply.chosen())});
    evaluate(id);
  }

  void fail(uint64_t id, const std::string& why) {
    flights_.at(id).flow.fail(why);
    // Later replies of this episode's other requests find no task and are ignored; its requests
    // still waiting for room are dropped.
    std::vector<std::string> released;
    for (auto it = tasks_.begin(); it != tasks_.end();)
      if (it->second.flight == id && it->second.stage != Stage::kEvaluate && it->second.stage != Stage::kCapacity) {
        client_.cancel(it->first);
        released.push_back(it->second.service);
        it = tasks_.erase(it);
      } else {
        ++it;
      }
    for (auto& [service, load] : load_)
      std::erase_if(load.waiting, [id](const Outgoing& o) { return o.task.flight == id && o.task.stage != Stage::kEvaluate; });
    for (const auto& service : released) release(service);
    evaluate(id);
  }

  void evaluate(uint64_t id) {
    Flight& f = flights_.at(id);
    v1::EvaluatorMessage message;
    message.set_run_id(f.run_id);
    *message.mutable_result() = to_proto(f.flow.result(), f.sequence);
    send(Stage::kEvaluate, id, kEvaluatorService, message.SerializeAsString());
  }

  void handle_evaluated(uint64_t id, const net::Reply& reply) {
    auto run_it = runs_.find(flights_.at(id).run_id);
    if (run_it == runs_.end()) {
      flights_.erase(id);
      return;
    }
    Run& run = run_it->second;
    v1::EvaluatorReply evaluated;
    if (evaluator_silent(reply)) {
      spdlog::warn("run {}: the evaluator did not record episode {} ({}); sending it again", run.id,
                   flights_.at(id).flow.episode().id, reply.status.message());
      return evaluate(id);
    }
    std::string error, record, prediction;
    if (!reply.ok())
      error = "evaluator failed to record the result: " + reply.status.message();
    else if (!evaluated.ParseFromString(reply.body))
      error = "evaluator reply does not parse";
    else if (evaluated.status().code() == v1::STATUS_CODE_NOT_FOUND) {
      run.awaiting_reopen.push_back(id);  // a restarted evaluator: it reads the run back when opened
      return reopen(run);
    } else if (evaluated.status().code() != v1::STATUS_CODE_OK)
      error = "evaluator failed to record the result: " + evaluated.status().message();
    else {
      error = evaluated.episode_error();
      record = std::move(*evaluated.mutable_record());
      prediction = std::move(*evaluated.mutable_prediction());
    }
    Flight flight = std::move(flights_.at(id));
    flights_.erase(id);
    try {
      run.journal->write({flight.sequence, flight.flow.episode().id, error});
    } catch (const std::exception& e) {
      spdlog::error("run {}: {}: episode {} would run again after a restart", run.id, e.what(), flight.flow.episode().id);
    }
    run.unfinished.erase(flight.sequence);
    mark_done(run, flight.sequence, error);
    finished_.push_back({run.id, {flight.sequence, flight.flow.episode().id, error}, std::move(record),
                         std::move(prediction)});
    maybe_close(run);
  }

  // The episodes finished in one turn of the loop: their journal records go to disk with one
  // sync per run, and only then do their clients hear of them.
  void announce_finished() {
    if (finished_.empty()) return;
    std::set<std::string> synced;
    for (const auto& finished : finished_) {
      const auto& run_id = finished.run_id;
      const auto run = runs_.find(run_id);
      if (run == runs_.end() || !synced.insert(run_id).second) continue;
      try {
        run->second.journal->sync();
      } catch (const std::exception& e) {
        spdlog::error("run {}: {}: its last episodes would run again after a restart", run_id, e.what());
      }
    }
    for (const auto& finished : std::exchange(finished_, {})) {
      const auto run = runs_.find(finished.run_id);
      if (run != runs_.end()) episode_done(run->second, finished);
    }
  }

  void ask_record_of(const Run& run, uint64_t sequence) {
    v1::EvaluatorMessage ask;
    ask.set_run_id(run.id);
    ask.mutable_record_of()->set_sequence(sequence);
    send(Stage::kRecordOf, 0, kEvaluatorService, ask.SerializeAsString(), run.id, sequence);
  }

  // An episode finished before, sent again: its EpisodeDone carries the evaluator's record of
  // it; one the evaluator has none of (it never recorded it) goes without, with its error.
  void handle_record_of(const std::string& run_id, uint64_t sequence, const net::Reply& reply) {
    auto it = runs_.find(run_id);
    if (it == runs_.end()) return;
    Run& run = it->second;
    if (evaluator_silent(reply)) return ask_record_of(run, sequence);
    v1::EvaluatorReply evaluated;
    const bool parsed = reply.ok() && evaluated.ParseFromString(reply.body);
    if (parsed && evaluated.status().code() == v1::STATUS_CODE_NOT_FOUND) {
      run.records_awaiting_reopen.push_back(sequence);
      return reopen(run);
    }
    const auto error = run.errors_of.find(sequence);
    Finished finished{run.id, {sequence, evaluated.episode_id(), error == run.errors_of.end() ? "" : error->second}, {}, {}};
    if (parsed && evaluated.status().code() == v1::STATUS_CODE_OK) {
      finished.record = std::move(*evaluated.mutable_record());
      finished.prediction = std::move(*evaluated.mutable_prediction());
    } else {
      const std::string why = !reply.ok() ? reply.status.message() : evaluated.status().message();
      spdlog::error("run {}: no record of episode #{} finished before: {}", run.id, sequence, why);
      if (finished.episode.error.empty()) finished.episode.error = "its record is lost: " + why;
    }
    episode_done(run, finished);
  }

  // No evaluator took the request (it is down, or restarting) or the broker went silent: the
  // evaluator is the only one that writes the record, so it is asked again rather than the
  // episode given up.
  static bool evaluator_silent(const net::Reply& reply) {
    return reply.status.code() == v1::STATUS_CODE_DEADLINE_EXCEEDED ||
           reply.status.code() == v1::STATUS_CODE_UNAVAILABLE;
  }

  void reopen(Run& run) {
    if (run.reopening) return;
    run.reopening = true;
    spdlog::warn("run {}: the evaluator does not have it open (restarted?); opening it again", run.id);
    v1::EvaluatorMessage open;
    *open.mutable_open_run() = run.options;
    send(Stage::kReopenRun, 0, kEvaluatorService, open.SerializeAsString(), run.id);
  }

  void handle_reopened(const Task& task, const net::Reply& reply) {
    auto it = runs_.find(task.run_id);
    if (it == runs_.end()) return;
    Run& run = it->second;
    v1::EvaluatorReply evaluator;
    if (evaluator_silent(reply)) {
      run.reopening = false;
      return reopen(run);
    }
    const bool ok = reply.ok() && evaluator.ParseFromString(reply.body) && evaluator.status().code() == v1::STATUS_CODE_OK;
    run.reopening = false;
    if (!ok) {
      const std::string why = !reply.ok() ? reply.status.message() : evaluator.status().message();
      spdlog::error("run {}: the evaluator did not open it again: {}", run.id, why);
      return finish_run(it, false, "evaluator did not open the run again: " + why);
    }
    for (uint64_t flight : std::exchange(run.awaiting_reopen, {}))
      if (flights_.count(flight)) evaluate(flight);
    for (uint64_t sequence : std::exchange(run.records_awaiting_reopen, {})) ask_record_of(run, sequence);
    maybe_close(run);
  }

  // ---- runs ----------------------------------------------------------------------------
  void maybe_close(Run& run) {
    if (!run.closing || run.close_sent || run.reopening || run.finished < run.expected || !run.unfinished.empty())
      return;
    run.close_sent = true;
    v1::EvaluatorMessage close;
    close.mutable_close_run()->set_run_id(run.id);
    close.mutable_close_run()->set_episodes(run.finished);
    send(Stage::kCloseRun, 0, kEvaluatorService, close.SerializeAsString(), run.id);
  }

  void handle_run_reply(const Task& task, const net::Reply& reply) {
    auto it = runs_.find(task.run_id);
    if (it == runs_.end()) return;
    Run& run = it->second;
    if (evaluator_silent(reply)) {
      spdlog::warn("run {}: the evaluator did not answer the {} ({}); sending it again", run.id,
                   task.stage == Stage::kOpenRun ? "open" : "close", reply.status.message());
      if (task.stage == Stage::kCloseRun) run.close_sent = false;
      if (task.stage == Stage::kOpenRun) {
        v1::EvaluatorMessage open;
        *open.mutable_open_run() = run.options;
        send(Stage::kOpenRun, 0, kEvaluatorService, open.SerializeAsString(), run.id);
      }
      return maybe_close(run);
    }
    v1::EvaluatorReply evaluator;
    const bool parsed = reply.ok() && evaluator.ParseFromString(reply.body);
    const bool ok = parsed && evaluator.status().code() == v1::STATUS_CODE_OK;
    const std::string why = !reply.ok() ? reply.status.message() : evaluator.status().message();
    if (task.stage == Stage::kOpenRun) {
      if (!ok) {
        reject(run.client, "evaluator did not open run " + run.id + ": " + why);
        runs_.erase(it);
        return;
      }
      run.open = true;
      accept(run);
      return;
    }
    if (parsed && evaluator.status().code() == v1::STATUS_CODE_NOT_FOUND) {
      run.close_sent = false;  // a restarted evaluator: open it again, then close
      return reopen(run);
    }
    finish_run(it, ok, ok ? "" : "evaluator could not conclude the run: " + why, evaluator.summary_json(),
               evaluator.summary_md());
  }

  void finish_run(std::map<std::string, Run>::iterator it, bool ok, const std::string& why,
                  const std::string& summary_json = "", const std::string& summary_md = "") {
    Run& run = it->second;
    v1::CoordinatorMessage out;
    auto* finished = out.mutable_run_finished();
    finished->set_run_id(run.id);
    finished->set_episodes(run.finished);
    finished->set_errors(run.errors);
    finished->set_out_dir(run.options.out_dir());
    finished->set_summary_json(summary_json);
    finished->set_summary_md(summary_md);
    finished->set_stage_requests(run.stage_requests);
    *finished->mutable_status() = net::make_status(ok ? v1::STATUS_CODE_OK : v1::STATUS_CODE_INTERNAL, why);
    reply_to(run.client, out);
    if (ok) run.journal->remove();
    spdlog::info("run {} finished: {} episodes ({} from its journal), {} errors, {} stage requests", run.id,
                 run.finished, run.resumed, run.errors, run.stage_requests);
    runs_.erase(it);
  }

  // One line every status_interval while anything is in flight: what the memory bound is
  // about (episodes held, requests outstanding).
  void log_load() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_status_ || (flights_.empty() && runs_.empty())) return;
    next_status_ = now + options_.status_interval;
    size_t queued = 0;
    for (const auto& [id, run] : runs_) queued += run.queued.size();
    size_t waiting = 0;
    for (const auto& [service, load] : load_) waiting += load.waiting.size();
    spdlog::info("load: {} runs, {} episodes in flight, {} queued, {} requests outstanding, {} waiting for room",
                 runs_.size(), flights_.size(), queued, client_.in_flight(), waiting);
  }

  CoordinatorOptions options_;
  // Per stage service: the run's options it reads, as every request of it carries them.
  struct StageOptions {
    std::string digest;
    google::protobuf::Map<std::string, std::string> entries;
  };
  std::map<std::string, StageOptions> stage_options_;
  std::optional<net::ZapAuthenticator> zap_;  // declared first: it outlives the socket it authenticates
  zmq::socket_t frontend_;
  net::Client client_;
  std::map<std::string, Run> runs_;
  std::map<uint64_t, Flight> flights_;
  std::vector<Finished> finished_;  // journaled but not yet synced and announced
  std::unordered_map<net::RequestId, Task> tasks_;
  std::unordered_map<std::string, ServiceLoad> load_;
  std::set<std::string> asking_capacity_;
  std::chrono::steady_clock::time_point next_capacity_query_{};
  uint64_t next_flight_ = 1;
  uint64_t next_request_ = 1;
  std::chrono::steady_clock::time_point next_status_{};
};

Coordinator::Coordinator(zmq::context_t& context, CoordinatorOptions options)
    : impl_(std::make_unique<Impl>(context, std::move(options))) {}
Coordinator::~Coordinator() = default;
std::string Coordinator::endpoint() const { return impl_->endpoint(); }
void Coordinator::run() { impl_->run(stopping_); }

}  // namespace travel::services
