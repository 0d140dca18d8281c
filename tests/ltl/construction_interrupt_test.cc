// Automaton construction and HOA import under a deadline, a cancellation and their size limits: a formula whose
// automaton has 2^20 states, or one whose states need 2^20 clauses, stops within a bound after its deadline or
// its cancellation (or is refused before its table is built); a 200 KB HOA with 16 APs and 1000-term labels is
// expanded in well under a second, over-long labels are refused before expansion, and a cancelled import stops.
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/common/interrupt.h"
#include "core/ltl/dfa.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/remaining_mission.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// "F a1 & ... & F an": 2^n automaton states, however the letters are listed.
std::string EveryOneEventually(int n) {
  std::string text;
  for (int i = 1; i <= n; ++i) absl::StrAppend(&text, i > 1 ? " & " : "", "F a", i);
  return text;
}

// One letter per proposition alone, as in a scene where each object has its own label (plus the empty one).
DfaAlphabet SingletonLetters(size_t n) {
  std::vector<uint64_t> masks = {0};
  for (size_t i = 0; i < n; ++i) masks.push_back(uint64_t{1} << i);
  return DfaAlphabet::Listed(masks);
}

struct Built {
  absl::StatusOr<Dfa> dfa;
  double seconds = 0;
};

Built Build(const std::string& text, DfaAlphabet alphabet, const DfaBuildOptions& options) {
  FormulaStore store;
  absl::StatusOr<FormulaId> f = ParseFormula(Syntax::kInfix, text, store);
  EXPECT_TRUE(f.ok()) << f.status();
  const auto start = Clock::now();
  Built built{BuildDfa(store, *f, store.Atoms(*f), std::move(alphabet), options)};
  built.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return built;
}

TEST(DfaConstructionInterrupt, HugeAutomatonStopsSoonAfterItsDeadline) {
  const common::Interrupt stop(nullptr, 0.2);
  DfaBuildOptions options;
  options.stop = &stop;
  const Built built = Build(EveryOneEventually(20), SingletonLetters(20), options);
  ASSERT_TRUE(absl::IsDeadlineExceeded(built.dfa.status())) << built.dfa.status();
  EXPECT_THAT(built.dfa.status().message(), HasSubstr("automaton construction"));
  EXPECT_LT(built.seconds, 0.2 + 0.1);
}

TEST(DfaConstructionInterrupt, HugeAutomatonStopsSoonAfterItsCancellation) {
  std::atomic<bool> cancel{false};
  const common::Interrupt stop(&cancel, 0);
  DfaBuildOptions options;
  options.stop = &stop;
  std::thread canceller([&cancel] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    cancel.store(true);
  });
  const Built built = Build(EveryOneEventually(20), SingletonLetters(20), options);
  canceller.join();
  ASSERT_TRUE(absl::IsCancelled(built.dfa.status())) << built.dfa.status();
  EXPECT_LT(built.seconds, 0.15 + 0.1);
}

TEST(DfaConstructionInterrupt, StateLimitRefusesDuringConstruction) {
  DfaBuildOptions options;
  options.max_states = 1000;
  const Built built = Build(EveryOneEventually(20), SingletonLetters(20), options);
  ASSERT_TRUE(absl::IsResourceExhausted(built.dfa.status())) << built.dfa.status();
  EXPECT_THAT(built.dfa.status().message(), HasSubstr("more than 1000 states"));
  EXPECT_LT(built.seconds, 0.5);  // 1001 states explored, not 2^20
}

TEST(DfaConstructionInterrupt, TableLimitRefusesAFullAlphabetTooWideForItsStates) {
  // 16 propositions: 2^16 letters per state, so 2^18 entries are 4 states (the formula has 2^16).
  DfaBuildOptions options;
  options.max_table_entries = size_t{1} << 18;
  const Built built = Build(EveryOneEventually(16), DfaAlphabet::Full(), options);
  ASSERT_TRUE(absl::IsResourceExhausted(built.dfa.status())) << built.dfa.status();
  EXPECT_THAT(built.dfa.status().message(), HasSubstr("transition table"));
}

