#include "common/net/client.hpp"

#include <algorithm>
#include <charconv>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/net/status.hpp"

namespace travel::net {
namespace {

using mdp::Clock;
using mdp::ClientCommand;

std::optional<RequestId> parse_request_id(std::string_view text) {
  RequestId id = 0;
  const auto end = text.data() + text.size();
  if (text.empty() || std::from_chars(text.data(), end, id).ptr != end) return std::nullopt;
  return id;
}

std::string ms_text(std::chrono::milliseconds ms) { return std::to_string(ms.count()) + " ms"; }

}  // namespace

Client::Client(zmq::context_t& context, ClientOptions options)
    : options_(std::move(options)), socket_(context, zmq::socket_type::dealer) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.set(zmq::sockopt::maxmsgsize, options_.max_message_size);
  secure_client_socket(socket_, options_.security, options_.broker_endpoint, "client");
  socket_.connect(options_.broker_endpoint);
}

RequestId Client::send(std::string service, std::string body) {
  return send(std::move(service), std::move(body), options_.retry);
}

RequestId Client::send(std::string service, std::string body, RetryPolicy policy) {
  RequestId id = next_id_++;
  Pending pending{std::move(service), std::move(body), policy};
  pending.policy.max_attempts = std::max(pending.policy.max_attempts, 1);
  if (static_cast<std::int64_t>(pending.body.size()) > options_.max_message_size) {
    auto size = pending.body.size();
    complete(id, pending,
             make_status(travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED,
                         "request body of " + std::to_string(size) +
                             " bytes exceeds the message size limit of " +
                             std::to_string(options_.max_message_size)),
             {});
    return id;
  }
  if (pending.policy.deadline.count() > 0) pending.deadline = Clock::now() + pending.policy.deadline;
  auto [entry, inserted] = pending_.emplace(id, std::move(pending));
  transmit(id, entry->second);
  return id;
}

void Client::transmit(RequestId id, Pending& pending) {
  ++pending.attempt;
  pending.attempt_deadline = Clock::now() + pending.policy.timeout;
  outbox_.push_back(id);
}

void Client::flush() {
  if (outbox_.empty()) return;
  // Grouped by service and time to live, in the order they were sent; a message stays well
  // under the size limit.
  std::map<std::pair<std::string, std::int64_t>, std::vector<RequestId>> groups;
  std::vector<std::pair<std::string, std::int64_t>> order;
  const auto now = Clock::now();
  for (RequestId id : std::exchange(outbox_, {})) {
    auto found = pending_.find(id);
    if (found == pending_.end()) continue;  // cancelled meanwhile
    std::int64_t ttl = 0;
    if (found->second.deadline)
      ttl = std::max<std::int64_t>(1, std::chrono::ceil<std::chrono::milliseconds>(*found->second.deadline - now).count());
    std::pair key{found->second.service, ttl};
    auto [group, inserted] = groups.try_emplace(key);
    if (inserted) order.push_back(key);
    group->second.push_back(id);
  }
  const std::size_t byte_budget = static_cast<std::size_t>(options_.max_message_size / 2);
  for (const auto& key : order) {
    std::vector<RequestId> batch;
    std::size_t bytes = 0;
    for (RequestId id : groups[key]) {
      const std::size_t size = pending_.at(id).body.size();
      if (!batch.empty() && (batch.size() >= mdp::kMaxBatch || bytes + size > byte_budget)) {
        send_batch(key.first, std::chrono::milliseconds(key.second), batch);
        batch.clear();
        bytes = 0;
      }
      batch.push_back(id);
      bytes += size;
    }
    if (!batch.empty()) send_batch(key.first, std::chrono::milliseconds(key.second), batch);
  }
}

