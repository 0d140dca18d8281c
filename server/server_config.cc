#include "server/server_config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <thread>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "core/common/status_macros.h"
#include "server/auth_tokens.h"

namespace sgplan::server {
namespace {

// HOST:PORT with a non-empty host and a port in 0..65535 (0 = any free port).
absl::Status CheckListenAddress(absl::string_view address) {
  const size_t colon = address.rfind(':');
  uint32_t port = 0;
  if (colon == absl::string_view::npos || colon == 0 || !absl::SimpleAtoi(address.substr(colon + 1), &port) ||
      port > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("'", address, "' is not HOST:PORT (e.g. 127.0.0.1:50051)"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> CanonicalDirectory(absl::string_view path) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(std::filesystem::path(std::string(path)), error);
  if (error || !std::filesystem::is_directory(canonical, error)) {
    return absl::InvalidArgumentError(absl::StrCat("data root '", path, "' does not exist or is not a directory"));
  }
  return canonical.string();
}

template <typename Int>
absl::Status ParseCount(absl::string_view text, Int min, Int max, Int* out) {
  uint64_t value = 0;
  if (!absl::SimpleAtoi(text, &value) || value < static_cast<uint64_t>(min) || value > static_cast<uint64_t>(max)) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a whole number in ", min, "..", max));
  }
  *out = static_cast<Int>(value);
  return absl::OkStatus();
}

// One setting: its flag, its environment variable and how a text value is applied.
struct Option {
  const char* flag;
  const char* env;  // nullptr: flag only
  const char* value_name;
  const char* help;
  std::function<absl::Status(ServerConfig&, absl::string_view, bool from_env)> apply;
  const char* fallback_env = nullptr;  // read when `env` is unset (e.g. OPENAI_BASE_URL)
  bool boolean = false;                // `--flag` alone means true; `--flag=false` and env 0/1/true/false also work
  // An empty or blank value is an error rather than "unset": for settings whose absence opens the server.
  bool refuse_blank = false;
};

bool IsBlank(absl::string_view value) { return absl::StripAsciiWhitespace(value).empty(); }

absl::Status BlankSettingError(absl::string_view name) {
  return absl::InvalidArgumentError(
      absl::StrCat(name,
                   " is set but empty: refusing to start without the bearer tokens it was meant to give "
                   "(name a token file or tokens, or leave the setting out entirely to serve without tokens)"));
}

absl::Status ParseSeconds(absl::string_view text, double max, absl::Duration* out) {
  double seconds = 0;
  if (!absl::SimpleAtod(text, &seconds) || !(seconds > 0) || seconds > max) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a number of seconds in (0, ", max, "]"));
  }
  *out = absl::Seconds(seconds);
  return absl::OkStatus();
}

// "none", "sqlite:///abs.db", "redis://host:port[/db]" or a plain path (made absolute, sqlite).
absl::StatusOr<std::string> CacheUrlOf(absl::string_view value) {
  if (value == "none" || absl::StartsWith(value, "redis://")) return std::string(value);
  if (absl::StartsWith(value, "sqlite://")) {
    if (value.size() == std::string_view("sqlite://").size()) {
      return absl::InvalidArgumentError(absl::StrCat("'", value, "' lacks the database path"));
    }
    return std::string(value);
  }
  if (value.find("://") != absl::string_view::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", value, "' is not none, a sqlite path, sqlite:///PATH or redis://HOST:PORT[/DB]"));
  }
  std::error_code error;
  const std::filesystem::path path = std::filesystem::absolute(std::filesystem::path(std::string(value)), error);
  if (error) return absl::InvalidArgumentError(absl::StrCat("'", value, "' is not a usable path"));
  return absl::StrCat("sqlite://", path.string());
}

// The first line of the key file; its content never appears in an error.
absl::StatusOr<llm::SecretString> ReadKeyFile(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    return absl::InvalidArgumentError(absl::StrCat("'", path, "' cannot be read"));
  }
  const std::string key(absl::StripAsciiWhitespace(line));
  if (key.empty()) return absl::InvalidArgumentError(absl::StrCat("'", path, "' has an empty first line"));
  return llm::SecretString(key);
}

absl::Status ParseBool(absl::string_view text, bool* out) {
  if (text == "true" || text == "1" || text == "yes") {
    *out = true;
  } else if (text == "false" || text == "0" || text == "no") {
    *out = false;
  } else {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not true or false"));
  }
  return absl::OkStatus();
}

// Where the server listens and which directories LoadScene may read.
std::vector<Option> ListenAndDataRootOptions() {
  return {
      {"--listen", "SGPLAN_LISTEN", "HOST:PORT", "address to serve on (default 127.0.0.1:50051)",
       [](ServerConfig& c, absl::string_view v, bool) {
         SGPLAN_RETURN_IF_ERROR(CheckListenAddress(v));
         c.listen_address = std::string(v);
         return absl::OkStatus();
       }},
      {"--data-root", "SGPLAN_DATA_ROOTS", "DIR", "directory LoadScene paths may read; repeatable (env: a:b:c)",
       [](ServerConfig& c, absl::string_view v, bool from_env) {
         const std::vector<absl::string_view> roots =
             from_env ? absl::StrSplit(v, ':', absl::SkipEmpty()) : std::vector<absl::string_view>{v};
         for (absl::string_view root : roots) {
           SGPLAN_ASSIGN_OR_RETURN(std::string canonical, CanonicalDirectory(root));
           c.data_roots.push_back(std::move(canonical));
         }
         return absl::OkStatus();
       }},
  };
}

// Log level and the bound on log lines held while stderr is not drained.
std::vector<Option> LoggingOptions() {
  return {
      {"--log-level", "SGPLAN_LOG_LEVEL", "LEVEL", "debug, info, warning or error (default info)",
       [](ServerConfig& c, absl::string_view v, bool) {
         SGPLAN_ASSIGN_OR_RETURN(c.log_level, ParseLogLevel(v));
         return absl::OkStatus();
       }},
      {"--log-queue-lines", "SGPLAN_LOG_QUEUE_LINES", "N",
       "log lines held while stderr is not drained; beyond them lines are dropped and counted (default 10000)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 1, 1 << 24, &c.log_queue_lines);
       }},
  };
}

