// Transport security and bearer-token auth of a real sgplan-server process: TLS and mutual TLS with
// certificates made by openssl in a temp dir, the loopback-only plaintext rule, and UNAUTHENTICATED on
// every ScenePlanner method (taken from the service descriptor, so a new RPC is covered automatically);
// rotation without a restart: a replaced token file after SIGHUP, replaced certificate files after the
// watcher's interval.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/server_process.h"

namespace sgplan {
namespace {

namespace fs = std::filesystem;
using sgplan::testing::RunCommand;
using sgplan::testing::ServerProcess;

constexpr char kToken[] = "s3cret-token-Ab9";
constexpr char kWrongToken[] = "wrong-token-Zz1";

std::string ServerBinary() { return std::string(SGPLAN_BIN_DIR) + "/sgplan-server"; }
std::string CliBinary() { return std::string(SGPLAN_BIN_DIR) + "/sgplan"; }

// Names in the working directory that openssl or the server could leave behind by mistake.
std::set<std::string> StrayCandidates() {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::current_path())) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".pem" || ext == ".key" || ext == ".srl" || ext == ".csr" || ext == ".rnd" || ext == ".ext") {
      names.insert(entry.path().filename().string());
    }
  }
  return names;
}

// RunCommand does not search PATH; openssl is wherever PATH has it.
std::string OpensslBinary() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "openssl";
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "/usr/bin/openssl";
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    stray_before_ = new std::set<std::string>(StrayCandidates());
    const char* tmp = std::getenv("TMPDIR");
    std::string templ =
        (tmp != nullptr && *tmp != '\0' ? std::string(tmp) : std::string("/tmp")) + "/sgplan-security-XXXXXX";
    std::vector<char> buffer(templ.begin(), templ.end());
    buffer.push_back('\0');
    const char* made = mkdtemp(buffer.data());
    if (made == nullptr) ADD_FAILURE() << "cannot create a temp dir from " << templ;
    dir_ = new fs::path(made != nullptr ? made : templ);
    setenv("RANDFILE", (*dir_ / "rnd").c_str(), 1);  // older openssl writes ~/.rnd otherwise

    const std::string openssl = OpensslBinary();
    const auto run = [&openssl](std::vector<std::string> argv) {
      argv.front() = openssl;
      std::string output;
      const int code = RunCommand(argv, &output);
      if (code != 0) ADD_FAILURE() << argv[0] << " " << argv[1] << " failed: " << output;
    };
    const auto path = [](const char* name) { return (*dir_ / name).string(); };
    run({"openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
         path("ca.key"), "-out", path("ca.pem"), "-days", "2", "-subj", "/CN=sgplan test CA"});
    // A second CA that signed nothing the server trusts.
    run({"openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
         path("other-ca.key"), "-out", path("other-ca.pem"), "-days", "2", "-subj", "/CN=other CA"});
    WriteFile(*dir_ / "server.ext",
              "subjectAltName=DNS:localhost,IP:127.0.0.1\nbasicConstraints=CA:FALSE\nextendedKeyUsage=serverAuth\n");
    WriteFile(*dir_ / "client.ext", "basicConstraints=CA:FALSE\nextendedKeyUsage=clientAuth\n");
    for (const std::string who : {"server", "client"}) {
      run({"openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
           path((who + ".key").c_str()), "-out", path((who + ".csr").c_str()), "-subj", "/CN=" + who});
      run({"openssl", "x509", "-req", "-in", path((who + ".csr").c_str()), "-CA", path("ca.pem"), "-CAkey",
           path("ca.key"), "-set_serial", who == "server" ? "2" : "3", "-days", "2", "-out",
           path((who + ".pem").c_str()), "-extfile", path((who + ".ext").c_str())});
    }
    // The rotated-in server certificate, signed by the other CA.
    run({"openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
         path("server2.key"), "-out", path("server2.csr"), "-subj", "/CN=server2"});
    run({"openssl", "x509", "-req", "-in", path("server2.csr"), "-CA", path("other-ca.pem"), "-CAkey",
         path("other-ca.key"), "-set_serial", "4", "-days", "2", "-out", path("server2.pem"), "-extfile",
         path("server.ext")});
    // A client certificate from the other CA, for a rotated --tls-client-ca.
    run({"openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
         path("client2.key"), "-out", path("client2.csr"), "-subj", "/CN=client2"});
    run({"openssl", "x509", "-req", "-in", path("client2.csr"), "-CA", path("other-ca.pem"), "-CAkey",
         path("other-ca.key"), "-set_serial", "5", "-days", "2", "-out", path("client2.pem"), "-extfile",
         path("client.ext")});
    WriteFile(*dir_ / "tokens", std::string("# accepted tokens\n\n") + kToken + "\nsecond-token\n");
    WriteFile(*dir_ / "client-token", std::string(kToken) + "\n");
    WriteFile(*dir_ / "wrong-token", std::string(kWrongToken) + "\n");
  }

  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*dir_, ignored);
    EXPECT_FALSE(fs::exists(*dir_));
    EXPECT_EQ(StrayCandidates(), *stray_before_) << "files were left in the working directory";
    delete dir_;
    delete stray_before_;
  }

  static std::string File(const char* name) { return (*dir_ / name).string(); }
  static std::string Pem(const char* name) { return ReadFile(*dir_ / name); }

  static std::shared_ptr<grpc::Channel> TlsChannel(const std::string& address, bool client_cert,
                                                   const char* ca = "ca.pem") {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = Pem(ca);
    if (client_cert) {
      ssl.pem_cert_chain = Pem("client.pem");
      ssl.pem_private_key = Pem("client.key");
    }
    return grpc::CreateChannel(address, grpc::SslCredentials(ssl));
  }

  // Like TlsChannel, on a connection of its own: a new handshake, never one shared with an earlier channel.
  static std::shared_ptr<grpc::Channel> FreshTlsChannel(const std::string& address, const char* ca) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = Pem(ca);
    grpc::ChannelArguments args;
    args.SetInt("grpc.use_local_subchannel_pool", 1);
    return grpc::CreateCustomChannel(address, grpc::SslCredentials(ssl), args);
  }

  // A mutual-TLS channel on a connection of its own, presenting `who`.pem / `who`.key.
  static std::shared_ptr<grpc::Channel> FreshMutualChannel(const std::string& address, const std::string& who) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = Pem("ca.pem");
    ssl.pem_cert_chain = ReadFile(*dir_ / (who + ".pem"));
    ssl.pem_private_key = ReadFile(*dir_ / (who + ".key"));
    grpc::ChannelArguments args;
    args.SetInt("grpc.use_local_subchannel_pool", 1);
    return grpc::CreateCustomChannel(address, grpc::SslCredentials(ssl), args);
  }

  // Polls `ok` every 50 ms for up to `timeout`; whether it held.
  template <typename Predicate>
  static bool Eventually(Predicate ok, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (ok()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return ok();
  }

  static std::shared_ptr<grpc::Channel> PlainChannel(const std::string& address) {
    return grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  }

  static grpc::Status Stats(const std::shared_ptr<grpc::Channel>& channel, const std::string& token = "") {
    auto stub = sgplan::v1::ScenePlanner::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
    sgplan::v1::ServerStats stats;
    return stub->GetStats(&context, {}, &stats);
  }

  static grpc::Status Health(const std::shared_ptr<grpc::Channel>& channel, const std::string& token = "") {
    auto stub = grpc::health::v1::Health::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
    grpc::health::v1::HealthCheckResponse response;
    return stub->Check(&context, {}, &response);
  }

  // Calls `method` ("/pkg.Service/Name") with an empty request whatever its arity: authentication happens
  // before the handler, so the request's content and the method's streaming shape do not matter.
  static grpc::Status CallEmpty(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                                const char* token) {
    grpc::GenericStub stub(channel);
    grpc::CompletionQueue queue;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    if (token != nullptr) context.AddMetadata("authorization", std::string("Bearer ") + token);
    grpc::Slice empty("");
    grpc::ByteBuffer request(&empty, 1);
    grpc::ByteBuffer response;
    grpc::Status status;
    auto call = stub.PrepareUnaryCall(&context, method, request, &queue);
    call->StartCall();
    call->Finish(&response, &status, reinterpret_cast<void*>(1));
    void* tag = nullptr;
    bool ok = false;
    EXPECT_TRUE(queue.Next(&tag, &ok));
    queue.Shutdown();
    while (queue.Next(&tag, &ok)) {
    }
    return status;
  }

  static std::vector<std::string> PlannerMethods() {
    std::vector<std::string> methods;
    const google::protobuf::ServiceDescriptor* service =
        google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(
            sgplan::v1::ScenePlanner::service_full_name());
    if (service == nullptr) return methods;
    for (int i = 0; i < service->method_count(); ++i) {
      methods.push_back("/" + service->full_name() + "/" + service->method(i)->name());
    }
    return methods;
  }

  static std::vector<std::string> TlsArgs() {
    return {"--tls-cert", File("server.pem"), "--tls-key", File("server.key")};
  }

  static inline fs::path* dir_ = nullptr;
  static inline std::set<std::string>* stray_before_ = nullptr;
};

