// TranslateMission and GenerateGuidance end to end: a real sgplan-server process pointed at the scripted mock
// LLM (tests/llm). Missions are translated, checked by the core/ltl checker (the re-prompt carries its verdict),
// compiled like CompileMission, cached, and planned; guides are generated or imported and used by Plan. The API
// key never leaves the Authorization header: not in logs, error messages or the cache file.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/ltl/atom_binding.h"
#include "core/ltl/dfa_equivalence.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/llm/mock_llm_server.h"
#include "tests/support/paper_llm_inputs.h"
#include "tests/support/server_process.h"

namespace sgplan {
namespace {

namespace fs = std::filesystem;
namespace v1 = ::sgplan::v1;
using ::sgplan::llm::testing::MockLlmServer;
using ::sgplan::llm::testing::MockReply;
using ::sgplan::testing::ServerProcess;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
const std::string kCli = std::string(SGPLAN_BIN_DIR) + "/sgplan";
constexpr char kApiKey[] = "sk-test-5f3c9a1e7d2b4c60";

// The demo building (core/scene generator): room_20 is the kitchen, object_32 the laptop upstairs.
constexpr char kDemoText[] = "Go to the kitchen on the ground floor, then reach the laptop in the office upstairs.";
constexpr char kDemoGrounded[] = "Go to room_20 on the ground floor, then reach object_32 in the office upstairs.";
constexpr char kDemoFormula[] = "['EVENTUALLY', 'AND', 'enter(room_20)', 'EVENTUALLY', 'reach(object_32)']";
constexpr char kUnknownRoomFormula[] = "['EVENTUALLY', 'AND', 'enter(room_9999)', 'EVENTUALLY', 'reach(object_32)']";
constexpr char kGuidancePrompt[] = "The robot can only use these functions";

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

class LlmRpcsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    state_dir_ = fs::temp_directory_path() / absl::StrCat("sgplan-llm-rpcs-", getpid(), "-", counter_++);
    fs::remove_all(state_dir_);
    fs::create_directories(state_dir_);
    key_file_ = (state_dir_ / "api_key").string();
    std::ofstream(key_file_) << kApiKey << "\n";
  }
  void TearDown() override {
    if (server_ != nullptr) server_->Stop(SIGTERM, std::chrono::seconds(3));
    fs::remove_all(state_dir_);
  }

