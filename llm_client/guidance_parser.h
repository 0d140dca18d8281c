// llm_client: tolerant parsing of a guidance answer into guide calls (paper §IV-D, Fig. 4). Prose, code
// fences and whitespace around the calls are ignored; the last <plan> block is read when there is one. Calls
// may be elements (<move from="room_1" to="room_2"/>, <reach>room_2, object_5</reach>) or call text
// (move(room_1, room_2), reach(2, 5)); calls with the wrong arity or argument kinds are dropped as invalid,
// calls naming ids the scene does not have are dropped as unknown — both counted.
#ifndef SGPLAN_LLM_CLIENT_GUIDANCE_PARSER_H_
#define SGPLAN_LLM_CLIENT_GUIDANCE_PARSER_H_

#include <vector>

#include "absl/strings/string_view.h"
#include "core/guide/guide_table.h"
#include "llm_client/scene_context.h"

namespace sgplan::llm {

struct ParsedGuidance {
  std::vector<guide::GuideCall> calls;
  int dropped_invalid = 0;
  int dropped_unknown = 0;
};

ParsedGuidance ParseGuidanceAnswer(absl::string_view answer, const SceneContext& scene);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_GUIDANCE_PARSER_H_