// How many Plan calls run or wait, per server and per client, and how large and long they may be.
std::vector<Option> PlanAdmissionOptions() {
  return {
      {"--max-plans", "SGPLAN_MAX_PLANS", "N", "Plan calls running at once (default: number of cores)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseCount<uint32_t>(v, 1, 4096, &c.max_plans); }},
      {"--max-queued-plans", "SGPLAN_MAX_QUEUED_PLANS", "N",
       "Plan calls waiting for a slot before RESOURCE_EXHAUSTED (default 64)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 0, 1 << 20, &c.max_queued_plans);
       }},
      {"--max-plans-per-client", "SGPLAN_MAX_PLANS_PER_CLIENT", "N",
       "Plan calls one client (bearer token, else IP address) may have running or queued; 0 = unlimited "
       "(default: max-plans + half of max-queued-plans)",
       [](ServerConfig& c, absl::string_view v, bool) {
         uint32_t value = 0;
         SGPLAN_RETURN_IF_ERROR(ParseCount<uint32_t>(v, 0, 1 << 21, &value));
         c.max_plans_per_client = value;
         return absl::OkStatus();
       }},
      {"--max-message-bytes", "SGPLAN_MAX_MESSAGE_BYTES", "N", "largest request accepted (default 64 MiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1024, 2047ull << 20, &c.max_message_bytes);
       }},
      {"--max-plan-seconds", "SGPLAN_MAX_PLAN_SECONDS", "S", "cap on a plan's time limit (default 600)",
       [](ServerConfig& c, absl::string_view v, bool) {
         double seconds = 0;
         if (!absl::SimpleAtod(v, &seconds) || !(seconds > 0) || seconds > 86400) {
           return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a number of seconds in (0, 86400]"));
         }
         c.max_plan_seconds = seconds;
         return absl::OkStatus();
       }},
  };
}

