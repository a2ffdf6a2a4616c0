#include "editor/viewport/coarse_mesh.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

#include "editor/model/live_eval.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::editor {

std::size_t drawn_triangles(const Scene& scene) {
  std::size_t n = 0;
  for (const auto& m : scene.meshes) {
    if (!m.mesh) continue;
    const std::size_t copies = m.transforms.empty() ? 1 : m.transforms.size() / 16;
    n += m.mesh->triangle_count() * copies;
  }
  return n;
}

std::vector<std::size_t> coarse_targets(const Scene& scene, std::size_t budget) {
  std::size_t plain = 0, instanced = 0;
  for (const auto& m : scene.meshes) {
    if (!m.mesh) continue;
    if (m.transforms.empty())
      plain += m.mesh->triangle_count();
    else
      instanced += m.mesh->triangle_count() * (m.transforms.size() / 16);
  }
  if (plain + instanced <= budget) return {};
  // The cave (plain meshes) may take half of the budget, the instances the rest; what either
  // does not need goes to the other.
  const std::size_t instanced_budget = budget - std::min(plain, budget / 2);
  const std::size_t plain_budget = budget - std::min(instanced, instanced_budget);
  auto fraction = [](std::size_t part, std::size_t whole) {
    return whole == 0 ? 1.0 : std::min(1.0, static_cast<double>(part) / static_cast<double>(whole));
  };
  const double plain_kept = fraction(plain_budget, plain);
  const double instanced_kept = fraction(instanced_budget, instanced);
  std::vector<std::size_t> targets;
  targets.reserve(scene.meshes.size());
  for (const auto& m : scene.meshes) {
    const std::size_t n = m.mesh ? m.mesh->triangle_count() : 0;
    const double kept = m.transforms.empty() ? plain_kept : instanced_kept;
    const auto share = static_cast<std::size_t>(std::ceil(kept * static_cast<double>(n)));
    targets.push_back(std::min(n, std::max(share, kMinCoarseTriangles)));
  }
  return targets;
}

std::vector<std::uint32_t> coarse_indices(const kernels::Mesh& mesh, std::size_t target) {
  if (mesh.triangle_count() <= target || mesh.positions.empty()) return mesh.indices;
  const float* positions = &mesh.positions[0].x;
  const std::size_t target_indices = std::max<std::size_t>(target, 1) * 3;
  std::vector<std::uint32_t> out(mesh.indices.size());
  // Any error is accepted: the triangle count is the goal (the picture is seen while the camera
  // moves), and both simplifiers remove the cheapest detail first.
  constexpr float kAnyError = 1.0f;
  std::size_t n = out.size();
  if (mesh.triangle_count() <= kEdgeCollapseTriangles)
    n = meshopt_simplify(out.data(), mesh.indices.data(), mesh.indices.size(), positions,
                         mesh.positions.size(), sizeof(glm::vec3), target_indices, kAnyError, 0,
                         nullptr);
  if (n > 2 * target_indices)
    n = meshopt_simplifySloppy(out.data(), mesh.indices.data(), mesh.indices.size(), positions,
                               mesh.positions.size(), sizeof(glm::vec3), target_indices,
                               kAnyError, nullptr);
  out.resize(n);
  out.shrink_to_fit();
  return out;
}

CoarseBuilder::~CoarseBuilder() {
  {
    std::lock_guard lock(mutex_);
    is_stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void CoarseBuilder::request(const Scene& scene, std::vector<std::size_t> targets,
                            std::uint64_t generation) {
  Job job;
  for (const auto& m : scene.meshes) job.meshes.push_back(m.mesh);
  job.targets = std::move(targets);
  job.generation = generation;
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(job);
    newest_ = generation;
    done_.reset();
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  }
  wake_.notify_all();
}

std::optional<CoarseScene> CoarseBuilder::take() {
  std::lock_guard lock(mutex_);
  if (!done_ || done_->generation != newest_) return std::nullopt;
  std::optional<CoarseScene> out = std::move(done_);
  done_.reset();
  return out;
}

void CoarseBuilder::run() {
  lower_this_thread_priority();
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return is_stopping_ || pending_.has_value(); });
    if (is_stopping_) return;
    Job job = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    CoarseScene scene;
    scene.generation = job.generation;
    for (std::size_t i = 0; i < job.meshes.size(); ++i)
      scene.indices.push_back(job.meshes[i] && i < job.targets.size()
                                  ? coarse_indices(*job.meshes[i], job.targets[i])
                                  : std::vector<std::uint32_t>{});
    lock.lock();
    if (scene.generation == newest_) done_ = std::move(scene);
  }
}

}  // namespace grotto::editor
