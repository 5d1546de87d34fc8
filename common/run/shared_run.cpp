#include "common/run/shared_run.hpp"

#include <spdlog/spdlog.h>

#include "common/core/error.hpp"

namespace travel {

SharedRun::SharedRun(Opener open, uint64_t episodes_per_run)
    : open_(std::move(open)), episodes_per_run_(std::max<uint64_t>(1, episodes_per_run)), driver_([this] { drive(); }) {}

SharedRun::~SharedRun() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    if (run_) run_->wake();
  }
  incoming_ready_.notify_all();
  driver_.join();
}

RunRecord SharedRun::run_one(Episode episode) {
  std::unique_lock lock(mutex_);
  const uint64_t ticket = next_ticket_++;
  incoming_.emplace_back(ticket, std::move(episode));
  if (run_) run_->wake();
  incoming_ready_.notify_all();
  answered_.wait(lock, [&] { return answers_.count(ticket) || failures_.count(ticket); });
  if (const auto failed = failures_.find(ticket); failed != failures_.end()) {
    const std::string why = failed->second;
    failures_.erase(failed);
    throw Error(why);
  }
  RunRecord record = std::move(answers_.at(ticket));
  answers_.erase(ticket);
  return record;
}

void SharedRun::fail_unfinished(const std::string& why) {
  std::lock_guard lock(mutex_);
  for (const auto& [sequence, ticket] : ticket_of_) failures_[ticket] = why;
  for (const auto& [ticket, episode] : incoming_) failures_[ticket] = why;
  ticket_of_.clear();
  incoming_.clear();
  run_.reset();
  answered_.notify_all();
}

void SharedRun::drive() {
  while (true) {
    std::vector<std::pair<uint64_t, Episode>> batch;
    bool idle = false;
    {
      std::unique_lock lock(mutex_);
      if (!run_) incoming_ready_.wait(lock, [this] { return stopping_ || !incoming_.empty(); });
      if (stopping_ && ticket_of_.empty()) break;
      batch = std::move(incoming_);
      incoming_.clear();
      idle = batch.empty() && ticket_of_.empty();
    }
    try {
      if (idle && run_ && submitted_in_run_ >= episodes_per_run_) {  // a fresh run from the next episode on
        run_->close();
        std::lock_guard lock(mutex_);
        run_.reset();
        continue;
      }
      if (!batch.empty() && !run_) {
        auto opened = open_();
        std::lock_guard lock(mutex_);
        run_ = std::move(opened);
        submitted_in_run_ = 0;
      }
      if (!batch.empty()) {
        std::vector<Episode> episodes;
        {
          std::lock_guard lock(mutex_);
          for (auto& [ticket, episode] : batch) {
            ticket_of_[submitted_in_run_++] = ticket;
            episodes.push_back(std::move(episode));
          }
        }
        run_->submit(std::move(episodes));
      }
      if (!run_) continue;
      auto record = run_->next(std::chrono::seconds(1));
      if (!record) continue;
      std::lock_guard lock(mutex_);
      const auto ticket = ticket_of_.find(record->sequence);
      if (ticket == ticket_of_.end()) continue;
      answers_[ticket->second] = std::move(*record);
      ticket_of_.erase(ticket);
      answered_.notify_all();
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      {
        std::lock_guard lock(mutex_);  // a batch the run could not take: not yet in ticket_of_
        for (const auto& [ticket, episode] : batch) failures_[ticket] = e.what();
      }
      fail_unfinished(e.what());
    }
  }
  try {
    if (run_ && run_->unfinished() == 0) run_->close();
  } catch (const std::exception& e) {
    spdlog::warn("closing the shared run: {}", e.what());
  }
  fail_unfinished("the run is shutting down");
}

}  // namespace travel
