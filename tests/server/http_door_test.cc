// Integration: the HTTP door of a real sgplan-server (--http-listen). Every unary RPC answers POST /v1/<Method> in
// the proto's JSON mapping as it answers over gRPC; bad JSON, an unknown field, an unknown method, an oversized
// body and a missing or wrong token each get their HTTP code and a JSON message; /metrics is Prometheus text that
// the Prometheus client's own parser accepts, public, with counters that move with the calls; /healthz and /readyz
// answer; Plan streams as Server-Sent Events ending with the call's status, and a client that goes away mid-stream
// frees the plan, as one that hangs up during a unary call (over HTTP or HTTPS) cancels it; rotated certificate
// files are presented by new HTTPS connections after --tls-reload-interval-s, not before, and a bad replacement keeps
// the previous pair; with --tls-client-ca every HTTPS connection needs a client certificate that CA signed, and a
// rotated client CA decides new connections.
#include <httplib.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/ssl.h>

#include <google/protobuf/util/json_util.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/support/sanitized_build.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ServerProcess;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
constexpr char kToken[] = "http-door-test-token-0123456789";

std::string ToJson(const google::protobuf::Message& message) {
  std::string out;
  EXPECT_TRUE(google::protobuf::util::MessageToJsonString(message, &out).ok());
  return out;
}

template <typename Message>
Message FromJson(const std::string& json) {
  Message message;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &message);
  EXPECT_TRUE(status.ok()) << status.ToString() << " in " << json.substr(0, 300);
  return message;
}

// A server with the HTTP door on, and its HTTP port.
struct Door {
  explicit Door(std::vector<std::string> args) : server(kServer, WithHttp(std::move(args))) {}
  static std::vector<std::string> WithHttp(std::vector<std::string> args) {
    args.insert(args.end(), {"--http-listen", "127.0.0.1:0"});
    return args;
  }
  bool Start() {
    if (!server.Start()) return false;
    std::smatch match;
    const std::regex line(R"(msg="serving http" .*port=(\d+))");
    const std::string& out = server.output();
    if (!std::regex_search(out, match, line)) return false;
    port = std::stoi(match[1]);
    return true;
  }
  httplib::Client Client() const {
    httplib::Client client("127.0.0.1", port);
    client.set_read_timeout(60, 0);
    return client;
  }
  ServerProcess server;
  int port = 0;
};

class HttpDoorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new testing::TempDir();
    // A large building and a mission over 10 objects in any order: its optimum takes seconds, so a plan is still
    // running when its client goes away (as in service_limits_test).
    absl::StatusOr<scene::SceneGraph> big =
        scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(300000, 2, /*seed=*/7));
    ASSERT_TRUE(big.ok()) << big.status();
    ASSERT_TRUE(scene::WriteSceneFile(*big, root_->path() + "/big.pb").ok());
    long_formula_ = new std::string();
    const auto& objects = big->objects();
    for (size_t i = 0; i < 10; ++i) {
      absl::StrAppend(long_formula_, i > 0 ? " & " : "", "F reach(object_",
                      big->entity(objects[(2 * i + 1) * objects.size() / 20]).id, ")");
    }
    open_ = new Door({"--data-root", root_->path(), "--max-plans-per-client", "0"});
    ASSERT_TRUE(open_->Start()) << open_->server.output();
    guarded_ = new Door({"--max-message-bytes", "1000000"});
    setenv("SGPLAN_AUTH_TOKENS", kToken, 1);
    const bool started = guarded_->Start();
    unsetenv("SGPLAN_AUTH_TOKENS");
    ASSERT_TRUE(started) << guarded_->server.output();
  }
  static void TearDownTestSuite() {
    delete open_;
    delete guarded_;
    delete root_;
    delete long_formula_;
  }
  void TearDown() override {
    if (HasFailure()) std::fprintf(stderr, "server output:\n%s\n", open_->server.output().c_str());
  }
  // Loads the large building as "big" and compiles the 10-object mission on it as "long"; *plan plans it from node 0.
  static void PrepareLongPlan(v1::ScenePlanner::Stub& stub, v1::PlanRequest* plan) {
    v1::LoadSceneRequest load;
    load.set_scene_id("big");
    load.set_path(root_->path() + "/big.pb");
    v1::SceneInfo info;
    ASSERT_TRUE(stub.LoadScene(testing::ContextWithTimeout(std::chrono::seconds(120)).get(), load, &info).ok());
    // Its 1024-state automaton takes a sanitizer build up to half a minute beside other tests: 120 s, as the load.
    const grpc::Status compiled =
        testing::CompileFormula(stub, "big", "long", *long_formula_, nullptr, std::chrono::seconds(120));
    ASSERT_TRUE(compiled.ok()) << compiled.error_message();
    plan->set_scene_id("big");
    plan->set_mission_id("long");
    plan->set_start_node(0);
  }
  static httplib::Result Post(const Door& door, const std::string& method, const std::string& body,
                              const std::string& token = "") {
    httplib::Headers headers;
    if (!token.empty()) headers.emplace("Authorization", absl::StrCat("Bearer ", token));
    return door.Client().Post(absl::StrCat("/v1/", method).c_str(), headers, body, "application/json");
  }
  static Door* open_;
  static Door* guarded_;
  static testing::TempDir* root_;
  static std::string* long_formula_;
};
Door* HttpDoorTest::open_ = nullptr;
Door* HttpDoorTest::guarded_ = nullptr;
testing::TempDir* HttpDoorTest::root_ = nullptr;
std::string* HttpDoorTest::long_formula_ = nullptr;

