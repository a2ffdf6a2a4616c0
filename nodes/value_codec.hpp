// Byte encodings of port values for the on-disk cache (graph/disk_cache.hpp). Raw little-endian
// arrays with counts; decoding checks every count against the bytes and returns nullptr for
// anything malformed, so a damaged entry is recomputed rather than trusted.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace grotto::nodes {

std::string encode_curve(const void* curve);
std::shared_ptr<const void> decode_curve(std::string_view bytes);
std::string encode_mesh(const void* mesh);
std::shared_ptr<const void> decode_mesh(std::string_view bytes);
std::string encode_glb(const void* document);
std::shared_ptr<const void> decode_glb(std::string_view bytes);
// A navigation report as a JSON object (the keys of docs/navigation.md), which is also how the
// CLI reads a NavReport value without seeing the kernel type.
std::string encode_nav_report(const void* report);
std::shared_ptr<const void> decode_nav_report(std::string_view bytes);

}  // namespace grotto::nodes