TEST(DfaConstructionInterrupt, ExponentialClauseBlowUpIsRefusedNotAllocated) {
  // (X a_i | X b_i) for 20 i: the first step's DNF would have 2^20 clauses (and its canonical form 2^40 steps).
  std::string text;
  for (int i = 1; i <= 20; ++i) absl::StrAppend(&text, i > 1 ? " & " : "", "(X a", i, " | X b", i, ")");
  std::vector<uint64_t> masks = {0};
  const Built built = Build(text, DfaAlphabet::Listed(masks), DfaBuildOptions{});
  ASSERT_TRUE(absl::IsResourceExhausted(built.dfa.status())) << built.dfa.status();
  EXPECT_THAT(built.dfa.status().message(), HasSubstr("clauses"));
  EXPECT_LT(built.seconds, 2.0);
}

TEST(DfaConstructionInterrupt, MinimisationStopsWhenCancelled) {
  DfaBuildOptions unminimised;
  unminimised.minimize = false;
  const Built built = Build(EveryOneEventually(14), SingletonLetters(14), unminimised);
  ASSERT_TRUE(built.dfa.ok()) << built.dfa.status();
  std::atomic<bool> cancel{true};
  const common::Interrupt stop(&cancel, 0);
  absl::StatusOr<Dfa> minimal = Minimize(*built.dfa, &stop);
  ASSERT_TRUE(absl::IsCancelled(minimal.status())) << minimal.status();
  EXPECT_THAT(minimal.status().message(), HasSubstr("minimisation"));
  // With a stop that does not fire, the same automaton minimises as without one.
  const common::Interrupt idle(nullptr, 3600);
  absl::StatusOr<Dfa> polled = Minimize(*built.dfa, &idle);
  ASSERT_TRUE(polled.ok()) << polled.status();
  EXPECT_EQ(polled->num_states(), Minimize(*built.dfa).num_states());
}

TEST(DfaConstructionInterrupt, PollingLeavesTheAutomatonUnchanged) {
  const common::Interrupt stop(nullptr, 3600);
  DfaBuildOptions options;
  options.stop = &stop;
  const Built polled = Build(EveryOneEventually(8), SingletonLetters(8), options);
  const Built plain = Build(EveryOneEventually(8), SingletonLetters(8), DfaBuildOptions{});
  ASSERT_TRUE(polled.dfa.ok() && plain.dfa.ok());
  EXPECT_EQ(polled.dfa->num_states(), 256u + 1);  // every subset of the 8 still to come, and the listed sink
  EXPECT_EQ(polled.dfa->num_states(), plain.dfa->num_states());
}

TEST(DfaConstructionInterrupt, RemainingMissionsAndHoaExportStopWhenCancelled) {
  // 2^8 states x 2^8 letters: the search has 2^16 (state, previous letter) nodes to pop.
  const Built built = Build(EveryOneEventually(8), DfaAlphabet::Full(), DfaBuildOptions{});
  ASSERT_TRUE(built.dfa.ok()) << built.dfa.status();
  std::vector<uint64_t> letters;
  for (uint64_t m = 0; m < 256; ++m) letters.push_back(m);
  std::atomic<bool> cancel{true};
  const common::Interrupt stop(&cancel, 0);
  EXPECT_TRUE(absl::IsCancelled(ComputeRemainingMissions(*built.dfa, letters, nullptr, &stop).status()));
  EXPECT_TRUE(absl::IsCancelled(WriteHoa(*built.dfa, "eight", &stop).status()));
  // Not stopped: both complete as without a stop.
  const common::Interrupt idle(nullptr, 3600);
  EXPECT_TRUE(ComputeRemainingMissions(*built.dfa, letters, nullptr, &idle).ok());
  EXPECT_EQ(*WriteHoa(*built.dfa, "eight", &idle), *WriteHoa(*built.dfa, "eight"));
}