// The events of a Server-Sent Events body: (name, data) in order, comment lines (": ...") skipped. (By hand:
// std::regex recurses per character and a path's JSON is hundreds of kilobytes.)
std::vector<std::pair<std::string, std::string>> Events(const std::string& body) {
  std::vector<std::pair<std::string, std::string>> out;
  size_t at = 0;
  while (at < body.size()) {
    const size_t end = body.find("\n\n", at);
    if (end == std::string::npos) break;
    const std::string block = body.substr(at, end - at);
    at = end + 2;
    if (block.rfind(":", 0) == 0) continue;
    const size_t line = block.find('\n');
    if (block.rfind("event: ", 0) != 0 || line == std::string::npos || block.compare(line + 1, 6, "data: ") != 0) {
      ADD_FAILURE() << "not an event: " << block.substr(0, 200);
      continue;
    }
    out.emplace_back(block.substr(7, line - 7), block.substr(line + 7));
  }
  return out;
}

TEST_F(HttpDoorTest, EveryUnaryMethodAnswersOverJsonAsOverGrpc) {
  std::map<std::string, int> called;
  auto call = [&](const std::string& method, const google::protobuf::Message& request, int want) {
    httplib::Result res = Post(*open_, method, ToJson(request));
    EXPECT_TRUE(res) << method;
    if (!res) return std::string();
    EXPECT_EQ(res->status, want) << method << ": " << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << method;
    ++called[method];
    return res->body;
  };
  v1::LoadSceneRequest load;
  load.set_scene_id("json");
  *load.mutable_scene() = testing::DemoSceneMessage();
  const auto loaded = FromJson<v1::SceneInfo>(call("LoadScene", load, 200));
  EXPECT_EQ(loaded.scene_id(), "json");
  EXPECT_GT(loaded.num_nodes(), 1000u);

  auto stub = testing::NewPlannerStub(open_->server.address());
  v1::GetSceneRequest get;
  get.set_scene_id("json");
  v1::SceneInfo over_grpc;
  ASSERT_TRUE(stub->GetScene(testing::ContextWithTimeout(std::chrono::seconds(30)).get(), get, &over_grpc).ok());
  const auto over_json = FromJson<v1::SceneInfo>(call("GetScene", get, 200));
  EXPECT_EQ(over_json.digest(), over_grpc.digest());
  EXPECT_EQ(over_json.num_nodes(), over_grpc.num_nodes());
  EXPECT_EQ(over_json.attribute_hierarchy_yaml(), over_grpc.attribute_hierarchy_yaml());
  EXPECT_FALSE(over_json.attribute_hierarchy_yaml().empty());
  EXPECT_THAT(call("ListScenes", v1::ListScenesRequest(), 200), HasSubstr("\"json\""));

  v1::CompileMissionRequest compile;
  compile.set_scene_id("json");
  compile.set_mission_id("m");
  compile.set_formula("F (reach(object_14) & F enter(room_3))");
  EXPECT_EQ(FromJson<v1::Mission>(call("CompileMission", compile, 200)).mission_id(), "m");

  v1::PlanRequest plan;
  plan.set_scene_id("json");
  plan.set_mission_id("m");
  plan.set_start_node(9000);
  const testing::PlanRun run = testing::RunPlan(*stub, plan);
  ASSERT_TRUE(run.status.ok() && !run.updates.empty()) << run.status.error_message();
  const v1::PlanUpdate& best = run.updates.back();
  v1::ValidatePathRequest validate;
  validate.set_scene_id("json");
  validate.set_mission_id("m");
  for (const v1::Waypoint& w : best.path()) validate.add_nodes(w.node());
  const auto valid = FromJson<v1::ValidatePathResponse>(call("ValidatePath", validate, 200));
  EXPECT_TRUE(valid.valid()) << valid.reason();
  EXPECT_NEAR(valid.cost(), best.cost(), 1e-9 * best.cost());

  v1::RenderPlanRequest render;
  render.set_scene_id("json");
  render.set_mission_id("m");
  *render.mutable_nodes() = validate.nodes();
  const auto rendered = FromJson<v1::RenderPlanResponse>(call("RenderPlan", render, 200));
  ASSERT_GT(rendered.floors_size(), 0);
  EXPECT_THAT(rendered.floors(0).image(), HasSubstr("<svg"));

  v1::UpdateSceneRequest update;
  update.set_scene_id("json");
  update.add_changes()->mutable_block()->add_nodes(best.path(best.path_size() / 2).node());
  EXPECT_EQ(FromJson<v1::SceneInfo>(call("UpdateScene", update, 200)).version(), 1u);

  // Without an LLM endpoint, as over gRPC: FAILED_PRECONDITION, as 400 with the status named.
  v1::TranslateMissionRequest translate;
  translate.set_scene_id("json");
  translate.set_text("go to the kitchen");
  EXPECT_THAT(call("TranslateMission", translate, 400), HasSubstr("FAILED_PRECONDITION"));
  v1::GenerateGuidanceRequest guidance;
  guidance.set_scene_id("json");
  guidance.set_mission_id("m");
  EXPECT_THAT(call("GenerateGuidance", guidance, 400), HasSubstr("FAILED_PRECONDITION"));

  const auto stats = FromJson<v1::ServerStats>(call("GetStats", v1::GetStatsRequest(), 200));
  EXPECT_GE(stats.scenes_loaded(), 1u);
  v1::DeleteSceneRequest del;
  del.set_scene_id("json");
  EXPECT_TRUE(FromJson<v1::DeleteSceneResponse>(call("DeleteScene", del, 200)).deleted());
  EXPECT_THAT(call("GetScene", get, 404), HasSubstr("NOT_FOUND"));
  EXPECT_EQ(called.size(), 11u) << "every unary method of the proto";
}