TEST_F(SecurityTest, TlsWorksEndToEndFromCppClient) {
  ServerProcess server(ServerBinary(), TlsArgs());
  ASSERT_TRUE(server.Start()) << server.output();
  EXPECT_NE(server.output().find("transport=tls"), std::string::npos) << server.output();
  const grpc::Status status = Stats(TlsChannel(server.address(), false));
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(Health(TlsChannel(server.address(), false)).ok());
}

TEST_F(SecurityTest, TlsServerRefusesPlaintextClientAndUntrustedCa) {
  ServerProcess server(ServerBinary(), TlsArgs());
  ASSERT_TRUE(server.Start()) << server.output();
  EXPECT_EQ(Stats(PlainChannel(server.address())).error_code(), grpc::StatusCode::UNAVAILABLE);
  // A client that does not trust the server's CA refuses the handshake.
  EXPECT_EQ(Stats(TlsChannel(server.address(), false, "other-ca.pem")).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, MutualTlsRequiresAClientCertificate) {
  std::vector<std::string> args = TlsArgs();
  args.insert(args.end(), {"--tls-client-ca", File("ca.pem")});
  ServerProcess server(ServerBinary(), args);
  ASSERT_TRUE(server.Start()) << server.output();
  EXPECT_NE(server.output().find("transport=mtls"), std::string::npos) << server.output();
  EXPECT_EQ(Stats(TlsChannel(server.address(), /*client_cert=*/false)).error_code(), grpc::StatusCode::UNAVAILABLE);
  const grpc::Status with_cert = Stats(TlsChannel(server.address(), /*client_cert=*/true));
  EXPECT_TRUE(with_cert.ok()) << with_cert.error_message();
}

TEST_F(SecurityTest, EveryPlannerMethodNeedsTheToken) {
  ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens")});
  ASSERT_TRUE(server.Start()) << server.output();
  const auto channel = PlainChannel(server.address());
  const std::vector<std::string> methods = PlannerMethods();
  ASSERT_GE(methods.size(), 11u) << "ScenePlanner descriptor not found or shrank";
  for (const std::string& method : methods) {
    SCOPED_TRACE(method);
    const grpc::Status missing = CallEmpty(channel, method, nullptr);
    EXPECT_EQ(missing.error_code(), grpc::StatusCode::UNAUTHENTICATED) << missing.error_message();
    const grpc::Status wrong = CallEmpty(channel, method, kWrongToken);
    EXPECT_EQ(wrong.error_code(), grpc::StatusCode::UNAUTHENTICATED) << wrong.error_message();
    EXPECT_EQ(wrong.error_message().find(kWrongToken), std::string::npos) << "the message echoes the token";
    const grpc::Status right = CallEmpty(channel, method, kToken);
    EXPECT_NE(right.error_code(), grpc::StatusCode::UNAUTHENTICATED) << right.error_message();
  }
  EXPECT_TRUE(Stats(channel, "second-token").ok()) << "every token of the file is accepted";
  EXPECT_EQ(server.output().find(kToken), std::string::npos) << "the server logged the token";
  EXPECT_EQ(server.output().find(kWrongToken), std::string::npos) << "the server logged the token";
}

// One call with two authorization headers: which one a proxy, the check and the per-client limit each read is not
// defined, so the call is refused whatever the two hold — even the accepted token twice.
TEST_F(SecurityTest, TwoAuthorizationHeadersAreUnauthenticated) {
  ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens")});
  ASSERT_TRUE(server.Start()) << server.output();
  auto stub = sgplan::v1::ScenePlanner::NewStub(PlainChannel(server.address()));
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {kWrongToken, kToken}, {kToken, kWrongToken}, {kToken, kToken}};
  for (const auto& [first, second] : pairs) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    context.AddMetadata("authorization", std::string("Bearer ") + first);
    context.AddMetadata("authorization", std::string("Bearer ") + second);
    sgplan::v1::ServerStats stats;
    const grpc::Status status = stub->GetStats(&context, {}, &stats);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << first << ", " << second;
    EXPECT_NE(status.error_message().find("2 'authorization' metadata entries"), std::string::npos)
        << status.error_message();
  }
  EXPECT_TRUE(Stats(PlainChannel(server.address()), kToken).ok()) << "one header with the token still works";
}

