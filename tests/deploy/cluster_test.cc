// The loopback scale-out topology (scripts/cluster-up.sh): two sgplan-server replicas behind nginx's gRPC
// load balancer. Proves that nginx spreads health and reflection calls over both replicas, that a stream on
// a replica killed mid-stream fails while the other replica's stream lives on, that the client's retry
// and every later call land on the survivor, and that Plan streams through nginx are answered by both replicas
// with the same optimum; that a translation made on one replica is a cache hit on the other; and that a whole
// workflow through nginx is answered right by whichever replica each call reaches (the shared registry).
#include <signal.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "absl/strings/ascii.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/deploy/loopback_cluster.h"
#include "tests/support/server_process.h"

namespace sgplan {
namespace {

using ::grpc::health::v1::Health;
using ::grpc::health::v1::HealthCheckRequest;
using ::grpc::health::v1::HealthCheckResponse;
using ::sgplan::testing::LoopbackCluster;
using ::sgplan::testing::ProcessRunning;
using ::sgplan::testing::ReadFileText;
using ::sgplan::testing::RunCommand;

const std::string kReflect = std::string(SGPLAN_SOURCE_DIR) + "/tests/tools/grpc_reflect.py";
constexpr char kUpstreamHeader[] = "x-sgplan-upstream";

std::chrono::system_clock::time_point In(std::chrono::seconds seconds) {
  return std::chrono::system_clock::now() + seconds;
}

// The replica nginx says answered: the last address of its x-sgplan-upstream header ("A, B" after a failover).
std::string AnsweringReplica(const grpc::ClientContext& context) {
  const auto& metadata = context.GetServerInitialMetadata();
  const auto it = metadata.find(kUpstreamHeader);
  if (it == metadata.end()) return "";
  const std::string value(it->second.data(), it->second.size());
  const size_t comma = value.rfind(", ");
  return comma == std::string::npos ? value : value.substr(comma + 2);
}

struct CheckResult {
  grpc::Status status;
  HealthCheckResponse::ServingStatus serving = HealthCheckResponse::UNKNOWN;
  std::string replica;
};

CheckResult Check(Health::Stub& stub) {
  grpc::ClientContext context;
  context.set_deadline(In(std::chrono::seconds(5)));
  HealthCheckResponse response;
  CheckResult result;
  result.status = stub.Check(&context, HealthCheckRequest(), &response);
  result.serving = response.status();
  result.replica = AnsweringReplica(context);
  return result;
}

// A Health/Watch server stream through the load balancer, opened and past its first (SERVING) message.
struct WatchStream {
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<HealthCheckResponse>> reader;
  HealthCheckResponse first;
  std::string replica;
};

// `deadline` bounds the whole stream: the streams a test keeps open outlive several steps, each retry attempt
// is short so that one attempt stuck before its first message is retried like a real client would.
std::unique_ptr<WatchStream> OpenWatch(Health::Stub& stub, std::chrono::seconds deadline = std::chrono::seconds(300)) {
  auto stream = std::make_unique<WatchStream>();
  stream->context.set_deadline(In(deadline));
  stream->reader = stub.Watch(&stream->context, HealthCheckRequest());
  if (!stream->reader->Read(&stream->first)) return nullptr;
  stream->replica = AnsweringReplica(stream->context);
  return stream;
}

// The client side of failover: reopen the watch until one delivers its first message (or attempts run out).
std::unique_ptr<WatchStream> OpenWatchWithRetry(Health::Stub& stub, int attempts) {
  for (int i = 0; i < attempts; ++i) {
    if (auto stream = OpenWatch(stub, std::chrono::seconds(10))) return stream;
  }
  return nullptr;
}

// Channels ping their server every second while calls are open, as a client behind nginx should: nginx 1.22
// queues the RST_STREAM of a stream whose replica died, but sends it only with the next frame it writes on that
// client connection, so while another stream there stays quiet the dead stream would hang until its deadline.
// A PING makes nginx answer, and the answer flushes the queued reset (docs/reliability.md).
std::shared_ptr<grpc::Channel> ChannelTo(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 1000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 5000);
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);  // quiet Watch streams send no data between pings
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
}

std::unique_ptr<Health::Stub> StubFor(const std::string& address) { return Health::NewStub(ChannelTo(address)); }

class ClusterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(cluster_.Start(2)) << cluster_.error();
    replicas_ = {cluster_.replica_address(1), cluster_.replica_address(2)};
    ASSERT_NE(replicas_[0], replicas_[1]);
    lb_ = StubFor(cluster_.load_balancer());
  }

  // Diagnostics for a failure: what nginx and the replicas logged.
  std::string Logs() {
    return "--- nginx access log\n" + ReadFileText(cluster_.nginx_access_log()) + "--- nginx error log\n" +
           ReadFileText(cluster_.dir() + "/nginx/error.log") + "--- replica 1\n" +
           ReadFileText(cluster_.replica_log(1)) + "--- replica 2\n" + ReadFileText(cluster_.replica_log(2));
  }

  // Replica number (1 or 2) of an address, 0 if it is neither.
  int ReplicaNumber(const std::string& address) const {
    for (int i = 0; i < 2; ++i) {
      if (replicas_[i] == address) return i + 1;
    }
    return 0;
  }

  LoopbackCluster cluster_;
  std::vector<std::string> replicas_;
  std::unique_ptr<Health::Stub> lb_;
};

TEST_F(ClusterTest, EveryReplicaIsServingOnItsOwnPort) {
  for (const std::string& address : replicas_) {
    auto stub = StubFor(address);
    const CheckResult result = Check(*stub);
    ASSERT_TRUE(result.status.ok()) << address << ": " << result.status.error_message();
    EXPECT_EQ(result.serving, HealthCheckResponse::SERVING) << address;
    EXPECT_EQ(result.replica, "") << "a direct call has no load balancer header";
  }
}

TEST_F(ClusterTest, LoadBalancerSpreadsHealthChecksOverBothReplicas) {
  std::multiset<std::string> answered_by;
  for (int i = 0; i < 6; ++i) {
    const CheckResult result = Check(*lb_);
    ASSERT_TRUE(result.status.ok()) << result.status.error_message() << "\n" << Logs();
    EXPECT_EQ(result.serving, HealthCheckResponse::SERVING);
    EXPECT_NE(ReplicaNumber(result.replica), 0) << "unknown upstream '" << result.replica << "'";
    answered_by.insert(result.replica);
  }
  // Round-robin over two healthy replicas: three calls each.
  EXPECT_EQ(answered_by.count(replicas_[0]), 3u) << Logs();
  EXPECT_EQ(answered_by.count(replicas_[1]), 3u) << Logs();
}

TEST_F(ClusterTest, ReflectionThroughLoadBalancerListsTheServicesFromBothReplicas) {
  // Round-robin alternates, so two consecutive calls reach both replicas.
  for (int i = 0; i < 2; ++i) {
    std::string listing;
    ASSERT_EQ(RunCommand({"/usr/bin/python3", kReflect, "list", cluster_.load_balancer()}, &listing), 0) << listing;
    EXPECT_NE(listing.find("sgplan.v1.ScenePlanner"), std::string::npos) << listing;
    EXPECT_NE(listing.find("grpc.health.v1.Health"), std::string::npos) << listing;
  }
  // nginx logs a line per call, when it ends, naming the replica that answered.
  const std::string access_log = ReadFileText(cluster_.nginx_access_log());
  for (const std::string& address : replicas_) {
    const std::string line_part =
        "method=/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo status=200 "
        "grpc_status=0 upstream=\"" +
        address + "\"";
    EXPECT_NE(access_log.find(line_part), std::string::npos) << "no reflection call answered by " << address << "\n"
                                                             << Logs();
  }
}