TEST_F(HttpDoorTest, BadRequestsGetTheirHttpCodeAndAJsonMessage) {
  httplib::Result bad = Post(*open_, "GetScene", "{not json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_THAT(bad->body, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(bad->body, HasSubstr("sgplan.v1.GetSceneRequest in JSON"));

  httplib::Result unknown_field = Post(*open_, "GetScene", R"({"sceneId": "x", "colour": "red"})");
  ASSERT_TRUE(unknown_field);
  EXPECT_EQ(unknown_field->status, 400);
  EXPECT_THAT(unknown_field->body, HasSubstr("colour"));

  httplib::Result unknown_method = Post(*open_, "Teleport", "{}");
  ASSERT_TRUE(unknown_method);
  EXPECT_EQ(unknown_method->status, 404);
  EXPECT_THAT(unknown_method->body, HasSubstr("Teleport"));

  httplib::Result wrong_verb = open_->Client().Get("/v1/GetScene");
  ASSERT_TRUE(wrong_verb);
  EXPECT_EQ(wrong_verb->status, 404);
  EXPECT_THAT(wrong_verb->body, HasSubstr("NOT_FOUND"));

  httplib::Result oversized = Post(*guarded_, "GetScene", std::string(2'000'000, ' '), kToken);
  ASSERT_TRUE(oversized);
  EXPECT_EQ(oversized->status, 413);
  EXPECT_THAT(oversized->body, HasSubstr("over 1000000 bytes"));
}

TEST_F(HttpDoorTest, CallsNeedTheTokenWhileMetricsAndHealthArePublic) {
  httplib::Result none = Post(*guarded_, "ListScenes", "{}");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  EXPECT_THAT(none->body, HasSubstr("UNAUTHENTICATED"));
  httplib::Result wrong = Post(*guarded_, "ListScenes", "{}", "not-the-token");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  EXPECT_THAT(wrong->body, ::testing::Not(HasSubstr("not-the-token")));
  httplib::Result right = Post(*guarded_, "ListScenes", "{}", kToken);
  ASSERT_TRUE(right);
  EXPECT_EQ(right->status, 200) << right->body;
  for (const char* path : {"/metrics", "/healthz", "/readyz"}) {
    httplib::Result res = guarded_->Client().Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path << ": " << res->body;
  }
}

// The samples of one scrape, as the Prometheus client's parser read them: "type name{labels} value" lines.
std::string ParsedScrape(const Door& door) {
  httplib::Result res = door.Client().Get("/metrics");
  EXPECT_TRUE(res);
  if (!res) return "";
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  const testing::TempDir dir;  // a directory of its own: tests of this file run in parallel processes
  const std::string file = dir.path() + "/scrape.txt";
  std::ofstream(file) << res->body;
  std::string parsed;
  const int code = testing::RunCommand(
      {"/usr/bin/python3", std::string(SGPLAN_SOURCE_DIR) + "/tests/tools/parse_prometheus.py", file}, &parsed);
  EXPECT_EQ(code, 0) << parsed << "\n" << res->body;
  return parsed;
}

double SampleValue(const std::string& parsed, const std::string& sample) {
  const size_t at = parsed.find(sample + " ");
  if (at == std::string::npos) return -1;
  return std::stod(parsed.substr(at + sample.size() + 1));
}

TEST_F(HttpDoorTest, MetricsAreValidPrometheusTextAndMoveWithTheCalls) {
  ASSERT_EQ(Post(*open_, "ListScenes", "{}")->status, 200);
  const std::string before = ParsedScrape(*open_);
  const std::string calls = R"(sgplan_rpc_calls_total{code="OK",method="ListScenes"})";
  const double listed = SampleValue(before, calls);
  ASSERT_GE(listed, 1) << before;
  for (int i = 0; i < 3; ++i) ASSERT_EQ(Post(*open_, "ListScenes", "{}")->status, 200);
  ASSERT_EQ(Post(*open_, "GetScene", R"({"sceneId": "absent"})")->status, 404);
  const std::string after = ParsedScrape(*open_);
  EXPECT_EQ(SampleValue(after, calls), listed + 3) << after;
  EXPECT_GE(SampleValue(after, R"(sgplan_rpc_errors_total{method="GetScene"})"), 1) << after;
  EXPECT_GE(SampleValue(after, R"(sgplan_rpc_calls_total{code="NOT_FOUND",method="GetScene"})"), 1) << after;
  // The latency histogram counts every call, in cumulative buckets up to +Inf.
  const double timed = SampleValue(after, R"(sgplan_rpc_duration_seconds_count{method="ListScenes"})");
  EXPECT_EQ(timed, listed + 3) << after;
  EXPECT_EQ(SampleValue(after, R"(sgplan_rpc_duration_seconds_bucket{le="+Inf",method="ListScenes"})"), timed);
  EXPECT_LE(SampleValue(after, R"(sgplan_rpc_duration_seconds_bucket{le="0.0005",method="ListScenes"})"), timed);
  EXPECT_GT(SampleValue(after, R"(sgplan_rpc_duration_seconds_sum{method="ListScenes"})"), 0) << after;
  EXPECT_THAT(after, HasSubstr("counter sgplan_plans_started_total{}"));
  EXPECT_THAT(after, HasSubstr("gauge sgplan_plans_running{}"));
  EXPECT_GT(SampleValue(after, "gauge process_resident_memory_bytes{}"), 0) << after;
  EXPECT_GT(SampleValue(after, "counter process_cpu_seconds_total{}"), 0) << after;
}

TEST_F(HttpDoorTest, PlanTimesAreHistogramsThatCountEveryOptimalPlan) {
  auto stub = testing::NewPlannerStub(open_->server.address());
  ASSERT_TRUE(testing::LoadDemoScene(*stub, "times").ok());
  ASSERT_TRUE(testing::CompileFormula(*stub, "times", "m", "F (reach(object_14) & F enter(room_3))").ok());
  const std::string before = ParsedScrape(*open_);
  const double optimal_before = SampleValue(before, "sgplan_plan_optimum_seconds_count{}");
  ASSERT_GE(optimal_before, 0) << before;
  v1::PlanRequest plan;
  plan.set_scene_id("times");
  plan.set_mission_id("m");
  for (uint64_t start : {9000, 100, 5000}) {
    plan.set_start_node(start);
    const testing::PlanRun run = testing::RunPlan(*stub, plan);
    ASSERT_TRUE(run.status.ok() && !run.updates.empty() && run.updates.back().status() == v1::OPTIMAL);
  }
  const std::string after = ParsedScrape(*open_);
  EXPECT_EQ(SampleValue(after, "sgplan_plan_optimum_seconds_count{}"), optimal_before + 3) << after;
  EXPECT_EQ(SampleValue(after, "sgplan_plan_first_path_seconds_count{}"),
            SampleValue(before, "sgplan_plan_first_path_seconds_count{}") + 3)
      << after;
  EXPECT_EQ(SampleValue(after, R"(sgplan_plan_optimum_seconds_bucket{le="+Inf"})"), optimal_before + 3);
  EXPECT_GT(SampleValue(after, "sgplan_plan_optimum_seconds_sum{}"), 0);
}

TEST_F(HttpDoorTest, PlanStreamsServerSentEventsEndingWithTheStatusAndTheGrpcOptimum) {
  auto stub = testing::NewPlannerStub(open_->server.address());
  ASSERT_TRUE(testing::LoadDemoScene(*stub, "sse").ok());
  ASSERT_TRUE(testing::CompileFormula(*stub, "sse", "m", "F (reach(object_14) & F enter(room_3))").ok());
  v1::PlanRequest plan;
  plan.set_scene_id("sse");
  plan.set_mission_id("m");
  plan.set_start_node(9000);
  const testing::PlanRun over_grpc = testing::RunPlan(*stub, plan);
  ASSERT_TRUE(over_grpc.status.ok() && !over_grpc.updates.empty());

  httplib::Result res = Post(*open_, "Plan", ToJson(plan));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_THAT(res->get_header_value("Content-Type"), HasSubstr("text/event-stream"));
  const auto events = Events(res->body);
  ASSERT_GE(events.size(), 2u) << res->body;
  for (size_t i = 0; i + 1 < events.size(); ++i) EXPECT_EQ(events[i].first, "update") << i;
  const auto last = FromJson<v1::PlanUpdate>(events[events.size() - 2].second);
  EXPECT_EQ(last.status(), v1::OPTIMAL);
  EXPECT_NEAR(last.cost(), over_grpc.updates.back().cost(), 1e-9 * last.cost());
  EXPECT_EQ(events.back().first, "end");
  EXPECT_THAT(events.back().second, HasSubstr("\"status\":\"OK\""));

  plan.set_mission_id("absent");
  httplib::Result refused = Post(*open_, "Plan", ToJson(plan));
  ASSERT_TRUE(refused);
  const auto refusal = Events(refused->body);
  ASSERT_EQ(refusal.size(), 1u) << refused->body;
  EXPECT_EQ(refusal[0].first, "end");
  EXPECT_THAT(refusal[0].second, HasSubstr("NOT_FOUND"));
}

TEST_F(HttpDoorTest, AnEventStreamClientThatGoesAwayFreesThePlan) {
  auto stub = testing::NewPlannerStub(open_->server.address());
  v1::PlanRequest plan;
  ASSERT_NO_FATAL_FAILURE(PrepareLongPlan(*stub, &plan));
  std::string received;
  httplib::Request request;
  request.method = "POST";
  request.path = "/v1/Plan";
  request.body = ToJson(plan);
  request.set_header("Content-Type", "application/json");
  request.content_receiver = [&received](const char* data, size_t size, uint64_t, uint64_t) {
    received.append(data, size);
    return received.find("event: update") == std::string::npos;  // gone at the first path
  };
  httplib::Result res = open_->Client().send(request);
  EXPECT_FALSE(res) << "the client hung up";
  EXPECT_THAT(received, HasSubstr("event: update"));
  ASSERT_TRUE(testing::WaitForStats(
      *stub, [](const v1::ServerStats& s) { return s.plans_running() == 0 && s.plans_started() > 0; },
      std::chrono::seconds(5)))
      << "the plan of the client that went away still holds its slot";
  EXPECT_TRUE(open_->server.WaitForOutput("method=Plan") && open_->server.WaitForOutput("code=CANCELLED"))
      << "the plan ended cancelled, not on its own";
}

// An LLM endpoint that never answers: each chat request waits until the endpoint is released (or 60 s pass).
class HangingLlm {
 public:
  HangingLlm() {
    server_.Post("/v1/chat/completions", [this](const httplib::Request&, httplib::Response& res) {
      ++requests_;
      for (int i = 0; i < 6000 && !released_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      res.status = 503;
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
  }
  ~HangingLlm() {
    released_ = true;
    server_.stop();
    thread_.join();
  }
  std::string base_url() const { return absl::StrCat("http://127.0.0.1:", port_, "/v1"); }
  int requests() const { return requests_; }

 private:
  httplib::Server server_;
  std::atomic<bool> released_{false};
  std::atomic<int> requests_{0};
  int port_ = 0;
  std::thread thread_;
};

// A self-signed certificate for 127.0.0.1 and its key, made by openssl: `dir`/`name`.pem and .key.
void MakeCertificate(const std::string& dir, const std::string& name) {
  std::string output;
  const int code = testing::RunCommand(
      {"/usr/bin/openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
       "-keyout", dir + "/" + name + ".key", "-out", dir + "/" + name + ".pem", "-days", "2", "-subj", "/CN=" + name,
       "-addext", "subjectAltName=IP:127.0.0.1"},
      &output);
  ASSERT_EQ(code, 0) << output;
}

// Starts a door whose LLM never answers, with the demo scene loaded, and posts a translation from a client that
// gives up after a second (`tls`: over HTTPS): the call is cancelled at once, as a gRPC client's hang-up cancels it,
// instead of waiting on the LLM to its timeout.
void ExpectHangUpCancelsTranslation(bool tls) {
  HangingLlm llm;
  testing::TempDir dir;
  std::vector<std::string> args = {
      "--llm-base-url", llm.base_url(), "--llm-timeout-s", "60", "--llm-max-attempts", "1"};
  if (tls) {
    ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir.path(), "door"));
    args.insert(args.end(), {"--tls-cert", dir.path() + "/door.pem", "--tls-key", dir.path() + "/door.key"});
  }
  Door door(args);
  ASSERT_TRUE(door.Start()) << door.server.output();
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  v1::LoadSceneRequest load;
  load.set_scene_id("demo");
  scene::ToProto(*demo, load.mutable_scene());
  const std::string scheme = tls ? "https" : "http";
  httplib::Client loader(absl::StrCat(scheme, "://127.0.0.1:", door.port));
  loader.enable_server_certificate_verification(false);
  loader.set_read_timeout(60, 0);  // the demo scene's load takes seconds under the sanitizers
  httplib::Result loaded = loader.Post("/v1/LoadScene", ToJson(load), "application/json");
  ASSERT_TRUE(loaded && loaded->status == 200) << (loaded ? loaded->body : "no answer");

  v1::TranslateMissionRequest translate;
  translate.set_scene_id("demo");
  translate.set_text("Go to the kitchen.");
  const auto started = std::chrono::steady_clock::now();
  {
    httplib::Client client(absl::StrCat(scheme, "://127.0.0.1:", door.port));
    client.enable_server_certificate_verification(false);
    client.set_read_timeout(1, 0);  // then the client gives up, and is gone with its connection
    httplib::Result res = client.Post("/v1/TranslateMission", ToJson(translate), "application/json");
    EXPECT_FALSE(res) << "the LLM answered: " << (res ? res->body : "");
  }
  EXPECT_EQ(llm.requests(), 1) << "the call never reached the LLM";
  ASSERT_TRUE(door.server.WaitForOutput("stopped_by=cancelled", std::chrono::seconds(5)))
      << "the call ran on after its client hung up:\n"
      << door.server.output();
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(6));
  EXPECT_THAT(door.server.output(), HasSubstr("method=TranslateMission"));
  EXPECT_THAT(door.server.output(), HasSubstr("code=CANCELLED"));
}

TEST_F(HttpDoorTest, AUnaryCallWhoseClientHangsUpIsCancelled) { ExpectHangUpCancelsTranslation(/*tls=*/false); }

TEST_F(HttpDoorTest, AUnaryCallWhoseHttpsClientHangsUpIsCancelled) { ExpectHangUpCancelsTranslation(/*tls=*/true); }

void CopyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary | std::ios::trunc);
  out << in.rdbuf();
}

