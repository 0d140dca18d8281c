#include "tests/support/hostile_inputs.h"

namespace sgplan::testing {

std::string GuideAliasBomb(int n) {
  std::string text = "100: &s\n  0: &c\n";
  for (int i = 0; i < n; ++i) text += "    - move(2, 20)\n";
  for (int i = 1; i < n; ++i) text += "  " + std::to_string(i) + ": *c\n";
  for (int i = 1; i < n; ++i) text += std::to_string(100 + i) + ": *s\n";
  return text;
}

std::string BuildingAliasBomb(int n) {
  std::string text =
      "name: Bomb\nuuid: 1\nfloors:\n  0:\n    id: 0\n    uuid: 100\n    grid_map_origin: [0.0, 0.0]\n"
      "    grid_map_resolution: [0.1, 0.1]\n    grid_map_size: [20, 30]\n    ground_z: 0.0\n"
      "    room_map: room_maps/0.png\n    cat_map: cat_maps/0.png\n    rooms:\n      1: &r\n        id: 1\n"
      "        uuid: 101\n        name: kitchen\n        location: [1.0, 0.75, 0.5]\n        objects:\n"
      "          1: &o\n            id: 1\n            uuid: 103\n            name: table\n"
      "            location: [0.6, 0.6, 0.4]\n            action_affordance:\n";
  for (int i = 0; i < n; ++i) text += "            - sit at\n";
  for (int i = 2; i <= n; ++i) text += "          " + std::to_string(i) + ": *o\n";
  for (int i = 2; i <= n; ++i) text += "      " + std::to_string(i) + ": *r\n";
  return text;
}

}  // namespace sgplan::testing
