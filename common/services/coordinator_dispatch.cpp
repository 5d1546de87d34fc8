// The coordinator's requests to the broker, within each service's share of outstanding requests (coordinator_impl.hpp).
#include <spdlog/spdlog.h>

#include <sstream>

#include "common/services/coordinator_impl.hpp"

namespace travel::services {

void Coordinator::Impl::send_step(Step step, uint64_t flight, const std::string& service, std::string body,
                                  size_t offset) {
  if (step != Step::kEvaluation) {
    const auto f = flights_.find(flight);
    const auto run = f == flights_.end() ? runs_.end() : runs_.find(f->second.run_id);
    if (run != runs_.end()) run->second.stage_requests++;
  }
  dispatch(Task{RunCall::kNone, step, flight, offset, {}, service}, std::move(body));
}

void Coordinator::Impl::send_call(RunCall call, const std::string& run_id, std::string body, uint64_t sequence) {
  dispatch(Task{call, Step::kEvaluation, 0, sequence, run_id, kEvaluatorService}, std::move(body));
}

void Coordinator::Impl::dispatch(Task task, std::string body) {
  auto [found, first_use] = load_.try_emplace(task.service);
  ServiceLoad& load = found->second;
  if (first_use) ask_capacity(task.service);
  Outgoing outgoing{std::move(task), std::move(body), options_.retry};
  if (load.outstanding < load.limit && load.waiting.empty()) return transmit(load, std::move(outgoing));
  load.waiting.push_back(std::move(outgoing));
}

void Coordinator::Impl::transmit(ServiceLoad& load, Outgoing outgoing) {
  const net::RequestId id = client_.send(outgoing.task.service, std::move(outgoing.body), outgoing.policy);
  ++load.outstanding;
  tasks_[id] = std::move(outgoing.task);
}

void Coordinator::Impl::release(const std::string& service) {
  ServiceLoad& load = load_[service];
  if (load.outstanding > 0) --load.outstanding;
  release_waiting(load);
}

void Coordinator::Impl::ask_capacities() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_capacity_query_) return;
  next_capacity_query_ = now + std::chrono::milliseconds(1000);
  for (const auto& [service, load] : load_) ask_capacity(service);
}

void Coordinator::Impl::ask_capacity(const std::string& service) {
  if (!asking_capacity_.insert(service).second) return;
  const net::RequestId id = client_.send(std::string(net::mdp::kServiceCapacity), service, options_.retry);
  tasks_[id] = Task{RunCall::kCapacity, Step::kEvaluation, 0, 0, service, {}};
}

void Coordinator::Impl::on_capacity(const std::string& service, const net::Reply& reply) {
  asking_capacity_.erase(service);
  std::istringstream text(reply.body);
  size_t capacity = 0, queue_limit = 0;
  if (!reply.ok() || !(text >> capacity >> queue_limit)) return;
  ServiceLoad& load = load_[service];
  const size_t ceiling = std::max<size_t>(1, queue_limit / 2);
  load.limit = std::min(ceiling, std::max(kMinimumOutstandingLimit, kOutstandingPerCapacity * capacity));
  release_waiting(load);
}

void Coordinator::Impl::release_waiting(ServiceLoad& load) {
  while (load.outstanding < load.limit && !load.waiting.empty()) {
    Outgoing next = std::move(load.waiting.front());
    load.waiting.pop_front();
    transmit(load, std::move(next));
  }
}

}  // namespace travel::services
