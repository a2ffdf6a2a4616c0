// The GLB container (glTF 2.0 spec §4.4): a 12-byte header, a JSON chunk and a BIN chunk, each
// 4-byte aligned. Internal to the glTF kernel files (writer, reader, summary); no tinygltf here.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "nodes/kernels/result.hpp"

namespace grotto::kernels::gltf {

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kGlbVersion = 2;
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;  // "BIN\0"
constexpr std::size_t kGlbHeaderBytes = 12;
constexpr std::size_t kChunkHeaderBytes = 8;
constexpr std::uint64_t kMaxGlbBytes = std::numeric_limits<std::uint32_t>::max();

std::uint64_t align4(std::uint64_t n);

// Where the chunks of a checked .glb lie. The BIN fields are 0 when it has no BIN chunk.
struct GlbLayout {
  std::size_t json_offset = 0;  // byte offset of the JSON text in the file
  std::size_t json_size = 0;  // bytes of JSON text, trailing padding included
  std::size_t bin_offset = 0;  // byte offset of the BIN chunk's data in the file
  std::size_t bin_size = 0;  // bytes of BIN chunk data, padding included
};

// Checks the 12-byte header and that every chunk lies inside the declared length (tinygltf's
// own BIN bound ignores the 8-byte chunk header). Errors: kInvalidInput ("glb") with a sentence.
KernelResult<GlbLayout> read_glb_layout(std::span<const std::uint8_t> bytes);

// False when arrays and objects in JSON text nest deeper than `max_depth`; strings are skipped.
// Malformed JSON is left for the parser to report.
bool json_depth_within(std::span<const std::uint8_t> text, int max_depth);

// A framed .glb whose BIN chunk is zeroed, for the caller to fill at bytes[bin_offset...].
struct GlbFrame {
  std::vector<std::uint8_t> bytes;  // the whole file
  std::size_t bin_offset = 0;  // where the BIN chunk's data starts
};

// Frames `json` (padded with spaces to 4 bytes) and a zeroed BIN chunk of `bin_bytes` (a multiple
// of 4). The caller checks that the total fits kMaxGlbBytes.
GlbFrame frame_glb(std::string json, std::size_t bin_bytes);

}  // namespace grotto::kernels::gltf
