// The geometry port types, and typed access to a node's inputs and outputs.
#pragma once

#include <cassert>
#include <memory>
#include <string_view>
#include <utility>

#include "graph/node_decl.hpp"
#include "graph/registry.hpp"
#include "nodes/kernels/navigation.hpp"
#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::nodes {

// Port type names, stable once shipped (they appear in `grotto nodes --json`).
inline constexpr const char* kCurveType = "Curve";
inline constexpr const char* kMeshType = "Mesh";
inline constexpr const char* kGltfType = "Gltf";
inline constexpr const char* kImageType = "Image";
inline constexpr const char* kInstancesType = "Instances";
inline constexpr const char* kLinesType = "Lines";
inline constexpr const char* kNavReportType = "NavReport";

template <class T>
struct PortTraits;
template <>
struct PortTraits<kernels::Curve> {
  static constexpr const char* kName = kCurveType;
};
template <>
struct PortTraits<kernels::Mesh> {
  static constexpr const char* kName = kMeshType;
};
template <>
struct PortTraits<kernels::GlbDocument> {
  static constexpr const char* kName = kGltfType;
};
template <>
struct PortTraits<kernels::Image> {
  static constexpr const char* kName = kImageType;
};
template <>
struct PortTraits<kernels::Instances> {
  static constexpr const char* kName = kInstancesType;
};
template <>
struct PortTraits<kernels::Lines> {
  static constexpr const char* kName = kLinesType;
};

template <>
struct PortTraits<kernels::NavigationReport> {
  static constexpr const char* kName = kNavReportType;
};

void register_port_types(graph::Registry& registry);

// The value on an input port as T, or nullptr when the port is unconnected.
template <class T>
const T* input_as(const graph::Value& value) {
  if (!value) return nullptr;
  assert(value.type && std::string_view(value.type->name) == PortTraits<T>::kName &&
         "input_as: the port carries another type");
  return static_cast<const T*>(value.data.get());
}
template <class T>
const T* input_as(const graph::ExecContext& ctx, std::string_view port) {
  return input_as<T>(ctx.input(port));
}

template <class T>
void output_as(graph::ExecContext& ctx, std::string_view port, T value) {
  ctx.set_output(port, std::make_shared<const T>(std::move(value)));
}

// Reports a kernel error on the node: a field naming one of its params ("points[3].tangent"
// names "points") becomes a param error (bad input), one naming an input port an input error,
// anything else an evaluation failure.
void fail_from_kernel(graph::ExecContext& ctx, const kernels::KernelError& error);

// Converts a graph vector param to GLM.
inline glm::dvec3 to_glm(const graph::Vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace grotto::nodes
