// The response cache on both backends (SQLite file, private redis-server): a repeated request makes no HTTP
// call, entries survive a restart, corrupted entries are detected and skipped, TTL and size limits hold,
// and requests at temperature > 0 bypass the cache unless asked.
#include <hiredis/hiredis.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "absl/strings/str_replace.h"
#include "absl/time/clock.h"
#include "gtest/gtest.h"
#include "llm_client/chat_client.h"
#include "llm_client/curl_transport.h"
#include "llm_client/response_cache.h"
#include "tests/llm/llm_test_config.h"
#include "tests/llm/mock_llm_server.h"
#include "tests/llm/redis_server_process.h"

namespace sgplan::llm {
namespace {

using testing::MockConfig;
using testing::MockLlmServer;
using testing::MockReply;
using testing::RedisServerProcess;

ChatRequest Ask(const std::string& text, double temperature = 0.0) {
  ChatRequest request;
  request.messages = {{"user", text}};
  request.temperature = temperature;
  request.template_version = "test/v1";
  return request;
}

// Rewrites every stored entry's bytes with `edit`, straight in the backend (what a disk fault would do).
void EditSqliteEntries(const std::string& path, const std::function<std::string(std::string)>& edit) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* select = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT key, value FROM llm_responses", -1, &select, nullptr), SQLITE_OK);
  std::vector<std::pair<std::string, std::string>> rows;
  while (sqlite3_step(select) == SQLITE_ROW) {
    rows.emplace_back(
        reinterpret_cast<const char*>(sqlite3_column_text(select, 0)),
        std::string(static_cast<const char*>(sqlite3_column_blob(select, 1)), sqlite3_column_bytes(select, 1)));
  }
  sqlite3_finalize(select);
  for (auto& [key, value] : rows) {
    sqlite3_stmt* update = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE llm_responses SET value = ? WHERE key = ?", -1, &update, nullptr),
              SQLITE_OK);
    std::string edited = edit(value);
    sqlite3_bind_blob(update, 1, edited.data(), static_cast<int>(edited.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(update, 2, key.c_str(), -1, SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(update), SQLITE_DONE);
    sqlite3_finalize(update);
  }
  sqlite3_close(db);
}

void EditRedisEntries(int port, const std::function<std::string(std::string)>& edit) {
  redisContext* c = redisConnect("127.0.0.1", port);
  ASSERT_TRUE(c != nullptr && c->err == 0);
  auto* keys = static_cast<redisReply*>(redisCommand(c, "KEYS sgplan:llm:*"));
  ASSERT_NE(keys, nullptr);
  for (size_t i = 0; i < keys->elements; ++i) {
    std::string key(keys->element[i]->str, keys->element[i]->len);
    if (key == "sgplan:llm:index") continue;
    auto* value = static_cast<redisReply*>(redisCommand(c, "GET %b", key.data(), key.size()));
    std::string edited = edit(std::string(value->str, value->len));
    freeReplyObject(value);
    freeReplyObject(redisCommand(c, "SET %b %b", key.data(), key.size(), edited.data(), edited.size()));
  }
  freeReplyObject(keys);
  redisFree(c);
}

class ResponseCacheTest : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    redis_ = new RedisServerProcess();
    std::string error;
    redis_started_ = redis_->Start(&error);
    redis_error_ = error;
  }
  static void TearDownTestSuite() {
    delete redis_;
    redis_ = nullptr;
  }

