// The pthread_once that revisit links in its place (src/geometry/lazy_once.cpp), through
// std::call_once as CGAL's lazy kernel calls it.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "revisit/core/kernel.h"

namespace {

TEST(LazyOnce, ThisBinaryCallsRevisitsOwnPthreadOnce) {
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&pthread_once), &info), 0);
  // glibc's lives in libc.so.6; the hidden one is this executable's own, and not exported.
  EXPECT_EQ(std::string(info.dli_fname).find("libc.so"), std::string::npos) << info.dli_fname;
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "pthread_once"), dlsym(RTLD_NEXT, "pthread_once"))
      << "the override must not be exported";
}

TEST(LazyOnce, RunsOnceAndPublishesToEveryThread) {
  constexpr int kFlags = 2000, kThreads = 6;
  std::vector<std::once_flag> flags(kFlags);
  std::vector<int> value(kFlags, 0);  // plain ints: call_once must order the reads after the write
  std::vector<std::atomic<int>> runs(kFlags);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < kFlags; ++k) {
        const int i = (k * 7 + t * 331) % kFlags;  // threads meet on the same flags in different orders
        std::call_once(flags[i], [&] {
          ++runs[i];
          value[i] = i + 1;
        });
        if (value[i] != i + 1) ++wrong;
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong, 0);
  for (int i = 0; i < kFlags; ++i) ASSERT_EQ(runs[i], 1) << i;
}

TEST(LazyOnce, WaitersSleepUntilTheRunnerIsDone) {
  std::once_flag flag;
  std::atomic<bool> started{false};
  int value = 0;
  std::thread runner([&] {
    std::call_once(flag, [&] {
      started = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      value = 42;
    });
  });
  while (!started) std::this_thread::yield();
  std::vector<int> seen(4, 0);
  std::vector<std::thread> waiters;
  for (int& s : seen)
    waiters.emplace_back([&] {
      std::call_once(flag, [&] { value = -1; });  // must not run: the runner has it
      s = value;
    });
  runner.join();
  for (std::thread& w : waiters) w.join();
  for (int s : seen) EXPECT_EQ(s, 42);
}

TEST(LazyOnce, AnInitThatThrowsLeavesTheFlagForTheNextCall) {
  std::once_flag flag;
  int calls = 0;
  EXPECT_THROW(std::call_once(flag,
                              [&] {
                                ++calls;
                                throw std::runtime_error("first");
                              }),
               std::runtime_error);
  std::call_once(flag, [&] { ++calls; });
  std::call_once(flag, [&] { ++calls; });
  EXPECT_EQ(calls, 2);
}

TEST(LazyOnce, AWaiterTakesOverWhenTheRunnerThrows) {
  std::once_flag flag;
  std::atomic<bool> started{false};
  std::atomic<int> runs{0};
  std::thread runner([&] {
    try {
      std::call_once(flag, [&] {
        ++runs;
        started = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        throw std::runtime_error("runner");
      });
    } catch (const std::runtime_error&) {
    }
  });
  while (!started) std::this_thread::yield();
  int value = 0;
  std::thread waiter([&] { std::call_once(flag, [&] { ++runs, value = 7; }); });
  runner.join();
  waiter.join();
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(value, 7);
}

TEST(LazyOnce, ExactValuesOfSharedLazyNumbersAgreeAcrossThreads) {
  // The kernel's own use: threads force the exact value of the same lazy nodes at once.
  const revisit::FT third = revisit::FT(1) / 3;
  std::vector<revisit::FT> sums;
  for (int i = 0; i < 200; ++i) sums.push_back(third * i + revisit::FT(i) / 7);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 200; ++i) {
        mpq_class expected(10 * i, 21);  // i/3 + i/7
        expected.canonicalize();
        if (sums[i].exact() != expected) ++wrong;
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong, 0);
}

}  // namespace
