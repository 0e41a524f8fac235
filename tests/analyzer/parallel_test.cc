#include "analyzer/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace graspscore {
namespace {

TEST(RunInOrder, HandsEveryResultOnInIndexOrderWhateverFinishesFirst) {
  for (int threads : {1, 2, 4}) {
    std::vector<int> out(20, -1), order;
    RunInOrder(
        20, threads,
        [&](size_t i, int worker) {
          EXPECT_GE(worker, 0);
          EXPECT_LT(worker, threads);
          if (i % 3 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // finish out of order
          out[i] = static_cast<int>(i * i);
        },
        [&](size_t i) {
          EXPECT_EQ(out[i], static_cast<int>(i * i));
          order.push_back(static_cast<int>(i));
        });
    ASSERT_EQ(order.size(), 20u);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(order[static_cast<size_t>(i)], i) << threads << " threads";
  }
}

TEST(RunInOrder, TheFirstErrorStopsTheRestAndIsRethrown) {
  std::atomic<int> ran{0};
  std::vector<int> done;
  EXPECT_THROW(RunInOrder(
                   1000, 2,
                   [&](size_t i, int) {
                     ++ran;
                     if (i == 5) throw std::runtime_error("job 5");
                     std::this_thread::sleep_for(std::chrono::microseconds(200));
                   },
                   [&](size_t i) { done.push_back(static_cast<int>(i)); }),
               std::runtime_error);
  EXPECT_LT(ran.load(), 1000);
  for (int i : done) EXPECT_LT(i, 5);
  EXPECT_THROW(RunInOrder(
                   10, 2, [](size_t, int) {}, [](size_t i) {
                     if (i == 3) throw std::logic_error("sink");
                   }),
               std::logic_error);
}

TEST(RunInOrder, NothingToDoRunsNothing) {
  int calls = 0;
  RunInOrder(0, 4, [&](size_t, int) { ++calls; }, [&](size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace graspscore