void Client::send_batch(const std::string& service, std::chrono::milliseconds ttl, const std::vector<RequestId>& ids) {
  const bool single = ids.size() == 1;
  Frames frames;
  frames.reserve(single ? mdp::kClientRequestFrames : mdp::kClientRequestsHeadFrames + 2 * ids.size());
  frames.push_back(make_frame(""));
  frames.push_back(make_frame(mdp::kClientHeader));
  frames.push_back(make_command_frame(static_cast<std::uint8_t>(single ? ClientCommand::kRequest : ClientCommand::kRequests)));
  frames.push_back(make_frame(service));
  if (single) {
    const Pending& pending = pending_.at(ids.front());
    frames.push_back(make_frame(std::to_string(ids.front())));
    frames.push_back(make_frame(std::to_string(ttl.count())));
    frames.push_back(make_frame(pending.body));
  } else {
    frames.push_back(make_frame(std::to_string(ttl.count())));
    for (RequestId id : ids) {
      const Pending& pending = pending_.at(id);
      frames.push_back(make_frame(std::to_string(id)));
      frames.push_back(make_frame(pending.body));
    }
  }
  // A message that cannot be queued now is as lost as one the broker never saw: the broker
  // does not name it, so the timeout sends it again.
  if (!try_send(socket_, frames)) {
    spdlog::debug("client: could not queue {} request(s) for '{}'", ids.size(), service);
  }
}

std::vector<Reply> Client::poll(std::chrono::milliseconds timeout) {
  auto now = Clock::now();
  pump(completed_.empty() ? now + timeout : now);
  return std::exchange(completed_, {});
}

Reply Client::request(std::string service, std::string body) {
  return request(std::move(service), std::move(body), options_.retry);
}

Reply Client::request(std::string service, std::string body, RetryPolicy policy) {
  RequestId id = send(std::move(service), std::move(body), policy);
  while (true) {
    auto done = std::find_if(completed_.begin(), completed_.end(),
                             [id](const Reply& reply) { return reply.id == id; });
    if (done != completed_.end()) {
      Reply reply = std::move(*done);
      completed_.erase(done);
      return reply;
    }
    // The request always completes: at the latest when its last attempt times out.
    pump(Clock::now() + policy.timeout);
  }
}

std::optional<Clock::time_point> Client::next_deadline() const {
  if (!completed_.empty() || !outbox_.empty()) return Clock::now();
  std::optional<Clock::time_point> due;
  for (const auto& [id, pending] : pending_) {
    if (!due || pending.attempt_deadline < *due) due = pending.attempt_deadline;
    if (pending.deadline && *pending.deadline < *due) due = pending.deadline;
  }
  return due;
}

bool Client::cancel(RequestId id) { return pending_.erase(id) > 0; }

void Client::pump(Clock::time_point until) {
  std::size_t completed_before = completed_.size();
  while (true) {
    receive_pending_messages();
    auto now = Clock::now();
    retry_or_fail_expired(now);
    flush();
    if (completed_.size() > completed_before || pending_.empty() || now >= until) return;
    auto due = until;
    for (const auto& [id, pending] : pending_) {
      due = std::min(due, pending.attempt_deadline);
      if (pending.deadline) due = std::min(due, *pending.deadline);
    }
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, 1, mdp::poll_timeout_until(due, now));
    } catch (const zmq::error_t& error) {
      if (error.num() != EINTR) throw;
    }
  }
}

void Client::receive_pending_messages() {
  while (auto frames = try_receive(socket_)) handle_message(*frames);
}