  void SetUp() override {
    if (GetParam() == "redis") {
      ASSERT_TRUE(redis_started_) << "redis-server is required for the shared cache tests: " << redis_error_;
      redisContext* c = redisConnect("127.0.0.1", redis_->port());
      ASSERT_TRUE(c != nullptr && c->err == 0);
      freeReplyObject(redisCommand(c, "FLUSHALL"));
      redisFree(c);
      url_ = redis_->url(0);
    } else {
      path_ = ::testing::TempDir() + "/llm_cache_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
              ".db";
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix);
      url_ = "sqlite://" + path_;
    }
  }

  std::unique_ptr<ResponseCache> Open(CacheLimits limits = {}) {
    absl::StatusOr<std::unique_ptr<ResponseCache>> cache = OpenResponseCache(url_, std::move(limits));
    EXPECT_TRUE(cache.ok()) << cache.status();
    if (!cache.ok()) ADD_FAILURE() << url_;
    return cache.ok() ? *std::move(cache) : nullptr;
  }

  void EditEntries(const std::function<std::string(std::string)>& edit) {
    if (GetParam() == "redis") {
      EditRedisEntries(redis_->port(), edit);
    } else {
      EditSqliteEntries(path_, edit);
    }
  }

  static RedisServerProcess* redis_;
  static bool redis_started_;
  static std::string redis_error_;
  MockLlmServer server_;
  CurlTransport transport_;
  std::string url_;
  std::string path_;
};

RedisServerProcess* ResponseCacheTest::redis_ = nullptr;
bool ResponseCacheTest::redis_started_ = false;
std::string ResponseCacheTest::redis_error_;

TEST_P(ResponseCacheTest, SecondIdenticalRequestMakesNoHttpCall) {
  server_.AddRule("", {MockReply::Answer("cached answer")});
  std::unique_ptr<ResponseCache> cache = Open();
  ASSERT_NE(cache, nullptr);
  ChatClient client(MockConfig(server_.base_url()), &transport_, cache.get());
  absl::StatusOr<ChatResponse> first = client.Complete(Ask("hello"));
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_FALSE(first->from_cache);
  absl::StatusOr<ChatResponse> second = client.Complete(Ask("hello"));
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_TRUE(second->from_cache);
  EXPECT_EQ(second->content, "cached answer");
  EXPECT_EQ(second->usage.total_tokens, first->usage.total_tokens);
  EXPECT_EQ(server_.request_count(), 1);
  EXPECT_EQ(cache->stats().hits, 1);
  EXPECT_EQ(cache->stats().misses, 1);
  EXPECT_EQ(cache->stats().stores, 1);
  EXPECT_EQ(client.stats().cache_hits, 1);
}

TEST_P(ResponseCacheTest, DifferentMessagesOrTemplateVersionsMiss) {
  server_.AddRule("", {MockReply::Answer("a")});
  std::unique_ptr<ResponseCache> cache = Open();
  ChatClient client(MockConfig(server_.base_url()), &transport_, cache.get());
  ASSERT_TRUE(client.Complete(Ask("one")).ok());
  ASSERT_TRUE(client.Complete(Ask("two")).ok());
  ChatRequest bumped = Ask("one");
  bumped.template_version = "test/v2";
  ASSERT_TRUE(client.Complete(bumped).ok());
  EXPECT_EQ(server_.request_count(), 3);
}

TEST_P(ResponseCacheTest, EntriesSurviveARestart) {
  server_.AddRule("", {MockReply::Answer("persistent")});
  {
    std::unique_ptr<ResponseCache> cache = Open();
    ChatClient client(MockConfig(server_.base_url()), &transport_, cache.get());
    ASSERT_TRUE(client.Complete(Ask("remember me")).ok());
  }
  std::unique_ptr<ResponseCache> reopened = Open();
  CurlTransport fresh_transport;
  ChatClient client(MockConfig(server_.base_url()), &fresh_transport, reopened.get());
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("remember me"));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_TRUE(response->from_cache);
  EXPECT_EQ(response->content, "persistent");
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_P(ResponseCacheTest, CorruptedEntriesAreDetectedAndSkipped) {
  server_.AddRule("", {MockReply::Answer("the genuine answer")});
  std::unique_ptr<ResponseCache> cache = Open();
  ChatClient client(MockConfig(server_.base_url()), &transport_, cache.get());
  ASSERT_TRUE(client.Complete(Ask("q1")).ok());
  ASSERT_TRUE(client.Complete(Ask("q2")).ok());
  int edits = 0;
  EditEntries([&](std::string value) {
    // One entry gets a flipped byte in its content (checksum mismatch), the other is plain garbage.
    return edits++ == 0 ? absl::StrReplaceAll(value, {{"genuine", "forged!"}}) : std::string("\x01garbage");
  });
  ASSERT_EQ(edits, 2);
  absl::StatusOr<ChatResponse> a = client.Complete(Ask("q1"));
  absl::StatusOr<ChatResponse> b = client.Complete(Ask("q2"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a->from_cache);
  EXPECT_FALSE(b->from_cache);
  EXPECT_EQ(a->content, "the genuine answer");
  EXPECT_EQ(server_.request_count(), 4);
  EXPECT_EQ(cache->stats().corrupt, 2);
  // Re-stored after the miss: served from the cache again.
  absl::StatusOr<ChatResponse> again = client.Complete(Ask("q1"));
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->from_cache);
  EXPECT_EQ(again->content, "the genuine answer");
}

