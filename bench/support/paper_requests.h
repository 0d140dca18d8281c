// The requests a benchmark sends to put one of the paper's scenes and missions on a real sgplan-server: the
// reference-grid LoadScene (with the radii the paper used), the mission's Spot formula as CompileMission (its
// aliases bound to the scene's propositions) and a Plan from one of its start cells. Shared by the benches so
// they plan the same thing the same way.
#ifndef SGPLAN_BENCH_SUPPORT_PAPER_REQUESTS_H_
#define SGPLAN_BENCH_SUPPORT_PAPER_REQUESTS_H_

#include <array>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "sgplan/v1/scene_planner.pb.h"
#include "tests/support/paper_mission.h"

namespace sgplan::bench {

struct PaperRequests {
  std::string scene_dir;    // <shared>/data/paper-scenes/<scene>
  std::string data_root;    // its parent: the server's --data-root
  std::string description;  // "paper scene <scene> mission <m> start <s>"
  plan::PaperMission mission;
  std::array<int32_t, 3> start_cell{};  // row, col, floor
  sgplan::v1::LoadSceneRequest load;
  sgplan::v1::CompileMissionRequest compile;
  sgplan::v1::PlanRequest plan;
};

// Reads <shared>/data/paper-scenes/<scene>: mission `mission`, start `start`. The requests carry `scene_id`
// and `mission_id` (a caller may set another mission id per call). NotFound / InvalidArgument naming the file.
absl::StatusOr<PaperRequests> MakePaperRequests(const std::string& shared, const std::string& scene, int mission,
                                                int start, const std::string& scene_id, const std::string& mission_id);

}  // namespace sgplan::bench

#endif  // SGPLAN_BENCH_SUPPORT_PAPER_REQUESTS_H_
