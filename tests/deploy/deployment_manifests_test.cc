// docker/compose.yaml, docker/k8s/ and the nginx configs agree with the image and the server: probes ask
// the gRPC health service on the port the server listens on, pods run as the image's user, every server
// setting they use is one sgplan-server knows, nginx accepts the compose config, and nothing is left out.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tests/deploy/loopback_cluster.h"
#include "tests/support/server_process.h"

namespace sgplan {
namespace {

using ::sgplan::testing::ReadFileText;
using ::sgplan::testing::RunCommand;

const std::string kDocker = std::string(SGPLAN_SOURCE_DIR) + "/docker";
const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";

YAML::Node Load(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    ADD_FAILURE() << path << ": " << error.what();
    return YAML::Node();
  }
}

YAML::Node ServerContainer() {
  const YAML::Node deployment = Load(kDocker + "/k8s/deployment.yaml");
  return deployment["spec"]["template"]["spec"]["containers"][0];
}

// The uid the Dockerfile gives the runtime user.
int ImageUid() {
  std::smatch match;
  const std::string dockerfile = ReadFileText(kDocker + "/Dockerfile");
  if (!std::regex_search(dockerfile, match, std::regex(R"(useradd [^\n]*--uid (\d+))"))) return -1;
  return std::stoi(match[1]);
}

TEST(DeploymentManifestsTest, KubernetesProbesAskTheGrpcHealthServiceOnTheServedPort) {
  const YAML::Node container = ServerContainer();
  ASSERT_TRUE(container.IsMap());
  const int port = container["ports"][0]["containerPort"].as<int>();
  EXPECT_EQ(port, 50051);
  bool listen_set = false;
  for (const auto& env : container["env"]) {
    if (env["name"].as<std::string>() == "SGPLAN_LISTEN") {
      EXPECT_EQ(env["value"].as<std::string>(), "0.0.0.0:" + std::to_string(port));
      listen_set = true;
    }
  }
  EXPECT_TRUE(listen_set) << "the pod must listen beyond loopback for probes and the Service";
  for (const char* probe : {"startupProbe", "readinessProbe", "livenessProbe"}) {
    ASSERT_TRUE(container[probe]["grpc"]) << probe << " is not a gRPC health probe";
    EXPECT_EQ(container[probe]["grpc"]["port"].as<int>(), port) << probe;
  }
}

TEST(DeploymentManifestsTest, PodsAreScrapedOnTheHttpPortTheServerListensOn) {
  const YAML::Node deployment = Load(kDocker + "/k8s/deployment.yaml");
  const YAML::Node annotations = deployment["spec"]["template"]["metadata"]["annotations"];
  ASSERT_TRUE(annotations.IsMap()) << "the pod template has no scrape annotations";
  EXPECT_EQ(annotations["prometheus.io/scrape"].as<std::string>(), "true");
  EXPECT_EQ(annotations["prometheus.io/path"].as<std::string>(), "/metrics");
  const std::string port = annotations["prometheus.io/port"].as<std::string>();
  const YAML::Node container = ServerContainer();
  bool http_port = false, http_listen = false;
  for (const auto& p : container["ports"]) {
    if (p["name"].as<std::string>() == "http") http_port = std::to_string(p["containerPort"].as<int>()) == port;
  }
  for (const auto& env : container["env"]) {
    if (env["name"].as<std::string>() == "SGPLAN_HTTP_LISTEN") {
      http_listen = env["value"].as<std::string>() == "0.0.0.0:" + port;
    }
  }
  EXPECT_TRUE(http_port) << "no container port named http is the scraped port " << port;
  EXPECT_TRUE(http_listen) << "SGPLAN_HTTP_LISTEN does not serve the scraped port " << port;
}

// compose's Prometheus finds the replicas by the sgplan service's name and scrapes the port their HTTP door serves.
TEST(DeploymentManifestsTest, ComposePrometheusScrapesEveryReplicasHttpDoor) {
  const YAML::Node services = Load(kDocker + "/compose.yaml")["services"];
  ASSERT_TRUE(services["prometheus"].IsMap()) << "compose.yaml has no prometheus service";
  const YAML::Node job = Load(kDocker + "/prometheus/prometheus.yml")["scrape_configs"][0];
  EXPECT_EQ(job["metrics_path"].as<std::string>(), "/metrics");
  const YAML::Node discovery = job["dns_sd_configs"][0];
  EXPECT_EQ(discovery["names"][0].as<std::string>(), "sgplan") << "not the replicas' service name";
  const std::string port = discovery["port"].as<std::string>();
  EXPECT_EQ(services["sgplan"]["environment"]["SGPLAN_HTTP_LISTEN"].as<std::string>(), "0.0.0.0:" + port);
  bool exposed = false;
  for (const auto& p : services["sgplan"]["expose"]) exposed = exposed || p.as<std::string>() == port;
  EXPECT_TRUE(exposed) << "the replicas do not expose the scraped port " << port;
  bool mounted = false;
  for (const auto& v : services["prometheus"]["volumes"]) {
    mounted = mounted || v.as<std::string>().rfind("./prometheus/prometheus.yml:", 0) == 0;
  }
  EXPECT_TRUE(mounted) << "the prometheus service does not read docker/prometheus/prometheus.yml";
  EXPECT_TRUE(Load(kDocker + "/compose.local.yaml")["services"]["prometheus"].IsMap())
      << "compose.local.yaml has no local prometheus image";
}

TEST(DeploymentManifestsTest, PodsRunAsTheImagesNonRootUser) {
  const YAML::Node pod = Load(kDocker + "/k8s/deployment.yaml")["spec"]["template"]["spec"];
  ASSERT_GT(ImageUid(), 0) << "no `useradd --uid N` in docker/Dockerfile";
  EXPECT_TRUE(pod["securityContext"]["runAsNonRoot"].as<bool>());
  EXPECT_EQ(pod["securityContext"]["runAsUser"].as<int>(), ImageUid());
  EXPECT_TRUE(pod["containers"][0]["securityContext"]["readOnlyRootFilesystem"].as<bool>());
}

TEST(DeploymentManifestsTest, ServerSettingsInManifestsAreOnesTheServerKnows) {
  std::string help;
  ASSERT_EQ(RunCommand({kServer, "--help"}, &help), 0) << help;
  std::set<std::string> used;
  for (const auto& entry : Load(kDocker + "/k8s/configmap.yaml")["data"]) used.insert(entry.first.as<std::string>());
  for (const auto& env : ServerContainer()["env"]) used.insert(env["name"].as<std::string>());
  for (const auto& entry : Load(kDocker + "/compose.yaml")["services"]["sgplan"]["environment"]) {
    used.insert(entry.first.as<std::string>());
  }
  ASSERT_FALSE(used.empty());
  for (const std::string& name : used) {
    // The LLM client's settings are read by llm_client/, not listed by the server's --help.
    if (name.starts_with("SGPLAN_LLM_") || name.starts_with("OPENAI_")) continue;
    EXPECT_NE(help.find("[" + name + "]"), std::string::npos) << name << " is not a setting of sgplan-server";
  }
}

TEST(DeploymentManifestsTest, NginxAcceptsTheComposeConfig) {
  // The compose config with its in-container paths and service name mapped onto this machine.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sgplan-nginx-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::string config = ReadFileText(kDocker + "/nginx/compose.conf");
  ASSERT_FALSE(config.empty());
  config = std::regex_replace(config, std::regex("/etc/nginx/sgplan/"), kDocker + "/nginx/");
  config = std::regex_replace(config, std::regex("server sgplan:"), "server 127.0.0.1:");
  config = std::regex_replace(config, std::regex("listen 50051"), "listen 127.0.0.1:50051");
  std::ofstream(dir / "compose.conf") << config;
  std::ofstream(dir / "nginx.conf") << "pid " << (dir / "nginx.pid").string() << ";\nevents {}\nhttp {\n  include "
                                    << (dir / "compose.conf").string() << ";\n}\n";
  std::string output;
  const int rc = RunCommand({"/usr/sbin/nginx", "-t", "-p", dir.string(), "-c", (dir / "nginx.conf").string(), "-e",
                             (dir / "error.log").string()},
                            &output);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(rc, 0) << output;
}

TEST(DeploymentManifestsTest, ComposeWiresReplicasToTheBalancerAndTheSharedRegistryAndCache) {
  const YAML::Node services = Load(kDocker + "/compose.yaml")["services"];
  ASSERT_TRUE(services["sgplan"] && services["nginx"] && services["redis"] && services["mock-llm"]);
  EXPECT_EQ(services["sgplan"]["build"]["dockerfile"].as<std::string>(), "docker/Dockerfile");
  EXPECT_TRUE(std::filesystem::exists(kDocker + "/../" + services["sgplan"]["build"]["dockerfile"].as<std::string>()));
  EXPECT_EQ(services["sgplan"]["environment"]["SGPLAN_LLM_CACHE_URL"].as<std::string>(), "redis://redis:6379/0");
  EXPECT_EQ(services["sgplan"]["environment"]["SGPLAN_REGISTRY_URL"].as<std::string>(), "redis://redis:6379/0");
  // The registry's keys have no TTL: only a volatile-* policy keeps them while the cache's entries are evicted,
  // and only the append-only file keeps them across a Redis restart.
  std::string redis_command;
  for (const auto& arg : services["redis"]["command"]) redis_command += arg.as<std::string>() + " ";
  EXPECT_NE(redis_command.find("--maxmemory-policy volatile-lru"), std::string::npos) << redis_command;
  EXPECT_NE(redis_command.find("--appendonly yes"), std::string::npos) << redis_command;
  EXPECT_EQ(services["mock-llm"]["profiles"][0].as<std::string>(), "mock-llm") << "the mock LLM is optional";
  // Every file compose mounts from the repository exists (paths are relative to docker/).
  for (const char* service : {"nginx", "mock-llm"}) {
    for (const auto& volume : services[service]["volumes"]) {
      const std::string spec = volume.as<std::string>();
      std::string source = spec.substr(0, spec.find(':'));
      if (spec.starts_with("${")) {  // ${VAR:-default}:/target
        const std::string inner = spec.substr(2, spec.find('}') - 2);
        source = inner.substr(inner.find(":-") + 2);
      }
      EXPECT_TRUE(std::filesystem::exists(kDocker + "/" + source)) << service << " mounts missing " << source;
    }
  }
}

TEST(DeploymentManifestsTest, KustomizationListsEveryKubernetesManifest) {
  std::set<std::string> listed;
  for (const auto& resource : Load(kDocker + "/k8s/kustomization.yaml")["resources"]) {
    listed.insert(resource.as<std::string>());
  }
  std::set<std::string> present;
  for (const auto& entry : std::filesystem::directory_iterator(kDocker + "/k8s")) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".yaml") && name != "kustomization.yaml") present.insert(name);
  }
  EXPECT_EQ(listed, present);
  for (const std::string& name : present) {
    try {
      EXPECT_FALSE(YAML::LoadAllFromFile(kDocker + "/k8s/" + name).empty()) << name;
    } catch (const YAML::Exception& error) {
      ADD_FAILURE() << name << ": " << error.what();
    }
  }
}

}  // namespace
}  // namespace sgplan
