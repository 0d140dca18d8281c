// sgplan-bench: the planner against its own plain-Dijkstra oracle, side by side, in the columns of the paper's
// Table IV (time to the first path, first cost / optimal cost, time to the proven optimum) plus expansions,
// preprocessing and peak RSS. Scenes: the paper's (../shared/data/paper-scenes; imported automaton and LLM guides)
// and generated buildings of growing size and growing |Q| (ordered, any-order and object-in-room missions). Every final
// cost is checked against the oracle: exit status 1 on any mismatch.
//
//   sgplan-bench [--scenes Allensville,Benevolence|none] [--configs ALL,NO_LLM,ASTAR] [--missions 1,2,3,4,5]
//                [--starts 0,1,2,3,4] [--generated-sizes 10000,100000,1000000] [--generated-goals 2,4,8]
//                [--generated-shapes seq,any,pairs]
//                [--time-limit SECONDS] [--w1 W] [--w2 W] [--decay F] [--paper-hltl] [--field-threads N]
//                [--no-scene-cache] [--no-walk] [--no-oracle] [--label-distances geodesic,euclidean]
//                [--hltl-budget-mib N] [--level-budget-mib N]
//                [--hard-missions all|none|Allensville:1,Benevolence:4] [--json FILE] [--data DIR]
//
// --hard-missions runs ../shared/data/paper-scenes/hard-missions.json (our own LTLf automaton of each formula) and
// also checks each cost against the file's independent optimum (0.5 %) and status. --no-oracle leaves our oracle out
// (costs are then checked against the file alone): the process then holds what a server holds for a mission — the
// scene, the planner, the search — so its peak RSS is one mission's, e.g.
//   sgplan-bench --scenes none --generated-sizes none --hard-missions Benevolence:4 --no-oracle
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "bench/support/flag_values.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/plan/start_cell.h"
#include "core/scene/generator.h"
#include "core/scene/grid_import.h"
#include "core/scene/labeling.h"
#include "tests/support/paper_mission.h"

