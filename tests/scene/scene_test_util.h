// Helpers for scene tests: temporary directories, 8-bit greyscale PNG writing, and a small synthetic
// reference-grid building (two floors, rooms, an object, stairs) whose every cell is known.
#ifndef SGPLAN_TESTS_SCENE_SCENE_TEST_UTIL_H_
#define SGPLAN_TESTS_SCENE_SCENE_TEST_UTIL_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sgplan::scene::testing {

// A fresh empty directory under the system temp dir.
std::filesystem::path MakeTempDir(const std::string& tag);
void WriteGrayPng(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& pixels);
void WriteText(const std::filesystem::path& path, const std::string& text);
std::string ReadText(const std::filesystem::path& path);
// Decodes an 8-bit greyscale PNG (independently of the importer's reader); empty on failure.
std::vector<uint8_t> ReadGrayPngForTest(const std::filesystem::path& path, int* width, int* height);

// The synthetic building: floors 0 and 1, each 20 rows x 30 cols, resolution 0.1 m, origin (0, 0).
// Floor 0 (uuid 100): room id 1 (uuid 101, "kitchen") in cols 1..14, room id 2 (uuid 102, "bedroom") in cols
// 16..28, a wall at col 15 with a door at rows 9..11, walls on the border; object id 1 (uuid 103, "table") is
// the 2x2 footprint at rows 5..6, cols 5..6 in room 1. Floor 1 (uuid 200): room id 3 (uuid 201, "office") in
// cols 1..28. Stairs: floor 0 up portal [17, 25] joins floor 1 down portal [17, 25], cost 3.5.
struct SyntheticBuilding {
  std::filesystem::path dir;
  std::string yaml;               // building.yaml text as written
  std::vector<uint8_t> rooms[2];  // room map pixels per floor
  std::vector<uint8_t> cats[2];   // category map pixels per floor
  static constexpr int kRows = 20;
  static constexpr int kCols = 30;
};
SyntheticBuilding WriteSyntheticBuilding(const std::string& tag);
// Rewrites files of a synthetic building (e.g. to break them).
void WriteSyntheticFiles(const SyntheticBuilding& b);

// An open one-floor building in `dir`: rows x cols cells at 0.1 m, every cell ground in room id 1 (uuid 11), no
// objects, so every cell is a node (a few kilobytes of files for millions of nodes).
void WriteOpenGridBuilding(const std::filesystem::path& dir, int rows, int cols);

}  // namespace sgplan::scene::testing

#endif  // SGPLAN_TESTS_SCENE_SCENE_TEST_UTIL_H_
