// The server's settings: parsed once from the command line and SGPLAN_* environment variables,
// validated, and then passed around as a typed value. Flags override the environment.
#ifndef SGPLAN_SERVER_SERVER_CONFIG_H_
#define SGPLAN_SERVER_SERVER_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "llm_client/llm_config.h"
#include "server/log.h"

namespace sgplan::server {

struct ServerConfig {
  std::string listen_address = "127.0.0.1:50051";
  std::vector<std::string> data_roots;  // canonical absolute paths, each an existing directory
  LogLevel log_level = LogLevel::kInfo;
  uint32_t log_queue_lines = kDefaultLogQueueLines;  // log lines queued for stderr before new ones are dropped
  uint32_t max_plans = 0;                            // concurrent Plan calls; 0 = number of cores
  uint32_t max_queued_plans = 64;                    // Plan calls waiting for a slot before RESOURCE_EXHAUSTED
  // Plan calls one client (token, else IP address) may have running or queued; 0 = unlimited. Unset (-1):
  // max_plans + ceil(max_queued_plans / 2), so one client can fill every slot but only half the queue.
  int64_t max_plans_per_client = -1;
  uint64_t max_message_bytes = 64ull << 20;         // largest request accepted
  double max_plan_seconds = 600;                    // cap on PlanRequest.time_limit_s (0 there = this cap)
  std::string state_dir;                            // LLM cache and other persistent state; "" = none
  uint64_t scene_memory_budget_bytes = 8ull << 30;  // loaded scenes beyond it are evicted, least recently used first
  // Compiled missions' tables and their planners (distance fields, h_LTL tables): idle planners beyond it are
  // freed, least recently used first; mission tables and planners in use count but are never freed.
  uint64_t planner_memory_budget_bytes = 2ull << 30;
  // What one mission's planner may spend on h_LTL's per-state cost-to-go tables (|V| doubles per reachable
  // automaton state): a mission whose tables do not all fit gets none and searches on the label abstraction.
  uint64_t heuristic_table_budget_bytes = 256ull << 20;
  // What one mission's planner may spend on the distance fields of its room and floor levels (|V| * 16 bytes each):
  // a mission whose level fields do not all fit searches without those levels.
  uint64_t level_field_budget_bytes = 128ull << 20;
  uint32_t worker_threads = 4;  // threads for scene imports, compiles, renders and LLM calls
  // The shared workflow registry (workflow_registry.h) replicas behind one load balancer read: "" = none, every
  // scene and mission lives in this process only; else redis://[:password@]host:port[/db].
  std::string registry_url;
  // glibc malloc arenas (M_ARENA_MAX), set before any thread starts; 0 = glibc's default (8 per core). One arena
  // lets malloc_trim give every freed page back after a plan: memory freed on other threads' arenas (a cold
  // precomputation's field threads) otherwise stays resident.
  uint32_t malloc_arena_max = 1;
  // The LLM endpoint for TranslateMission / GenerateGuidance. llm.base_url empty = none configured: those
  // RPCs answer FAILED_PRECONDITION. The key (from --llm-api-key-file or OPENAI_API_KEY) is read at start.
  llm::LlmConfig llm;
  std::string llm_api_key_file;
  std::string llm_cache;  // as given: "none", a sqlite path or URL, redis://host:port[/db]; "" = default
  bool show_help = false;

  // Transport security and authentication (tls_credentials.h, auth_tokens.h).
  std::string tls_cert_file;             // PEM certificate chain; set with tls_key_file to serve TLS
  std::string tls_key_file;              // PEM private key (unencrypted)
  std::string tls_client_ca_file;        // PEM CA: clients must present a certificate it signed (mTLS)
  uint32_t tls_reload_interval_s = 60;   // the three files above are re-read this often (rotation)
  bool allow_insecure_remote = false;    // plaintext on a non-loopback address
  std::string auth_token_file;           // bearer tokens, one a line; "" = none
  std::vector<std::string> auth_tokens;  // from SGPLAN_AUTH_TOKENS (comma or newline separated)
  bool auth_public_health = true;        // health checks need no token
  bool auth_public_reflection = true;    // reflection needs no token

  // The optional HTTP door (http_door.h); "" = off.
  std::string http_listen;
  uint32_t http_max_connections = 16;
  uint32_t http_io_timeout_s = 10;
  uint32_t http_call_timeout_s = 300;
  bool http_public_metrics = true;

  // Request size limits (request_limits.h): RESOURCE_EXHAUSTED beyond them.
  uint64_t max_scene_nodes = 50'000'000;
  uint64_t max_scene_edges = 500'000'000;  // directed
  uint64_t max_scene_entities = 1'000'000;
  uint64_t max_formula_bytes = 64 * 1024;  // the compiler's own hard cap is also 64 KiB
  uint32_t max_automaton_states = 1 << 20;
  // Grid cells of a reference-grid import (all floors), checked from building.yaml before any map is decoded;
  // 0 = 4 x max_scene_nodes.
  uint64_t max_grid_cells = 0;
  // Client-supplied YAML (reference_guide_yaml, building.yaml): its size, the nodes a walk of it visits with
  // every alias expanded, and its alias uses.
  uint64_t max_yaml_bytes = 16ull << 20;
  uint64_t max_yaml_nodes = 2'000'000;
  uint64_t max_yaml_aliases = 100'000;
  uint64_t max_scene_file_bytes = 256ull << 20;  // each file a scene import reads (building.yaml, each map)
  // PlanRequest.start_position farther than this (metres, 3D) from the node it snaps to is INVALID_ARGUMENT:
  // a few robot footprints, well above any grid's cell size.
  double max_start_distance_m = 2.0;
};

// True when bearer tokens are configured (every non-public call then carries an accepted one).
inline bool AuthEnabled(const ServerConfig& config) {
  return !config.auth_token_file.empty() || !config.auth_tokens.empty();
}

// True when an LLM endpoint is configured.
inline bool LlmEnabled(const ServerConfig& config) { return !config.llm.base_url.empty(); }

// Reads the SGPLAN_* variables through `getenv`, then the flags in argv[1..]. Returns
// InvalidArgument naming the flag or variable on any problem.
absl::StatusOr<ServerConfig> ParseServerConfig(int argc, const char* const* argv, const char* (*getenv)(const char*));

// The --help text.
std::string ServerUsage(const char* program);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SERVER_CONFIG_H_
