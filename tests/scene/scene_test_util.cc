// Test helpers: temp dirs, PNG write/read with libpng, the synthetic building.
#include "tests/scene/scene_test_util.h"

#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sgplan::scene::testing {

std::filesystem::path MakeTempDir(const std::string& tag) {
  static int counter = 0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("sgplan_scene_" + tag + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void WriteGrayPng(const std::filesystem::path& path, int width, int height, const std::vector<uint8_t>& pixels) {
  std::filesystem::create_directories(path.parent_path());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < height; ++r) png_write_row(png, pixels.data() + static_cast<size_t>(r) * width);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

std::vector<uint8_t> ReadGrayPngForTest(const std::filesystem::path& path, int* width, int* height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
  image.format = PNG_FORMAT_GRAY;
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) return {};
  *width = static_cast<int>(image.width);
  *height = static_cast<int>(image.height);
  return pixels;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

constexpr char kYaml[] = R"(floors:
  0:
    id: 0
    uuid: 100
    name: A
    grid_map_origin: [0.0, 0.0]
    grid_map_resolution: [0.1, 0.1]
    grid_map_size: [20, 30]
    ground_z: 0.0
    room_map: room_maps/0.png
    cat_map: cat_maps/0.png
    up_stairs_id: 9
    up_stairs_portal: [17, 25]
    up_stairs_cost: 3.5
    down_stairs_id: -1
    down_stairs_portal: null
    down_stairs_cost: .inf
    rooms:
      1:
        id: 1
        uuid: 101
        name: kitchen
        location: [1.0, 0.75, 0.5]
        size: [2.0, 1.5, 1.0]
        connected_room_ids: [2]
        connected_room_uuids: [102]
        objects:
          1:
            id: 1
            uuid: 103
            name: table
            location: [0.6, 0.6, 0.4]
            size: [0.2, 0.2, 0.8]
            action_affordance: &aff
            - place on
            - sit at
            material: [wood, null]
      2:
        id: 2
        uuid: 102
        name: bedroom
        location: [1.0, 2.2, 0.5]
        connected_room_uuids: [101]
  1:
    id: 1
    uuid: 200
    name: B
    grid_map_origin: [0.0, 0.0]
    grid_map_resolution: [0.1, 0.1]
    grid_map_size: [20, 30]
    ground_z: 3.0
    room_map: room_maps/1.png
    cat_map: cat_maps/1.png
    up_stairs_portal: null
    up_stairs_cost: null
    down_stairs_id: 9
    down_stairs_portal: [17, 25]
    down_stairs_cost: 3.5
    rooms:
      3:
        id: 3
        uuid: 201
        name: office
        location: [1.0, 1.5, 3.5]
        connected_room_uuids: []
name: Synthetic
uuid: 1
)";

}  // namespace

void WriteSyntheticFiles(const SyntheticBuilding& b) {
  WriteText(b.dir / "building.yaml", b.yaml);
  for (int f = 0; f < 2; ++f) {
    WriteGrayPng(b.dir / "room_maps" / (std::to_string(f) + ".png"), SyntheticBuilding::kCols, SyntheticBuilding::kRows,
                 b.rooms[f]);
    WriteGrayPng(b.dir / "cat_maps" / (std::to_string(f) + ".png"), SyntheticBuilding::kCols, SyntheticBuilding::kRows,
                 b.cats[f]);
  }
}

SyntheticBuilding WriteSyntheticBuilding(const std::string& tag) {
  SyntheticBuilding b;
  b.dir = MakeTempDir(tag);
  b.yaml = kYaml;
  const int rows = SyntheticBuilding::kRows, cols = SyntheticBuilding::kCols;
  for (int f = 0; f < 2; ++f) {
    b.rooms[f].assign(rows * cols, 0);  // v = 0: no room
    b.cats[f].assign(rows * cols, 2);   // v = 2: wall (category -3)
    for (int r = 1; r < rows - 1; ++r) {
      for (int c = 1; c < cols - 1; ++c) {
        const int cell = r * cols + c;
        if (f == 0 && c == 15 && (r < 9 || r > 11)) continue;  // the wall between the rooms, door at 9..11
        b.cats[f][cell] = 5;                                   // ground
        b.rooms[f][cell] = static_cast<uint8_t>(5 + (f == 1 ? 3 : (c <= 15 ? 1 : 2)));
      }
    }
  }
  for (int r = 5; r <= 6; ++r) {
    for (int c = 5; c <= 6; ++c) b.cats[0][r * cols + c] = 5 + 1;  // object id 1
  }
  b.cats[0][17 * cols + 25] = 4;  // stairs up (category -1)
  b.cats[1][17 * cols + 25] = 3;  // stairs down (category -2)
  WriteSyntheticFiles(b);
  return b;
}

void WriteOpenGridBuilding(const std::filesystem::path& dir, int rows, int cols) {
  std::filesystem::create_directories(dir);
  WriteText(dir / "building.yaml",
            "name: Open\nuuid: 1\nfloors:\n  0:\n    id: 0\n    uuid: 10\n    grid_map_origin: [0.0, 0.0]\n"
            "    grid_map_resolution: [0.1, 0.1]\n    grid_map_size: [" +
                std::to_string(rows) + ", " + std::to_string(cols) +
                "]\n    ground_z: 0.0\n    room_map: room_maps/0.png\n    cat_map: cat_maps/0.png\n    rooms:\n"
                "      1:\n        id: 1\n        uuid: 11\n        name: hall\n        location: [1.0, 1.0, 0.5]\n");
  const std::vector<uint8_t> ground(static_cast<size_t>(rows) * cols, 5);  // category 0
  const std::vector<uint8_t> room(static_cast<size_t>(rows) * cols, 6);    // room id 1
  WriteGrayPng(dir / "room_maps" / "0.png", cols, rows, room);
  WriteGrayPng(dir / "cat_maps" / "0.png", cols, rows, ground);
}

}  // namespace sgplan::scene::testing