  // Starts the server against the mock; `extra` adds flags.
  void StartServer(std::vector<std::string> extra = {}, bool with_llm = true) {
    std::vector<std::string> args = {"--state-dir", (state_dir_ / "state").string(), "--log-level", "debug"};
    if (with_llm) {
      for (const std::string& a :
           {std::string("--llm-base-url"), mock_.base_url(), std::string("--llm-model"), std::string("mock-gpt"),
            std::string("--llm-api-key-file"), key_file_, std::string("--llm-timeout-s"), std::string("5")}) {
        args.push_back(a);
      }
    }
    if (!llm::testing::PaperScenesDir().empty()) {
      args.push_back("--data-root");
      args.push_back(llm::testing::PaperScenesDir());
    }
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<ServerProcess>(kServer, args);
    ASSERT_TRUE(server_->Start()) << server_->output();
    stub_ = v1::ScenePlanner::NewStub(grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  }

  static void SetDeadline(grpc::ClientContext* context, std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
    context->set_deadline(std::chrono::system_clock::now() + timeout);
  }

  void LoadDemo() {
    absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
    ASSERT_TRUE(demo.ok()) << demo.status();
    v1::LoadSceneRequest request;
    request.set_scene_id("demo");
    scene::ToProto(*demo, request.mutable_scene());
    grpc::ClientContext context;
    SetDeadline(&context);
    v1::SceneInfo info;
    const grpc::Status status = stub_->LoadScene(&context, request, &info);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  void ScriptDemoMission(std::vector<MockReply> translation_replies) {
    mock_.AddRule(absl::StrCat("Mission: ", kDemoGrounded), std::move(translation_replies));
    mock_.AddRule(kDemoText, {MockReply::Answer(kDemoGrounded)});
  }

  grpc::Status Translate(const std::string& scene, const std::string& text, const std::string& id,
                         v1::Mission* mission) {
    v1::TranslateMissionRequest request;
    request.set_scene_id(scene);
    request.set_text(text);
    request.set_mission_id(id);
    grpc::ClientContext context;
    SetDeadline(&context);
    return stub_->TranslateMission(&context, request, mission);
  }

  grpc::Status Compile(const std::string& scene, const std::string& formula, const std::string& id) {
    v1::CompileMissionRequest request;
    request.set_scene_id(scene);
    request.set_formula(formula);
    request.set_mission_id(id);
    grpc::ClientContext context;
    SetDeadline(&context);
    v1::Mission mission;
    return stub_->CompileMission(&context, request, &mission);
  }

  static v1::PlanRequest PlanFromNode(const std::string& scene, const std::string& mission, uint64_t start,
                                      v1::PlannerConfig config) {
    v1::PlanRequest request;
    request.set_scene_id(scene);
    request.set_mission_id(mission);
    request.set_start_node(start);
    request.set_config(config);
    return request;
  }

  // Streams a plan to its end; returns the updates.
  std::vector<v1::PlanUpdate> PlanAll(v1::PlanRequest request) {
    grpc::ClientContext context;
    SetDeadline(&context, std::chrono::seconds(120));
    auto reader = stub_->Plan(&context, request);
    std::vector<v1::PlanUpdate> updates;
    v1::PlanUpdate update;
    while (reader->Read(&update)) updates.push_back(update);
    const grpc::Status status = reader->Finish();
    EXPECT_TRUE(status.ok()) << status.error_message();
    return updates;
  }

  int TranslationRequests() const {
    int n = 0;
    for (const auto& r : mock_.requests()) n += absl::StrContains(r.messages_text, "prefix notation") ? 1 : 0;
    return n;
  }

  std::vector<const v1::TranslationAttempt*> TranslationAttempts(const v1::Mission& mission) {
    std::vector<const v1::TranslationAttempt*> out;
    for (const auto& a : mission.attempts()) {
      if (a.stage() == "translation") out.push_back(&a);
    }
    return out;
  }

  static inline int counter_ = 0;
  MockLlmServer mock_;
  fs::path state_dir_;
  std::string key_file_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

TEST_F(LlmRpcsTest, DemoSceneMissionIsTranslatedCompiledAndPlanned) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  ScriptDemoMission({MockReply::Answer(absl::StrCat("```\n", kDemoFormula, "\n```"))});
  v1::Mission mission;
  const grpc::Status status = Translate("demo", kDemoText, "kitchen-laptop", &mission);
  ASSERT_TRUE(status.ok()) << status.error_message() << "\n" << server_->output();
  EXPECT_EQ(mission.mission_id(), "kitchen-laptop");
  EXPECT_EQ(mission.grounded_text(), kDemoGrounded);
  EXPECT_EQ(std::vector<std::string>(mission.propositions().begin(), mission.propositions().end()),
            (std::vector<std::string>{"enter(room_20)", "reach(object_32)"}));
  EXPECT_TRUE(mission.co_safe());
  EXPECT_EQ(mission.automaton_states(), 3u);
  EXPECT_FALSE(mission.formula_prefix().empty());
  ASSERT_EQ(mission.attempts_size(), 2);
  EXPECT_EQ(mission.attempts(0).stage(), "grounding");
  EXPECT_EQ(mission.attempts(1).stage(), "translation");
  EXPECT_TRUE(mission.attempts(1).accepted());
  EXPECT_EQ(mission.attempts(1).candidate(), kDemoFormula);
  EXPECT_EQ(mission.llm_usage().requests(), 2u);
  EXPECT_EQ(mission.llm_usage().cache_hits(), 0u);
  EXPECT_GT(mission.llm_usage().total_tokens(), 0u);
  // The endpoint got the key, as a bearer token.
  ASSERT_FALSE(mock_.requests().empty());
  EXPECT_EQ(mock_.requests()[0].authorization, absl::StrCat("Bearer ", kApiKey));

  const std::vector<v1::PlanUpdate> updates = PlanAll(PlanFromNode("demo", "kitchen-laptop", 0, v1::NO_LLM));
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().status(), v1::OPTIMAL);
}

TEST_F(LlmRpcsTest, RejectedFormulaIsRepromptedWithTheCheckersMessage) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  ScriptDemoMission({MockReply::Answer(kUnknownRoomFormula), MockReply::Answer(kDemoFormula)});
  v1::Mission mission;
  const grpc::Status status = Translate("demo", kDemoText, "", &mission);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const auto attempts = TranslationAttempts(mission);
  ASSERT_EQ(attempts.size(), 2u);
  EXPECT_FALSE(attempts[0]->accepted());
  EXPECT_EQ(attempts[0]->candidate(), kUnknownRoomFormula);
  // core/ltl's binding message: names the id and the closest ones the scene has.
  EXPECT_TRUE(absl::StrContains(attempts[0]->verdict(), "9999")) << attempts[0]->verdict();
  EXPECT_TRUE(attempts[1]->accepted());
  EXPECT_EQ(TranslationRequests(), 2);
  // The second translation request carried the verdict verbatim.
  std::string second;
  int seen = 0;
  for (const auto& r : mock_.requests()) {
    if (absl::StrContains(r.messages_text, "prefix notation") && ++seen == 2) second = r.messages_text;
  }
  EXPECT_TRUE(absl::StrContains(second, attempts[0]->verdict())) << second;
}