// The persistent state directory, memory budgets of scenes and planners, worker threads and malloc arenas.
std::vector<Option> StateAndResourceOptions() {
  return {
      {"--state-dir", "SGPLAN_STATE_DIR", "DIR", "persistent state such as the LLM response cache (default: none)",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.state_dir = std::string(v);
         return absl::OkStatus();
       }},
      {"--scene-memory-budget-bytes", "SGPLAN_SCENE_MEMORY_BUDGET_BYTES", "N",
       "memory for loaded scenes; least recently used ones are evicted beyond it (default 8 GiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1 << 20, 1ull << 50, &c.scene_memory_budget_bytes);
       }},
      {"--planner-memory-budget-bytes", "SGPLAN_PLANNER_MEMORY_BUDGET_BYTES", "N",
       "memory for compiled missions and their planners (distance fields, h_LTL tables); idle planners beyond it "
       "are freed, least recently used first (default 2 GiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 0, 1ull << 50, &c.planner_memory_budget_bytes);
       }},
      {"--heuristic-table-budget-bytes", "SGPLAN_HEURISTIC_TABLE_BUDGET_BYTES", "N",
       "memory one mission's planner may spend on exact per-automaton-state cost-to-go tables (|V| doubles each); "
       "states beyond it use a weaker heuristic (default 256 MiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 0, 1ull << 50, &c.heuristic_table_budget_bytes);
       }},
      {"--level-field-budget-bytes", "SGPLAN_LEVEL_FIELD_BUDGET_BYTES", "N",
       "memory one mission's planner may spend on its room and floor levels' distance fields (|V| * 16 bytes each); "
       "a mission whose level fields do not all fit searches without those levels (default 128 MiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 0, 1ull << 50, &c.level_field_budget_bytes);
       }},
      {"--worker-threads", "SGPLAN_WORKER_THREADS", "N",
       "threads for scene imports, compiles, renders and LLM calls (default 4)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseCount<uint32_t>(v, 1, 256, &c.worker_threads); }},
      {"--malloc-arena-max", "SGPLAN_MALLOC_ARENA_MAX", "N",
       "glibc malloc arenas; 1 returns a finished plan's memory to the system, 0 = glibc's default (default 1)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 0, 1024, &c.malloc_arena_max);
       }},
  };
}

// Which LLM endpoint and model to call and where its API key is.
std::vector<Option> LlmEndpointOptions() {
  return {
      {"--llm-base-url", "SGPLAN_LLM_BASE_URL", "URL",
       "OpenAI-compatible endpoint, e.g. https://api.openai.com/v1 (default: none, no LLM RPCs)",
       [](ServerConfig& c, absl::string_view v, bool) {
         if (!absl::StartsWith(v, "http://") && !absl::StartsWith(v, "https://")) {
           return absl::InvalidArgumentError(absl::StrCat("'", v, "' must start with http:// or https://"));
         }
         c.llm.base_url = std::string(v);
         return absl::OkStatus();
       },
       "OPENAI_BASE_URL"},
      {"--llm-model", "SGPLAN_LLM_MODEL", "NAME", "chat model (default gpt-4)",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.llm.model = std::string(v);
         return absl::OkStatus();
       }},
      {"--llm-api-key-file", "SGPLAN_LLM_API_KEY_FILE", "FILE",
       "file whose first line is the API key (else OPENAI_API_KEY; none for local servers)",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.llm_api_key_file = std::string(v);
         return absl::OkStatus();
       }},
  };
}