TEST_F(ClusterTest, StreamOnKilledReplicaFailsWhileTheOtherLivesOnAndTheRetryLandsOnTheSurvivor) {
  // One open Watch stream on each replica (round-robin alternates, so a few opens suffice).
  std::unique_ptr<WatchStream> on_replica[3];
  for (int i = 0; i < 6 && !(on_replica[1] && on_replica[2]); ++i) {
    auto stream = OpenWatch(*lb_);
    ASSERT_NE(stream, nullptr) << Logs();
    ASSERT_EQ(stream->first.status(), HealthCheckResponse::SERVING);
    const int n = ReplicaNumber(stream->replica);
    ASSERT_NE(n, 0) << "unknown upstream '" << stream->replica << "'";
    if (!on_replica[n]) on_replica[n] = std::move(stream);
  }
  ASSERT_TRUE(on_replica[1] && on_replica[2]) << "streams did not reach both replicas\n" << Logs();

  // Replica 1 dies without a goodbye, mid-stream.
  ASSERT_EQ(kill(cluster_.replica_pid(1), SIGKILL), 0);
  HealthCheckResponse update;
  EXPECT_FALSE(on_replica[1]->reader->Read(&update)) << "the stream on the killed replica still delivers";
  const grpc::Status broken = on_replica[1]->reader->Finish();
  // nginx resets the client's stream when its upstream vanishes after answering started (RST_STREAM
  // INTERNAL_ERROR, which gRPC reports as INTERNAL); before that it would be UNAVAILABLE. Both mean "retry".
  EXPECT_TRUE(broken.error_code() == grpc::StatusCode::INTERNAL || broken.error_code() == grpc::StatusCode::UNAVAILABLE)
      << broken.error_code() << ": " << broken.error_message();

  // The client retries through the same load balancer and lands on replica 2.
  auto retried = OpenWatchWithRetry(*lb_, 3);
  ASSERT_NE(retried, nullptr) << Logs();
  EXPECT_EQ(retried->first.status(), HealthCheckResponse::SERVING);
  EXPECT_EQ(retried->replica, replicas_[1]) << Logs();

  // Replica 2's original stream was never interrupted: it still sees replica 2 going NOT_SERVING at shutdown.
  ASSERT_EQ(kill(cluster_.replica_pid(2), SIGTERM), 0);
  ASSERT_TRUE(on_replica[2]->reader->Read(&update)) << "replica 2's stream ended early\n" << Logs();
  EXPECT_EQ(update.status(), HealthCheckResponse::NOT_SERVING);
  on_replica[2]->context.TryCancel();
  on_replica[2]->reader->Finish();
  retried->context.TryCancel();
  retried->reader->Finish();
}

// Each replica has its own scene registry: the client loads the scene and compiles the mission on every
// replica under the same ids (as a deployment does from a shared data root), then plans through nginx.
TEST_F(ClusterTest, PlansThroughTheLoadBalancerAreAnsweredByBothReplicasWithTheSameOptimum) {
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  v1::LoadSceneRequest load;
  load.set_scene_id("demo");
  scene::ToProto(*demo, load.mutable_scene());
  v1::CompileMissionRequest compile;
  compile.set_scene_id("demo");
  compile.set_mission_id("m1");
  compile.set_formula("F(enter(room_20) & F reach(object_32))");
  compile.set_syntax(v1::INFIX);
  for (const std::string& replica : replicas_) {
    auto stub = v1::ScenePlanner::NewStub(grpc::CreateChannel(replica, grpc::InsecureChannelCredentials()));
    grpc::ClientContext load_context, compile_context;
    load_context.set_deadline(In(std::chrono::seconds(30)));
    compile_context.set_deadline(In(std::chrono::seconds(30)));
    v1::SceneInfo info;
    v1::Mission mission;
    grpc::Status status = stub->LoadScene(&load_context, load, &info);
    ASSERT_TRUE(status.ok()) << replica << ": " << status.error_message();
    status = stub->CompileMission(&compile_context, compile, &mission);
    ASSERT_TRUE(status.ok()) << replica << ": " << status.error_message();
  }

  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  auto lb = v1::ScenePlanner::NewStub(
      grpc::CreateCustomChannel(cluster_.load_balancer(), grpc::InsecureChannelCredentials(), args));
  std::set<std::string> answered_by;
  std::vector<double> optima;
  for (int i = 0; i < 4; ++i) {
    grpc::ClientContext context;
    context.set_deadline(In(std::chrono::seconds(60)));
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("m1");
    request.set_start_node(0);
    request.set_config(v1::ALL);
    auto reader = lb->Plan(&context, request);
    v1::PlanUpdate update, last;
    int updates = 0;
    while (reader->Read(&update)) {
      last = update;
      ++updates;
    }
    const grpc::Status status = reader->Finish();
    ASSERT_TRUE(status.ok()) << "plan " << i << ": " << status.error_message() << "\n" << Logs();
    ASSERT_GE(updates, 1);
    EXPECT_EQ(last.status(), v1::OPTIMAL) << "plan " << i;
    optima.push_back(last.cost());
    answered_by.insert(AnsweringReplica(context));
  }
  EXPECT_EQ(answered_by, std::set<std::string>(replicas_.begin(), replicas_.end()));
  for (double cost : optima) EXPECT_DOUBLE_EQ(cost, optima.front());
}