TEST_P(ResponseCacheTest, EntriesOlderThanTheTtlMiss) {
  auto now = std::make_shared<absl::Time>(absl::Now());
  CacheLimits limits;
  limits.ttl = absl::Hours(1);
  limits.clock = [now] { return *now; };
  std::unique_ptr<ResponseCache> cache = Open(limits);
  CachedAnswer answer{"old", "stop", {}, *now};
  ASSERT_TRUE(cache->Store("k1", answer).ok());
  *now += absl::Minutes(59);
  ASSERT_TRUE(cache->Lookup("k1")->has_value());
  *now += absl::Minutes(2);
  EXPECT_FALSE(cache->Lookup("k1")->has_value());
  EXPECT_EQ(cache->stats().expired, 1);
}

TEST_P(ResponseCacheTest, SizeLimitEvictsTheOldest) {
  CacheLimits limits;
  limits.max_entries = 2;
  std::unique_ptr<ResponseCache> cache = Open(limits);
  absl::Time t = absl::Now();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(cache->Store("k" + std::to_string(i), CachedAnswer{"v", "stop", {}, t + absl::Seconds(i)}).ok());
  }
  EXPECT_FALSE(cache->Lookup("k0")->has_value());
  EXPECT_TRUE(cache->Lookup("k1")->has_value());
  EXPECT_TRUE(cache->Lookup("k2")->has_value());
  EXPECT_EQ(cache->stats().evicted, 1);
}

TEST_P(ResponseCacheTest, NonZeroTemperatureBypassesTheCacheUnlessAsked) {
  server_.AddRule("", {MockReply::Answer("creative")});
  std::unique_ptr<ResponseCache> cache = Open();
  ChatClient client(MockConfig(server_.base_url()), &transport_, cache.get());
  ASSERT_TRUE(client.Complete(Ask("poem", 0.7)).ok());
  ASSERT_TRUE(client.Complete(Ask("poem", 0.7)).ok());
  EXPECT_EQ(server_.request_count(), 2);
  EXPECT_EQ(cache->stats().stores, 0);
  ChatRequest opted_in = Ask("poem", 0.7);
  opted_in.cache_nonzero_temperature = true;
  ASSERT_TRUE(client.Complete(opted_in).ok());
  absl::StatusOr<ChatResponse> cached = client.Complete(opted_in);
  ASSERT_TRUE(cached.ok());
  EXPECT_TRUE(cached->from_cache);
  EXPECT_EQ(server_.request_count(), 3);
}

INSTANTIATE_TEST_SUITE_P(Backends, ResponseCacheTest, ::testing::Values("sqlite", "redis"),
                         [](const auto& info) { return info.param; });