// The shared workflow registry and the LLM response cache.
std::vector<Option> RegistryAndCacheOptions() {
  return {
      {"--registry-url", "SGPLAN_REGISTRY_URL", "URL",
       "shared workflow registry of replicas behind one load balancer: none, or redis://HOST:PORT[/DB] "
       "(default: none, scenes and missions live in this process only)",
       [](ServerConfig& c, absl::string_view v, bool) {
         if (v == "none") {
           c.registry_url.clear();
           return absl::OkStatus();
         }
         if (!absl::StartsWith(v, "redis://")) {
           return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not none or redis://HOST:PORT[/DB]"));
         }
         c.registry_url = std::string(v);
         return absl::OkStatus();
       }},
      {"--llm-cache", "SGPLAN_LLM_CACHE", "CACHE",
       "response cache: none, a sqlite path, or redis://HOST:PORT[/DB] (default: STATE_DIR/llm_cache.db)",
       [](ServerConfig& c, absl::string_view v, bool) {
         SGPLAN_ASSIGN_OR_RETURN(c.llm_cache, CacheUrlOf(v));
         return absl::OkStatus();
       },
       "SGPLAN_LLM_CACHE_URL"},
  };
}

// LLM request timeouts, CA bundle, retries, concurrency and response/prompt limits.
std::vector<Option> LlmRequestOptions() {
  return {
      {"--llm-timeout-s", "SGPLAN_LLM_TIMEOUT_S", "S", "per HTTP attempt (default 120)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseSeconds(v, 3600, &c.llm.request_timeout); }},
      {"--llm-connect-timeout-s", "SGPLAN_LLM_CONNECT_TIMEOUT_S", "S", "TCP/TLS connect timeout (default 10)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseSeconds(v, 600, &c.llm.connect_timeout); }},
      {"--llm-ca-bundle", "SGPLAN_LLM_CA_BUNDLE", "FILE", "CA certificates for https endpoints (default: system)",
       [](ServerConfig& c, absl::string_view v, bool) {
         std::error_code error;
         if (!std::filesystem::is_regular_file(std::filesystem::path(std::string(v)), error)) {
           return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a readable file"));
         }
         c.llm.ca_bundle_path = std::string(v);
         return absl::OkStatus();
       }},
      {"--llm-max-attempts", "SGPLAN_LLM_MAX_ATTEMPTS", "N",
       "HTTP attempts per LLM request, with backoff on 429/5xx/timeouts (default 4)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseCount<int>(v, 1, 20, &c.llm.retry.max_attempts); }},
      {"--llm-translation-attempts", "SGPLAN_LLM_TRANSLATION_ATTEMPTS", "N",
       "formula candidates per translation before giving up (default 3)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<int>(v, 1, 10, &c.llm.translation_attempts);
       }},
      {"--llm-concurrency", "SGPLAN_LLM_CONCURRENCY", "N", "guidance requests in flight at once (default 4)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<int>(v, 1, 64, &c.llm.guidance_concurrency);
       }},
      {"--llm-max-response-bytes", "SGPLAN_LLM_MAX_RESPONSE_BYTES", "N",
       "largest LLM response body, as received and as decoded; beyond it RESOURCE_EXHAUSTED (default 4194304)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<int64_t>(v, llm::kMinMaxResponseBytes, llm::kMaxMaxResponseBytes, &c.llm.max_response_bytes);
       }},
      {"--llm-max-guidance-prompts", "SGPLAN_LLM_MAX_GUIDANCE_PROMPTS", "N",
       "prompts one GenerateGuidance call may send (rooms x automaton states); beyond it RESOURCE_EXHAUSTED, "
       "nothing sent (default 1024)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<int64_t>(v, 1, llm::kMaxMaxGuidancePrompts, &c.llm.max_guidance_prompts);
       }},
  };
}

// Transport security: server certificate and key, client CA (mTLS), reload interval, insecure remote.
std::vector<Option> TlsOptions() {
  return {
      {"--tls-cert", "SGPLAN_TLS_CERT", "FILE", "PEM certificate chain: serve TLS (with --tls-key)",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.tls_cert_file = std::string(v);
         return absl::OkStatus();
       }},
      {"--tls-key", "SGPLAN_TLS_KEY", "FILE", "PEM private key of --tls-cert",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.tls_key_file = std::string(v);
         return absl::OkStatus();
       }},
      {"--tls-client-ca", "SGPLAN_TLS_CLIENT_CA", "FILE", "require client certificates signed by this PEM CA (mTLS)",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.tls_client_ca_file = std::string(v);
         return absl::OkStatus();
       }},
      {"--tls-reload-interval-s", "SGPLAN_TLS_RELOAD_INTERVAL_S", "S",
       "re-read --tls-cert/--tls-key/--tls-client-ca this often; new handshakes use the new files (default 60)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 1, 86400, &c.tls_reload_interval_s);
       }},
      {"--allow-insecure-remote", "SGPLAN_ALLOW_INSECURE_REMOTE", "[=BOOL]",
       "allow plaintext on a non-loopback --listen address (default false)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseBool(v, &c.allow_insecure_remote); }, nullptr,
       true},
  };
}