// GET /healthz over a new HTTPS connection that trusts only the certificate in `trusted`.
bool HealthyTrusting(int port, const std::string& trusted) {
  httplib::SSLClient client("127.0.0.1", port);
  client.set_ca_cert_path(trusted.c_str());
  client.enable_server_certificate_verification(true);
  client.set_connection_timeout(5, 0);
  httplib::Result res = client.Get("/healthz");
  return res && res->status == 200;
}

bool Eventually(const std::function<bool()>& condition) {
  for (int i = 0; i < 100; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// As on the gRPC port, replaced certificate files are presented by new HTTPS connections without a restart; a
// replacement that does not load keeps the previous pair in use, says why, and the door serves on.
TEST_F(HttpDoorTest, ARotatedCertificateIsPresentedByNewHttpsConnections) {
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir.path(), "first"));
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir.path(), "second"));
  const std::string cert = dir.path() + "/live.pem", key = dir.path() + "/live.key";
  CopyFile(dir.path() + "/first.pem", cert);
  CopyFile(dir.path() + "/first.key", key);
  Door door({"--tls-cert", cert, "--tls-key", key, "--tls-reload-interval-s", "1"});
  ASSERT_TRUE(door.Start()) << door.server.output();
  const std::string first = dir.path() + "/first.pem", second = dir.path() + "/second.pem";
  ASSERT_TRUE(HealthyTrusting(door.port, first)) << door.server.output();
  EXPECT_FALSE(HealthyTrusting(door.port, second)) << "a client trusting another certificate was answered";

  std::ofstream(cert, std::ios::trunc) << "not a certificate\n";
  EXPECT_TRUE(Eventually([&] {
    return HealthyTrusting(door.port, first) && absl::StrContains(door.server.output(), "certificate not reloaded");
  })) << "a bad certificate file was not reported, or the door stopped presenting the previous one:\n"
      << door.server.output();
  EXPECT_THAT(door.server.output(), HasSubstr("holds no PEM certificate"));

  // Key first, then certificate: in between the pair does not match and the previous one stays in use.
  CopyFile(dir.path() + "/second.key", key);
  CopyFile(second, cert);
  EXPECT_TRUE(Eventually([&] { return HealthyTrusting(door.port, second); }))
      << "the rotated certificate was never presented:\n"
      << door.server.output();
  EXPECT_FALSE(HealthyTrusting(door.port, first)) << "a new connection still got the old certificate";
  EXPECT_THAT(door.server.output(), HasSubstr("https certificate reloaded"));
}