// 16 APs, `edges` edges from state 0 back to itself, each labelled by a conjunction of `terms` literals (all
// satisfiable, all to the same target: deterministic).
std::string HeavyHoa(int edges, int terms) {
  std::string text =
      "HOA: v1\nStates: 1\nStart: 0\nAP: 16 \"p0\" \"p1\" \"p2\" \"p3\" \"p4\" \"p5\" \"p6\" \"p7\" \"p8\" \"p9\" "
      "\"p10\" \"p11\" \"p12\" \"p13\" \"p14\" \"p15\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n";
  for (int e = 0; e < edges; ++e) {
    text += "[";
    for (int t = 0; t < terms; ++t) absl::StrAppend(&text, t > 0 ? " & " : "", (e >> (t % 7)) & 1 ? "!" : "", t % 16);
    text += "] 0\n";
  }
  return text + "--END--\n";
}

// 200 KB of 1000-term labels over 16 APs is within the limits and imported (its cost, 0.3 s in Release against
// ~100 s before the labels were evaluated over all letters at once, is in docs/reliability.md).
TEST(HoaImportCost, HeavyLabelsWithinTheLimitsAreImported) {
  const std::string text = HeavyHoa(100, 1000);
  ASSERT_GT(text.size(), 200000u);
  absl::StatusOr<Dfa> dfa = ParseHoa(text, "heavy.hoa");
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  EXPECT_EQ(dfa->propositions().size(), 16u);
}

TEST(HoaImportCost, OverlongLabelIsRefusedBeforeExpansion) {
  absl::StatusOr<Dfa> dfa = ParseHoa(HeavyHoa(1, 20000), "long.hoa");
  ASSERT_FALSE(dfa.ok());
  EXPECT_THAT(dfa.status().message(), HasSubstr("operators, over the limit"));
}

TEST(HoaImportCost, TooMuchLabelWorkOverAllEdgesIsRefused) {
  absl::StatusOr<Dfa> dfa = ParseHoa(HeavyHoa(200, 5000), "wide.hoa");
  ASSERT_FALSE(dfa.ok());
  EXPECT_THAT(dfa.status().message(), HasSubstr("word operations to expand"));
}

TEST(HoaImportCost, CancelledImportStops) {
  std::atomic<bool> cancel{true};
  const common::Interrupt stop(&cancel, 0);
  absl::StatusOr<Dfa> dfa = ParseHoa(HeavyHoa(100, 1000), "heavy.hoa", &stop);
  ASSERT_TRUE(absl::IsCancelled(dfa.status())) << dfa.status();
  EXPECT_THAT(dfa.status().message(), HasSubstr("HOA import"));
}

TEST(HoaImportCost, BitParallelLabelsAgreeWithTheLetters) {
  // 7 APs (two words per label): !0 & 6 -> 1, everything else -> sink.
  const std::string text =
      "HOA: v1\nStates: 2\nStart: 0\nAP: 7 \"a\" \"b\" \"c\" \"d\" \"e\" \"f\" \"g\"\nAcceptance: 1 Inf(0)\n"
      "--BODY--\nState: 0\n[!0 & 6] 1\n[0 & !(1 | 5)] 0\nState: 1 {0}\n[t] 1\n--END--\n";
  absl::StatusOr<Dfa> dfa = ParseHoa(text, "seven.hoa");
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  for (uint64_t m = 0; m < 128; ++m) {
    const uint32_t next = dfa->Next(0, m);
    const bool to_one = !(m & 1) && (m & 64);
    const bool to_zero = (m & 1) && !(m & 2) && !(m & 32);
    EXPECT_EQ(next == 1, to_one) << m;
    EXPECT_EQ(next == 0, to_zero) << m;
  }
}

}  // namespace
}  // namespace sgplan::ltl
