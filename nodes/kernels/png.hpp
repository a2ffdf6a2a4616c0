// 8-bit pictures: PNG encoding (stb_image_write, used in png.cpp only) and contact sheets.
#pragma once

#include <cstdint>
#include <vector>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

// Encodes `image.rgb` as a PNG file (8-bit RGB, no metadata). Deterministic: the same pixels
// give the same bytes. Errors: kInvalidInput "image" when the size is not positive or rgb does
// not hold width x height x 3 bytes; kFailed if the encoder fails.
KernelResult<std::vector<std::uint8_t>> encode_png(const Image& image);

struct ContactSheetParams {
  int columns = 4;              // tiles per row, >= 1
  int gap = 4;                  // pixels between tiles and around the sheet, 0..256
  std::uint8_t background = 16;  // grey level of the gaps
  std::int64_t max_pixel_count = std::int64_t{1} << 26;  // refuse (kTooLarge) above this
};

// Tiles pictures row by row, left to right, in the given order, each at its own size in a cell
// as large as the largest picture (top-left aligned). The result has rgb filled and png empty.
// Errors: kInvalidInput "images" (none, or one without pixels), "columns", "gap"; kTooLarge
// "images" when the sheet would exceed max_pixel_count.
KernelResult<Image> contact_sheet(const std::vector<const Image*>& images,
                                  const ContactSheetParams& params);

}  // namespace grotto::kernels
