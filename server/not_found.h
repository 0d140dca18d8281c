// The NOT_FOUND answers for ids a call names, worded the same wherever a scene or mission is looked up (the local
// stores, the shared registry, DeleteScene), so a client sees one message per cause.
#ifndef SGPLAN_SERVER_NOT_FOUND_H_
#define SGPLAN_SERVER_NOT_FOUND_H_

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "core/common/text_excerpt.h"

namespace sgplan::server {

// "scene_id '<id>' is not loaded[ (<why>)]".
inline absl::Status SceneNotLoaded(absl::string_view scene_id, absl::string_view why = "") {
  return absl::NotFoundError(absl::StrCat("scene_id '", Excerpt(scene_id), "' is not loaded",
                                          why.empty() ? "" : absl::StrCat(" (", why, ")")));
}

// "mission_id '<id>' is not compiled for scene '<scene>'; CompileMission or TranslateMission it first".
inline absl::Status MissionNotCompiled(absl::string_view mission_id, absl::string_view scene_id) {
  return absl::NotFoundError(absl::StrCat("mission_id '", Excerpt(mission_id), "' is not compiled for scene '",
                                          Excerpt(scene_id), "'; CompileMission or TranslateMission it first"));
}

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_NOT_FOUND_H_
