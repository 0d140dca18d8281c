// SceneRegistry's deduplicated loads: a call waiting for another call's load of the same source is bound by its
// own deadline and cancel, and the load it gave up on still finishes for everyone else.
#include "server/scene_registry.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "absl/synchronization/notification.h"
#include "core/scene/generator.h"

namespace sgplan::server {
namespace {

constexpr size_t kBudget = size_t{1} << 30;

// A loader that blocks until released, so that a second call finds the load in flight.
struct HeldLoader {
  absl::Notification started;
  absl::Notification release;
  SceneRegistry::Loader loader() {
    return [this]() -> absl::StatusOr<scene::SceneGraph> {
      started.Notify();
      release.WaitForNotification();
      return scene::DemoScene();
    };
  }
};

SceneRegistry::Loader MustNotRun() {
  return []() -> absl::StatusOr<scene::SceneGraph> {
    ADD_FAILURE() << "a waiting call must share the load in flight, not import again";
    return scene::DemoScene();
  };
}

TEST(SceneRegistryTest, WaiterStopsAtItsOwnDeadlineWhileTheLoadRunsOn) {
  SceneRegistry registry(kBudget);
  HeldLoader held;
  std::thread leader([&] { EXPECT_TRUE(registry.Load("demo", "source-a", held.loader()).ok()); });
  held.started.WaitForNotification();

  const common::Interrupt deadline(nullptr, 0.05);
  const auto begin = std::chrono::steady_clock::now();
  absl::StatusOr<std::shared_ptr<const SceneEntry>> waited = registry.Load("demo", "source-a", MustNotRun(), &deadline);
  const auto waited_for = std::chrono::steady_clock::now() - begin;
  EXPECT_TRUE(absl::IsDeadlineExceeded(waited.status())) << waited.status();
  EXPECT_NE(waited.status().message().find("waiting for another call's load"), absl::string_view::npos)
      << waited.status();
  // Bounded by its 50 ms, not by the load it waited for (still held).
  EXPECT_FALSE(held.release.HasBeenNotified());
  EXPECT_LT(waited_for, std::chrono::seconds(30));

  held.release.Notify();
  leader.join();
  EXPECT_TRUE(registry.Get("demo").ok());
}

TEST(SceneRegistryTest, WaiterStopsWhenItsClientCancels) {
  SceneRegistry registry(kBudget);
  HeldLoader held;
  std::thread leader([&] { EXPECT_TRUE(registry.Load("", "source-b", held.loader()).ok()); });
  held.started.WaitForNotification();

  std::atomic<bool> cancelled{false};
  const common::Interrupt cancel(&cancelled, 0);
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    cancelled.store(true);
  });
  absl::StatusOr<std::shared_ptr<const SceneEntry>> waited = registry.Load("", "source-b", MustNotRun(), &cancel);
  EXPECT_TRUE(absl::IsCancelled(waited.status())) << waited.status();
  canceller.join();

  held.release.Notify();
  leader.join();
  EXPECT_EQ(registry.List().size(), 1u);
}

TEST(SceneRegistryTest, WaiterNotStoppedSharesTheLoadInFlight) {
  SceneRegistry registry(kBudget);
  HeldLoader held;
  absl::StatusOr<std::shared_ptr<const SceneEntry>> first;
  std::thread leader([&] { first = registry.Load("demo", "source-c", held.loader()); });
  held.started.WaitForNotification();

  std::atomic<bool> never{false};
  const common::Interrupt running(&never, 60);
  std::thread releaser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    held.release.Notify();
  });
  absl::StatusOr<std::shared_ptr<const SceneEntry>> second = registry.Load("demo", "source-c", MustNotRun(), &running);
  releaser.join();
  leader.join();
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(first->get(), second->get());
}

}  // namespace
}  // namespace sgplan::server