TEST(CacheKeyTest, KeyCoversModelMessagesParametersAndTemplateVersion) {
  ChatRequest base = Ask("hello");
  base.model = "m";
  const std::string key = CacheKeyFor(base);
  EXPECT_EQ(key.size(), 64u);
  EXPECT_EQ(key, CacheKeyFor(base));
  auto differs = [&](auto mutate) {
    ChatRequest changed = base;
    mutate(changed);
    return CacheKeyFor(changed) != key;
  };
  EXPECT_TRUE(differs([](ChatRequest& r) { r.model = "n"; }));
  EXPECT_TRUE(differs([](ChatRequest& r) { r.messages[0].content = "hello!"; }));
  EXPECT_TRUE(differs([](ChatRequest& r) { r.messages[0].role = "system"; }));
  EXPECT_TRUE(differs([](ChatRequest& r) { r.temperature = 0.5; }));
  EXPECT_TRUE(differs([](ChatRequest& r) { r.max_tokens = 10; }));
  EXPECT_TRUE(differs([](ChatRequest& r) { r.seed = 1; }));
  EXPECT_TRUE(differs([](ChatRequest& r) { r.template_version = "test/v2"; }));
  EXPECT_FALSE(differs([](ChatRequest& r) { r.cache_nonzero_temperature = true; }));
}

TEST(CacheKeyTest, EntryEncodingRejectsTamperingAndForeignKeys) {
  CachedAnswer answer{"text", "stop", {1, 2, 3}, absl::FromUnixMillis(1700000000000)};
  std::string encoded = EncodeCacheEntry("key-a", answer);
  absl::StatusOr<CachedAnswer> decoded = DecodeCacheEntry("key-a", encoded);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_EQ(decoded->content, "text");
  EXPECT_EQ(decoded->usage.total_tokens, 3);
  EXPECT_EQ(decoded->stored_at, answer.stored_at);
  EXPECT_EQ(DecodeCacheEntry("key-b", encoded).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeCacheEntry("key-a", absl::StrReplaceAll(encoded, {{"text", "tExt"}})).status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeCacheEntry("key-a", "no newline").status().code(), absl::StatusCode::kDataLoss);
}

// A garbage file where the database should be (a disk fault, a crash mid-copy): the cache moves it aside, keeps
// its bytes, and starts empty instead of keeping the server from starting.
TEST(SqliteCacheTest, AFileThatIsNotADatabaseIsMovedAsideAndTheCacheStartsEmpty) {
  const std::filesystem::path dir = ::testing::TempDir() + "/llm_cache_not_a_database";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "llm_cache.db").string();
  const std::string garbage(8192, '\x5a');
  { std::ofstream(path, std::ios::binary) << garbage; }

  absl::StatusOr<std::unique_ptr<ResponseCache>> cache = OpenResponseCache("sqlite://" + path, {});
  ASSERT_TRUE(cache.ok()) << cache.status();
  std::vector<std::filesystem::path> moved;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("llm_cache.db.corrupt-", 0) == 0) moved.push_back(entry.path());
  }
  ASSERT_EQ(moved.size(), 1u);
  std::ifstream kept(moved[0], std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), garbage) << "the corrupt bytes are kept";
  EXPECT_NE((*cache)->Describe().find(moved[0].string()), std::string::npos) << (*cache)->Describe();

  CachedAnswer answer;
  answer.content = "stored after the restart";
  answer.stored_at = absl::Now();
  ASSERT_TRUE((*cache)->Store("key", answer).ok());
  absl::StatusOr<std::optional<CachedAnswer>> found = (*cache)->Lookup("key");
  ASSERT_TRUE(found.ok() && found->has_value()) << found.status();
  EXPECT_EQ((*found)->content, "stored after the restart");

  // A healthy file is opened as it is: nothing moved.
  cache->reset();
  cache = OpenResponseCache("sqlite://" + path, {});
  ASSERT_TRUE(cache.ok()) << cache.status();
  EXPECT_EQ((*cache)->Describe(), "sqlite://" + path);
  std::filesystem::remove_all(dir);
}

TEST(CacheUrlTest, RejectsUnknownSchemesAndBadRedisUrls) {
  EXPECT_FALSE(OpenResponseCache("memcached://x", {}).ok());
  EXPECT_FALSE(OpenResponseCache("redis://127.0.0.1:notaport/0", {}).ok());
  absl::StatusOr<std::unique_ptr<ResponseCache>> none = OpenResponseCache("none", {});
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, nullptr);
}

}  // namespace
}  // namespace sgplan::llm