// Bearer-token authentication and the RPCs exempt from it.
std::vector<Option> AuthOptions() {
  return {
      {"--auth-token-file", "SGPLAN_AUTH_TOKEN_FILE", "FILE",
       "accepted bearer tokens, one a line (blank and # lines ignored); re-read on SIGHUP; empty refused",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.auth_token_file = std::string(v);
         return absl::OkStatus();
       },
       nullptr, false, /*refuse_blank=*/true},
      {nullptr, "SGPLAN_AUTH_TOKENS", "TOKENS",
       "accepted bearer tokens, comma separated (environment only); empty refused",
       [](ServerConfig& c, absl::string_view v, bool) {
         SGPLAN_ASSIGN_OR_RETURN(c.auth_tokens, ParseTokens(v, "value", /*commas=*/true));
         return absl::OkStatus();
       },
       nullptr, false, /*refuse_blank=*/true},
      {"--auth-public-health", "SGPLAN_AUTH_PUBLIC_HEALTH", "[=BOOL]", "health checks need no token (default true)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseBool(v, &c.auth_public_health); }, nullptr, true},
      {"--auth-public-reflection", "SGPLAN_AUTH_PUBLIC_REFLECTION", "[=BOOL]",
       "server reflection needs no token (default true)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseBool(v, &c.auth_public_reflection); }, nullptr,
       true},
  };
}

// Request size limits on scenes, mission formulas and automata.
std::vector<Option> SceneAndMissionSizeOptions() {
  return {
      {"--max-scene-nodes", "SGPLAN_MAX_SCENE_NODES", "N", "largest scene accepted, in nodes (default 50000000)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1, 1ull << 40, &c.max_scene_nodes);
       }},
      {"--max-scene-edges", "SGPLAN_MAX_SCENE_EDGES", "N", "largest scene accepted, in directed edges (default 5e8)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 0, 1ull << 42, &c.max_scene_edges);
       }},
      {"--max-scene-entities", "SGPLAN_MAX_SCENE_ENTITIES", "N",
       "largest scene accepted, in floors+rooms+objects (default 1000000)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1, 1ull << 32, &c.max_scene_entities);
       }},
      {"--max-formula-bytes", "SGPLAN_MAX_FORMULA_BYTES", "N", "longest mission formula accepted (default 65536)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 16, 64 * 1024, &c.max_formula_bytes);
       }},
      {"--max-automaton-states", "SGPLAN_MAX_AUTOMATON_STATES", "N",
       "largest mission automaton kept, in states (default 1048576)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 2, 1u << 30, &c.max_automaton_states);
       }},
  };
}