TEST_F(LlmRpcsTest, GivesUpAfterTheConfiguredAttemptsNamingTheLastCandidate) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--llm-translation-attempts", "3"}));
  LoadDemo();
  ScriptDemoMission({MockReply::Answer(kUnknownRoomFormula)});
  v1::Mission mission;
  const grpc::Status status = Translate("demo", kDemoText, "", &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "3 attempts")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "rephrase")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "room_9999")) << status.error_message();
  EXPECT_EQ(TranslationRequests(), 3);
  EXPECT_FALSE(absl::StrContains(status.error_message(), kApiKey));
}

TEST_F(LlmRpcsTest, TranslatedFormulaIsUnderTheSameLimitsAsCompileMission) {
  // The demo mission translates to a 3-state automaton over a formula of more than 20 bytes.
  for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{{"--max-formula-bytes", "20"},
                                                                                    {"--max-automaton-states", "2"}}) {
    SCOPED_TRACE(flag);
    ASSERT_NO_FATAL_FAILURE(StartServer({flag, value}));
    LoadDemo();
    ScriptDemoMission({MockReply::Answer(kDemoFormula)});
    v1::Mission mission;
    const grpc::Status status = Translate("demo", kDemoText, "translated", &mission);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
    EXPECT_TRUE(absl::StrContains(status.error_message(), flag)) << status.error_message();
    EXPECT_TRUE(absl::StrContains(status.error_message(), "TranslateMissionRequest")) << status.error_message();
    // Nothing was kept under the requested id.
    grpc::ClientContext context;
    SetDeadline(&context);
    auto reader = stub_->Plan(&context, PlanFromNode("demo", "translated", 0, v1::ALL));
    v1::PlanUpdate update;
    EXPECT_FALSE(reader->Read(&update));
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
    server_->Stop(SIGTERM, std::chrono::seconds(3));
    server_.reset();
  }
  // At the defaults the same answer is accepted.
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  ScriptDemoMission({MockReply::Answer(kDemoFormula)});
  v1::Mission mission;
  const grpc::Status status = Translate("demo", kDemoText, "translated", &mission);
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(LlmRpcsTest, WithoutAnEndpointTheLlmRpcsAreFailedPrecondition) {
  ASSERT_NO_FATAL_FAILURE(StartServer({}, /*with_llm=*/false));
  LoadDemo();
  v1::Mission mission;
  grpc::Status status = Translate("demo", kDemoText, "", &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--llm-base-url")) << status.error_message();

  ASSERT_TRUE(Compile("demo", "F enter(room_20)", "m").ok());
  v1::GenerateGuidanceRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("m");
  grpc::ClientContext context;
  v1::Guidance guidance;
  status = stub_->GenerateGuidance(&context, request, &guidance);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--llm-base-url")) << status.error_message();
  EXPECT_EQ(mock_.request_count(), 0);
}

TEST_F(LlmRpcsTest, SecondIdenticalTranslationIsServedFromTheCache) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  ScriptDemoMission({MockReply::Answer(kDemoFormula)});
  v1::Mission first, second;
  ASSERT_TRUE(Translate("demo", kDemoText, "a", &first).ok());
  const int calls = mock_.request_count();
  EXPECT_EQ(calls, 2);
  ASSERT_TRUE(Translate("demo", kDemoText, "b", &second).ok());
  EXPECT_EQ(mock_.request_count(), calls) << "the second translation reached the endpoint";
  EXPECT_EQ(second.llm_usage().cache_hits(), 2u);
  EXPECT_EQ(second.llm_usage().total_tokens(), 0u);
  EXPECT_EQ(second.formula_infix(), first.formula_infix());
  for (const auto& a : second.attempts()) EXPECT_TRUE(a.from_cache());

  // Stores are written by the server's background writer: wait for it to have both.
  v1::ServerStats stats;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  do {
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->GetStats(&context, {}, &stats).ok());
    if (stats.llm_cache_stores_pending() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < until);
  EXPECT_EQ(stats.llm_cache_stores_pending(), 0u);
  EXPECT_EQ(stats.llm_requests(), 4u);
  EXPECT_EQ(stats.llm_cache_hits(), 2u);
  EXPECT_EQ(stats.llm_http_attempts(), 2u);
  EXPECT_EQ(stats.llm_cache_stores(), 2u);
  EXPECT_TRUE(absl::StartsWith(stats.llm_cache(), "sqlite://")) << stats.llm_cache();
}

