// Hydra's label space: the YAML that names a scene graph's semantic labels
// (`label_names: [{label: 5, name: chair}, ...]`), as read with the graph to name its objects.
#ifndef SGPLAN_CORE_SCENE_SPARK_DSG_LABELS_H_
#define SGPLAN_CORE_SCENE_SPARK_DSG_LABELS_H_

#include <cstdint>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sgplan::scene {

using LabelNames = absl::flat_hash_map<int64_t, std::string>;

// InvalidArgument naming `source` on YAML errors (with the line), a missing or non-list `label_names`, an entry
// without an integer `label` or a non-empty `name`, or a label given twice.
absl::StatusOr<LabelNames> ParseLabelSpace(absl::string_view yaml, absl::string_view source);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SPARK_DSG_LABELS_H_
