// Decodes 8-bit greyscale PNG maps (the reference scenes' room and category maps) from memory with libpng. The
// header's dimensions are checked against the size the caller expects before any pixel memory is allocated,
// rows are decoded one at a time with the caller's stop condition polled between them, and libpng errors
// (truncated or corrupt data) become a Status naming the map.
#ifndef SGPLAN_CORE_SCENE_PNG_GRAY_IMAGE_H_
#define SGPLAN_CORE_SCENE_PNG_GRAY_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/interrupt.h"

namespace sgplan::scene {

struct GrayImage {
  int32_t width = 0;
  int32_t height = 0;
  std::vector<uint8_t> pixels;  // height * width, row-major
};

// `name` labels messages. A header other than `height` rows x `width` columns is INVALID_ARGUMENT, before the
// pixels are allocated; `interrupt` may be null.
absl::StatusOr<GrayImage> DecodeGrayPng(absl::string_view bytes, absl::string_view name, int64_t height, int64_t width,
                                        const common::Interrupt* interrupt);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_PNG_GRAY_IMAGE_H_
