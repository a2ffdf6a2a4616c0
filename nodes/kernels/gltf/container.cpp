#include "nodes/kernels/gltf/container.hpp"

#include <bit>
#include <cstring>
#include <utility>

namespace grotto::kernels::gltf {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and these files copy them as host numbers");

std::uint32_t read_u32(const std::uint8_t* p) {
  std::uint32_t value = 0;
  std::memcpy(&value, p, sizeof(value));
  return value;
}

void put_u32(std::uint8_t* out, std::uint32_t v) { std::memcpy(out, &v, sizeof v); }

}  // namespace

std::uint64_t align4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

KernelResult<GlbLayout> read_glb_layout(std::span<const std::uint8_t> bytes) {
  const auto bad = [](std::string message) { return invalid_input("glb", std::move(message)); };
  GlbLayout layout;
  if (bytes.size() < kGlbHeaderBytes || read_u32(bytes.data()) != kGlbMagic) {
    return bad(
        "The file is not a glTF binary (.glb): it does not start with the \"glTF\" header; "
        "pick a .glb file.");
  }
  const std::uint32_t version = read_u32(bytes.data() + 4);
  if (version != kGlbVersion) {
    return bad("The .glb is container version " + std::to_string(version) +
               "; only glTF 2.0 (version 2) can be read, so re-export it as glTF 2.0.");
  }
  const std::uint64_t length = read_u32(bytes.data() + 8);
  if (length > bytes.size()) {
    return bad("The .glb is truncated: its header declares " + std::to_string(length) +
               " bytes but only " + std::to_string(bytes.size()) +
               " are there; copy or export it again.");
  }
  if (length < bytes.size()) {
    return bad("The .glb has " + std::to_string(bytes.size() - length) +
               " unexpected bytes after the end its header declares (" + std::to_string(length) +
               " bytes); the file is damaged, export it again.");
  }
  std::size_t offset = kGlbHeaderBytes;
  int chunk_index = 0;
  for (; offset < length; ++chunk_index) {
    const std::string chunk = "chunk " + std::to_string(chunk_index);
    if (length - offset < kChunkHeaderBytes) {
      return bad("The .glb is damaged: the header of " + chunk + " is cut off; export it again.");
    }
    const std::uint64_t chunk_length = read_u32(bytes.data() + offset);
    const std::uint32_t chunk_type = read_u32(bytes.data() + offset + 4);
    if (chunk_length > length - offset - kChunkHeaderBytes) {
      return bad("The .glb is damaged: " + chunk + " declares " + std::to_string(chunk_length) +
                 " bytes, past the end of the file; export it again.");
    }
    if (chunk_length % 4 != 0) {
      return bad("The .glb is damaged: " + chunk + " is " + std::to_string(chunk_length) +
                 " bytes long, but glTF chunks are padded to a multiple of 4; export it again.");
    }
    if (chunk_index == 0) {
      if (chunk_type != kChunkJson || chunk_length == 0) {
        return bad(
            "The .glb is damaged: its first chunk is not the JSON description; export it "
            "again.");
      }
      layout.json_offset = offset + kChunkHeaderBytes;
      layout.json_size = static_cast<std::size_t>(chunk_length);
    } else if (chunk_index == 1) {
      if (chunk_type != kChunkBin) {
        return bad(
            "The .glb has an unknown chunk where its binary (BIN) chunk belongs; re-export it "
            "without extensions.");
      }
      layout.bin_offset = offset + kChunkHeaderBytes;
      layout.bin_size = static_cast<std::size_t>(chunk_length);
    }
    offset += kChunkHeaderBytes + static_cast<std::size_t>(chunk_length);
  }
  if (chunk_index == 0) {
    return bad("The .glb is damaged: it has no JSON chunk; export it again.");
  }
  return layout;
}

bool json_depth_within(std::span<const std::uint8_t> text, int max_depth) {
  int depth = 0;
  bool is_in_string = false;
  bool is_escaped = false;
  for (const std::uint8_t c : text) {
    if (is_in_string) {
      if (is_escaped) {
        is_escaped = false;
      } else if (c == '\\') {
        is_escaped = true;
      } else if (c == '"') {
        is_in_string = false;
      }
    } else if (c == '"') {
      is_in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

GlbFrame frame_glb(std::string json, std::size_t bin_bytes) {
  json.resize(align4(json.size()), ' ');  // the JSON chunk is padded with spaces
  GlbFrame frame;
  const std::size_t total =
      kGlbHeaderBytes + kChunkHeaderBytes + json.size() + kChunkHeaderBytes + bin_bytes;
  frame.bytes.resize(total);  // zeroed, so the BIN chunk's alignment padding is zeros
  std::uint8_t* out = frame.bytes.data();
  put_u32(out, kGlbMagic);
  put_u32(out + 4, kGlbVersion);
  put_u32(out + 8, static_cast<std::uint32_t>(total));
  out += kGlbHeaderBytes;
  put_u32(out, static_cast<std::uint32_t>(json.size()));
  put_u32(out + 4, kChunkJson);
  std::memcpy(out + kChunkHeaderBytes, json.data(), json.size());
  out += kChunkHeaderBytes + json.size();
  put_u32(out, static_cast<std::uint32_t>(bin_bytes));
  put_u32(out + 4, kChunkBin);
  frame.bin_offset = static_cast<std::size_t>(out + kChunkHeaderBytes - frame.bytes.data());
  return frame;
}

}  // namespace grotto::kernels::gltf
