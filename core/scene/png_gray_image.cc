// libpng reader for 8-bit greyscale maps; errors longjmp back here and become Status values.
#include "core/scene/png_gray_image.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <memory>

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

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

absl::StatusOr<GrayImage> ReadGrayPng(const std::string& path, uint64_t max_pixels) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) return absl::NotFoundError(absl::StrCat(path, ": cannot open map"));
  unsigned char signature[8];
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a PNG file"));
  }
  PngErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, OnPngError, OnPngWarning);
  if (png == nullptr) return absl::InternalError("libpng: cannot create read struct");
  png_infop info = png_create_info_struct(png);
  // Everything libpng-owned or touched between setjmp and longjmp lives outside the jump scope.
  GrayImage image;
  std::vector<png_bytep> rows;
  absl::Status status;
  if (setjmp(state.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return absl::InvalidArgumentError(absl::StrCat(path, ": corrupt or truncated PNG: ", state.message));
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  if (static_cast<uint64_t>(width) * height > max_pixels) {
    status = absl::ResourceExhaustedError(
        absl::StrCat(path, ": ", width, "x", height, " pixels exceed the limit of ", max_pixels));
  } else if (color_type != PNG_COLOR_TYPE_GRAY || bit_depth != 8) {
    status = absl::InvalidArgumentError(absl::StrCat(path, ": expected an 8-bit greyscale map, got colour type ",
                                                     color_type, " with bit depth ", bit_depth));
  }
  if (!status.ok()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return status;
  }
  image.width = static_cast<int32_t>(width);
  image.height = static_cast<int32_t>(height);
  image.pixels.resize(static_cast<size_t>(width) * height);
  rows.resize(height);
  for (png_uint_32 r = 0; r < height; ++r) rows[r] = image.pixels.data() + static_cast<size_t>(r) * width;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace sgplan::scene
