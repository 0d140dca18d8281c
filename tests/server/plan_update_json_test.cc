// The event stream's update JSON, which reuses a repeated path's text, is exactly protobuf's JSON of each update.
#include "server/plan_update_json.h"

#include <string>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "server/http_json_api.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// A path whose strings hold what could confuse a text splice: the path key itself, quotes, brackets, escapes.
v1::PlanUpdate UpdateWithPath(int waypoints, const std::string& room_name) {
  v1::PlanUpdate update;
  for (int i = 0; i < waypoints; ++i) {
    v1::Waypoint* w = update.add_path();
    w->set_node(1000 + i);
    w->mutable_position()->set_x(0.5 * i);
    w->set_room_id(i % 3);
    w->set_room_name(room_name);
    w->add_propositions("\"path\":[]");
    w->set_node_symbol(i % 2 == 0 ? "p(12)" : "");
  }
  return update;
}

// Prints `update` through `printer` and checks the text against protobuf's printer and the path given back.
void ExpectPrintedAsProtobufDoes(PlanUpdateJson& printer, v1::PlanUpdate update) {
  const v1::PlanUpdate before = update;
  std::string out = "prefix:";
  printer.Append(update, &out);
  EXPECT_EQ(out, "prefix:" + MessageJson(before));
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(update, before)) << "the path was not given back";
}

TEST(PlanUpdateJsonTest, EveryUpdateOfAStreamPrintsAsProtobufsPrinterDoes) {
  WaypointJsonCache cache;
  PlanUpdateJson printer(cache);
  v1::PlanUpdate first = UpdateWithPath(40, "kitchen \"north\" ]},\\");
  first.set_iteration(1);
  first.set_cost(12.5);
  first.set_status(v1::IMPROVED);
  ExpectPrintedAsProtobufDoes(printer, first);

  v1::PlanUpdate optimal = first;  // the same path, proven optimal
  optimal.set_status(v1::OPTIMAL);
  optimal.set_suboptimality_bound(1.0);
  optimal.set_message("\"path\":[] in a message");
  optimal.set_config("ALL");
  ExpectPrintedAsProtobufDoes(printer, optimal);

  v1::PlanUpdate other = UpdateWithPath(7, "hall");
  other.add_entities_entered(4);
  ExpectPrintedAsProtobufDoes(printer, other);
  ExpectPrintedAsProtobufDoes(printer, v1::PlanUpdate());  // no path at all
  ExpectPrintedAsProtobufDoes(printer, first);             // back to the first path

  v1::PlanUpdate long_path = UpdateWithPath(301, "a long \"corridor\"");
  long_path.set_status(v1::IMPROVED);
  ExpectPrintedAsProtobufDoes(printer, long_path);
  long_path.set_status(v1::OPTIMAL);
  ExpectPrintedAsProtobufDoes(printer, long_path);
}

TEST(PlanUpdateJsonTest, APathRepeatedByTheNextUpdateIsPrintedOnce) {
  WaypointJsonCache cache;
  PlanUpdateJson printer(cache);
  v1::PlanUpdate update = UpdateWithPath(20, "hall");
  std::string out;
  printer.Append(update, &out);
  update.set_status(v1::OPTIMAL);
  printer.Append(update, &out);
  EXPECT_EQ(printer.paths_printed(), 1u);

  update.mutable_path(19)->set_automaton_state(2);  // one field of one waypoint differs: a new path
  printer.Append(update, &out);
  EXPECT_EQ(printer.paths_printed(), 2u);
}

// Two streams sharing a cache: the second prints only the waypoints the first did not, and its text is still
// exactly protobuf's, strings that look like the boundary between two waypoints included.
TEST(PlanUpdateJsonTest, AWaypointAnotherStreamPrintedComesFromTheCacheAndTheTextIsTheSame) {
  WaypointJsonCache cache;
  v1::PlanUpdate earlier = UpdateWithPath(30, "},{\"node\":\"7\"");
  PlanUpdateJson first_stream(cache);
  ExpectPrintedAsProtobufDoes(first_stream, earlier);
  EXPECT_EQ(first_stream.waypoints_from_cache(), 0u);
  EXPECT_EQ(cache.size(), 30u);

  v1::PlanUpdate later = UpdateWithPath(12, "hall");  // 12 new waypoints, then the last 20 of the earlier path
  for (int i = 10; i < 30; ++i) *later.add_path() = earlier.path(i);
  later.mutable_path(11)->set_node(earlier.path(10).node());  // one node again, in another room: a new waypoint
  PlanUpdateJson second_stream(cache);
  ExpectPrintedAsProtobufDoes(second_stream, later);
  EXPECT_EQ(second_stream.waypoints_from_cache(), 20u);
  ExpectPrintedAsProtobufDoes(second_stream, UpdateWithPath(5, "hall"));  // from the cache alone
  EXPECT_EQ(second_stream.waypoints_from_cache(), 25u);
}

TEST(PlanUpdateJsonTest, AFullCacheStartsOverAndStillGivesTheSameText) {
  WaypointJsonCache cache(/*max_entries=*/8);
  PlanUpdateJson printer(cache);
  ExpectPrintedAsProtobufDoes(printer, UpdateWithPath(20, "hall"));
  EXPECT_LE(cache.size(), 8u);
  ExpectPrintedAsProtobufDoes(printer, UpdateWithPath(21, "hall"));
  EXPECT_LE(cache.size(), 8u);
}

}  // namespace
}  // namespace sgplan::server
