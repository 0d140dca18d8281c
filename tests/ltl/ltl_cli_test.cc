// `sgplan ltl check|dfa|accepts` end to end: the real binary, its output and exit codes.
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

using ::testing::HasSubstr;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result RunSgplan(const std::string& args) {
  const std::string command = std::string(SGPLAN_BIN_DIR) + "/sgplan " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST(LtlCli, CheckReportsClassification) {
  const Result r = RunSgplan("ltl check 'F (enter(room_13) & F reach(object_43)) & G !enter(room_2)'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("co-safe: no"));
  EXPECT_THAT(r.output, HasSubstr("satisfiable: yes"));
  EXPECT_THAT(r.output, HasSubstr("atoms: 3 [enter(room_13), enter(room_2), reach(object_43)]"));
}

TEST(LtlCli, CheckExplainsSyntaxErrors) {
  const Result r = RunSgplan("ltl check --syntax word-prefix \"['AND', 'EVENTUALLY', 'enter(room_2)']\"");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("token 1 of 3"));
  EXPECT_EQ(RunSgplan("ltl check 'a & !a'").exit_code, 1);
  EXPECT_EQ(RunSgplan("ltl check --syntax lisp a").exit_code, 2);
}

TEST(LtlCli, DfaInEveryFormat) {
  const Result hoa = RunSgplan("ltl dfa --syntax spot-prefix '& F p1 G ! p2'");
  EXPECT_EQ(hoa.exit_code, 0) << hoa.output;
  EXPECT_THAT(hoa.output, HasSubstr("properties: trans-labels explicit-labels state-acc deterministic complete"));
  EXPECT_THAT(hoa.output, HasSubstr("States: 3"));
  EXPECT_THAT(RunSgplan("ltl dfa --format dot 'F a'").output, HasSubstr("digraph"));
  const Result json = RunSgplan("ltl dfa --format=json 'F a'");
  EXPECT_EQ(json.exit_code, 0) << json.output;
  EXPECT_EQ(nlohmann::json::parse(json.output)["propositions"], nlohmann::json::array({"a"})) << json.output;
}

// An automaton tool prints the empty language's automaton for an unsatisfiable formula (with a note), while
// `ltl check` keeps refusing the mission.
TEST(LtlCli, DfaOfAnUnsatisfiableFormulaIsTheEmptyLanguage) {
  const Result hoa = RunSgplan("ltl dfa 'Fa & G!a'");
  EXPECT_EQ(hoa.exit_code, 0) << hoa.output;
  EXPECT_THAT(hoa.output, HasSubstr("note: Fa & G!a is unsatisfiable on finite traces; the automaton accepts no word"));
  EXPECT_THAT(hoa.output, HasSubstr("States: 1"));
  EXPECT_THAT(hoa.output, ::testing::Not(HasSubstr("{0}\n")));
  const Result check = RunSgplan("ltl check 'Fa & G!a'");
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_THAT(check.output, HasSubstr("satisfiable: no"));
}

// Spot's glued forms reach the command line: the atoms are Spot's.
TEST(LtlCli, CheckReadsSpotGluedForms) {
  const Result r = RunSgplan("ltl check 'F!(Fp2 -> !(p2 xor Xp1))'");
  EXPECT_THAT(r.output, HasSubstr("atoms: 2 [p1, p2]"));
  EXPECT_THAT(r.output, HasSubstr("formula: F!(Fp2 -> !(p2 xor Xp1))"));
}

TEST(LtlCli, AcceptsFollowsFiniteTraceSemantics) {
  EXPECT_EQ(RunSgplan("ltl accepts 'F p1 & G !p2' --word ';p1;'").exit_code, 0);
  EXPECT_EQ(RunSgplan("ltl accepts 'F p1 & G !p2' --word 'p1;p1,p2;'").exit_code, 1);
  EXPECT_EQ(RunSgplan("ltl accepts 'X p1' --word 'p1;'").exit_code, 1);
  const Result unknown = RunSgplan("ltl accepts 'F p1' --word 'p3;'");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.output, HasSubstr("'p3' is not a proposition"));
}

}  // namespace
