#include "nodes/kernels/embree.hpp"

#include <algorithm>

namespace grotto::kernels::embree {

RTCDevice device() {
  static const std::unique_ptr<RTCDeviceTy, void (*)(RTCDevice)> d(rtcNewDevice(nullptr),
                                                                   [](RTCDevice x) {
                                                                     if (x) rtcReleaseDevice(x);
                                                                   });
  return d.get();
}

Scene new_scene() {
  RTCDevice d = device();
  return Scene(d ? rtcNewScene(d) : nullptr);
}

bool add_triangles(RTCScene scene, const Mesh& mesh, unsigned id,
                   const std::vector<std::uint32_t>* triangles) {
  RTCDevice d = device();
  if (!d || !scene) return false;
  RTCGeometry geometry = rtcNewGeometry(d, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (!geometry) return false;
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.positions.size()));
  auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t),
      triangles ? triangles->size() : mesh.triangle_count()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    return false;
  }
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    vertices[3 * i] = mesh.positions[i].x;
    vertices[3 * i + 1] = mesh.positions[i].y;
    vertices[3 * i + 2] = mesh.positions[i].z;
  }
  if (!triangles) {
    std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
  } else {
    for (std::size_t i = 0; i < triangles->size(); ++i)
      std::copy_n(mesh.indices.begin() + 3 * std::ptrdiff_t{(*triangles)[i]}, 3, indices + 3 * i);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, id);
  rtcReleaseGeometry(geometry);
  return rtcGetDeviceError(d) == RTC_ERROR_NONE;
}

std::string error_text() {
  RTCDevice d = device();
  if (!d) {
    const std::string why = library_error();
    return why.empty() ? "Embree could not start" : "Embree could not start: " + why;
  }
  return "Embree error " + std::to_string(static_cast<int>(rtcGetDeviceError(d)));
}

}  // namespace grotto::kernels::embree