void Client::handle_message(Frames& frames) {
  const auto command = frames.size() > 2 ? command_byte(frames[2]) : std::nullopt;
  if (command == static_cast<std::uint8_t>(ClientCommand::kHeartbeat) && frames[0].size() == 0 &&
      frame_view(frames[1]) == mdp::kClientHeader)
    return handle_heartbeat(frames);
  const bool batch = command == static_cast<std::uint8_t>(ClientCommand::kReplies);
  const bool well_formed =
      frames.size() >= 3 && frames[0].size() == 0 && frame_view(frames[1]) == mdp::kClientHeader &&
      (batch ? frames.size() >= mdp::kClientRepliesHeadFrames + mdp::kClientRepliesItemFrames &&
                   (frames.size() - mdp::kClientRepliesHeadFrames) % mdp::kClientRepliesItemFrames == 0
             : frames.size() == mdp::kClientReplyFrames);
  if (!well_formed) {
    spdlog::warn("client: malformed {}-frame message from the broker; ignored", frames.size());
    return;
  }
  if (!batch) return handle_answer(*command, frame_view(frames[4]), frames[5]);
  for (std::size_t i = mdp::kClientRepliesHeadFrames; i < frames.size(); i += mdp::kClientRepliesItemFrames) {
    const auto item_command = command_byte(frames[i]);
    if (!item_command) {
      spdlog::warn("client: REPLIES item without a command byte; ignored");
      continue;
    }
    handle_answer(*item_command, frame_view(frames[i + 1]), frames[i + 2]);
  }
}

// The broker holds these requests: their timeout starts again.
void Client::handle_heartbeat(const Frames& frames) {
  const auto due = Clock::now();
  for (std::size_t i = 3; i < frames.size(); ++i) {
    const auto id = parse_request_id(frame_view(frames[i]));
    const auto pending = id ? pending_.find(*id) : pending_.end();
    if (pending != pending_.end()) pending->second.attempt_deadline = due + pending->second.policy.timeout;
  }
}

void Client::handle_answer(std::uint8_t command, std::string_view wire_request_id, const zmq::message_t& body) {
  auto id = parse_request_id(wire_request_id);
  auto pending = id ? pending_.find(*id) : pending_.end();
  if (pending == pending_.end()) {
    ++late_replies_dropped_;
    spdlog::debug("client: dropped late or duplicate answer for request {}", printable(wire_request_id));
    return;
  }
  if (command == static_cast<std::uint8_t>(ClientCommand::kReply)) {
    return complete(pending->first, pending->second, {}, std::string(frame_view(body)));
  }
  if (command != static_cast<std::uint8_t>(ClientCommand::kError)) {
    spdlog::warn("client: unknown command {} from the broker; ignored", static_cast<int>(command));
    return;
  }
  travel::v1::Status status;
  if (!status.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
    status = make_status(travel::v1::STATUS_CODE_INTERNAL, "unreadable error status");
  }
  complete(pending->first, pending->second, std::move(status), {});
}

void Client::retry_or_fail(RequestId id, Pending& pending, Clock::time_point now) {
  if (pending.deadline && *pending.deadline <= now) {
    const auto message = "its deadline of " + ms_text(pending.policy.deadline) + " passed before service '" +
                         pending.service + "' answered";
    return complete(id, pending, make_status(travel::v1::STATUS_CODE_DEADLINE_EXCEEDED, message), {});
  }
  if (pending.attempt < pending.policy.max_attempts) {
    spdlog::debug("client: the broker has not mentioned request {} for '{}' for {}; sending it again (attempt {})", id,
                  pending.service, ms_text(pending.policy.timeout), pending.attempt + 1);
    transmit(id, pending);
    return;
  }
  auto message = "no word from the broker about the request to service '" + pending.service + "' for " +
                 ms_text(pending.policy.timeout) + ", " + std::to_string(pending.attempt) +
                 " times (is the broker running?)";
  complete(id, pending, make_status(travel::v1::STATUS_CODE_UNAVAILABLE, message), {});
}

void Client::retry_or_fail_expired(Clock::time_point now) {
  std::vector<RequestId> expired;
  for (const auto& [id, pending] : pending_) {
    if (pending.attempt_deadline <= now || (pending.deadline && *pending.deadline <= now)) expired.push_back(id);
  }
  for (RequestId id : expired) retry_or_fail(id, pending_.at(id), now);
}

void Client::complete(RequestId id, Pending& pending, travel::v1::Status status,
                      std::string body) {
  completed_.push_back(
      Reply{id, std::move(pending.service), std::move(status), std::move(body), pending.attempt});
  pending_.erase(id);
}

}  // namespace travel::net
