#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "gui/command_queue.h"

namespace sg::gui {

TEST(CommandQueue, TakeAllReturnsEverythingInPushOrderAndEmpties) {
  CommandQueue<int> q;
  EXPECT_TRUE(q.empty());
  q.push(3), q.push(1), q.push(2);
  EXPECT_FALSE(q.empty());
  EXPECT_EQ(q.take_all(), (std::vector<int>{3, 1, 2}));
  EXPECT_TRUE(q.empty());
  EXPECT_TRUE(q.take_all().empty());
  q.push(7);
  EXPECT_EQ(q.take_all(), std::vector<int>{7});
}

// Pushes from several threads while another takes: nothing is lost or duplicated, and each thread's
// commands keep their order.
TEST(CommandQueue, ConcurrentPushesArriveOnceEachInPerThreadOrder) {
  CommandQueue<int> q;
  constexpr int kThreads = 4, kEach = 5000;
  std::vector<std::thread> pushers;
  for (int t = 0; t < kThreads; ++t)
    pushers.emplace_back([&q, t] {
      for (int k = 0; k < kEach; ++k) q.push(t * kEach + k);
    });
  std::vector<int> got;
  while (got.size() < std::size_t(kThreads * kEach))
    for (int c : q.take_all()) got.push_back(c);
  for (auto& p : pushers) p.join();
  EXPECT_TRUE(q.take_all().empty());
  std::vector<int> last(kThreads, -1), seen(kThreads * kEach, 0);
  for (int c : got) {
    ++seen[c];
    EXPECT_GT(c, last[c / kEach]) << "thread " << c / kEach << " out of order";
    last[c / kEach] = c;
  }
  for (int s : seen) ASSERT_EQ(s, 1);
}

}  // namespace sg::gui