// An empty or blank token setting is a mistake that would otherwise serve every call without a token.
TEST_F(SecurityTest, EmptyTokenSettingsRefuseToStartNamingTheSetting) {
  struct Case {
    std::vector<std::string> flags;
    const char* env_name;  // nullptr: none
    const char* env_value;
    const char* named;
  };
  const std::vector<Case> cases = {
      {{"--auth-token-file", ""}, nullptr, nullptr, "--auth-token-file"},
      {{"--auth-token-file="}, nullptr, nullptr, "--auth-token-file"},
      {{"--auth-token-file", "  "}, nullptr, nullptr, "--auth-token-file"},
      {{}, "SGPLAN_AUTH_TOKEN_FILE", "", "SGPLAN_AUTH_TOKEN_FILE"},
      {{}, "SGPLAN_AUTH_TOKENS", "", "SGPLAN_AUTH_TOKENS"},
      {{}, "SGPLAN_AUTH_TOKENS", " ", "SGPLAN_AUTH_TOKENS"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.named);
    std::vector<std::string> argv = {ServerBinary(), "--listen", "127.0.0.1:0"};
    argv.insert(argv.end(), c.flags.begin(), c.flags.end());
    if (c.env_name != nullptr) setenv(c.env_name, c.env_value, 1);
    std::string output;
    const auto start = std::chrono::steady_clock::now();
    const int code = RunCommand(argv, &output, std::chrono::seconds(10));
    if (c.env_name != nullptr) unsetenv(c.env_name);
    EXPECT_NE(code, 0) << output;
    EXPECT_NE(code, -1) << "the server started and served: " << output;
    EXPECT_NE(output.find(c.named), std::string::npos) << output;
    EXPECT_EQ(output.find("serving"), std::string::npos) << output;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  }
}

