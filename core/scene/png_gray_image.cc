// libpng reader for 8-bit greyscale maps held in memory; errors longjmp back here and become Status values.
#include "core/scene/png_gray_image.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace sgplan::scene {
namespace {

struct PngErrorState {
  std::jmp_buf jump;
  char message[256] = {0};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  std::longjmp(state->jump, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

struct MemoryReader {
  absl::string_view bytes;
  size_t offset = 0;
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > reader->bytes.size() - reader->offset) png_error(png, "unexpected end of data");
  std::memcpy(out, reader->bytes.data() + reader->offset, length);
  reader->offset += length;
}

}  // namespace

absl::StatusOr<GrayImage> DecodeGrayPng(absl::string_view bytes, absl::string_view name, int64_t height, int64_t width,
                                        const common::Interrupt* interrupt) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": not a PNG file"));
  }
  PngErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, OnPngError, OnPngWarning);
  if (png == nullptr) return absl::InternalError("libpng: cannot create read struct");
  png_infop info = png_create_info_struct(png);
  // Everything libpng-owned or touched between setjmp and longjmp lives outside the jump scope.
  MemoryReader reader{bytes, 8};
  GrayImage image;
  absl::Status status;
  if (setjmp(state.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return absl::InvalidArgumentError(absl::StrCat(name, ": corrupt or truncated PNG: ", state.message));
  }
  png_set_read_fn(png, &reader, ReadFromMemory);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 png_width = png_get_image_width(png, info);
  const png_uint_32 png_height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  if (png_height != height || png_width != width) {
    status =
        absl::InvalidArgumentError(absl::StrCat(name, ": map is ", png_height, " rows x ", png_width,
                                                " cols but the floor's grid_map_size is [", height, ", ", width, "]"));
  } else if (color_type != PNG_COLOR_TYPE_GRAY || bit_depth != 8) {
    status = absl::InvalidArgumentError(absl::StrCat(name, ": expected an 8-bit greyscale map, got colour type ",
                                                     color_type, " with bit depth ", bit_depth));
  }
  if (!status.ok()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return status;
  }
  image.width = static_cast<int32_t>(png_width);
  image.height = static_cast<int32_t>(png_height);
  image.pixels.resize(static_cast<size_t>(png_width) * png_height);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 r = 0; r < png_height; ++r) {
      if (interrupt != nullptr && (r & 63) == 0 && interrupt->Stopped()) {
        status = interrupt->ToStatus(absl::StrCat(r, " rows of ", name), "map decoding");
        break;
      }
      png_read_row(png, image.pixels.data() + static_cast<size_t>(r) * png_width, nullptr);
    }
    if (!status.ok()) break;
  }
  if (status.ok()) png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  if (!status.ok()) return status;
  return image;
}

}  // namespace sgplan::scene
