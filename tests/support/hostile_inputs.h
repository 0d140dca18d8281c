// Test support: small documents that cost far more than their size to walk — YAML whose nested anchors and
// aliases expand to n^3 nodes — in the two formats clients send (a reference guide table and building.yaml).
#ifndef SGPLAN_TESTS_SUPPORT_HOSTILE_INPUTS_H_
#define SGPLAN_TESTS_SUPPORT_HOSTILE_INPUTS_H_

#include <string>

namespace sgplan::testing {

// llm_heuristic.yaml: room 100's state 0 lists `move(2, 20)` n times, its states 1..n-1 alias that list, and rooms
// 101..100+n-1 alias room 100: n^3 calls from about 36 n bytes (n = 650: 23 KB).
std::string GuideAliasBomb(int n);

// building.yaml over the synthetic building's floor 0 (room_maps/0.png, cat_maps/0.png, 20 x 30): room 1's
// object 1 lists n affordances, objects 2..n alias object 1 and rooms 2..n alias room 1: n^3 affordances from
// about 55 n bytes (n = 150: 8 KB).
std::string BuildingAliasBomb(int n);

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_SUPPORT_HOSTILE_INPUTS_H_