TEST_F(SecurityTest, TokensFromTheEnvironmentOverTls) {
  setenv("SGPLAN_AUTH_TOKENS", "env-token-1,env-token-2", 1);
  ServerProcess server(ServerBinary(), TlsArgs());
  const bool started = server.Start();
  unsetenv("SGPLAN_AUTH_TOKENS");
  ASSERT_TRUE(started) << server.output();
  const auto channel = TlsChannel(server.address(), false);
  EXPECT_EQ(Stats(channel).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Stats(channel, kToken).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Stats(channel, "env-token-2").ok());
}

TEST_F(SecurityTest, TokenFileIsReadAgainOnSighup) {
  const fs::path tokens = *dir_ / "rotating-tokens";
  WriteFile(tokens, "old-token-1\n");
  ServerProcess server(ServerBinary(), {"--auth-token-file", tokens.string()});
  ASSERT_TRUE(server.Start()) << server.output();
  const auto channel = PlainChannel(server.address());
  ASSERT_TRUE(Stats(channel, "old-token-1").ok());
  EXPECT_EQ(Stats(channel, "new-token-2").error_code(), grpc::StatusCode::UNAUTHENTICATED);

  WriteFile(tokens, "# rotated\nnew-token-2\n");
  ASSERT_EQ(kill(server.pid(), SIGHUP), 0);
  EXPECT_TRUE(Eventually([&] { return Stats(channel, "new-token-2").ok(); }, std::chrono::seconds(5)))
      << server.output();
  EXPECT_EQ(Stats(channel, "old-token-1").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(server.output().find("tokens reloaded"), std::string::npos) << server.output();

  // A file left without a token keeps the tokens in force rather than locking everyone out (or opening up).
  WriteFile(tokens, "# nothing yet\n");
  ASSERT_EQ(kill(server.pid(), SIGHUP), 0);
  EXPECT_TRUE(Eventually([&] { return server.output().find("tokens not reloaded") != std::string::npos; },
                         std::chrono::seconds(5)))
      << server.output();
  EXPECT_TRUE(Stats(channel, "new-token-2").ok());
  EXPECT_EQ(Stats(channel, "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(server.output().find("new-token-2"), std::string::npos) << "a token was logged";
  EXPECT_EQ(server.output().find("old-token-1"), std::string::npos) << "a token was logged";
}

TEST_F(SecurityTest, RotatedCertificateIsUsedByNewHandshakes) {
  const fs::path cert = *dir_ / "rotating.pem";
  const fs::path key = *dir_ / "rotating.key";
  fs::copy_file(*dir_ / "server.pem", cert, fs::copy_options::overwrite_existing);
  fs::copy_file(*dir_ / "server.key", key, fs::copy_options::overwrite_existing);
  ServerProcess server(ServerBinary(),
                       {"--tls-cert", cert.string(), "--tls-key", key.string(), "--tls-reload-interval-s", "1"});
  ASSERT_TRUE(server.Start()) << server.output();
  ASSERT_TRUE(Stats(FreshTlsChannel(server.address(), "ca.pem")).ok());
  EXPECT_FALSE(Stats(FreshTlsChannel(server.address(), "other-ca.pem")).ok());

  // Key first, then certificate: in between the pair does not match and the watcher keeps the old one.
  fs::copy_file(*dir_ / "server2.key", key, fs::copy_options::overwrite_existing);
  fs::copy_file(*dir_ / "server2.pem", cert, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(Eventually([&] { return Stats(FreshTlsChannel(server.address(), "other-ca.pem")).ok(); },
                         std::chrono::seconds(10)))
      << server.output();
  // New handshakes present the new certificate only: a client trusting just the old CA is refused.
  EXPECT_EQ(Stats(FreshTlsChannel(server.address(), "ca.pem")).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, RotatedClientCaDecidesNewHandshakes) {
  const fs::path client_ca = *dir_ / "rotating-client-ca.pem";
  fs::copy_file(*dir_ / "ca.pem", client_ca, fs::copy_options::overwrite_existing);
  std::vector<std::string> args = TlsArgs();
  args.insert(args.end(), {"--tls-client-ca", client_ca.string(), "--tls-reload-interval-s", "1"});
  ServerProcess server(ServerBinary(), args);
  ASSERT_TRUE(server.Start()) << server.output();
  ASSERT_TRUE(Stats(FreshMutualChannel(server.address(), "client")).ok());
  EXPECT_FALSE(Stats(FreshMutualChannel(server.address(), "client2")).ok());

  fs::copy_file(*dir_ / "other-ca.pem", client_ca, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(
      Eventually([&] { return Stats(FreshMutualChannel(server.address(), "client2")).ok(); }, std::chrono::seconds(10)))
      << server.output();
  EXPECT_EQ(Stats(FreshMutualChannel(server.address(), "client")).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, HealthIsPublicUnlessMadePrivate) {
  {
    ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens")});
    ASSERT_TRUE(server.Start()) << server.output();
    EXPECT_TRUE(Health(PlainChannel(server.address())).ok());
  }
  ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens"), "--auth-public-health=false"});
  ASSERT_TRUE(server.Start()) << server.output();
  EXPECT_EQ(Health(PlainChannel(server.address())).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Health(PlainChannel(server.address()), kToken).ok());
}

TEST_F(SecurityTest, ReflectionIsPublicUnlessMadePrivate) {
  const std::string method = "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";
  {
    ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens")});
    ASSERT_TRUE(server.Start()) << server.output();
    const grpc::Status status = CallEmpty(PlainChannel(server.address()), method, nullptr);
    EXPECT_NE(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << status.error_message();
  }
  ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens"), "--auth-public-reflection=false"});
  ASSERT_TRUE(server.Start()) << server.output();
  const auto channel = PlainChannel(server.address());
  EXPECT_EQ(CallEmpty(channel, method, nullptr).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(CallEmpty(channel, method, kToken).error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(SecurityTest, RemotePlaintextNeedsTheExplicitFlag) {
  ServerProcess refused(ServerBinary(), {"--listen", "0.0.0.0:0"});
  EXPECT_FALSE(refused.Start(std::chrono::seconds(10)));
  EXPECT_NE(refused.output().find("--allow-insecure-remote"), std::string::npos) << refused.output();

  ServerProcess allowed(ServerBinary(), {"--listen", "0.0.0.0:0", "--allow-insecure-remote"});
  ASSERT_TRUE(allowed.Start()) << allowed.output();
  EXPECT_TRUE(Stats(PlainChannel(allowed.address())).ok());

  // TLS on a remote address needs no flag.
  std::vector<std::string> args = TlsArgs();
  args.insert(args.end(), {"--listen", "0.0.0.0:0"});
  ServerProcess tls(ServerBinary(), args);
  ASSERT_TRUE(tls.Start()) << tls.output();
  EXPECT_TRUE(Stats(TlsChannel(tls.address(), false)).ok());
}

TEST_F(SecurityTest, BadCertificateFilesAreNamed) {
  ServerProcess wrong_key(ServerBinary(), {"--tls-cert", File("server.pem"), "--tls-key", File("client.key")});
  EXPECT_FALSE(wrong_key.Start(std::chrono::seconds(10)));
  EXPECT_NE(wrong_key.output().find("--tls-key"), std::string::npos) << wrong_key.output();

  ServerProcess missing(ServerBinary(), {"--tls-cert", File("absent.pem"), "--tls-key", File("server.key")});
  EXPECT_FALSE(missing.Start(std::chrono::seconds(10)));
  EXPECT_NE(missing.output().find("--tls-cert: cannot read"), std::string::npos) << missing.output();
}

TEST_F(SecurityTest, CliSpeaksTlsMutualTlsAndTokens) {
  std::vector<std::string> args = TlsArgs();
  args.insert(args.end(), {"--tls-client-ca", File("ca.pem"), "--auth-token-file", File("tokens")});
  ServerProcess server(ServerBinary(), args);
  ASSERT_TRUE(server.Start()) << server.output();
  const std::vector<std::string> tls = {CliBinary(),        "--server",     server.address(),
                                        "--tls-ca",         File("ca.pem"), "--tls-cert",
                                        File("client.pem"), "--tls-key",    File("client.key")};
  std::string output;
  std::vector<std::string> argv = tls;
  argv.insert(argv.end(), {"--token-file", File("client-token"), "stats"});
  EXPECT_EQ(RunCommand(argv, &output), 0) << output;

  argv = tls;
  argv.insert(argv.end(), {"--token-file", File("client-token"), "health"});
  EXPECT_EQ(RunCommand(argv, &output), 0) << output;
  EXPECT_NE(output.find("SERVING"), std::string::npos) << output;

  argv = tls;
  argv.push_back("stats");
  EXPECT_EQ(RunCommand(argv, &output), 1) << output;
  EXPECT_NE(output.find("UNAUTHENTICATED"), std::string::npos) << output;

  argv = tls;
  argv.insert(argv.end(), {"--token-file", File("wrong-token"), "stats"});
  EXPECT_EQ(RunCommand(argv, &output), 1) << output;
  EXPECT_EQ(output.find(kWrongToken), std::string::npos) << output;

  // Plaintext CLI against the TLS server cannot connect.
  EXPECT_EQ(
      RunCommand({CliBinary(), "--server", server.address(), "--token-file", File("client-token"), "stats"}, &output),
      3)
      << output;
}

TEST_F(SecurityTest, CliSendsTheEnvironmentTokenOverPlaintext) {
  ServerProcess server(ServerBinary(), {"--auth-token-file", File("tokens")});
  ASSERT_TRUE(server.Start()) << server.output();
  std::string output;
  setenv("SGPLAN_TOKEN", kToken, 1);
  const int with_token = RunCommand({CliBinary(), "--server", server.address(), "stats"}, &output);
  unsetenv("SGPLAN_TOKEN");
  EXPECT_EQ(with_token, 0) << output;
  EXPECT_EQ(RunCommand({CliBinary(), "--server", server.address(), "stats"}, &output), 1) << output;
  EXPECT_EQ(RunCommand({CliBinary(), "--token-file", File("absent"), "stats"}, &output), 2) << output;
  EXPECT_NE(output.find("--token-file"), std::string::npos) << output;
}

}  // namespace
}  // namespace sgplan