// The files are looked at no more often than the gRPC port's --tls-reload-interval-s: a rotation is not presented
// before the interval has passed.
TEST_F(HttpDoorTest, ARotatedCertificateWaitsForTheReloadInterval) {
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir.path(), "first"));
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir.path(), "second"));
  const std::string cert = dir.path() + "/live.pem", key = dir.path() + "/live.key";
  CopyFile(dir.path() + "/first.pem", cert);
  CopyFile(dir.path() + "/first.key", key);
  Door door({"--tls-cert", cert, "--tls-key", key, "--tls-reload-interval-s", "30"});
  ASSERT_TRUE(door.Start()) << door.server.output();
  CopyFile(dir.path() + "/second.key", key);
  CopyFile(dir.path() + "/second.pem", cert);
  for (int i = 0; i < 25; ++i) {
    ASSERT_TRUE(HealthyTrusting(door.port, dir.path() + "/first.pem"))
        << "the rotated certificate was presented " << i * 100 << " ms after the change, before the interval";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_THAT(door.server.output(), ::testing::Not(HasSubstr("https certificate reloaded")));
}

// `dir`/`name`.pem and .key: a client certificate (clientAuth) signed by the CA `dir`/`ca`.pem and .key.
void MakeClientCertificate(const std::string& dir, const std::string& name, const std::string& ca, int serial) {
  std::ofstream(dir + "/client.ext") << "basicConstraints=CA:FALSE\nextendedKeyUsage=clientAuth\n";
  std::string output;
  int code = testing::RunCommand(
      {"/usr/bin/openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
       dir + "/" + name + ".key", "-out", dir + "/" + name + ".csr", "-subj", "/CN=" + name},
      &output);
  ASSERT_EQ(code, 0) << output;
  code = testing::RunCommand(
      {"/usr/bin/openssl", "x509", "-req", "-in", dir + "/" + name + ".csr", "-CA", dir + "/" + ca + ".pem", "-CAkey",
       dir + "/" + ca + ".key", "-set_serial", absl::StrCat(serial), "-days", "2", "-out", dir + "/" + name + ".pem",
       "-extfile", dir + "/client.ext"},
      &output);
  ASSERT_EQ(code, 0) << output;
}

