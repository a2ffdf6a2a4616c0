// Coarse stand-ins for a big scene, drawn while the camera moves. On software GL the picture of
// a big cave takes several frames (long-cave-128: ~1.3 M triangles with its instances, ~10,000
// triangles per ms); while the user orbits, pans or zooms, a picture of about
// kCoarseTriangleBudget triangles follows the camera in every frame instead, and the full
// picture is drawn, in slices, once the camera rests (docs/editor.md, "Big caves").
//
// A coarse mesh is an index buffer over its mesh's own vertices (so it shares the mesh's vertex
// buffer on the GPU), made by meshoptimizer. The buffers are built on
// a background thread below the UI's priority, never in a frame.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "editor/viewport/scene.hpp"

namespace grotto::editor {

// The triangles drawn per coarse picture, instances counted: about 4 ms of llvmpipe here.
constexpr std::size_t kCoarseTriangleBudget = 40000;

// Triangles a scene's picture draws: each mesh's, times its instances.
std::size_t drawn_triangles(const Scene& scene);

// The triangles each of `scene.meshes` keeps in its coarse picture (same order): empty when the
// scene draws no more than `budget` triangles (the full picture is then as fast). Else the
// plain meshes (the cave) may take half of the budget and the instanced ones the rest, what
// either does not need going to the other; within each half every mesh keeps the same
// fraction of its triangles, but at least kMinCoarseTriangles (or all of a smaller mesh).
constexpr std::size_t kMinCoarseTriangles = 8;
std::vector<std::size_t> coarse_targets(const Scene& scene, std::size_t budget);

// An index buffer over `mesh`'s vertices with about `target` triangles (at most twice as many),
// front faces kept counter-clockwise. Meshes of up to
// kEdgeCollapseTriangles (assets) go through meshoptimizer's edge-collapse simplifier, which
// keeps their shape; bigger ones (a cave: ~10 ms for 256k triangles against ~150 ms), and
// those it stops short of twice the target, through vertex clustering. `mesh`'s own indices
// when it has no more than `target`.
constexpr std::size_t kEdgeCollapseTriangles = 20000;
std::vector<std::uint32_t> coarse_indices(const kernels::Mesh& mesh, std::size_t target);

// The coarse index buffers of one scene: one per scene mesh, in its order.
struct CoarseScene {
  std::uint64_t generation = 0;  // the caller's number for the scene it was requested for
  std::vector<std::vector<std::uint32_t>> indices;
};

// Builds coarse scenes on its own thread, one at a time: a request replaces one not yet
// started, and only the newest request's result is kept.
class CoarseBuilder {
 public:
  CoarseBuilder() = default;
  ~CoarseBuilder();
  CoarseBuilder(const CoarseBuilder&) = delete;
  CoarseBuilder& operator=(const CoarseBuilder&) = delete;

  // Builds the coarse buffers of `scene` (its meshes are shared, read-only) for `targets`
  // (coarse_targets of it, not empty). Starts the thread on first use.
  void request(const Scene& scene, std::vector<std::size_t> targets, std::uint64_t generation);
  // The newest request's result, once it is finished (then cleared); nothing before that, or
  // when a newer request is pending.
  std::optional<CoarseScene> take();

 private:
  struct Job {
    std::vector<std::shared_ptr<const kernels::Mesh>> meshes;
    std::vector<std::size_t> targets;
    std::uint64_t generation = 0;
  };
  void run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> pending_;
  std::optional<CoarseScene> done_;
  std::uint64_t newest_ = 0;  // generation of the newest request
  bool is_stopping_ = false;
  std::thread thread_;
};

}  // namespace grotto::editor
