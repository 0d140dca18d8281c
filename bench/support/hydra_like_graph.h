// A synthetic scene graph in Spark-DSG's JSON layout, shaped like Hydra's output: places on a jittered
// lattice (two heights, clearance per place, 4-neighbour edges plus some diagonals), square rooms with their
// room-place edges and room-room edges, objects with boxes linked to a nearby place, one building, and an agent
// trajectory with its own edges — for import benchmarks at sizes no real file in the repository has.
#ifndef SGPLAN_BENCH_SUPPORT_HYDRA_LIKE_GRAPH_H_
#define SGPLAN_BENCH_SUPPORT_HYDRA_LIKE_GRAPH_H_

#include <cstdint>
#include <string>

namespace sgplan::bench {

struct HydraLikeCounts {
  uint64_t places = 0, rooms = 0, objects = 0, agents = 0, edges = 0;
};

// About `places` places (rounded to whole rooms of 20 x 20 x 2); the JSON text, and what it holds.
std::string HydraLikeGraphJson(uint64_t places, uint64_t seed, HydraLikeCounts* counts);

}  // namespace sgplan::bench

#endif  // SGPLAN_BENCH_SUPPORT_HYDRA_LIKE_GRAPH_H_
