#include "editor/platform/screenshot.hpp"

// Static: the PNG encoder stays private to this file. The kernels' png.cpp has its own copy for
// the Render node; the editor may not include a kernel header (STYLE.md section 1).
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "editor/platform/gl.hpp"

namespace grotto::editor {

bool write_framebuffer_png(const std::string& path, int width, int height) {
  const auto row_bytes = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> rgb(row_bytes * static_cast<std::size_t>(height));
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  // GL's rows start at the bottom.
  std::vector<unsigned char> flipped(rgb.size());
  for (int y = 0; y < height; ++y)
    std::memcpy(&flipped[static_cast<std::size_t>(y) * row_bytes],
                &rgb[static_cast<std::size_t>(height - 1 - y) * row_bytes], row_bytes);
  const std::string tmp = path + ".tmp.png";
  if (!stbi_write_png(tmp.c_str(), width, height, 3, flipped.data(), static_cast<int>(row_bytes)))
    return false;
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (!ec) return true;
  std::filesystem::remove(tmp, ec);
  return false;
}

}  // namespace grotto::editor