// In `dir`: the door's certificate (door.pem), two CAs (ca, other-ca; self-signed, as MakeCertificate makes them)
// and a client certificate signed by each (client by ca, stranger by other-ca).
void MakeMutualTlsFiles(const std::string& dir) {
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir, "door"));
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir, "ca"));
  ASSERT_NO_FATAL_FAILURE(MakeCertificate(dir, "other-ca"));
  ASSERT_NO_FATAL_FAILURE(MakeClientCertificate(dir, "client", "ca", 3));
  ASSERT_NO_FATAL_FAILURE(MakeClientCertificate(dir, "stranger", "other-ca", 4));
}

// An HTTPS client of `port` presenting `dir`/`who`.pem and .key (none when `who` is empty); it does not check the
// door's own certificate, only the door checks.
std::unique_ptr<httplib::SSLClient> ClientPresenting(int port, const std::string& dir, const std::string& who) {
  // In TLS 1.3 the client's side of the handshake ends first, so a refused client writes its request to a connection
  // the door has closed: that write must fail, not end the test process.
  std::signal(SIGPIPE, SIG_IGN);
  auto client = who.empty() ? std::make_unique<httplib::SSLClient>("127.0.0.1", port)
                            : std::make_unique<httplib::SSLClient>("127.0.0.1", port, dir + "/" + who + ".pem",
                                                                   dir + "/" + who + ".key");
  client->enable_server_certificate_verification(false);
  client->set_connection_timeout(5, 0);
  client->set_read_timeout(10, 0);
  return client;
}

// The outcome of POST /v1/ListScenes over a new connection presenting `who`'s certificate: the HTTP status, or -1
// when the connection failed; *error: the body, or the connection's error.
int ListScenesPresenting(int port, const std::string& dir, const std::string& who, std::string* error = nullptr) {
  httplib::Result res = ClientPresenting(port, dir, who)->Post("/v1/ListScenes", "{}", "application/json");
  if (error != nullptr) *error = res ? res->body : httplib::to_string(res.error());
  return res ? res->status : -1;
}

