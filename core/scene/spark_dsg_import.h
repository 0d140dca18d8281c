// Spark-DSG / Hydra scene graph -> SceneGraph (the mapping is written down in README "Scene formats"):
// places are the nodes and place-place edges the edges (cost = distance between the positions); rooms from
// room-place edges, room adjacency from place edges that cross rooms and from room-room edges; objects with
// their boxes, members = the places linked by object-place edges; one floor per building; NodeSymbols kept as
// node and entity external ids. Edges with an end not in the file are counted and skipped (ImportReport).
#ifndef SGPLAN_CORE_SCENE_SPARK_DSG_IMPORT_H_
#define SGPLAN_CORE_SCENE_SPARK_DSG_IMPORT_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/confined_files.h"
#include "core/common/interrupt.h"
#include "core/scene/scene_graph.h"
#include "core/scene/spark_dsg_format.h"
#include "core/scene/spark_dsg_labels.h"

namespace sgplan::scene {

struct SparkDsgImportOptions {
  double robot_radius = 0.0;            // metres; places whose clearance is smaller are dropped (0 keeps all)
  double default_reach_distance = 0.7;  // metres, 3-D distance to an object's box for reach(object_<id>)
  LabelNames label_names;               // semantic label -> name; empty = the graph's own names
  DsgParseLimits limits;
  common::FileAccess files;                      // where ImportSparkDsgFile may read (the server: its data roots)
  const common::Interrupt* interrupt = nullptr;  // the call's stop, polled while the file is read (may be null)
};

// Records -> scene. InvalidArgument naming `source` and the node: a node id given twice, no places (or none
// left after the robot radius).
absl::StatusOr<SceneGraph> BuildSceneFromDsg(const DsgFile& file, absl::string_view source,
                                             const SparkDsgImportOptions& options);
// Bytes -> records -> scene.
absl::StatusOr<SceneGraph> ImportSparkDsg(absl::string_view bytes, absl::string_view source,
                                          const SparkDsgImportOptions& options);
// A file, read as common::ReadRegularFile reads it under `options.files` (a regular file within the limit of
// both `files` and `limits`, confined to the roots when `files` says so).
absl::StatusOr<SceneGraph> ImportSparkDsgFile(const std::string& path, const SparkDsgImportOptions& options);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SPARK_DSG_IMPORT_H_