TEST_F(LlmRpcsTest, TheApiKeyAppearsInNoLogErrorOrCacheFile) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  ScriptDemoMission({MockReply::Answer(kDemoFormula)});
  // An endpoint that rejects the key, echoing it back in its error body as some proxies do.
  mock_.AddRule("reject me", {MockReply::Error(401, absl::StrCat("Incorrect API key provided: ", kApiKey))});
  v1::Mission mission;
  ASSERT_TRUE(Translate("demo", kDemoText, "", &mission).ok());
  const grpc::Status rejected = Translate("demo", "reject me: go to the kitchen", "", &mission);
  EXPECT_FALSE(rejected.ok());
  EXPECT_FALSE(absl::StrContains(rejected.error_message(), kApiKey)) << rejected.error_message();

  const ::sgplan::testing::ProcessExit exit = server_->Stop(SIGTERM, std::chrono::seconds(3));
  EXPECT_TRUE(exit.exited);
  EXPECT_TRUE(absl::StrContains(server_->output(), "TranslateMission")) << "the log has no calls at all";
  EXPECT_FALSE(absl::StrContains(server_->output(), kApiKey)) << server_->output();
  server_.reset();
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(state_dir_ / "state")) {
    if (!entry.is_regular_file()) continue;
    files++;
    EXPECT_FALSE(absl::StrContains(ReadAll(entry.path()), kApiKey)) << entry.path();
  }
  EXPECT_GT(files, 0) << "no cache file was written";
}

TEST_F(LlmRpcsTest, UnreachableEndpointIsUnavailable) {
  // A port nothing listens on (the mock's own port once that server is gone would race; port 1 is privileged).
  ASSERT_NO_FATAL_FAILURE(StartServer({"--llm-base-url", "http://127.0.0.1:1/v1", "--llm-max-attempts", "2"}));
  LoadDemo();
  v1::Mission mission;
  const grpc::Status status = Translate("demo", kDemoText, "", &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "grounding")) << status.error_message();
  EXPECT_EQ(mock_.request_count(), 0);
}

TEST_F(LlmRpcsTest, ClientDeadlineStopsTheLlmCall) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  MockReply slow = MockReply::Answer(kDemoGrounded);
  slow.delay = absl::Seconds(4);
  mock_.AddRule(kDemoText, {slow});
  v1::TranslateMissionRequest request;
  request.set_scene_id("demo");
  request.set_text(kDemoText);
  grpc::ClientContext context;
  SetDeadline(&context, std::chrono::milliseconds(600));
  v1::Mission mission;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = stub_->TranslateMission(&context, request, &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
  // The server abandoned the transfer: its worker is free for the next call at once.
  grpc::ClientContext stats_context;
  v1::ServerStats stats;
  ASSERT_TRUE(stub_->GetStats(&stats_context, {}, &stats).ok());
  for (int i = 0; i < 40 && stats.llm_failures() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    grpc::ClientContext again;
    ASSERT_TRUE(stub_->GetStats(&again, {}, &stats).ok());
  }
  EXPECT_EQ(stats.llm_failures(), 1u);
}

