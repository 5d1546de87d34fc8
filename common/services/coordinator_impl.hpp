#pragma once
// The coordinator's inside (coordinator.hpp), one class whose work is split by job over
// coordinator.cpp (the loop and the clients), coordinator_runs.cpp (each run's lifecycle, its
// journal and the evaluator), coordinator_flights.cpp (stepping each episode's flow) and
// coordinator_dispatch.cpp (requests to the broker, backpressure).
//
// Backpressure: requests outstanding per service stay within what its workers take at once;
// the rest wait in the coordinator.
//
// Faults: each finished episode goes into the run's journal (run_journal.hpp) before its
// EpisodeDone is sent, so a coordinator killed and started again resumes a run its client opens
// again and runs only what the journal does not list; an episode sent twice (by sequence
// number) runs once, and one finished before is answered with the evaluator's record of it. A
// restarted evaluator (NOT_FOUND) gets the run opened again; an evaluator that does not answer
// is asked again until it does, since only it makes the record.
//
// Memory: at most `window` episodes in flight over all runs, and per run at most `window`
// unfinished episodes held (queued or in flight; a client that sends more is told so and the
// rest dropped), plus a bit per finished episode and the text of its error if it failed.
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "common/net/client.hpp"
#include "common/net/zap_authenticator.hpp"
#include "common/pipeline/episode_flow.hpp"
#include "common/services/coordinator.hpp"
#include "common/services/run_journal.hpp"
#include "travel/v1/pipeline.pb.h"
#include "travel/v1/run.pb.h"

namespace travel::services {

inline int64_t unix_ms_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A ROUTER identity as the logs show it.
inline std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

class Coordinator::Impl {
 public:
  Impl(zmq::context_t& context, CoordinatorOptions options);
  std::string endpoint() const { return frontend_.get(zmq::sockopt::last_endpoint); }
  // One zmq::poll waits on the clients and the broker at once (until the next attempt of a
  // request times out, at most 100 ms so that stop() is seen), so neither side waits for the
  // other's poll to time out.
  void run(const std::atomic<bool>& stopping);

 private:
  using Step = EpisodeFlow::Step;
  // A call about a run to the evaluator, or the broker's capacity of a service; kNone: a step of
  // an episode's flow (to its stage service, or kEvaluation: its result to the evaluator).
  enum class RunCall {
    kNone,
    kOpenRun,
    kReopenRun,  // the evaluator lost the run (it was restarted)
    kRecordOf,   // the record of an episode finished before, for a client that sent it again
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
    RunCall call = RunCall::kNone;
    Step step = Step::kEvaluation;  // with RunCall::kNone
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

  // clients (coordinator.cpp)
  void drain_frontend();
  void handle_client(const std::string& client, const v1::ClientMessage& message);
  void accept(const Run& run);
  void episode_done(const Run& run, const Finished& finished);
  void reply_to(const std::string& client, const v1::CoordinatorMessage& message);
  void reject(const std::string& client, const std::string& why);
  // One line every status_interval while anything is in flight: what the memory bound is
  // about (episodes held, requests outstanding).
  void log_load();

  // runs: their lifecycle, journal and evaluator (coordinator_runs.cpp)
  // A new run, a run this coordinator knows (a client that reconnected), or a run its journal
  // knows (this coordinator was restarted).
  void open_run(const std::string& client, const v1::RunOptions& options);
  // Queues the batch's episodes that are neither finished (those are answered again at once)
  // nor already queued or in flight, up to the run's window of unfinished episodes. One whose
  // id an earlier position of the run holds is queued to end as an error record saying so.
  void receive_episodes(Run& run, const v1::EpisodeBatch& batch);
  void mark_done(Run& run, uint64_t sequence, const std::string& error);
  void handle_evaluated(uint64_t id, const net::Reply& reply);
  // The episodes finished in one turn of the loop: their journal records go to disk with one
  // sync per run, and only then do their clients hear of them.
  void announce_finished();
  void ask_record_of(const Run& run, uint64_t sequence);
  // An episode finished before, sent again: its EpisodeDone carries the evaluator's record of
  // it; one the evaluator has none of (it never recorded it) goes without, with its error.
  void handle_record_of(const std::string& run_id, uint64_t sequence, const net::Reply& reply);
  // No evaluator took the request (it is down, or restarting) or the broker went silent: the
  // evaluator is the only one that writes the record, so it is asked again rather than the
  // episode given up.
  static bool evaluator_silent(const net::Reply& reply);
  void reopen(Run& run);
  void handle_reopened(const Task& task, const net::Reply& reply);
  void maybe_close(Run& run);
  void handle_run_reply(const Task& task, const net::Reply& reply);
  void finish_run(std::map<std::string, Run>::iterator it, bool ok, const std::string& why,
                  const std::string& summary_json = "", const std::string& summary_md = "");

  // episodes: stepping each flow (coordinator_flights.cpp)
  void admit();
  void start(Run& run, uint64_t sequence, Episode episode);
  // What the episode's flow needs next, as a request to its stage service.
  void request_next(uint64_t id);
  template <typename Header>
  void fill_header(Header* header, uint64_t flight, const std::string& what);
  void handle_reply(net::Reply& reply);
  void on_landmarks(uint64_t id, const v1::LandmarksReply& reply);
  void on_retrieval(uint64_t id, v1::RetrievalReply reply);
  void on_paths(uint64_t id, v1::PathsReply&& reply);
  // A grounding round's nodes go out in batches across the grounding workers; the flow takes
  // the round when all have answered.
  void request_grounding_round(uint64_t id);
  void on_grounding(uint64_t id, size_t offset, const v1::GroundingReply& reply);
  void on_alignment(uint64_t id, const v1::AlignmentReply& reply);
  void on_rating(uint64_t id, const v1::RatingReply& reply);
  void fail(uint64_t id, const std::string& why);
  void evaluate(uint64_t id);

  // dispatch and backpressure (coordinator_dispatch.cpp)
  // A request of an episode's step to `service`; `offset`: the first node of a grounding batch.
  void send_step(Step step, uint64_t flight, const std::string& service, std::string body, size_t offset = 0);
  // A call about a run to the evaluator; `sequence` with kRecordOf.
  void send_call(RunCall call, const std::string& run_id, std::string body, uint64_t sequence = 0);
  void dispatch(Task task, std::string body);
  void transmit(ServiceLoad& load, Outgoing outgoing);
  // A request of `service` is no longer outstanding: the next waiting ones go out.
  void release(const std::string& service);
  // Once a second, each service in use is asked what its workers take at once.
  void ask_capacities();
  void ask_capacity(const std::string& service);
  // "<capacity> <queue limit>": the limit follows the capacity, within the broker's queue.
  void on_capacity(const std::string& service, const net::Reply& reply);
  void release_waiting(ServiceLoad& load);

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

}  // namespace travel::services
