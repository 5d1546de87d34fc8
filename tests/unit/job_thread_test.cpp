#include "common/net/job_thread.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace travel::net {
namespace {

using namespace std::chrono_literals;

TEST(JobThread, RunsEveryJobInOrderOnOneThreadThatIsNotTheCaller) {
  JobThread jobs;
  std::vector<int> order;
  std::vector<std::thread::id> threads;
  for (int i = 0; i < 50; ++i) {
    jobs.run([&, i] {
      order.push_back(i);
      threads.push_back(std::this_thread::get_id());
    });
    jobs.wait();
  }
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[i], i);
  for (const auto& id : threads) {
    EXPECT_EQ(id, threads.front());
    EXPECT_NE(id, std::this_thread::get_id());
  }
}

TEST(JobThread, WaitReturnsOnlyAfterTheJobReturned) {
  JobThread jobs;
  std::atomic<bool> finished{false};
  jobs.run([&] {
    std::this_thread::sleep_for(50ms);
    finished = true;
  });
  jobs.wait();
  EXPECT_TRUE(finished);
  jobs.wait();  // nothing in hand: returns at once
}

TEST(JobThread, RefusesASecondJobWhileOneRuns) {
  JobThread jobs;
  std::atomic<bool> release{false};
  jobs.run([&] {
    while (!release) std::this_thread::sleep_for(1ms);
  });
  EXPECT_THROW(jobs.run([] {}), std::logic_error);
  release = true;
  jobs.wait();
  bool ran = false;
  jobs.run([&] { ran = true; });
  jobs.wait();
  EXPECT_TRUE(ran);
}

TEST(JobThread, DestructionWaitsForTheJobInHand) {
  std::atomic<bool> finished{false};
  {
    JobThread jobs;
    jobs.run([&] {
      std::this_thread::sleep_for(50ms);
      finished = true;
    });
  }
  EXPECT_TRUE(finished);
}

TEST(JobThread, ItsThreadTakesNoTerminationSignal) {
  JobThread jobs;
  bool blocked = false;
  jobs.run([&] {
    sigset_t mask;
    pthread_sigmask(SIG_BLOCK, nullptr, &mask);
    blocked = sigismember(&mask, SIGTERM) == 1 && sigismember(&mask, SIGINT) == 1 && sigismember(&mask, SIGSEGV) == 0;
  });
  jobs.wait();
  EXPECT_TRUE(blocked);
}

}  // namespace
}  // namespace travel::net
