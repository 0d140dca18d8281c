// ltl_dfa_bench: LTLf -> minimal DFA figures. Per paper mission: parse (GPT word list + Spot prefix + ap_dict
// renaming) + DFA over the full 2^AP alphabet, versus Spot's automaton size. Then "visit n rooms in any order"
// (F r1 & ... & F rn) over the occurring labels (each room alone, or none) and over the full alphabet: states,
// build + minimise time, table bytes and peak RSS. Usage: ltl_dfa_bench [SHARED_DIR] [MAX_ROOMS]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/ltl/atom_binding.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"

namespace {

namespace fs = std::filesystem;
using sgplan::ltl::BuildDfa;
using sgplan::ltl::DfaAlphabet;
using sgplan::ltl::FormulaId;
using sgplan::ltl::FormulaStore;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Process CPU time: robust against other processes sharing the cores.
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

long PeakRssKiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void PaperMissions(const fs::path& shared) {
  const fs::path root = shared / "data" / "paper-scenes";
  if (!fs::exists(root)) {
    std::printf("paper missions: %s not found, skipped\n", root.c_str());
    return;
  }
  std::vector<fs::path> dirs;
  for (const auto& scene : fs::directory_iterator(root)) {
    if (!fs::exists(scene.path() / "missions")) continue;
    for (const auto& m : fs::directory_iterator(scene.path() / "missions")) dirs.push_back(m.path());
  }
  std::sort(dirs.begin(), dirs.end());
  std::printf("parse (word list + Spot prefix + ap_dict) + minimal DFA over 2^AP, mean of 200 runs\n");
  std::printf("%-26s %4s %8s %8s %10s %10s\n", "mission", "AP", "ours", "spot", "cpu (us)", "wall (us)");
  double worst = 0;
  for (const fs::path& dir : dirs) {
    const std::string gpt = ReadFile(dir / "GPT_LTL_formula.txt");
    const std::string spot = ReadFile(dir / "Spot_LTL_formula.txt");
    const std::string ap_dict = ReadFile(dir / "ap_dict.txt");
    auto spot_dfa = sgplan::ltl::ParseHoa(ReadFile(dir / "automaton.aut"), (dir / "automaton.aut").string());
    if (!spot_dfa.ok()) {
      std::printf("%s: %s\n", dir.c_str(), std::string(spot_dfa.status().message()).c_str());
      continue;
    }
    constexpr int kRepeats = 200;
    uint32_t states = 0;
    size_t num_ap = 0;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = CpuSeconds();
    for (int r = 0; r < kRepeats; ++r) {
      FormulaStore store;
      auto words = sgplan::ltl::ParseWordPrefix(gpt, store);
      auto prefix = sgplan::ltl::ParseSpotPrefix(spot, store);
      auto aliases = sgplan::ltl::ParseApDict(ap_dict, "ap_dict.txt");
      if (!words.ok() || !prefix.ok() || !aliases.ok()) return;
      auto renamed = sgplan::ltl::RenameAtoms(store, *prefix, *aliases, true);
      const std::vector<std::string> props = store.Atoms(*words);
      auto dfa = BuildDfa(store, *words, props);
      if (!renamed.ok() || !dfa.ok() || *renamed != *words) return;
      states = dfa->num_states();
      num_ap = props.size();
    }
    const double per = Seconds(start) / kRepeats * 1e6;
    const double cpu_per = (CpuSeconds() - cpu_start) / kRepeats * 1e6;
    worst = std::max(worst, cpu_per);
    const std::string name =
        absl::StrCat(dir.parent_path().parent_path().filename().string(), "/", dir.filename().string());
    std::printf("%-26s %4zu %8u %8u %10.1f %10.1f\n", name.c_str(), num_ap, states, spot_dfa->num_states(), cpu_per,
                per);
  }
  std::printf("worst paper mission parse+dfa: %.1f us cpu (target <= 1000 us)\n\n", worst);
}

void UnorderedGoals(int max_rooms) {
  std::printf("visit n rooms in any order: F r1 & ... & F rn\n");
  std::printf("%3s | %-34s | %-40s\n", "", "occurring labels (n+1 letters)", "full alphabet (2^n letters)");
  std::printf("%3s | %7s %9s %8s %7s | %7s %9s %10s %9s\n", "n", "states", "time(ms)", "table KB", "RSS MB", "states",
              "time(ms)", "table KB", "RSS MB");
  for (int n = 1; n <= max_rooms; ++n) {
    FormulaStore store;
    std::vector<std::string> props;
    FormulaId f = store.True();
    std::vector<uint64_t> letters = {0};
    for (int i = 0; i < n; ++i) {
      props.push_back(absl::StrCat("enter(room_", i + 1, ")"));
      const FormulaId visit = store.Unary(sgplan::ltl::Op::kFinally, store.Atom(props.back()));
      f = i == 0 ? visit : store.And(f, visit);
      letters.push_back(uint64_t{1} << i);
    }
    auto start = std::chrono::steady_clock::now();
    auto listed = BuildDfa(store, f, props, DfaAlphabet::Listed(letters));
    const double listed_ms = Seconds(start) * 1e3;
    const long listed_rss = PeakRssKiB();
    std::printf("%3d | %7u %9.2f %8.1f %7.1f |", n, listed->num_states(), listed_ms,
                listed->num_states() * listed->num_letters() * 4 / 1024.0, listed_rss / 1024.0);
    if (n <= 10) {  // 4^n transitions: 0.8 s at n = 10
      start = std::chrono::steady_clock::now();
      auto full = BuildDfa(store, f, props);
      const double full_ms = Seconds(start) * 1e3;
      std::printf(" %7u %9.1f %10.1f %9.1f\n", full->num_states(), full_ms,
                  full->num_states() * static_cast<double>(full->num_letters()) * 4 / 1024.0, PeakRssKiB() / 1024.0);
    } else {
      std::printf(" %7s\n", "-");
    }
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path shared = argc > 1 && argv[1][0] != 0 ? fs::path(argv[1]) : fs::path(SGPLAN_SHARED_DIR);
  const int max_rooms = argc > 2 ? std::atoi(argv[2]) : 14;
  PaperMissions(shared);
  UnorderedGoals(max_rooms);
  return 0;
}