// Limits on imported grids, YAML and scene files, and on how far a Plan start may snap.
std::vector<Option> ImportAndStartLimitOptions() {
  return {
      {"--max-grid-cells", "SGPLAN_MAX_GRID_CELLS", "N",
       "largest reference grid imported, in cells of all floors, refused before decoding a map "
       "(default 4 x max-scene-nodes)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1, 1ull << 40, &c.max_grid_cells);
       }},
      {"--max-yaml-bytes", "SGPLAN_MAX_YAML_BYTES", "N",
       "largest YAML text accepted (reference_guide_yaml, building.yaml) (default 16 MiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1024, 1ull << 31, &c.max_yaml_bytes);
       }},
      {"--max-yaml-nodes", "SGPLAN_MAX_YAML_NODES", "N",
       "nodes a YAML document may expand to, every alias counted at each use (default 2000000)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 16, 1ull << 34, &c.max_yaml_nodes);
       }},
      {"--max-yaml-aliases", "SGPLAN_MAX_YAML_ALIASES", "N", "alias uses a YAML document may make (default 100000)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 0, 1ull << 32, &c.max_yaml_aliases);
       }},
      {"--max-scene-file-bytes", "SGPLAN_MAX_SCENE_FILE_BYTES", "N",
       "largest file a scene import reads (building.yaml, each map) (default 256 MiB)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint64_t>(v, 1024, 1ull << 40, &c.max_scene_file_bytes);
       }},
      {"--max-start-distance-m", "SGPLAN_MAX_START_DISTANCE_M", "M",
       "farthest a Plan start_position may be from the node it snaps to, in metres (default 2)",
       [](ServerConfig& c, absl::string_view v, bool) {
         double metres = 0;
         if (!absl::SimpleAtod(v, &metres) || !(metres > 0) || metres > 1e6) {
           return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a distance in metres in (0, 1e6]"));
         }
         c.max_start_distance_m = metres;
         return absl::OkStatus();
       }},
  };
}

// The optional HTTP door (http_door.h).
std::vector<Option> HttpOptions() {
  return {
      {"--http-listen", "SGPLAN_HTTP_LISTEN", "HOST:PORT",
       "also serve /metrics, /healthz, /readyz and the unary RPCs as JSON (POST /v1/<Method>) over HTTP here; the "
       "--listen rules apply: loopback unless --tls-cert/--tls-key or --allow-insecure-remote (default off)",
       [](ServerConfig& c, absl::string_view v, bool) {
         c.http_listen = std::string(v);
         return absl::OkStatus();
       }},
      {"--http-max-connections", "SGPLAN_HTTP_MAX_CONNECTIONS", "N",
       "HTTP connections served at once (as many more may wait; beyond, 503) (default 16)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 1, 1024, &c.http_max_connections);
       }},
      {"--http-io-timeout-s", "SGPLAN_HTTP_IO_TIMEOUT_S", "S",
       "time to read an HTTP request and to write its answer (default 10)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 1, 3600, &c.http_io_timeout_s);
       }},
      {"--http-call-timeout-s", "SGPLAN_HTTP_CALL_TIMEOUT_S", "S", "deadline of each call made over HTTP (default 300)",
       [](ServerConfig& c, absl::string_view v, bool) {
         return ParseCount<uint32_t>(v, 1, 86400, &c.http_call_timeout_s);
       }},
      {"--http-public-metrics", "SGPLAN_HTTP_PUBLIC_METRICS", "[=BOOL]",
       "/metrics, /healthz and /readyz need no token (default true)",
       [](ServerConfig& c, absl::string_view v, bool) { return ParseBool(v, &c.http_public_metrics); }, nullptr, true},
  };
}

const std::vector<Option>& Options() {
  static const std::vector<Option> options = [] {
    std::vector<Option> all;
    for (std::vector<Option> (*group)() :
         {ListenAndDataRootOptions, LoggingOptions, PlanAdmissionOptions, StateAndResourceOptions, LlmEndpointOptions,
          RegistryAndCacheOptions, LlmRequestOptions, TlsOptions, AuthOptions, SceneAndMissionSizeOptions,
          ImportAndStartLimitOptions, HttpOptions}) {
      std::vector<Option> part = group();
      all.insert(all.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
    }
    return all;
  }();
  return options;
}

absl::Status Named(absl::string_view source, const absl::Status& status) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", status.message()));
}