TEST_F(ClusterTest, LoadBalancerKeepsAnsweringFromTheSurvivorAfterAReplicaIsKilled) {
  ASSERT_TRUE(Check(*lb_).status.ok()) << Logs();
  ASSERT_TRUE(cluster_.KillReplica(2)) << cluster_.error();
  // The dead replica is now unreachable directly...
  auto direct = StubFor(replicas_[1]);
  EXPECT_FALSE(Check(*direct).status.ok());
  // ...and every call through nginx is answered, by replica 1 (nginx skips the refused connection itself).
  for (int i = 0; i < 6; ++i) {
    const CheckResult result = Check(*lb_);
    ASSERT_TRUE(result.status.ok()) << "call " << i << ": " << result.status.error_message() << "\n" << Logs();
    EXPECT_EQ(result.serving, HealthCheckResponse::SERVING);
    EXPECT_EQ(result.replica, replicas_[0]) << "call " << i;
  }
}

TEST(ClusterScriptsTest, DownStopsEveryProcessUpStarted) {
  LoopbackCluster cluster;
  ASSERT_TRUE(cluster.Start(2)) << cluster.error();
  const auto pids = cluster.pids();
  // Two replicas, nginx, redis, the LLM and the watchdog that ties them to this test.
  EXPECT_EQ(pids.size(), 6u);
  for (const auto& [name, pid] : pids) EXPECT_TRUE(ProcessRunning(pid)) << name << " " << pid << " not running";
  ASSERT_TRUE(cluster.Stop()) << cluster.error();
  for (const auto& [name, pid] : pids) EXPECT_FALSE(ProcessRunning(pid)) << name << " " << pid << " still running";
}

TEST(ClusterScriptsTest, RedisRestartedByTheScriptAnswersAndIsStoppedByDown) {
  LoopbackCluster cluster;
  ASSERT_TRUE(cluster.Start(1)) << cluster.error();
  const pid_t first = static_cast<pid_t>(std::stol(cluster.Get("SGPLAN_CLUSTER_REDIS_PID")));
  ASSERT_TRUE(cluster.RestartRedis()) << cluster.error();
  EXPECT_FALSE(ProcessRunning(first));
  const std::string restarted = cluster.Get("SGPLAN_CLUSTER_REDIS_RESTARTED_1_PID");
  ASSERT_FALSE(restarted.empty());
  const pid_t second = static_cast<pid_t>(std::stol(restarted));
  EXPECT_TRUE(ProcessRunning(second));
  ASSERT_TRUE(cluster.Stop()) << cluster.error();
  EXPECT_FALSE(ProcessRunning(second));
}

// The replicas share one Redis response cache: a translation first made on replica 1 is answered from the cache
// on replica 2, without a request to the LLM.
TEST(ClusterCacheTest, TranslationMadeOnOneReplicaIsACacheHitOnTheOther) {
  const std::string text = "Go to the kitchen on the ground floor, then reach the laptop in the office upstairs.";
  const std::string replies = std::string(SGPLAN_SOURCE_DIR) + "/docker/mock-llm/demo-replies.json";
  LoopbackCluster cluster;
  ASSERT_TRUE(cluster.Start(2, replies)) << cluster.error();
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  v1::LoadSceneRequest load;
  load.set_scene_id("demo");
  scene::ToProto(*demo, load.mutable_scene());

  std::vector<v1::Mission> missions;
  for (int i = 1; i <= 2; ++i) {
    auto stub =
        v1::ScenePlanner::NewStub(grpc::CreateChannel(cluster.replica_address(i), grpc::InsecureChannelCredentials()));
    grpc::ClientContext load_context, translate_context;
    load_context.set_deadline(In(std::chrono::seconds(30)));
    translate_context.set_deadline(In(std::chrono::seconds(60)));
    v1::SceneInfo info;
    grpc::Status status = stub->LoadScene(&load_context, load, &info);
    ASSERT_TRUE(status.ok()) << "replica " << i << ": " << status.error_message();
    v1::TranslateMissionRequest translate;
    translate.set_scene_id("demo");
    translate.set_text(text);
    translate.set_mission_id("kitchen-then-laptop");
    v1::Mission mission;
    status = stub->TranslateMission(&translate_context, translate, &mission);
    ASSERT_TRUE(status.ok()) << "replica " << i << ": " << status.error_message() << "\n"
                             << ReadFileText(cluster.replica_log(i));
    missions.push_back(mission);
  }
  EXPECT_EQ(missions[0].llm_usage().cache_hits(), 0u);
  EXPECT_EQ(missions[1].llm_usage().cache_hits(), missions[1].llm_usage().requests());
  EXPECT_GT(missions[1].llm_usage().requests(), 0u);
  EXPECT_EQ(missions[0].formula_prefix(), missions[1].formula_prefix());
  EXPECT_EQ(missions[1].propositions_size(), 2);

  // The LLM itself saw only replica 1's requests.
  const std::string llm_url = cluster.Get("SGPLAN_CLUSTER_LLM_URL");
  std::string stats;
  ASSERT_EQ(RunCommand({"/usr/bin/python3", "-c",
                        "import json, sys, urllib.request; "
                        "print(json.load(urllib.request.urlopen(sys.argv[1]))['requests'])",
                        llm_url.substr(0, llm_url.rfind("/v1")) + "/stats"},
                       &stats),
            0)
      << stats;
  EXPECT_EQ(std::string(absl::StripAsciiWhitespace(stats)), std::to_string(missions[0].llm_usage().requests()));
}

