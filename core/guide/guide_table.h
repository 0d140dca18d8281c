// core/guide: the LLM guide table that the planner's h_LLM reads (paper §IV-D).
// For each (room id, automaton state) it holds the sequence of motion calls move(room_a, room_b) /
// reach(room, object) an LLM suggested for finishing the mission from that room in that state. Plain data:
// no HTTP, no LLM; llm_client/ produces it, core/plan consumes it, guide_yaml.h reads and writes it.
#ifndef SGPLAN_CORE_GUIDE_GUIDE_TABLE_H_
#define SGPLAN_CORE_GUIDE_GUIDE_TABLE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/container/btree_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sgplan::guide {

// One motion function call. Ids are the scene's unique entity ids (the reference data's uuids).
struct GuideCall {
  enum class Kind { kMove, kReach };
  Kind kind = Kind::kMove;
  int64_t first = 0;   // move: from-room; reach: the room the object is in
  int64_t second = 0;  // move: to-room; reach: the object

  static GuideCall Move(int64_t from_room, int64_t to_room) { return {Kind::kMove, from_room, to_room}; }
  static GuideCall Reach(int64_t room, int64_t object) { return {Kind::kReach, room, object}; }
  friend bool operator==(const GuideCall&, const GuideCall&) = default;
};

// The guide for one (room, state). `answered` is false when the guide exists as a key but holds no answer
// (a YAML `null`, e.g. a request that failed); an answered guide may be empty (`[]`: nothing left to do).
struct Guide {
  bool answered = true;
  std::vector<GuideCall> calls;
  friend bool operator==(const Guide&, const Guide&) = default;
};

// "move(2, 9)" / "reach(4, 42)" — the reference text form of a call (bare ids, as in llm_heuristic.yaml).
std::string FormatGuideCall(const GuideCall& call);
// Parses the reference text form; also accepts prefixed ids ("move(room_2, room_9)").
absl::StatusOr<GuideCall> ParseGuideCall(absl::string_view text);

class GuideTable {
 public:
  struct Key {
    int64_t room = 0;
    int32_t state = 0;
    friend auto operator<=>(const Key&, const Key&) = default;
  };

  // Replaces any guide already stored for (room, state).
  void Set(int64_t room, int32_t state, Guide guide) { guides_[Key{room, state}] = std::move(guide); }
  // nullptr when the table has no key (room, state).
  const Guide* Find(int64_t room, int32_t state) const;

  size_t size() const { return guides_.size(); }
  bool empty() const { return guides_.empty(); }
  // Ordered by room, then state — the export order.
  const absl::btree_map<Key, Guide>& entries() const { return guides_; }

  friend bool operator==(const GuideTable&, const GuideTable&) = default;

 private:
  absl::btree_map<Key, Guide> guides_;
};

}  // namespace sgplan::guide

#endif  // SGPLAN_CORE_GUIDE_GUIDE_TABLE_H_