TEST_F(LlmRpcsTest, GeneratedGuidanceCoversRoomsTimesStatesAndPlanUsesIt) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--llm-concurrency", "3"}));
  LoadDemo();
  // Guidance prompts first (they also carry the grounded mission text).
  MockReply guide = MockReply::Answer("<plan>\n<reach room=\"room_20\" object=\"object_999\"/>\n</plan>");
  guide.delay = absl::Milliseconds(30);  // so that requests overlap: the bound is what is checked
  mock_.AddRule(kGuidancePrompt, {guide});
  ScriptDemoMission({MockReply::Answer(kDemoFormula)});
  v1::Mission mission;
  ASSERT_TRUE(Translate("demo", kDemoText, "m", &mission).ok());

  v1::GetSceneRequest get;
  get.set_scene_id("demo");
  grpc::ClientContext get_context;
  v1::SceneInfo info;
  ASSERT_TRUE(stub_->GetScene(&get_context, get, &info).ok());

  v1::GenerateGuidanceRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("m");
  request.set_include_yaml(true);
  grpc::ClientContext context;
  SetDeadline(&context);
  v1::Guidance guidance;
  const grpc::Status status = stub_->GenerateGuidance(&context, request, &guidance);
  ASSERT_TRUE(status.ok()) << status.error_message();
  // F(a & F b) has two non-accepting, non-sink states.
  EXPECT_EQ(guidance.prompts_sent(), info.num_rooms() * 2);
  EXPECT_EQ(guidance.prompts_answered(), guidance.prompts_sent());
  EXPECT_EQ(guidance.prompts_failed(), 0u);
  EXPECT_EQ(guidance.entries_size(), static_cast<int>(guidance.prompts_sent()));
  EXPECT_EQ(guidance.calls_dropped_unknown(), guidance.prompts_sent()) << "object_999 is not in the scene";
  EXPECT_EQ(guidance.calls_dropped(), guidance.calls_dropped_invalid() + guidance.calls_dropped_unknown());
  EXPECT_TRUE(absl::StrContains(guidance.guide_yaml(), ":")) << guidance.guide_yaml();
  EXPECT_GT(mock_.max_in_flight(), 1);
  EXPECT_LE(mock_.max_in_flight(), 3);

  // The same guidance again: every prompt from the cache.
  grpc::ClientContext again_context;
  v1::Guidance again;
  ASSERT_TRUE(stub_->GenerateGuidance(&again_context, request, &again).ok());
  EXPECT_EQ(again.cache_hits(), again.prompts_sent());

  const std::vector<v1::PlanUpdate> updates = PlanAll(PlanFromNode("demo", "m", 0, v1::ALL));
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().status(), v1::OPTIMAL);
  EXPECT_EQ(updates.back().config(), "ALL");
}

