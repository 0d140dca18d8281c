// Faults of the LLM response cache under a real sgplan-server: the SQLite file's directory removed, the file
// locked by another process, garbage written over it, Redis restarted, and the server SIGKILLed after an entry
// was cached. The server must keep answering — a cache miss goes to the LLM (the mock counts requests), or a
// clear error — never crash, and never serve a wrong cached answer: every translation is checked against the
// mission it was asked for (its propositions and automaton size).
#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "tests/faults/fault_server.h"
#include "tests/llm/mock_llm_server.h"
#include "tests/llm/redis_server_process.h"
#include "tests/support/service_client.h"

namespace sgplan::faults {
namespace {

namespace fs = std::filesystem;
namespace v1 = ::sgplan::v1;
using ::sgplan::llm::testing::MockLlmServer;
using ::sgplan::llm::testing::MockReply;
using Clock = std::chrono::steady_clock;

// Three missions with distinct answers, so that an answer served for the wrong request would show.
struct MissionScript {
  std::string text, grounded, formula;
  std::vector<std::string> propositions;
  uint32_t states;
};
const std::vector<MissionScript>& Missions() {
  static const std::vector<MissionScript> missions = {
      {kDemoText, kDemoGrounded, kDemoFormula, {"enter(room_20)", "reach(object_32)"}, 3},
      {"Reach the laptop in the office upstairs.",
       "Reach object_32 in the office upstairs.",
       "['EVENTUALLY', 'reach(object_32)']",
       {"reach(object_32)"},
       2},
      {"Walk into the kitchen.", "Walk into room_20.", "['EVENTUALLY', 'enter(room_20)']", {"enter(room_20)"}, 2},
  };
  return missions;
}

class CacheFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const MissionScript& m : Missions()) {
      mock_.AddRule(absl::StrCat("Mission: ", m.grounded), {MockReply::Answer(m.formula)});
      mock_.AddRule(m.text, {MockReply::Answer(m.grounded)});
    }
  }

  void StartServer(const std::string& cache) {
    std::vector<std::string> args = {"--llm-base-url",     mock_.base_url(),
                                     "--llm-model",        "mock-gpt",
                                     "--llm-timeout-s",    "5",
                                     "--llm-max-attempts", "2"};
    if (cache.empty()) {
      args.insert(args.end(), {"--state-dir", state_dir()});
    } else {
      args.insert(args.end(), {"--llm-cache", cache});
    }
    server_ = std::make_unique<FaultServer>(args);
    ASSERT_TRUE(server_->Start()) << server_->output();
    ASSERT_TRUE(server_->LoadDemo().ok());
  }

  std::string state_dir() const { return dir_.path() + "/state"; }
  std::string db_path() const { return state_dir() + "/llm_cache.db"; }

  // Translates mission `index` and checks that the answer is that mission's; returns the LLM requests it made.
  int TranslateAndCheck(size_t index, const std::string& when) {
    const MissionScript& m = Missions()[index];
    const int before = mock_.request_count();
    v1::Mission mission;
    const grpc::Status status = server_->Translate(m.text, absl::StrCat("m", index), &mission);
    EXPECT_TRUE(status.ok()) << when << ": " << status.error_code() << " " << status.error_message() << "\n"
                             << server_->output();
    if (status.ok()) {
      EXPECT_EQ(std::vector<std::string>(mission.propositions().begin(), mission.propositions().end()), m.propositions)
          << when << ": answer of another mission";
      EXPECT_EQ(mission.automaton_states(), m.states) << when;
      EXPECT_EQ(mission.grounded_text(), m.grounded) << when;
    }
    return mock_.request_count() - before;
  }

  void ExpectStillServing() {
    EXPECT_EQ(server_->Health(), "SERVING");
    EXPECT_EQ(server_->PlanDemo(), "OPTIMAL") << server_->output();
  }

  v1::ServerStats Stats() {
    v1::ServerStats stats;
    EXPECT_TRUE(server_->Stats(&stats).ok());
    return stats;
  }

  // Polls GetStats until `done` holds (up to 15 s).
  bool WaitForStats(const std::function<bool(const v1::ServerStats&)>& done) {
    return sgplan::testing::WaitForStats(server_->stub(), done, std::chrono::seconds(15));
  }
  // The server's background writer has put every queued store into the backend.
  bool WaitUntilCacheWritten() {
    return WaitForStats([](const v1::ServerStats& s) { return s.llm_cache_stores_pending() == 0; });
  }
  // Entries in the SQLite file, read by a connection of this process; -1 when unreadable.
  int CountRows() {
    sqlite3* db = nullptr;
    int rows = -1;
    if (sqlite3_open(db_path().c_str(), &db) == SQLITE_OK) {
      sqlite3_stmt* count = nullptr;
      if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM llm_responses", -1, &count, nullptr) == SQLITE_OK &&
          sqlite3_step(count) == SQLITE_ROW) {
        rows = sqlite3_column_int(count, 0);
      }
      sqlite3_finalize(count);
    }
    sqlite3_close(db);
    return rows;
  }

  MockLlmServer mock_;
  sgplan::testing::TempDir dir_;
  std::unique_ptr<FaultServer> server_;
};