// One door for the client-certificate tests: --tls-client-ca with the CA that signed `client` only.
class HttpDoorMutualTlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    ASSERT_NO_FATAL_FAILURE(MakeMutualTlsFiles(dir_->path()));
    const std::string d = dir_->path();
    door_ = new Door({"--tls-cert", d + "/door.pem", "--tls-key", d + "/door.key", "--tls-client-ca", d + "/ca.pem"});
    ASSERT_TRUE(door_->Start()) << door_->server.output();
  }
  static void TearDownTestSuite() {
    delete door_;
    delete dir_;
  }
  void SetUp() override { ASSERT_NE(door_, nullptr); }
  void TearDown() override {
    if (HasFailure() && door_ != nullptr) std::fprintf(stderr, "server output:\n%s\n", door_->server.output().c_str());
  }
  static testing::TempDir* dir_;
  static Door* door_;
};
testing::TempDir* HttpDoorMutualTlsTest::dir_ = nullptr;
Door* HttpDoorMutualTlsTest::door_ = nullptr;

// As on the gRPC port, whose health service is behind the client certificate too: TLS decides per connection, before
// a path is read, so no path is open to a client without one.
TEST_F(HttpDoorMutualTlsTest, AClientWithoutACertificateFailsTheHandshake) {
  std::string error;
  EXPECT_EQ(ListScenesPresenting(door_->port, dir_->path(), "", &error), -1) << "answered: " << error;
  for (const char* path : {"/healthz", "/readyz", "/metrics", "/"}) {
    httplib::Result res = ClientPresenting(door_->port, dir_->path(), "")->Get(path);
    EXPECT_FALSE(res) << path << " answered " << res->status;
  }
}

TEST_F(HttpDoorMutualTlsTest, AClientCertificateSignedByTheClientCaIsServed) {
  std::string body;
  EXPECT_EQ(ListScenesPresenting(door_->port, dir_->path(), "client", &body), 200) << body;
  httplib::Result health = ClientPresenting(door_->port, dir_->path(), "client")->Get("/healthz");
  ASSERT_TRUE(health) << httplib::to_string(health.error());
  EXPECT_EQ(health->status, 200);
}

TEST_F(HttpDoorMutualTlsTest, AClientCertificateSignedByAnotherCaFailsTheHandshake) {
  std::string error;
  EXPECT_EQ(ListScenesPresenting(door_->port, dir_->path(), "stranger", &error), -1) << "answered: " << error;
}

using SessionPtr = std::unique_ptr<SSL_SESSION, decltype(&SSL_SESSION_free)>;

// A TLS 1.2 handshake with `port` presenting `dir`/client.pem, offering *session when there is one and keeping the
// connection's own there; *reused: whether the door resumed the one offered. The OpenSSL error when it fails.
std::string Tls12Handshake(int port, const std::string& dir, SessionPtr* session, bool* reused) {
  std::unique_ptr<SSL_CTX, decltype(&SSL_CTX_free)> context(SSL_CTX_new(TLS_client_method()), &SSL_CTX_free);
  SSL_CTX_set_max_proto_version(context.get(), TLS1_2_VERSION);
  SSL_CTX_use_certificate_file(context.get(), (dir + "/client.pem").c_str(), SSL_FILETYPE_PEM);
  SSL_CTX_use_PrivateKey_file(context.get(), (dir + "/client.key").c_str(), SSL_FILETYPE_PEM);
  std::unique_ptr<BIO, decltype(&BIO_free_all)> connection(BIO_new_ssl_connect(context.get()), &BIO_free_all);
  BIO_set_conn_hostname(connection.get(), absl::StrCat("127.0.0.1:", port).c_str());
  SSL* ssl = nullptr;
  BIO_get_ssl(connection.get(), &ssl);
  if (*session != nullptr) SSL_set_session(ssl, session->get());
  if (BIO_do_handshake(connection.get()) != 1) {
    char error[256] = "no detail";
    ERR_error_string_n(ERR_get_error(), error, sizeof(error));
    ERR_clear_error();
    return error;
  }
  *reused = SSL_session_reused(ssl) == 1;
  session->reset(SSL_get1_session(ssl));
  return "";
}

// A resumed session skips the client certificate, so it would outlive a client CA rotated out; and OpenSSL refuses
// a TLS 1.2 resumption on a server that verifies peers without a session id context. So each connection is a full
// handshake: a client offering its previous session is served, and checked again.
TEST_F(HttpDoorMutualTlsTest, AClientOfferingItsPreviousSessionIsCheckedAgain) {
  SessionPtr session(nullptr, &SSL_SESSION_free);
  bool reused = false;
  ASSERT_EQ(Tls12Handshake(door_->port, dir_->path(), &session, &reused), "");
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(Tls12Handshake(door_->port, dir_->path(), &session, &reused), "")
      << "a client offering its previous session was refused";
  EXPECT_FALSE(reused) << "the session was resumed without the client certificate";
}