TEST_F(LlmRpcsTest, ImportedGuideInTheMissionsOwnNumberingNeedsNoEndpoint) {
  ASSERT_NO_FATAL_FAILURE(StartServer({}, /*with_llm=*/false));
  LoadDemo();
  ASSERT_TRUE(Compile("demo", "F(enter(room_20) & F reach(object_32))", "m").ok());

  v1::GenerateGuidanceRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("m");
  request.set_include_yaml(true);
  request.set_reference_guide_yaml("20:\n  0: []\n2:\n  0:\n  - move(2, 20)\n");
  grpc::ClientContext context;
  v1::Guidance guidance;
  grpc::Status status = stub_->GenerateGuidance(&context, request, &guidance);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(guidance.imported());
  ASSERT_EQ(guidance.entries_size(), 2);
  EXPECT_EQ(guidance.entries(0).room_id(), 2u);
  ASSERT_EQ(guidance.entries(0).calls_size(), 1);
  EXPECT_EQ(guidance.entries(0).calls(0).function(), "move");
  EXPECT_EQ(guidance.entries(0).calls(0).to_id(), 20u);
  EXPECT_TRUE(absl::StrContains(guidance.guide_yaml(), "move(2, 20)")) << guidance.guide_yaml();

  // A state the automaton does not have, and a room the scene does not have: errors naming the field.
  for (const char* yaml : {"20:\n  9: []\n", "777:\n  0: []\n"}) {
    request.set_reference_guide_yaml(yaml);
    grpc::ClientContext bad_context;
    status = stub_->GenerateGuidance(&bad_context, request, &guidance);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << yaml;
    EXPECT_TRUE(absl::StrContains(status.error_message(), "reference_guide_yaml")) << status.error_message();
  }

  const std::vector<v1::PlanUpdate> updates = PlanAll(PlanFromNode("demo", "m", 0, v1::ROOM));
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().status(), v1::OPTIMAL);
}

TEST_F(LlmRpcsTest, CliTranslateAndGuidancePrintAttemptsAndCounts) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  LoadDemo();
  mock_.AddRule(kGuidancePrompt, {MockReply::Answer("<plan></plan>")});
  ScriptDemoMission({MockReply::Answer(kUnknownRoomFormula), MockReply::Answer(kDemoFormula)});
  std::string out;
  ASSERT_EQ(::sgplan::testing::RunCommand({kCli, "--server", server_->address(), "mission", "translate", "--scene",
                                           "demo", "--text", kDemoText, "--id", "cli"},
                                          &out),
            0)
      << out;
  EXPECT_TRUE(absl::StrContains(out, "rejected")) << out;
  EXPECT_TRUE(absl::StrContains(out, "accepted")) << out;
  EXPECT_TRUE(absl::StrContains(out, "room_9999")) << out;
  ASSERT_EQ(::sgplan::testing::RunCommand(
                {kCli, "--server", server_->address(), "guidance", "--scene", "demo", "--mission", "cli"}, &out),
            0)
      << out;
  EXPECT_TRUE(absl::StrContains(out, "answered")) << out;
}

