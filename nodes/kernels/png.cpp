#include "nodes/kernels/png.hpp"

#include <algorithm>
#include <cstring>
#include <new>
#include <string>

// The only translation unit with the stb_image_write implementation.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace grotto::kernels {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* p = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}

bool has_pixels(const Image& image) {
  return image.width > 0 && image.height > 0 &&
         image.rgb.size() == static_cast<std::size_t>(image.width) *
                                 static_cast<std::size_t>(image.height) * 3;
}

}  // namespace

KernelResult<std::vector<std::uint8_t>> encode_png(const Image& image) {
  if (!has_pixels(image))
    return invalid_input("image", "the picture has no pixels or its pixel buffer has the wrong size");
  std::vector<std::uint8_t> out;
  try {
    out.reserve(image.rgb.size() / 2 + 1024);
  } catch (const std::bad_alloc&) {
    return too_large("image", "not enough memory to encode the picture; render a smaller one");
  }
  const int ok = stbi_write_png_to_func(append_bytes, &out, image.width, image.height, 3,
                                        image.rgb.data(), image.width * 3);
  if (!ok || out.empty()) return KernelError{KernelErrc::kFailed, "image", "PNG encoding failed"};
  return out;
}

KernelResult<Image> contact_sheet(const std::vector<const Image*>& images,
                                  const ContactSheetParams& params) {
  if (images.empty()) return invalid_input("images", "connect at least one picture");
  if (params.columns < 1) return invalid_input("columns", "columns must be at least 1");
  if (params.gap < 0 || params.gap > 256) return invalid_input("gap", "gap must be 0..256 pixels");
  int cell_w = 0, cell_h = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!images[i] || !has_pixels(*images[i]))
      return invalid_input("images[" + std::to_string(i) + "]", "this picture has no pixels");
    cell_w = std::max(cell_w, images[i]->width);
    cell_h = std::max(cell_h, images[i]->height);
  }
  const auto count = static_cast<std::int64_t>(images.size());
  const std::int64_t columns = std::min<std::int64_t>(params.columns, count);
  const std::int64_t rows = (count + columns - 1) / columns;
  const std::int64_t w = columns * (cell_w + params.gap) + params.gap;
  const std::int64_t h = rows * (cell_h + params.gap) + params.gap;
  if (w * h > params.max_pixel_count)
    return too_large("images", "the contact sheet would be " + std::to_string(w) + " x " +
                                   std::to_string(h) + " pixels; use fewer or smaller frames");
  Image sheet;
  sheet.width = static_cast<int>(w);
  sheet.height = static_cast<int>(h);
  try {
    sheet.rgb.assign(static_cast<std::size_t>(w * h * 3), params.background);
  } catch (const std::bad_alloc&) {
    return too_large("images", "not enough memory for the contact sheet; use fewer frames");
  }
  for (std::int64_t i = 0; i < count; ++i) {
    const Image& tile = *images[static_cast<std::size_t>(i)];
    const std::int64_t x0 = params.gap + (i % columns) * (cell_w + params.gap);
    const std::int64_t y0 = params.gap + (i / columns) * (cell_h + params.gap);
    for (int y = 0; y < tile.height; ++y)
      std::memcpy(&sheet.rgb[static_cast<std::size_t>(((y0 + y) * w + x0) * 3)],
                  &tile.rgb[static_cast<std::size_t>(y) * tile.width * 3],
                  static_cast<std::size_t>(tile.width) * 3);
  }
  return sheet;
}

}  // namespace grotto::kernels