namespace {

using sgplan::bench::FlagValues;
using sgplan::plan::MissionPlanner;
using sgplan::plan::PlannerConfig;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the calling thread: on a machine shared with other work, the figure wall time cannot give.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

// CPU time of the whole process (all threads), for multi-threaded preprocessing.
double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double PeakRssMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

struct Flags {
  std::vector<std::string> scenes = {"Allensville", "Benevolence"};
  std::vector<PlannerConfig> configs = {PlannerConfig::kAll, PlannerConfig::kNoLlm, PlannerConfig::kAStar};
  std::vector<int> missions = {1, 2, 3, 4, 5};
  std::vector<int> starts = {0, 1, 2, 3, 4};
  std::vector<uint64_t> generated_sizes = {10000, 100000, 1000000};
  std::vector<int> generated_goals = {2, 4, 8};
  std::vector<std::string> generated_shapes = {"seq", "any", "pairs"};  // see GeneratedFormula
  double time_limit_s = 120.0;
  double w1 = 10.0, w2 = 10.0, decay = 0.2;
  bool paper_hltl = false;    // h_LTL without its per-state fields, as in the paper
  int field_threads = 2;      // threads for distance fields and h_LTL's per-state fields
  int hltl_budget_mib = -1;   // h_LTL per-state fields' memory budget; -1: the planner's default
  int level_budget_mib = -1;  // room and floor levels' fields' memory budget; -1: the planner's default
  bool scene_cache = true;    // share scene-only distance fields between the missions of a scene
  bool walk = true;           // PlanOptions::walk_cost_to_go (off: every plan searches)
  bool oracle = true;         // run our plain-Dijkstra oracle beside every plan
  // h_LTL label distances to compare (one planner per mission and mode; configs get a "+euc" suffix).
  std::vector<sgplan::plan::LabelDistance> label_distances = {sgplan::plan::LabelDistance::kPerProposition};
  // hard-missions.json entries to run: {"all"}, {} (none) or "<scene>:<mission>" keys.
  std::vector<std::string> hard_missions = {"all"};
  std::string json_path;
  std::string data_dir = std::string(SGPLAN_SHARED_DIR) + "/data/paper-scenes";
};

// --scenes, --missions, --starts, --hard-missions and the generated buildings: comma-separated lists ("none":
// empty).
bool ParseLists(const FlagValues& flags, Flags* f) {
  if (auto scenes = flags.GetList("scenes")) f->scenes = *std::move(scenes);
  if (auto hard = flags.GetList("hard-missions")) f->hard_missions = *std::move(hard);
  if (!flags.GetIntList("missions", &f->missions) || !flags.GetIntList("starts", &f->starts) ||
      !flags.GetIntList("generated-sizes", &f->generated_sizes) ||
      !flags.GetIntList("generated-goals", &f->generated_goals)) {
    return false;
  }
  if (auto shapes = flags.GetList("generated-shapes")) {
    for (const std::string& shape : *shapes) {
      if (shape != "seq" && shape != "any" && shape != "pairs") {
        return flags.Invalid("generated-shapes", shape, "seq, any or pairs");
      }
    }
    f->generated_shapes = *std::move(shapes);
  }
  return true;
}

// --configs and --label-distances: names of the planner configurations and of h_LTL's label distances.
bool ParseModes(const FlagValues& flags, Flags* f) {
  if (auto configs = flags.GetList("configs")) {
    f->configs.clear();
    for (const std::string& s : *configs) {
      auto c = sgplan::plan::ParsePlannerConfig(s);
      if (!c.ok()) return flags.Error("configs", c.status().ToString());
      f->configs.push_back(*c);
    }
  }
  if (auto modes = flags.GetList("label-distances")) {
    f->label_distances.clear();
    for (const std::string& s : *modes) {
      if (s == "geodesic") {
        f->label_distances.push_back(sgplan::plan::LabelDistance::kPerProposition);
      } else if (s == "euclidean") {
        f->label_distances.push_back(sgplan::plan::LabelDistance::kEuclidean);
      } else {
        return flags.Invalid("label-distances", s, "geodesic or euclidean");
      }
    }
  }
  return true;
}

// The search's numbers: time limit, weights and their decay, the budgets of h_LTL's tables and of the levels'
// fields, field threads.
bool ParseNumbers(const FlagValues& flags, Flags* f) {
  return flags.GetDouble("time-limit", &f->time_limit_s, "a non-negative number", [](double s) { return s >= 0; }) &&
         flags.GetDouble("w1", &f->w1, "a number >= 1", [](double w) { return w >= 1.0; }) &&
         flags.GetDouble("w2", &f->w2, "a number >= 1", [](double w) { return w >= 1.0; }) &&
         flags.GetDouble("decay", &f->decay, "in (0, 1)", [](double d) { return d > 0.0 && d < 1.0; }) &&
         flags.GetInt("hltl-budget-mib", &f->hltl_budget_mib, "an integer >= 0", [](int n) { return n >= 0; }) &&
         flags.GetInt("level-budget-mib", &f->level_budget_mib, "an integer >= 0", [](int n) { return n >= 0; }) &&
         flags.GetInt("field-threads", &f->field_threads, "an integer >= 1", [](int n) { return n >= 1; });
}

bool ParseFlags(int argc, char** argv, Flags* f) {
  const std::optional<FlagValues> flags =
      FlagValues::Parse("sgplan-bench", argc, argv,
                        {"scenes", "configs", "missions", "starts", "generated-sizes", "generated-goals",
                         "generated-shapes", "time-limit", "w1", "w2", "decay", "field-threads", "label-distances",
                         "hltl-budget-mib", "level-budget-mib", "hard-missions", "json", "data"},
                        {"paper-hltl", "no-scene-cache", "no-walk", "no-oracle"});
  if (!flags) return false;
  if (flags->Has("paper-hltl")) f->paper_hltl = true;
  if (flags->Has("no-scene-cache")) f->scene_cache = false;
  if (flags->Has("no-walk")) f->walk = false;
  if (flags->Has("no-oracle")) f->oracle = false;
  flags->GetString("json", &f->json_path);
  flags->GetString("data", &f->data_dir);
  return ParseLists(*flags, f) && ParseModes(*flags, f) && ParseNumbers(*flags, f);
}

// One (scene, mission, start, config) row.
struct Row {
  std::string scene, mission, config;
  int start = 0;
  size_t nodes = 0;
  uint32_t num_q = 0;
  double import_s = 0, mission_s = 0;  // scene import (shared by the scene's missions); per-mission preprocessing
  // mission_s in parts: compile (mission files / formula to DFA), labels, and Create()'s fields and h_LTL.
  double compile_s = 0, labels_s = 0, fields_s = 0, ltl_s = 0;
  bool feasible = false;
  double h_start = 0;
  double oracle_s = 0, oracle_cost = 0, oracle_cpu_s = 0, plan_cpu_s = 0;
  uint64_t oracle_settled = 0;
  std::string status;
  double first_s = 0, first_cost = 0, final_s = 0, final_cost = 0;
  uint64_t first_expansions = 0, expansions = 0;
  double search_mib = 0, rss_mib = 0;
  bool match = true;
  bool checked = true;              // false: neither our oracle nor the file gave a cost to check against (--no-oracle)
  std::optional<double> file_cost;  // an independent program's optimum (hard-missions.json), when known
};

// What an independent program found for one start (hard-missions.json): checked beside our own oracle.
using ExpectedRuns = std::map<int, sgplan::plan::HardMissionRun>;

// Whether our outcome agrees with the independent one: same status, and the optimum within 0.5 % (the exact
// inflation shape moves a few boundary cells, README).
bool AgreesWithFile(const Row& r, const sgplan::plan::HardMissionRun& expected) {
  if (expected.status == "ok") {
    return r.status == "OPTIMAL" && expected.optimal_cost &&
           std::abs(r.final_cost - *expected.optimal_cost) <= 0.005 * *expected.optimal_cost;
  }
  return r.status == "INFEASIBLE";
}

// A JSON number; null for inf / NaN, which JSON cannot spell.
std::string Num(double x) { return std::isfinite(x) ? absl::StrCat(x) : std::string("null"); }

std::string Json(const Row& r) {
  return absl::StrCat(
      "{\"scene\":\"", r.scene, "\",\"mission\":\"", r.mission, "\",\"start\":", r.start, ",\"config\":\"", r.config,
      "\",\"nodes\":", r.nodes, ",\"num_q\":", r.num_q, ",\"import_s\":", Num(r.import_s),
      ",\"mission_s\":", Num(r.mission_s), ",\"compile_s\":", Num(r.compile_s), ",\"labels_s\":", Num(r.labels_s),
      ",\"fields_s\":", Num(r.fields_s), ",\"ltl_s\":", Num(r.ltl_s), ",\"feasible\":", r.feasible ? "true" : "false",
      ",\"oracle_s\":", Num(r.oracle_s), ",\"oracle_cost\":", Num(r.oracle_cost), ",\"h_start\":", Num(r.h_start),
      ",\"oracle_cpu_s\":", Num(r.oracle_cpu_s), ",\"plan_cpu_s\":", Num(r.plan_cpu_s),
      ",\"oracle_settled\":", r.oracle_settled, ",\"status\":\"", r.status, "\",\"first_s\":", Num(r.first_s),
      ",\"first_cost\":", Num(r.first_cost), ",\"final_s\":", Num(r.final_s), ",\"final_cost\":", Num(r.final_cost),
      ",\"first_expansions\":", r.first_expansions, ",\"expansions\":", r.expansions,
      ",\"search_mib\":", Num(r.search_mib), ",\"peak_rss_mib\":", Num(r.rss_mib),
      ",\"file_cost\":", r.file_cost ? Num(*r.file_cost) : std::string("null"),
      ",\"match\":", r.match ? "true" : "false", "}");
}

double Max(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

// Summary group of a row: the scene, with the hard missions apart from the paper's (mission "h<n>").
std::string GroupName(const Row& r) { return r.mission.starts_with("h") ? r.scene + " (hard)" : r.scene; }

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Preprocessing of one mission, by phase (wall seconds).
struct Prep {
  double import_s = 0, compile_s = 0, labels_s = 0, create_s = 0;
  sgplan::plan::PreprocessStats stats;
};

class Bench {
 public:
  explicit Bench(const Flags& flags) : flags_(flags) {
    if (!flags.json_path.empty()) json_.open(flags.json_path);
    std::printf("%-12s %-4s %-2s %-7s %8s %3s | %9s %9s %8s | %-10s %9s %7s %9s %10s %10s %9s %8s %6s | %7s %7s\n",
                "scene", "mis", "st", "config", "nodes", "|Q|", "prep_s", "oracle_ms", "settled", "status", "first_ms",
                "1st/opt", "opt_ms", "exp_first", "exp_total", "opt/orcl", "cpu_rat", "match", "srchMiB", "rssMiB");
  }

  // Runs every start and config of one mission; false on a cost mismatch.
  void RunMission(const sgplan::scene::SceneGraph& scene, const std::string& scene_name, const std::string& mission,
                  MissionPlanner& planner, const Prep& prep,
                  const std::vector<std::pair<int, std::optional<sgplan::scene::NodeIndex>>>& starts,
                  const std::string& config_suffix = "", const ExpectedRuns& expected = {}) {
    for (const auto& [si, start] : starts) {
      Row base;
      base.scene = scene_name;
      base.mission = mission;
      base.start = si;
      base.nodes = scene.num_nodes();
      base.num_q = planner.automaton().num_states;
      base.import_s = prep.import_s;
      base.mission_s = prep.compile_s + prep.labels_s + prep.create_s;
      base.compile_s = prep.compile_s;
      base.labels_s = prep.labels_s;
      base.fields_s = prep.stats.create_fields_seconds;
      base.ltl_s = prep.stats.ltl_seconds;
      const auto file = expected.find(si);
      if (!start) {
        std::printf("%-12s %-4s %-2d start not free (inside the inflated obstacles): skipped\n", scene_name.c_str(),
                    mission.c_str(), si);
        if (file != expected.end() && file->second.status != "start not free") {
          std::printf("  MISMATCH: the independent program planned from this start (%s)\n",
                      file->second.status.c_str());
          ++mismatches_;
        }
        continue;
      }
      if (file != expected.end()) base.file_cost = file->second.optimal_cost;
      const double c0 = ThreadCpuSeconds();
      const sgplan::plan::OracleResult oracle =
          flags_.oracle ? planner.SolveWithOracle(*start) : FileOracle(file, expected);
      base.oracle_cpu_s = flags_.oracle ? ThreadCpuSeconds() - c0 : 0.0;  // 0: no CPU ratio printed
      {
        const auto& a = planner.automaton();
        base.h_start = planner.ltl_heuristic().NodeValue(*start, a.Next(a.initial, planner.graph().node_label[*start]));
      }
      base.feasible = oracle.feasible;
      base.oracle_s = oracle.seconds;
      base.oracle_cost = oracle.cost;
      base.oracle_settled = oracle.settled;
      for (PlannerConfig config : flags_.configs) {
        Row r = base;
        r.config = absl::StrCat(sgplan::plan::PlannerConfigName(config), config_suffix);
        sgplan::plan::PlanOptions opt;
        opt.config = config;
        opt.w1 = flags_.w1;
        opt.w2 = flags_.w2;
        opt.w1_decay = opt.w2_decay = flags_.decay;
        opt.walk_cost_to_go = flags_.walk;
        bool have_first = false;
        const double c1 = ThreadCpuSeconds();
        const sgplan::common::Interrupt time_limit(nullptr, flags_.time_limit_s);
        auto outcome = planner.Plan(
            *start, opt,
            [&](const sgplan::plan::PlanUpdate& u) {
              if (have_first) return;
              have_first = true;
              r.first_s = u.elapsed_s;
              r.first_cost = u.cost;
              r.first_expansions = u.stats.expansions;
            },
            &time_limit);
        r.plan_cpu_s = ThreadCpuSeconds() - c1;
        if (!outcome.ok()) {
          std::fprintf(stderr, "%s mission %s start %d: %s\n", scene_name.c_str(), mission.c_str(), si,
                       outcome.status().ToString().c_str());
          r.match = false;
        } else {
          r.status = std::string(sgplan::search::SearchStatusName(outcome->status));
          r.expansions = outcome->stats.expansions;
          r.search_mib = outcome->stats.memory_bytes / 1048576.0;
          r.final_s = outcome->has_solution ? outcome->stats.elapsed_s : outcome->stats.elapsed_s;
          r.final_cost = outcome->has_solution ? outcome->best.cost : 0.0;
          if (!flags_.oracle) {
            r.checked = file != expected.end();  // checked below against the file, else not at all
          } else if (oracle.feasible) {
            r.match = outcome->status == sgplan::search::SearchStatus::kOptimal &&
                      std::abs(r.final_cost - oracle.cost) <= 1e-9 * oracle.cost;
          } else {
            r.match = outcome->status == sgplan::search::SearchStatus::kInfeasible;
          }
          if (file != expected.end() && !AgreesWithFile(r, file->second)) {
            std::printf("  MISMATCH against %s: the independent program found %s %s\n", "hard-missions.json",
                        file->second.status.c_str(),
                        file->second.optimal_cost ? absl::StrCat(*file->second.optimal_cost).c_str() : "");
            r.match = false;
          }
        }
        r.rss_mib = PeakRssMib();
        if (!r.match) ++mismatches_;
        Print(r);
        rows_.push_back(r);
      }
    }
  }

  // Without our oracle: the file's outcome in its place (feasible and cost; no time, no settled states).
  static sgplan::plan::OracleResult FileOracle(ExpectedRuns::const_iterator file, const ExpectedRuns& expected) {
    sgplan::plan::OracleResult out;
    if (file == expected.end()) return out;
    out.feasible = file->second.status == "ok" && file->second.optimal_cost.has_value();
    if (out.feasible) out.cost = *file->second.optimal_cost;
    return out;
  }

  void Print(const Row& r) {
    const double ratio = r.oracle_s > 0 ? r.final_s / r.oracle_s : 0.0;
    std::printf(
        "%-12s %-4s %-2d %-7s %8zu %3u | %9.3f %9.1f %8llu | %-10s %9.2f %7.4f %9.1f %10llu %10llu %9.3f %8.3f %6s | "
        "%7.1f "
        "%7.0f\n",
        r.scene.c_str(), r.mission.c_str(), r.start, r.config.c_str(), r.nodes, r.num_q, r.import_s + r.mission_s,
        r.oracle_s * 1e3, static_cast<unsigned long long>(r.oracle_settled), r.status.c_str(), r.first_s * 1e3,
        r.feasible && r.final_cost > 0 ? r.first_cost / r.final_cost : 0.0, r.final_s * 1e3,
        static_cast<unsigned long long>(r.first_expansions), static_cast<unsigned long long>(r.expansions), ratio,
        r.oracle_cpu_s > 0 ? r.plan_cpu_s / r.oracle_cpu_s : 0.0,
        !r.match    ? "MISMATCH"
        : r.checked ? "ok"
                    : "-",
        r.search_mib, r.rss_mib);
    std::fflush(stdout);
    if (json_.is_open()) json_ << Json(r) << "\n";
  }

  void Summary() {
    std::printf(
        "\nMedians over solvable (mission, start), per scene and configuration; 'worst' columns: the largest\n"
        "first-path time, optimum/oracle time ratio and expansions/oracle-settled ratio of the group:\n");
    std::printf("%-22s %-7s %5s %9s %10s %9s %9s %9s %10s %9s %9s | %8s %8s %8s %8s %8s | %6s %9s %9s %9s %9s\n",
                "scene", "config", "runs", "prep_s", "first_ms", "1st/opt", "opt_ms", "oracle_ms", "exp_first",
                "opt/orcl", "cpu_rat", "import_s", "compile", "labels", "fields", "h_LTL", "h0/opt", "exp/setl",
                "wst_1stms", "wst_ratio", "wst_exp/s");
    std::map<std::pair<std::string, std::string>, std::vector<const Row*>> groups;
    for (const Row& r : rows_) {
      if (r.feasible) groups[{GroupName(r), r.config}].push_back(&r);
    }
    for (const auto& [key, rows] : groups) {
      std::vector<double> prep, first, ratio1, opt, orc, exp1, rel, cpu, imp, comp, lab, fld, ltl, tight, exp_rel;
      for (const Row* r : rows) {
        prep.push_back(r->import_s + r->mission_s);
        imp.push_back(r->import_s);
        comp.push_back(r->compile_s);
        lab.push_back(r->labels_s);
        fld.push_back(r->fields_s);
        ltl.push_back(r->ltl_s);
        first.push_back(r->first_s * 1e3);
        ratio1.push_back(r->final_cost > 0 ? r->first_cost / r->final_cost : 1.0);
        opt.push_back(r->final_s * 1e3);
        orc.push_back(r->oracle_s * 1e3);
        exp1.push_back(static_cast<double>(r->first_expansions));
        rel.push_back(r->oracle_s > 0 ? r->final_s / r->oracle_s : 0.0);
        cpu.push_back(r->oracle_cpu_s > 0 ? r->plan_cpu_s / r->oracle_cpu_s : 0.0);
        tight.push_back(r->oracle_cost > 0 ? r->h_start / r->oracle_cost : 1.0);
        exp_rel.push_back(r->oracle_settled > 0 ? static_cast<double>(r->expansions) / r->oracle_settled : 0.0);
      }
      std::printf(
          "%-22s %-7s %5zu %9.3f %10.2f %9.4f %9.1f %9.1f %10.0f %9.3f %9.3f | %8.3f %8.3f %8.3f %8.3f %8.3f | %6.3f "
          "%9.3f %9.2f %9.3f %9.3f\n",
          key.first.c_str(), key.second.c_str(), rows.size(), Median(prep), Median(first), Median(ratio1), Median(opt),
          Median(orc), Median(exp1), Median(rel), Median(cpu), Median(imp), Median(comp), Median(lab), Median(fld),
          Median(ltl), Median(tight), Median(exp_rel), Max(first), Max(rel), Max(exp_rel));
    }
    std::printf("peak RSS %.0f MiB; %d cost mismatches against %s\n", PeakRssMib(), mismatches_,
                flags_.oracle ? "the oracle" : "hard-missions.json (no oracle)");
  }

  int mismatches() const { return mismatches_; }

 private:
  const Flags& flags_;
  std::ofstream json_;
  std::vector<Row> rows_;
  int mismatches_ = 0;
};

sgplan::plan::MissionPlannerOptions PlannerOptions(const Flags& flags, sgplan::plan::SceneFieldCache* cache,
                                                   sgplan::plan::LabelDistance mode) {
  sgplan::plan::MissionPlannerOptions o;
  o.label_distance = mode;
  o.scene_cache = flags.scene_cache ? cache : nullptr;
  o.ltl.product_fields = !flags.paper_hltl;
  o.field_threads = flags.field_threads;
  if (flags.hltl_budget_mib >= 0) o.ltl.product_fields_max_bytes = static_cast<size_t>(flags.hltl_budget_mib) << 20;
  if (flags.level_budget_mib >= 0) o.level_fields_max_bytes = static_cast<size_t>(flags.level_budget_mib) << 20;
  o.ltl.threads = flags.field_threads;
  return o;
}

[[noreturn]] void Fail(const absl::Status& status) {
  std::fprintf(stderr, "sgplan-bench: %s\n", status.ToString().c_str());
  std::exit(2);
}

// Labels the scene, builds the planner and prints the preprocessing breakdown (exits on an error). `labeling`
// must outlive the planner; prep->import_s and prep->compile_s are the caller's.
std::unique_ptr<MissionPlanner> BuildPlanner(const Flags& flags, const sgplan::scene::SceneGraph& scene,
                                             const std::string& what,
                                             const std::vector<sgplan::scene::Proposition>& scene_props,
                                             const std::vector<std::string>& props, const sgplan::ltl::Dfa& dfa,
                                             const sgplan::guide::GuideTable* guide,
                                             sgplan::plan::SceneFieldCache* cache, sgplan::plan::LabelDistance mode,
                                             sgplan::scene::Labeling* labeling, Prep* prep) {
  const auto t0 = Clock::now();
  const double cpu0 = ProcessCpuSeconds();
  auto labels = sgplan::scene::ComputeLabeling(scene, scene_props);
  if (!labels.ok()) Fail(labels.status());
  *labeling = *std::move(labels);
  prep->labels_s = Since(t0);
  const auto t1 = Clock::now();
  auto planner = MissionPlanner::Create(scene, *labeling, props, dfa, guide, PlannerOptions(flags, cache, mode));
  if (!planner.ok()) Fail(planner.status());
  prep->create_s = Since(t1);
  prep->stats = (*planner)->preprocess_stats();
  const auto& st = prep->stats;
  std::printf(
      "%s: import %.3f s, mission %.3f s = compile %.3f + labels %.3f + create %.3f (tables %.3f, fields %.3f, "
      "h_LTL %.3f of which per-state %.3f, h_LLM %.3f); CPU %.3f s after compile; %zu distance fields (%zu from the "
      "scene cache), %zu h_LTL per-state fields, %zu active labels, %.0f MiB%s\n",
      what.c_str(), prep->import_s, prep->compile_s + prep->labels_s + prep->create_s, prep->compile_s, prep->labels_s,
      prep->create_s, st.tables_seconds, st.create_fields_seconds, st.ltl_seconds, st.ltl_product_seconds,
      st.llm_seconds, ProcessCpuSeconds() - cpu0, st.fields_computed, st.fields_from_cache, st.ltl_product_fields,
      st.active_labels, st.memory_bytes / 1048576.0,
      st.level_fields_left_out > 0
          ? absl::StrCat("; room and floor levels left out (", st.level_fields_left_out, " fields over their budget)")
                .c_str()
          : "");
  return *std::move(planner);
}

// One imported paper scene: its start nodes and its scene-field cache (one per scene, as a server keeps it).
struct ImportedScene {
  sgplan::scene::SceneGraph scene;
  double import_s = 0;
  std::vector<std::pair<int, std::optional<sgplan::scene::NodeIndex>>> starts;  // flags.starts; nullopt: not free
  sgplan::plan::SceneFieldCache cache;
};

// Imports <data>/<name> with `radii`; nullptr (after a message) when the shared paper-scene data is absent.
std::unique_ptr<ImportedScene> ImportPaperScene(const Flags& flags, const std::string& name,
                                                sgplan::plan::PaperRadii radii) {
  const std::string dir = flags.data_dir + "/" + name;
  if (!std::filesystem::exists(dir + "/building.yaml")) {
    std::printf("%s: skipped: %s/building.yaml not found (the shared paper-scene data is absent)\n", name.c_str(),
                dir.c_str());
    return nullptr;
  }
  const auto t0 = Clock::now();
  const double cpu0 = ProcessCpuSeconds();
  auto scene = sgplan::scene::ImportReferenceGrid(dir, {radii.robot_radius, radii.reach_distance});
  if (!scene.ok()) Fail(scene.status());
  auto out = std::make_unique<ImportedScene>();
  out->scene = *std::move(scene);
  out->import_s = Since(t0);
  std::printf("%s: import %.3f s (CPU %.3f s), %zu nodes (robot radius %.2f m, reach %.2f m)\n", name.c_str(),
              out->import_s, ProcessCpuSeconds() - cpu0, out->scene.num_nodes(), radii.robot_radius,
              radii.reach_distance);
  auto cells = sgplan::plan::LoadPaperStarts(dir + "/initial_positions.yaml");
  if (!cells.ok()) Fail(cells.status());
  for (int si : flags.starts) {
    if (si < 0 || si >= static_cast<int>(cells->size())) continue;
    const auto& c = (*cells)[si];
    auto node = sgplan::plan::ResolveStartCell(out->scene, c[0], c[1], static_cast<uint64_t>(c[2]));
    out->starts.push_back({si, node.ok() ? std::optional(*node) : std::nullopt});
  }
  return out;
}

void RunPaperScene(Bench& bench, const Flags& flags, const std::string& name) {
  const std::unique_ptr<ImportedScene> imported = ImportPaperScene(flags, name, sgplan::plan::PaperRadiiFor(name));
  if (!imported) return;
  const std::string dir = flags.data_dir + "/" + name;
  for (int m : flags.missions) {
    const std::string mdir = absl::StrCat(dir, "/missions/", m);
    if (!std::filesystem::exists(mdir)) continue;
    Prep prep;
    prep.import_s = imported->import_s;
    const auto t1 = Clock::now();
    auto mission = sgplan::plan::LoadPaperMission(mdir, m);
    if (!mission.ok()) Fail(mission.status());
    prep.compile_s = Since(t1);
    for (sgplan::plan::LabelDistance mode : flags.label_distances) {
      const std::string suffix = mode == sgplan::plan::LabelDistance::kEuclidean ? "+euc" : "";
      sgplan::scene::Labeling labeling;
      auto planner = BuildPlanner(flags, imported->scene, absl::StrCat(name, " mission ", m, suffix),
                                  mission->scene_propositions, mission->propositions, mission->hoa_dfa, &mission->guide,
                                  &imported->cache, mode, &labeling, &prep);
      bench.RunMission(imported->scene, name, std::to_string(m), *planner, prep, imported->starts, suffix);
    }
  }
}

bool HardMissionSelected(const Flags& flags, const sgplan::plan::HardMission& m) {
  const std::string key = absl::StrCat(m.scene, ":", m.mission);
  for (const std::string& s : flags.hard_missions) {
    if (s == "all" || s == key) return true;
  }
  return false;
}

// The formula's atoms as scene propositions (each object's reach at `reach_distance`; <= 0: the scene's default).
std::vector<sgplan::scene::Proposition> HardMissionPropositions(const std::vector<std::string>& atoms,
                                                                double reach_distance) {
  std::vector<sgplan::scene::Proposition> out;
  for (const std::string& text : atoms) {
    auto prop = sgplan::scene::ParseProposition(text);
    if (!prop.ok()) Fail(prop.status());
    if (prop->kind == sgplan::scene::PropositionKind::kReachObject && reach_distance > 0) {
      prop->reach_distance = reach_distance;
    }
    out.push_back(*prop);
  }
  return out;
}

// hard-missions.json: each formula through our own LTLf -> DFA, no LLM guide; every cost checked against our
// oracle and the file's independent optimum.
void RunHardMissions(Bench& bench, const Flags& flags) {
  if (flags.hard_missions.empty()) return;
  const std::string path = flags.data_dir + "/hard-missions.json";
  if (!std::filesystem::exists(path)) {
    std::printf("hard missions: skipped: %s not found (the shared paper-scene data is absent)\n", path.c_str());
    return;
  }
  auto missions = sgplan::plan::LoadHardMissions(path);
  if (!missions.ok()) Fail(missions.status());
  std::map<std::string, std::unique_ptr<ImportedScene>> scenes;  // by scene and radii
  for (const sgplan::plan::HardMission& m : *missions) {
    if (!HardMissionSelected(flags, m)) continue;
    std::unique_ptr<ImportedScene>& imported =
        scenes[absl::StrCat(m.scene, "/", m.radii.robot_radius, "/", m.radii.reach_distance)];
    if (!imported) imported = ImportPaperScene(flags, m.scene, m.radii);
    if (!imported) return;
    Prep prep;
    prep.import_s = imported->import_s;
    const auto t1 = Clock::now();
    sgplan::ltl::FormulaStore store;
    auto compiled = sgplan::ltl::CompileMission(store, sgplan::ltl::Syntax::kInfix, m.formula_infix);
    if (!compiled.ok()) Fail(compiled.status());
    prep.compile_s = Since(t1);
    const std::vector<std::string>& atoms = compiled->dfa.propositions();
    const std::string name = absl::StrCat("h", m.mission);
    std::printf("%s hard mission %d (%s): |Q| = %u\n", m.scene.c_str(), m.mission, m.shape.c_str(),
                compiled->dfa.num_states());
    ExpectedRuns expected;
    for (const sgplan::plan::HardMissionRun& run : m.runs) expected[run.start] = run;
    for (sgplan::plan::LabelDistance mode : flags.label_distances) {
      const std::string suffix = mode == sgplan::plan::LabelDistance::kEuclidean ? "+euc" : "";
      sgplan::scene::Labeling labeling;
      auto planner = BuildPlanner(flags, imported->scene, absl::StrCat(m.scene, " hard mission ", m.mission, suffix),
                                  HardMissionPropositions(atoms, m.radii.reach_distance), atoms, compiled->dfa, nullptr,
                                  &imported->cache, mode, &labeling, &prep);
      bench.RunMission(imported->scene, m.scene, name, *planner, prep, imported->starts, suffix, expected);
    }
  }
}

// A generated mission over k objects spread through the building, in INFIX over their atoms: "seq" visits them
// in order (|Q| = k + 1), "any" in any order (2^k states), "pairs" reaches k/2 of them any order, each while
// inside its own room (an object-in-room pair that must hold on one cell).
std::string GeneratedFormula(const sgplan::scene::SceneGraph& scene, const std::string& shape, int k) {
  const auto objects = scene.objects();
  auto object = [&](int i) { return objects[(static_cast<size_t>(i) * 7919 + 13) % objects.size()]; };
  auto reach = [&](int i) { return absl::StrCat("reach(object_", scene.entity(object(i)).id, ")"); };
  if (shape == "seq") {
    std::string formula = absl::StrCat("F ", reach(k - 1));
    for (int i = k - 2; i >= 0; --i) formula = absl::StrCat("F(", reach(i), " & ", formula, ")");
    return formula;
  }
  std::vector<std::string> goals;
  if (shape == "any") {
    for (int i = 0; i < k; ++i) goals.push_back(absl::StrCat("F ", reach(i)));
  } else {
    for (int i = 0; i < std::max(1, k / 2); ++i) {
      const auto room = scene.entity(object(i)).parent;
      goals.push_back(room == sgplan::scene::kNoEntity
                          ? absl::StrCat("F ", reach(i))
                          : absl::StrCat("F(", reach(i), " & enter(room_", scene.entity(room).id, "))"));
    }
  }
  return absl::StrJoin(goals, " & ");
}

// Generated building of about `size` nodes; missions of every shape in flags.generated_shapes and size in
// flags.generated_goals.
void RunGenerated(Bench& bench, const Flags& flags, uint64_t size) {
  const int floors = size >= 1000000 ? 3 : 2;
  const auto t0 = Clock::now();
  auto scene = sgplan::scene::GenerateBuilding(sgplan::scene::GeneratorParams::ForNodeCount(size, floors, 7));
  if (!scene.ok()) Fail(scene.status());
  const double import_s = Since(t0);
  const std::string name = absl::StrCat("gen-", size);
  std::vector<std::pair<int, std::optional<sgplan::scene::NodeIndex>>> starts;
  for (int si : flags.starts) {
    starts.push_back({si, static_cast<sgplan::scene::NodeIndex>((scene->num_nodes() - 1) * (2 * si + 1) / 10)});
  }
  sgplan::plan::SceneFieldCache cache;
  for (const std::string& shape : flags.generated_shapes) {
    for (int k : flags.generated_goals) {
      if (k < 1 || static_cast<size_t>(k) > scene->objects().size()) continue;
      Prep prep;
      prep.import_s = import_s;
      const auto t1 = Clock::now();
      sgplan::ltl::FormulaStore store;
      auto compiled =
          sgplan::ltl::CompileMission(store, sgplan::ltl::Syntax::kInfix, GeneratedFormula(*scene, shape, k));
      if (!compiled.ok()) Fail(compiled.status());
      const std::vector<std::string>& atoms = compiled->dfa.propositions();
      prep.compile_s = Since(t1);
      const std::string mission = absl::StrCat(shape, k);
      for (sgplan::plan::LabelDistance mode : flags.label_distances) {
        const std::string suffix = mode == sgplan::plan::LabelDistance::kEuclidean ? "+euc" : "";
        sgplan::scene::Labeling labeling;
        auto planner =
            BuildPlanner(flags, *scene, absl::StrCat(name, " ", mission, suffix), HardMissionPropositions(atoms, -1.0),
                         atoms, compiled->dfa, nullptr, &cache, mode, &labeling, &prep);
        bench.RunMission(*scene, name, mission, *planner, prep, starts, suffix);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  if (!ParseFlags(argc, argv, &flags)) return 2;
  Bench bench(flags);
  for (const std::string& s : flags.scenes) RunPaperScene(bench, flags, s);
  RunHardMissions(bench, flags);
  for (uint64_t n : flags.generated_sizes) RunGenerated(bench, flags, n);
  bench.Summary();
  return bench.mismatches() == 0 ? 0 : 1;
}
