// Reads 8-bit greyscale PNG maps (the reference scenes' room and category maps) with libpng, refusing
// anything larger than a caller-given pixel budget before allocating, and turning libpng errors (truncated or
// corrupt files) into a Status naming the file.
#ifndef SGPLAN_CORE_SCENE_PNG_GRAY_IMAGE_H_
#define SGPLAN_CORE_SCENE_PNG_GRAY_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace sgplan::scene {

struct GrayImage {
  int32_t width = 0;
  int32_t height = 0;
  std::vector<uint8_t> pixels;  // height * width, row-major
};

absl::StatusOr<GrayImage> ReadGrayPng(const std::string& path, uint64_t max_pixels);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_PNG_GRAY_IMAGE_H_