// Key, cache default and a final consistency check, once every row is applied.
absl::Status FinishLlmSettings(const char* (*getenv)(const char*), ServerConfig& config) {
  if (!config.llm_api_key_file.empty()) {
    absl::StatusOr<llm::SecretString> key = ReadKeyFile(config.llm_api_key_file);
    if (!key.ok()) return Named("--llm-api-key-file", key.status());
    config.llm.api_key = *std::move(key);
  } else if (const char* key = getenv("OPENAI_API_KEY"); key != nullptr && *key != '\0') {
    config.llm.api_key = llm::SecretString(std::string(absl::StripAsciiWhitespace(key)));
  }
  if (config.llm_cache.empty()) {
    config.llm.cache_url = config.state_dir.empty() ? "" : absl::StrCat("sqlite://", config.state_dir, "/llm_cache.db");
  } else {
    config.llm.cache_url = config.llm_cache == "none" ? "" : config.llm_cache;
  }
  if (!LlmEnabled(config)) return absl::OkStatus();
  if (config.llm.model.empty()) return absl::InvalidArgumentError("--llm-model: the model name is empty");
  if (absl::Status s = llm::ValidateLlmConfig(config.llm); !s.ok()) return Named("LLM settings", s);
  return absl::OkStatus();
}

}  // namespace

std::string ServerUsage(const char* program) {
  std::string text = absl::StrCat(
      "Usage: ", program, " [flags]\n",
      "sgplan-server: the ScenePlanner gRPC service (optimal LTL mission planning on 3D scene graphs).\n\n",
      "Flags (each also read from the environment variable shown; flags win):\n");
  for (const Option& option : Options()) {
    const std::string left =
        absl::StrCat(option.flag != nullptr ? option.flag : "(env)", option.boolean ? "" : " ", option.value_name);
    absl::StrAppend(&text, "  ", left, std::string(left.size() < 26 ? 26 - left.size() : 1, ' '), option.help,
                    option.env ? absl::StrCat("  [", option.env,
                                              option.fallback_env ? absl::StrCat(" or ", option.fallback_env) : "", "]")
                               : "",
                    "\n");
  }
  absl::StrAppend(&text, "  --help                    print this text and exit\n");
  return text;
}

absl::StatusOr<ServerConfig> ParseServerConfig(int argc, const char* const* argv, const char* (*getenv)(const char*)) {
  ServerConfig config;
  for (const Option& option : Options()) {
    if (option.env == nullptr) continue;
    const char* name = option.env;
    const char* value = getenv(name);
    if ((value == nullptr || *value == '\0') && option.fallback_env != nullptr) {
      name = option.fallback_env;
      value = getenv(name);
    }
    if (value != nullptr && option.refuse_blank && IsBlank(value)) return BlankSettingError(name);
    if (value == nullptr || *value == '\0') continue;
    if (absl::Status s = option.apply(config, value, /*from_env=*/true); !s.ok()) return Named(name, s);
  }

  bool data_roots_from_flags = false;
  for (int i = 1; i < argc; ++i) {
    absl::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      config.show_help = true;
      continue;
    }
    absl::string_view value;
    bool has_inline_value = false;
    if (const size_t eq = arg.find('='); absl::StartsWith(arg, "--") && eq != absl::string_view::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_inline_value = true;
    }
    const Option* option = nullptr;
    for (const Option& candidate : Options()) {
      if (candidate.flag != nullptr && arg == candidate.flag) option = &candidate;
    }
    if (option == nullptr) return absl::InvalidArgumentError(absl::StrCat("unknown flag '", argv[i], "' (see --help)"));
    if (option->boolean && !has_inline_value) {
      value = "true";
    } else if (!has_inline_value) {
      if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat("flag ", arg, " needs a value"));
      value = argv[++i];
    }
    if (option->refuse_blank && IsBlank(value)) return BlankSettingError(option->flag);
    if (arg == "--data-root" && !data_roots_from_flags) {
      config.data_roots.clear();  // flags replace the environment's list
      data_roots_from_flags = true;
    }
    if (absl::Status s = option->apply(config, value, /*from_env=*/false); !s.ok()) return Named(option->flag, s);
  }
  if (config.max_plans == 0) config.max_plans = std::max(1u, std::thread::hardware_concurrency());
  if (config.max_grid_cells == 0) config.max_grid_cells = 4 * config.max_scene_nodes;
  if (config.max_plans_per_client < 0) {
    config.max_plans_per_client = int64_t{config.max_plans} + (int64_t{config.max_queued_plans} + 1) / 2;
  }
  SGPLAN_RETURN_IF_ERROR(FinishLlmSettings(getenv, config));
  return config;
}

}  // namespace sgplan::server