// The paper's Allensville mission 2 with the recorded GPT-4 answers: the translated mission is equivalent to
// Spot_LTL_formula.txt, the reference guide imports onto its states, and Plan with h_LLM reaches OPTIMAL.
TEST_F(LlmRpcsTest, PaperMissionTranslatesToTheSpotFormulaAndPlansWithTheReferenceGuide) {
  if (llm::testing::PaperScenesDir().empty()) GTEST_SKIP() << "paper scenes not found under " << SGPLAN_SHARED_DIR;
  std::optional<llm::testing::PaperMission> paper = llm::testing::LoadPaperMission("Allensville", 2);
  ASSERT_TRUE(paper.has_value());
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::LoadSceneRequest load;
  load.set_scene_id("allensville");
  load.set_path(fs::canonical(llm::testing::PaperScenesDir() + "/Allensville").string());
  load.set_format(v1::REFERENCE_GRID);
  load.set_robot_radius(0.15);
  load.set_object_reach_distance(0.7);
  grpc::ClientContext load_context;
  SetDeadline(&load_context, std::chrono::seconds(120));
  v1::SceneInfo info;
  const grpc::Status loaded = stub_->LoadScene(&load_context, load, &info);
  ASSERT_TRUE(loaded.ok()) << loaded.error_message();

  mock_.AddRule("Mission: " + paper->nl_instructions_uuid, {MockReply::Answer(paper->gpt_formula)});
  mock_.AddRule("Mission: " + paper->nl_instructions, {MockReply::Answer(paper->nl_instructions_uuid)});
  v1::Mission mission;
  const grpc::Status status = Translate("allensville", paper->nl_instructions, "paper-2", &mission);
  ASSERT_TRUE(status.ok()) << status.error_message();

  // Equivalent to the recorded Spot formula over the ap_dict names.
  ltl::FormulaStore store;
  absl::StatusOr<ltl::AtomAliases> aliases = ltl::ParseApDict(paper->ap_dict, "ap_dict.txt");
  ASSERT_TRUE(aliases.ok()) << aliases.status();
  absl::StatusOr<ltl::FormulaId> spot = ltl::ParseSpotPrefix(paper->spot_formula, store);
  ASSERT_TRUE(spot.ok()) << spot.status();
  absl::StatusOr<ltl::FormulaId> renamed = ltl::RenameAtoms(store, *spot, *aliases, /*require_all=*/true);
  ASSERT_TRUE(renamed.ok()) << renamed.status();
  absl::StatusOr<ltl::FormulaId> ours = ltl::ParseInfix(mission.formula_infix(), store);
  ASSERT_TRUE(ours.ok()) << ours.status();
  std::vector<std::string> propositions(mission.propositions().begin(), mission.propositions().end());
  absl::StatusOr<ltl::Dfa> expected = ltl::BuildDfa(store, *renamed, propositions);
  absl::StatusOr<ltl::Dfa> translated = ltl::BuildDfa(store, *ours, propositions);
  ASSERT_TRUE(expected.ok() && translated.ok());
  absl::StatusOr<std::optional<std::vector<uint64_t>>> word = ltl::FindDistinguishingWord(*expected, *translated);
  ASSERT_TRUE(word.ok()) << word.status();
  EXPECT_FALSE(word->has_value()) << "the translation differs from Spot_LTL_formula.txt";

  // The reference guide, keyed by automaton.aut's states, mapped onto the mission's automaton.
  v1::GenerateGuidanceRequest import;
  import.set_scene_id("allensville");
  import.set_mission_id("paper-2");
  import.set_reference_guide_yaml(llm::testing::ReadFileText(paper->dir + "/llm_heuristic.yaml"));
  import.set_reference_automaton_hoa(llm::testing::ReadFileText(paper->dir + "/automaton.aut"));
  for (const auto& [alias, proposition] : *aliases) (*import.mutable_reference_propositions())[alias] = proposition;
  grpc::ClientContext import_context;
  v1::Guidance guidance;
  const grpc::Status imported = stub_->GenerateGuidance(&import_context, import, &guidance);
  ASSERT_TRUE(imported.ok()) << imported.error_message();
  EXPECT_TRUE(guidance.imported());
  EXPECT_GT(guidance.entries_size(), 0);
  EXPECT_EQ(guidance.reference_entries_dropped(), 0u) << "reference states that the mission never reaches";
  EXPECT_EQ(mock_.request_count(), 2) << "importing asked the LLM";

  // Without the automaton the reference's own state numbers are taken as the mission's: another table
  // (automaton.aut starts in state 2, the mission's automaton elsewhere), or an error when they do not fit.
  const v1::Guidance mapped = guidance;
  import.clear_reference_automaton_hoa();
  grpc::ClientContext unmapped_context;
  v1::Guidance unmapped_guidance;
  const grpc::Status unmapped = stub_->GenerateGuidance(&unmapped_context, import, &unmapped_guidance);
  if (unmapped.ok()) {
    EXPECT_NE(unmapped_guidance.SerializeAsString(), mapped.SerializeAsString());
  } else {
    EXPECT_EQ(unmapped.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_TRUE(absl::StrContains(unmapped.error_message(), "reference_guide_yaml")) << unmapped.error_message();
  }

  // Re-import with the mapping: the table Plan uses is the last one stored.
  import.set_reference_automaton_hoa(llm::testing::ReadFileText(paper->dir + "/automaton.aut"));
  grpc::ClientContext reimport_context;
  ASSERT_TRUE(stub_->GenerateGuidance(&reimport_context, import, &guidance).ok());

  v1::PlanRequest plan;
  plan.set_scene_id("allensville");
  plan.set_mission_id("paper-2");
  plan.mutable_start_cell()->set_row(300);
  plan.mutable_start_cell()->set_col(800);
  plan.mutable_start_cell()->set_floor(0);
  plan.set_config(v1::ALL);
  const std::vector<v1::PlanUpdate> updates = PlanAll(plan);
  ASSERT_GE(updates.size(), 2u);
  EXPECT_EQ(updates.back().status(), v1::OPTIMAL);
}

}  // namespace
}  // namespace sgplan