// The whole workflow through nginx, each call landing on whichever replica nginx picks: the replicas share one
// workflow registry, so every call is answered right — also after the replica that served LoadScene is killed and
// after Redis restarts — and a deleted scene is gone everywhere.
TEST(ClusterWorkflowTest, EveryCallOfAWorkflowThroughTheLoadBalancerIsAnsweredRight) {
  const std::string replies = std::string(SGPLAN_SOURCE_DIR) + "/docker/mock-llm/demo-replies.json";
  LoopbackCluster cluster;
  ASSERT_TRUE(cluster.Start(2, replies)) << cluster.error();
  auto logs = [&cluster] {
    return "--- nginx access log\n" + ReadFileText(cluster.nginx_access_log()) + "--- nginx error log\n" +
           ReadFileText(cluster.dir() + "/nginx/error.log") + "--- replica 1\n" + ReadFileText(cluster.replica_log(1)) +
           "--- replica 2\n" + ReadFileText(cluster.replica_log(2));
  };
  auto lb = v1::ScenePlanner::NewStub(ChannelTo(cluster.load_balancer()));
  auto call = [](auto method) {
    grpc::ClientContext context;
    context.set_deadline(In(std::chrono::seconds(60)));
    const grpc::Status status = method(&context);
    return std::make_pair(status, AnsweringReplica(context));
  };
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  v1::LoadSceneRequest load;
  load.set_scene_id("d3");
  scene::ToProto(*demo, load.mutable_scene());
  v1::SceneInfo info;
  const auto [loaded, loader] = call([&](grpc::ClientContext* c) { return lb->LoadScene(c, load, &info); });
  ASSERT_TRUE(loaded.ok()) << loaded.error_message();

  v1::CompileMissionRequest compile;
  compile.set_scene_id("d3");
  compile.set_mission_id("m3");
  compile.set_formula("F(enter(room_20) & F reach(object_32))");
  v1::Mission mission;
  ASSERT_TRUE(call([&](grpc::ClientContext* c) { return lb->CompileMission(c, compile, &mission); }).first.ok())
      << logs();
  v1::TranslateMissionRequest translate;
  translate.set_scene_id("d3");
  translate.set_mission_id("t3");
  translate.set_text("Go to the kitchen on the ground floor, then reach the laptop in the office upstairs.");
  v1::Mission translated;
  const grpc::Status translated_status =
      call([&](grpc::ClientContext* c) { return lb->TranslateMission(c, translate, &translated); }).first;
  ASSERT_TRUE(translated_status.ok()) << translated_status.error_message() << "\n" << logs();
  v1::GenerateGuidanceRequest guidance;
  guidance.set_scene_id("d3");
  guidance.set_mission_id("t3");
  v1::Guidance guide;
  const grpc::Status guided =
      call([&](grpc::ClientContext* c) { return lb->GenerateGuidance(c, guidance, &guide); }).first;
  ASSERT_TRUE(guided.ok()) << guided.error_message() << "\n" << logs();

  auto plan = [&](const std::string& mission_id) {
    v1::PlanRequest request;
    request.set_scene_id("d3");
    request.set_mission_id(mission_id);
    request.set_start_node(0);
    grpc::ClientContext context;
    context.set_deadline(In(std::chrono::seconds(60)));
    auto reader = lb->Plan(&context, request);
    v1::PlanUpdate update, last;
    while (reader->Read(&update)) last = update;
    const grpc::Status status = reader->Finish();
    EXPECT_TRUE(status.ok()) << mission_id << ": " << status.error_message() << "\n" << logs();
    EXPECT_EQ(last.status(), v1::OPTIMAL) << mission_id;
    return std::make_tuple(last, AnsweringReplica(context), status);
  };
  std::set<std::string> planned_by;
  std::vector<double> optima;
  for (int i = 0; i < 4; ++i) {
    for (const char* id : {"m3", "t3"}) {
      const auto [last, replica, status] = plan(id);
      if (std::string(id) == "m3") optima.push_back(last.cost());
      planned_by.insert(replica);
    }
  }
  EXPECT_EQ(planned_by.size(), 2u) << "nginx sends calls to both replicas";
  for (double cost : optima) EXPECT_DOUBLE_EQ(cost, optima.front());

  const auto [last, replica, status] = plan("m3");
  v1::ValidatePathRequest validate;
  validate.set_scene_id("d3");
  validate.set_mission_id("m3");
  for (const v1::Waypoint& waypoint : last.path()) validate.add_nodes(waypoint.node());
  v1::ValidatePathResponse verdict;
  ASSERT_TRUE(call([&](grpc::ClientContext* c) { return lb->ValidatePath(c, validate, &verdict); }).first.ok());
  EXPECT_TRUE(verdict.valid()) << verdict.reason();
  v1::RenderPlanRequest render;
  render.set_scene_id("d3");
  render.set_mission_id("m3");
  *render.mutable_nodes() = validate.nodes();
  v1::RenderPlanResponse rendered;
  ASSERT_TRUE(call([&](grpc::ClientContext* c) { return lb->RenderPlan(c, render, &rendered); }).first.ok());
  EXPECT_GT(rendered.floors_size(), 0);
  for (int i = 0; i < 4; ++i) {
    v1::ListScenesResponse listed;
    ASSERT_TRUE(
        call([&](grpc::ClientContext* c) { return lb->ListScenes(c, v1::ListScenesRequest(), &listed); }).first.ok());
    ASSERT_EQ(listed.scenes_size(), 1) << "call " << i;
    EXPECT_EQ(listed.scenes(0).scene_id(), "d3");
  }

  // The replica that served LoadScene dies: the other, and nginx, go on answering every call.
  // Once it has exited, nginx finds its port refusing and passes each call on; a call that nginx had already
  // sent to the dying process is not replayed (gRPC request bodies are not buffered) and fails UNAVAILABLE.
  const int loader_number = loader == cluster.replica_address(1) ? 1 : 2;
  ASSERT_TRUE(cluster.KillReplica(loader_number)) << cluster.error();
  for (const char* id : {"m3", "t3"}) {
    const auto [after, by, ok] = plan(id);
    EXPECT_EQ(by, cluster.replica_address(3 - loader_number));
  }

  // Redis restarts (its append-only file keeps the registry): every call is still answered right.
  ASSERT_TRUE(cluster.RestartRedis()) << cluster.error();
  for (const char* id : {"m3", "t3"}) plan(id);
  v1::ListScenesResponse relisted;
  ASSERT_TRUE(
      call([&](grpc::ClientContext* c) { return lb->ListScenes(c, v1::ListScenesRequest(), &relisted); }).first.ok());
  EXPECT_EQ(relisted.scenes_size(), 1);

  v1::DeleteSceneRequest del;
  del.set_scene_id("d3");
  v1::DeleteSceneResponse deleted;
  ASSERT_TRUE(call([&](grpc::ClientContext* c) { return lb->DeleteScene(c, del, &deleted); }).first.ok());
  v1::ListScenesResponse listed;
  ASSERT_TRUE(
      call([&](grpc::ClientContext* c) { return lb->ListScenes(c, v1::ListScenesRequest(), &listed); }).first.ok());
  EXPECT_EQ(listed.scenes_size(), 0);
  v1::GetSceneRequest get;
  get.set_scene_id("d3");
  EXPECT_EQ(call([&](grpc::ClientContext* c) { return lb->GetScene(c, get, &info); }).first.error_code(),
            grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace sgplan
