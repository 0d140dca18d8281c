// The JSON of one Plan call's updates, for the event stream. A plan's updates often repeat the path of the update
// before them (the first path, then the same path proven optimal), and the path is nearly all of an update's JSON
// (tens of kilobytes, about a millisecond of protobuf's printer): so the printer keeps the last path's JSON and
// reuses it while the path stays the same; a new path prints only the waypoints the WaypointJsonCache, shared by
// all streams, has not seen. The text is exactly what protobuf's printer gives for the whole update.
#ifndef SGPLAN_SERVER_PLAN_UPDATE_JSON_H_
#define SGPLAN_SERVER_PLAN_UPDATE_JSON_H_

#include <cstddef>
#include <string>

#include "server/waypoint_json_cache.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

class PlanUpdateJson {
 public:
  // `waypoints` must outlive this.
  explicit PlanUpdateJson(WaypointJsonCache& waypoints);

  // Appends the JSON of `update` to `out`. `update`'s path is moved out while the rest is printed and given back.
  void Append(sgplan::v1::PlanUpdate& update, std::string* out);
  // How many distinct paths were printed so far (the others were reused).
  size_t paths_printed() const { return paths_printed_; }
  // How many waypoints of those paths came from the cache.
  size_t waypoints_from_cache() const { return waypoints_from_cache_; }

 private:
  // The JSON array of `path_only`'s path, printed once per distinct path; null if the printer's text is not the
  // expected one (then the caller prints the whole update).
  const std::string* PathJson(const sgplan::v1::PlanUpdate& path_only);
  // The array, each waypoint's text taken from the cache or printed (all those it lacks in one call) and kept there.
  bool ArrayThroughCache(const sgplan::v1::PlanUpdate& path_only, std::string* array);
  // The array cut out of protobuf's text for `path_only` (an update with nothing but a path); false if that text
  // is not the empty update's with the array in place of its "[]".
  bool ArrayOf(const sgplan::v1::PlanUpdate& path_only, std::string* array) const;

  WaypointJsonCache& waypoints_;
  std::string empty_json_;  // an update with every field at its default
  size_t path_value_at_;    // where its "path" value, "[]", starts (npos: not found)
  std::string path_bytes_;  // the last path, serialised: the key of path_json_
  std::string path_json_;   // its JSON array
  size_t paths_printed_ = 0;
  size_t waypoints_from_cache_ = 0;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLAN_UPDATE_JSON_H_