TEST_F(CacheFaultTest, StateDirectoryRemovedMidRun) {
  ASSERT_NO_FATAL_FAILURE(StartServer(""));
  EXPECT_EQ(TranslateAndCheck(0, "first"), 2);
  EXPECT_EQ(TranslateAndCheck(0, "cached"), 0);
  fs::remove_all(state_dir());
  ASSERT_FALSE(fs::exists(db_path()));
  // The open database lives on as an unlinked file (or errors, then the LLM answers): either way right answers.
  TranslateAndCheck(0, "after removal, same mission");
  EXPECT_EQ(TranslateAndCheck(1, "after removal, new mission"), 2);
  ExpectStillServing();
}

TEST_F(CacheFaultTest, DatabaseLockedByAnotherProcess) {
  ASSERT_NO_FATAL_FAILURE(StartServer(""));
  EXPECT_EQ(TranslateAndCheck(0, "first"), 2);
  ASSERT_TRUE(WaitUntilCacheWritten()) << server_->output();
  EXPECT_EQ(CountRows(), 2);
  // This test process holds the write lock (BEGIN EXCLUSIVE), as another process writing the file would. The
  // cache is in WAL mode, so readers go on: lookups work. Stores are queued for the server's background writer,
  // which keeps retrying, so the call does not wait out the busy timeout.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  const auto start = Clock::now();
  EXPECT_EQ(TranslateAndCheck(1, "while locked"), 2);
  const long locked_ms = MillisSince(start);
  // The bound is behaviour, not performance: one store waiting out the busy timeout alone took 5 s.
  EXPECT_LT(locked_ms, 2500) << "a locked cache must not hold a call";
  EXPECT_EQ(Stats().llm_cache_stores_pending(), 2u) << "both stores wait for the lock";
  EXPECT_TRUE(WaitForStats([](const v1::ServerStats& s) { return s.llm_cache_errors() > 0; }))
      << "the background writer's attempts should fail while the file is locked";
  EXPECT_EQ(TranslateAndCheck(0, "stored before the lock, read while locked"), 0);
  // Not in the file yet, but answered from the writer's queue.
  EXPECT_EQ(TranslateAndCheck(1, "while locked, again"), 0);
  ExpectStillServing();

  ASSERT_EQ(sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  // Unlocked: the queued entries reach the file, and new ones are stored and found again.
  ASSERT_TRUE(WaitUntilCacheWritten()) << server_->output();
  EXPECT_EQ(CountRows(), 4);
  EXPECT_EQ(Stats().llm_cache_stores_dropped(), 0u);
  EXPECT_EQ(TranslateAndCheck(2, "unlocked"), 2);
  EXPECT_EQ(TranslateAndCheck(2, "unlocked, cached"), 0);
  // What was queued during the lock is in the file for the next process too.
  ASSERT_TRUE(WaitUntilCacheWritten()) << server_->output();
  server_->Kill();
  ASSERT_TRUE(server_->Start()) << server_->output();
  ASSERT_TRUE(server_->LoadDemo().ok());
  EXPECT_EQ(TranslateAndCheck(1, "queued while locked, after a restart"), 0);
  std::cout << "translation while locked: " << locked_ms << " ms\n";
}

// SIGTERM while stores wait for a locked file: the shutdown waits for them at most its flush bound (1 s), then
// drops and names them; it never hangs on the lock. What was dropped is asked of the LLM again after a restart.
TEST_F(CacheFaultTest, SigtermWithStoresQueuedBehindALockExitsWithinTheFlushBound) {
  ASSERT_NO_FATAL_FAILURE(StartServer(""));
  EXPECT_EQ(TranslateAndCheck(0, "first"), 2);
  ASSERT_TRUE(WaitUntilCacheWritten()) << server_->output();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  EXPECT_EQ(TranslateAndCheck(1, "while locked"), 2);
  EXPECT_EQ(Stats().llm_cache_stores_pending(), 2u);

  const auto exit = server_->Terminate(std::chrono::seconds(10));
  const std::string output = server_->output();
  EXPECT_TRUE(exit.exited && exit.exit_code == 0) << output;
  // At most the RPC grace (1.5 s) + the cache's flush bound (1 s) + the store in progress finishing its busy
  // wait (<= 1 s) + the log's flush; a shutdown that hung on the lock would take the whole 10 s.
  EXPECT_LT(exit.waited.count(), 5000) << output;
  EXPECT_NE(output.find("2 stores not written at shutdown"), std::string::npos) << output;

  ASSERT_EQ(sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  EXPECT_EQ(CountRows(), 2) << "only the entries stored before the lock are in the file";
  ASSERT_TRUE(server_->Start()) << server_->output();
  ASSERT_TRUE(server_->LoadDemo().ok());
  EXPECT_EQ(TranslateAndCheck(0, "stored before the lock, after the restart"), 0);
  EXPECT_EQ(TranslateAndCheck(1, "dropped at shutdown, after the restart"), 2);
  std::cout << "shutdown with 2 stores queued behind the lock: " << exit.waited.count() << " ms\n";
}

TEST_F(CacheFaultTest, DatabaseCorruptedMidRunAndAtRestart) {
  ASSERT_NO_FATAL_FAILURE(StartServer(""));
  EXPECT_EQ(TranslateAndCheck(0, "first"), 2);
  EXPECT_EQ(TranslateAndCheck(1, "first"), 2);
  // Garbage over the whole file (and its write-ahead log), keeping the sizes.
  std::mt19937 random(99);
  for (const std::string& path : {db_path(), db_path() + "-wal"}) {
    if (!fs::exists(path)) continue;
    const auto size = fs::file_size(path);
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    for (uintmax_t i = 0; i < size; ++i) file.put(static_cast<char>(random()));
  }
  TranslateAndCheck(0, "after corruption");
  TranslateAndCheck(1, "after corruption");
  TranslateAndCheck(2, "after corruption, new mission");
  ExpectStillServing();

  // A restart on the corrupted file: the server moves the file aside (its bytes kept for inspection), starts
  // with an empty cache and serves; the LLM answers what the cache no longer holds.
  server_->Kill();
  server_ = std::make_unique<FaultServer>(std::vector<std::string>{"--state-dir", state_dir(), "--llm-base-url",
                                                                   mock_.base_url(), "--llm-model", "mock-gpt"});
  ASSERT_TRUE(server_->Start()) << server_->output();
  EXPECT_TRUE(absl::StrContains(server_->output(), ".corrupt-")) << server_->output();
  bool moved_aside = false;
  for (const auto& entry : fs::directory_iterator(fs::path(db_path()).parent_path())) {
    moved_aside = moved_aside || absl::StrContains(entry.path().filename().string(), ".corrupt-");
  }
  EXPECT_TRUE(moved_aside) << "the corrupt cache file was not kept beside the new one";
  ASSERT_TRUE(server_->LoadDemo().ok());
  TranslateAndCheck(0, "restarted on the corrupted file");
  ExpectStillServing();
}

TEST_F(CacheFaultTest, RedisRestartedMidRun) {
  sgplan::llm::testing::RedisServerProcess redis;
  std::string error;
  ASSERT_TRUE(redis.Start(&error)) << error;
  ASSERT_NO_FATAL_FAILURE(StartServer(redis.url(3)));
  EXPECT_EQ(TranslateAndCheck(0, "first"), 2);
  EXPECT_EQ(TranslateAndCheck(0, "cached"), 0);

  redis.Stop();
  // Redis down: misses, the LLM answers.
  EXPECT_EQ(TranslateAndCheck(1, "redis down"), 2);
  EXPECT_GT(Stats().llm_cache_errors(), 0u);
  ExpectStillServing();

  ASSERT_TRUE(redis.Restart(&error)) << error;
  // A fresh, empty Redis on the same port: the server reconnects, stores and finds entries again.
  EXPECT_EQ(TranslateAndCheck(0, "redis restarted (empty)"), 2);
  EXPECT_EQ(TranslateAndCheck(0, "redis restarted, cached again"), 0);
  EXPECT_EQ(TranslateAndCheck(2, "redis restarted, new mission"), 2);
  ExpectStillServing();
}

TEST_F(CacheFaultTest, EntrySurvivesSigkillAndRestart) {
  ASSERT_NO_FATAL_FAILURE(StartServer(""));
  EXPECT_EQ(TranslateAndCheck(0, "first"), 2);
  // A SIGKILL loses only what the background writer still has queued.
  ASSERT_TRUE(WaitUntilCacheWritten()) << server_->output();
  server_->Kill();
  ASSERT_TRUE(server_->Start()) << server_->output();
  ASSERT_TRUE(server_->LoadDemo().ok());
  // Answered from the file the killed server wrote: no LLM request.
  EXPECT_EQ(TranslateAndCheck(0, "after SIGKILL"), 0);
  EXPECT_EQ(Stats().llm_cache_hits(), 2u);
  ExpectStillServing();
}

}  // namespace
}  // namespace sgplan::faults