// As on the gRPC port, a replaced client CA decides new connections after --tls-reload-interval-s; a replacement that
// does not load keeps the previous CA in use and says why.
TEST_F(HttpDoorTest, ARotatedClientCaDecidesNewHttpsConnections) {
  testing::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(MakeMutualTlsFiles(dir.path()));
  const std::string d = dir.path(), client_ca = d + "/live-ca.pem";
  CopyFile(d + "/ca.pem", client_ca);
  Door door({"--tls-cert", d + "/door.pem", "--tls-key", d + "/door.key", "--tls-client-ca", client_ca,
             "--tls-reload-interval-s", "1"});
  ASSERT_TRUE(door.Start()) << door.server.output();
  ASSERT_EQ(ListScenesPresenting(door.port, d, "client"), 200) << door.server.output();
  EXPECT_EQ(ListScenesPresenting(door.port, d, "stranger"), -1);

  std::ofstream(client_ca, std::ios::trunc) << "not a certificate\n";
  EXPECT_TRUE(Eventually([&] {
    return ListScenesPresenting(door.port, d, "client") == 200 &&
           absl::StrContains(door.server.output(), "https client CA not reloaded");
  })) << "a bad client CA file was not reported, or the door stopped trusting the previous CA:\n"
      << door.server.output();

  CopyFile(d + "/other-ca.pem", client_ca);
  EXPECT_TRUE(Eventually([&] { return ListScenesPresenting(door.port, d, "stranger") == 200; }))
      << "the rotated client CA was never used:\n"
      << door.server.output();
  EXPECT_EQ(ListScenesPresenting(door.port, d, "client"), -1) << "a new connection was still checked by the old CA";
  EXPECT_THAT(door.server.output(), HasSubstr("https client CA reloaded"));
}

// Over the in-process channel every HTTP call would have the same peer; the door forwards its client's address, so
// an HTTP client on this host shares the per-client plan quota with a gRPC client on it, and logs name it. Forged
// forwarding metadata from a gRPC client (without the process's secret) is not believed.
TEST_F(HttpDoorTest, AnHttpClientIsCountedAndLoggedByItsOwnAddress) {
  Door door({"--data-root", root_->path(), "--max-plans-per-client", "1"});
  ASSERT_TRUE(door.Start()) << door.server.output();
  auto stub = testing::NewPlannerStub(door.server.address());
  v1::PlanRequest plan;
  ASSERT_NO_FATAL_FAILURE(PrepareLongPlan(*stub, &plan));
  grpc::ClientContext held;
  std::thread holder([&] {
    auto reader = stub->Plan(&held, plan);
    v1::PlanUpdate update;
    while (reader->Read(&update)) {
    }
    reader->Finish();
  });
  ASSERT_TRUE(testing::WaitForStats(
      *stub, [](const v1::ServerStats& s) { return s.plans_running() == 1; }, std::chrono::seconds(30)))
      << "the held plan did not start";

  httplib::Result refused = Post(door, "Plan", ToJson(plan));
  ASSERT_TRUE(refused) << "no answer";
  const auto events = Events(refused->body);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().first, "end");
  EXPECT_THAT(events.back().second, HasSubstr("RESOURCE_EXHAUSTED"));
  EXPECT_THAT(events.back().second, HasSubstr("--max-plans-per-client"));

  grpc::ClientContext forged;
  forged.AddMetadata("x-sgplan-forwarded-peer", "ipv4:10.9.8.7:4242");
  forged.AddMetadata("x-sgplan-forwarding-secret", std::string(32, '0'));
  auto forged_reader = stub->Plan(&forged, plan);
  v1::PlanUpdate ignored;
  while (forged_reader->Read(&ignored)) {
  }
  EXPECT_EQ(forged_reader->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << "a forged address escaped the quota";
  held.TryCancel();
  holder.join();

  const std::string out = door.server.output();
  EXPECT_THAT(out, ::testing::Not(HasSubstr("peer=unknown"))) << "a call went without its client's address";
  EXPECT_THAT(out, ::testing::Not(HasSubstr("10.9.8.7")));
}

TEST_F(HttpDoorTest, SigtermDuringAnEventStreamEndsItAndTheServerExitsPromptly) {
  Door door({"--data-root", root_->path()});
  ASSERT_TRUE(door.Start()) << door.server.output();
  auto stub = testing::NewPlannerStub(door.server.address());
  v1::PlanRequest plan;
  ASSERT_NO_FATAL_FAILURE(PrepareLongPlan(*stub, &plan));
  std::atomic<bool> streaming{false};
  std::string received;
  std::thread client([&] {
    httplib::Request request;
    request.method = "POST";
    request.path = "/v1/Plan";
    request.body = ToJson(plan);
    request.content_receiver = [&](const char* data, size_t size, uint64_t, uint64_t) {
      received.append(data, size);
      if (received.find("event: update") != std::string::npos) streaming = true;
      return true;
    };
    door.Client().send(request);
  });
  for (int i = 0; i < 600 && !streaming; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(streaming.load()) << "no path streamed";
  const testing::ProcessExit exit = door.server.Stop(SIGTERM, std::chrono::seconds(5));
  client.join();
  EXPECT_TRUE(exit.exited) << door.server.output();
  EXPECT_EQ(exit.exit_code, 0);
  // The server's own shutdown is bounded at 1.85 s (its watchdog, whose line is checked below); a sanitized
  // process then spends seconds more on its exit (leak check over a 300 K-node scene).
  const auto bound = testing::kSanitizedBuild ? std::chrono::milliseconds(15000) : std::chrono::milliseconds(2500);
  EXPECT_LT(exit.waited, bound) << "the server took " << exit.waited.count() << " ms";
  EXPECT_THAT(received, HasSubstr("event: end")) << "the stream was cut, not ended";
  EXPECT_THAT(door.server.output(), ::testing::Not(HasSubstr("stopped with work still running")));
}

}  // namespace
}  // namespace sgplan
