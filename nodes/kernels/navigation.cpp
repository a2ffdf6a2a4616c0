// The only translation unit that sees Recast and Detour (STYLE.md §1).
#include "nodes/kernels/navigation.hpp"

#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <Recast.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <limits>
#include <memory>
#include <string>

#include <glm/geometric.hpp>

namespace grotto::kernels {
namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "positions are passed to Recast as floats");

constexpr int kVertsPerPoly = 6;  // Detour's DT_VERTS_PER_POLYGON
constexpr float kClearanceSearchCm = 2000.0f;  // findDistanceToWall radius
constexpr int kMaxQueryNodes = 65534;  // Detour's 16-bit node pool limit
const glm::vec3 kReachableColor{0.1f, 0.9f, 0.2f};
const glm::vec3 kPartialColor{0.95f, 0.1f, 0.1f};
const glm::vec3 kClearanceColor{1.0f, 0.85f, 0.1f};

// Keeps Recast's last error message, so a failure can say why.
class Context : public rcContext {
 public:
  Context() : rcContext(true) { enableTimer(false); }
  std::string last_error;

 protected:
  void doLog(const rcLogCategory category, const char* msg, const int len) override {
    if (category == RC_LOG_ERROR)
      last_error.assign(msg, static_cast<std::size_t>(std::max(len, 0)));
  }
};

struct RecastDeleter {
  void operator()(rcHeightfield* p) const { rcFreeHeightField(p); }
  void operator()(rcCompactHeightfield* p) const { rcFreeCompactHeightfield(p); }
  void operator()(rcContourSet* p) const { rcFreeContourSet(p); }
  void operator()(rcPolyMesh* p) const { rcFreePolyMesh(p); }
  void operator()(rcPolyMeshDetail* p) const { rcFreePolyMeshDetail(p); }
  void operator()(dtNavMesh* p) const { dtFreeNavMesh(p); }
  void operator()(dtNavMeshQuery* p) const { dtFreeNavMeshQuery(p); }
};
template <class T>
using Owned = std::unique_ptr<T, RecastDeleter>;

KernelError failed(const std::string& what, const Context& ctx) {
  std::string message = "the navigation mesh could not be built (" + what + ")";
  if (!ctx.last_error.empty()) message += ": " + ctx.last_error;
  return KernelError{KernelErrc::kFailed, "", message};
}

bool is_finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::optional<KernelError> check_mesh(const Mesh& m, const std::string& field) {
  if (m.indices.empty() || m.indices.size() % 3 != 0)
    return invalid_input(field, "the mesh has no triangles; connect a cave mesh with triangles");
  if (m.positions.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return too_large(field, "the mesh has more vertices than Recast can index");
  for (std::uint32_t i : m.indices)
    if (i >= m.positions.size()) return invalid_input(field, "a triangle index is out of range");
  for (const glm::vec3& p : m.positions)
    if (!is_finite(p)) return invalid_input(field, "a vertex position is not finite");
  return std::nullopt;
}

// Placed obstacle meshes in world space, one per instance.
struct Obstacle {
  std::vector<glm::vec3> positions;
  const std::vector<std::uint32_t>* indices = nullptr;
  glm::vec3 lo{0.0f}, hi{0.0f};
};

KernelResult<std::vector<Obstacle>> place_obstacles(
    const std::vector<const Instances*>& obstacles) {
  std::vector<Obstacle> out;
  for (const Instances* in : obstacles) {
    if (!in) continue;
    if (in->asset_index.size() != in->transforms.size())
      return invalid_input("instances", "the instances have mismatched asset and transform counts");
    for (std::size_t i = 0; i < in->transforms.size(); ++i) {
      const std::uint32_t a = in->asset_index[i];
      if (a >= in->assets.size() || !in->assets[a])
        return invalid_input("instances", "an instance refers to an asset that is not there");
      const Mesh& asset = *in->assets[a];
      if (auto e = check_mesh(asset, "instances")) return *e;
      Obstacle o;
      o.indices = &asset.indices;
      o.positions.reserve(asset.positions.size());
      o.lo = glm::vec3(std::numeric_limits<float>::max());
      o.hi = -o.lo;
      for (const glm::vec3& p : asset.positions) {
        const glm::vec3 w = glm::vec3(in->transforms[i] * glm::vec4(p, 1.0f));
        if (!is_finite(w)) return invalid_input("instances", "an instance transform is not finite");
        o.positions.push_back(w);
        o.lo = glm::min(o.lo, w);
        o.hi = glm::max(o.hi, w);
      }
      out.push_back(std::move(o));
    }
  }
  return out;
}

const float* floats(const std::vector<glm::vec3>& v) {
  return reinterpret_cast<const float*>(v.data());
}
const int* ints(const std::vector<std::uint32_t>& v) {
  return reinterpret_cast<const int*>(v.data());
}

// Rasterises an obstacle as solid: in every cell it covers, one span from its lowest to its
// highest surface, with the area (walkable or not) of its top surface.
bool add_solid(Context& ctx, rcHeightfield& hf, const Obstacle& o, float slope_deg, int climb) {
  const int x0 =
      std::clamp(static_cast<int>(std::floor((o.lo.x - hf.bmin[0]) / hf.cs)), 0, hf.width - 1);
  const int x1 =
      std::clamp(static_cast<int>(std::floor((o.hi.x - hf.bmin[0]) / hf.cs)), 0, hf.width - 1);
  const int z0 =
      std::clamp(static_cast<int>(std::floor((o.lo.z - hf.bmin[2]) / hf.cs)), 0, hf.height - 1);
  const int z1 =
      std::clamp(static_cast<int>(std::floor((o.hi.z - hf.bmin[2]) / hf.cs)), 0, hf.height - 1);
  const int w = x1 - x0 + 1, h = z1 - z0 + 1;
  const float bmin[3] = {hf.bmin[0] + x0 * hf.cs, hf.bmin[1], hf.bmin[2] + z0 * hf.cs};
  const float bmax[3] = {bmin[0] + w * hf.cs, hf.bmax[1], bmin[2] + h * hf.cs};
  Owned<rcHeightfield> local(rcAllocHeightfield());
  if (!local || !rcCreateHeightfield(&ctx, *local, w, h, bmin, bmax, hf.cs, hf.ch)) return false;
  const int nt = static_cast<int>(o.indices->size() / 3);
  std::vector<unsigned char> areas(static_cast<std::size_t>(nt), RC_NULL_AREA);
  const int nv = static_cast<int>(o.positions.size());
  rcMarkWalkableTriangles(&ctx, slope_deg, floats(o.positions), nv, ints(*o.indices), nt,
                          areas.data());
  if (!rcRasterizeTriangles(&ctx, floats(o.positions), nv, ints(*o.indices), areas.data(), nt,
                            *local, climb))
    return false;
  for (int z = 0; z < h; ++z)
    for (int x = 0; x < w; ++x) {
      const rcSpan* s = local->spans[x + z * w];
      if (!s) continue;
      const unsigned int lo = s->smin;
      while (s->next) s = s->next;
      if (!rcAddSpan(&ctx, hf, x0 + x, z0 + z, static_cast<unsigned short>(lo),
                     static_cast<unsigned short>(s->smax), static_cast<unsigned char>(s->area),
                     climb))
        return false;
    }
  return true;
}

// The outer hull's top faces the open sky: a walkable span with no span above it is not under
// any roof, so it is not cave floor.
void drop_open_sky(rcHeightfield& hf) {
  for (int i = 0; i < hf.width * hf.height; ++i)
    for (rcSpan* s = hf.spans[i]; s; s = s->next)
      if (!s->next) s->area = RC_NULL_AREA;
}

struct Built {
  Owned<rcPolyMesh> pmesh;
  Owned<rcPolyMeshDetail> dmesh;
};

KernelResult<Built> build_polymesh(const Mesh& cave, const std::vector<Obstacle>& obstacles,
                                   const NavigationParams& p) {
  Context ctx;
  rcConfig cfg{};
  cfg.cs = static_cast<float>(p.cell_size);
  cfg.ch = static_cast<float>(p.cell_height);
  cfg.walkableSlopeAngle = static_cast<float>(p.max_slope_deg);
  cfg.walkableHeight = static_cast<int>(std::ceil(p.agent_height / p.cell_height));
  cfg.walkableClimb = static_cast<int>(std::floor(p.max_climb / p.cell_height));
  cfg.walkableRadius = static_cast<int>(std::ceil(p.agent_radius / p.cell_size));
  cfg.maxEdgeLen = static_cast<int>(600.0 / p.cell_size);
  cfg.maxSimplificationError = 1.3f;
  cfg.minRegionArea = 64;  // 8 x 8 cells: specks below this are dropped
  cfg.mergeRegionArea = 400;  // 20 x 20 cells: smaller regions merge into a neighbour
  cfg.maxVertsPerPoly = kVertsPerPoly;
  cfg.detailSampleDist = cfg.cs * 6.0f;
  cfg.detailSampleMaxError = cfg.ch;

  const int nv = static_cast<int>(cave.positions.size());
  const int nt = static_cast<int>(cave.triangle_count());
  rcCalcBounds(floats(cave.positions), nv, cfg.bmin, cfg.bmax);
  for (const Obstacle& o : obstacles)
    for (int k = 0; k < 3; ++k) {
      cfg.bmin[k] = std::min(cfg.bmin[k], o.lo[k]);
      cfg.bmax[k] = std::max(cfg.bmax[k], o.hi[k]);
    }
  cfg.bmax[1] += cfg.ch;  // room for the topmost span
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  const double cells = static_cast<double>(cfg.width) * static_cast<double>(cfg.height);
  if (cells > static_cast<double>(p.max_cell_count) || cfg.width >= 0xffff || cfg.height >= 0xffff)
    return too_large("cell_size", "the cave spans " + std::to_string(cfg.width) + " x " +
                                      std::to_string(cfg.height) + " cells; raise cell_size");
  if ((cfg.bmax[1] - cfg.bmin[1]) / cfg.ch >= RC_SPAN_MAX_HEIGHT)
    return too_large("cell_height", "the cave is too tall for this cell_height; raise cell_height");

  Owned<rcHeightfield> hf(rcAllocHeightfield());
  if (!hf ||
      !rcCreateHeightfield(&ctx, *hf, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    return failed("heightfield", ctx);
  std::vector<unsigned char> areas(static_cast<std::size_t>(nt), RC_NULL_AREA);
  rcMarkWalkableTriangles(&ctx, cfg.walkableSlopeAngle, floats(cave.positions), nv,
                          ints(cave.indices), nt, areas.data());
  if (!rcRasterizeTriangles(&ctx, floats(cave.positions), nv, ints(cave.indices), areas.data(), nt,
                            *hf, cfg.walkableClimb))
    return failed("rasterising the cave", ctx);
  for (const Obstacle& o : obstacles)
    if (!add_solid(ctx, *hf, o, cfg.walkableSlopeAngle, cfg.walkableClimb))
      return failed("rasterising the instances", ctx);
  drop_open_sky(*hf);
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *hf);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *hf);

  Owned<rcCompactHeightfield> chf(rcAllocCompactHeightfield());
  if (!chf || !rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf, *chf))
    return failed("compact heightfield", ctx);
  hf.reset();
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *chf)) return failed("erosion", ctx);
  if (!rcBuildDistanceField(&ctx, *chf)) return failed("distance field", ctx);
  if (!rcBuildRegions(&ctx, *chf, 0, cfg.minRegionArea, cfg.mergeRegionArea))
    return failed("regions", ctx);
  Owned<rcContourSet> cset(rcAllocContourSet());
  if (!cset || !rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset))
    return failed("contours", ctx);
  Built b;
  b.pmesh.reset(rcAllocPolyMesh());
  if (!b.pmesh || !rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *b.pmesh))
    return too_large("cell_size", "the navigation mesh is too large for one Recast tile (" +
                                      ctx.last_error + "); raise cell_size");
  b.dmesh.reset(rcAllocPolyMeshDetail());
  if (!b.dmesh || !rcBuildPolyMeshDetail(&ctx, *b.pmesh, *chf, cfg.detailSampleDist,
                                         cfg.detailSampleMaxError, *b.dmesh))
    return failed("detail mesh", ctx);
  for (int i = 0; i < b.pmesh->npolys; ++i) b.pmesh->flags[i] = 1;
  return b;
}

// Connected components of the polygon mesh, by shared edges.
std::vector<std::uint32_t> components(const rcPolyMesh& pm, std::size_t& count) {
  const auto n = static_cast<std::size_t>(pm.npolys);
  std::vector<std::uint32_t> comp(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::size_t> stack;
  count = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (comp[seed] != std::numeric_limits<std::uint32_t>::max()) continue;
    comp[seed] = static_cast<std::uint32_t>(count);
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const unsigned short* poly = &pm.polys[i * 2 * static_cast<std::size_t>(pm.nvp)];
      for (int j = 0; j < pm.nvp; ++j) {
        const unsigned short nei = poly[pm.nvp + j];
        if (nei == RC_MESH_NULL_IDX || (nei & 0x8000) || nei >= n) continue;
        if (comp[nei] == std::numeric_limits<std::uint32_t>::max()) {
          comp[nei] = static_cast<std::uint32_t>(count);
          stack.push_back(nei);
        }
      }
    }
    ++count;
  }
  return comp;
}

// The detail triangles as a mesh, front faces up; also sums their area.
Mesh detail_mesh(const rcPolyMeshDetail& dm, double& area_cm2) {
  Mesh m;
  m.positions.reserve(static_cast<std::size_t>(dm.nverts));
  for (int i = 0; i < dm.nverts; ++i)
    m.positions.emplace_back(dm.verts[3 * i], dm.verts[3 * i + 1], dm.verts[3 * i + 2]);
  m.normals.assign(m.positions.size(), glm::vec3(0.0f));
  area_cm2 = 0.0;
  for (int s = 0; s < dm.nmeshes; ++s) {
    const unsigned int* sub = &dm.meshes[4 * s];
    for (unsigned int t = 0; t < sub[3]; ++t) {
      const unsigned char* tri = &dm.tris[4 * (sub[2] + t)];
      std::uint32_t a = sub[0] + tri[0], b = sub[0] + tri[1], c = sub[0] + tri[2];
      glm::vec3 n = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
      if (n.y < 0) {
        std::swap(b, c);
        n = -n;
      }
      area_cm2 += 0.5 * glm::length(n);
      for (std::uint32_t v : {a, b, c}) m.normals[v] += n;
      m.indices.insert(m.indices.end(), {a, b, c});
    }
  }
  for (glm::vec3& n : m.normals) n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 1, 0);
  return m;
}

// Detour queries on the single-tile navmesh.
class Navigator {
 public:
  bool init(const rcPolyMesh& pm, const rcPolyMeshDetail& dm, const NavigationParams& p) {
    dtNavMeshCreateParams c{};
    c.verts = pm.verts;
    c.vertCount = pm.nverts;
    c.polys = pm.polys;
    c.polyAreas = pm.areas;
    c.polyFlags = pm.flags;
    c.polyCount = pm.npolys;
    c.nvp = pm.nvp;
    c.detailMeshes = dm.meshes;
    c.detailVerts = dm.verts;
    c.detailVertsCount = dm.nverts;
    c.detailTris = dm.tris;
    c.detailTriCount = dm.ntris;
    c.walkableHeight = static_cast<float>(p.agent_height);
    c.walkableRadius = static_cast<float>(p.agent_radius);
    c.walkableClimb = static_cast<float>(p.max_climb);
    rcVcopy(c.bmin, pm.bmin);
    rcVcopy(c.bmax, pm.bmax);
    c.cs = pm.cs;
    c.ch = pm.ch;
    c.buildBvTree = true;
    unsigned char* data = nullptr;
    int size = 0;
    if (!dtCreateNavMeshData(&c, &data, &size)) return false;
    nav_.reset(dtAllocNavMesh());
    if (!nav_ || dtStatusFailed(nav_->init(data, size, DT_TILE_FREE_DATA))) {
      dtFree(data);
      return false;
    }
    query_.reset(dtAllocNavMeshQuery());
    const int nodes = std::min(kMaxQueryNodes, pm.npolys + 64);
    if (!query_ || dtStatusFailed(query_->init(nav_.get(), nodes))) return false;
    poly_count_ = pm.npolys;
    half_[0] = half_[2] = static_cast<float>(p.probe_half_width);
    half_[1] = static_cast<float>(p.probe_height);
    return true;
  }

  // The nearest polygon below or around `at`, or 0.
  dtPolyRef project(const glm::vec3& at, glm::vec3& on) const {
    dtPolyRef ref = 0;
    float pt[3];
    if (!query_ || dtStatusFailed(query_->findNearestPoly(&at.x, half_, &filter_, &ref, pt)) ||
        ref == 0)
      return 0;
    on = {pt[0], pt[1], pt[2]};
    return ref;
  }
  std::size_t poly_index(dtPolyRef ref) const { return nav_->decodePolyIdPoly(ref); }

  // The straight path from a to b; false when it stops short of b.
  bool route(dtPolyRef ra, const glm::vec3& a, dtPolyRef rb, const glm::vec3& b,
             std::vector<glm::vec3>& points) const {
    std::vector<dtPolyRef> polys(static_cast<std::size_t>(poly_count_) + 2);
    int count = 0;
    const dtStatus st = query_->findPath(ra, rb, &a.x, &b.x, &filter_, polys.data(), &count,
                                         static_cast<int>(polys.size()));
    if (dtStatusFailed(st) || count == 0) return false;
    const bool is_complete =
        polys[static_cast<std::size_t>(count) - 1] == rb && !dtStatusDetail(st, DT_PARTIAL_RESULT);
    std::vector<float> straight(3 * (static_cast<std::size_t>(count) + 8));
    int n = 0;
    if (dtStatusFailed(query_->findStraightPath(&a.x, &b.x, polys.data(), count, straight.data(),
                                                nullptr, nullptr, &n, count + 8)))
      return false;
    for (int i = 0; i < n; ++i)
      points.emplace_back(straight[3 * i], straight[3 * i + 1], straight[3 * i + 2]);
    return is_complete;
  }

  // How far the floor runs from `at` along the horizontal `dir` (unit), up to kClearanceSearchCm.
  float reach(dtPolyRef ref, const glm::vec3& at, const glm::vec3& dir) const {
    const glm::vec3 to = at + dir * kClearanceSearchCm;
    float t = 0.0f, normal[3];
    dtPolyRef visited[256];
    int count = 0;
    if (dtStatusFailed(
            query_->raycast(ref, &at.x, &to.x, &filter_, &t, normal, visited, &count, 256)))
      return 0.0f;
    return kClearanceSearchCm * std::min(t, 1.0f);
  }

 private:
  Owned<dtNavMesh> nav_;
  Owned<dtNavMeshQuery> query_;
  dtQueryFilter filter_;
  int poly_count_ = 0;
  float half_[3] = {0, 0, 0};
};

double polyline_length(const std::vector<glm::vec3>& pts) {
  double len = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) len += glm::length(pts[i] - pts[i - 1]);
  return len;
}

void add_mark(Lines& lines, const glm::vec3& at, float height, const glm::vec3& color) {
  lines.positions.push_back(at - glm::vec3(0, 0.5f * height, 0));
  lines.positions.push_back(at + glm::vec3(0, 0.5f * height, 0));
  lines.colors.insert(lines.colors.end(), 2, color);
}

// Projects each curve's ends, moving inwards along the curve while nothing is found.
NavigationEnd find_end(const Navigator& nav, const Curve& c, std::size_t curve, bool is_start,
                       double search, dtPolyRef& ref) {
  const std::size_t n = c.positions.size();
  NavigationEnd e;
  e.curve = curve;
  e.is_curve_start = is_start;
  e.sample = is_start ? 0 : n - 1;
  e.position = c.positions[e.sample];
  ref = 0;
  const float origin = c.arc_lengths[e.sample];
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t s = is_start ? k : n - 1 - k;
    if (std::abs(c.arc_lengths[s] - origin) > search) break;
    glm::vec3 on;
    if (dtPolyRef r = nav.project(c.positions[s], on)) {
      ref = r;
      e.sample = s;
      e.position = on;
      e.is_on_navmesh = true;
      break;
    }
  }
  return e;
}

}  // namespace

std::optional<KernelError> check_navigation_params(const NavigationParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(p.agent_radius))
    return invalid_input("agent_radius", "must be a positive number of cm");
  if (!positive(p.agent_height))
    return invalid_input("agent_height", "must be a positive number of cm");
  if (!std::isfinite(p.max_climb) || p.max_climb < 0)
    return invalid_input("max_climb", "must be zero or a positive number of cm");
  if (!std::isfinite(p.max_slope_deg) || p.max_slope_deg <= 0 || p.max_slope_deg >= 90)
    return invalid_input("max_slope_deg", "must be between 0 and 90 degrees");
  if (!positive(p.cell_size)) return invalid_input("cell_size", "must be a positive number of cm");
  if (p.cell_size > p.agent_radius)
    return invalid_input("cell_size",
                         "must not exceed agent_radius (" + std::to_string(p.agent_radius) +
                             " cm), or the agent's width is lost; use about a third of it");
  if (!positive(p.cell_height))
    return invalid_input("cell_height", "must be a positive number of cm");
  if (p.max_climb > 0 && p.cell_height > p.max_climb)
    return invalid_input("cell_height", "must not exceed max_climb, or no step can be climbed");
  if (!std::isfinite(p.end_search_cm) || p.end_search_cm < 0)
    return invalid_input("end_search_cm", "must be zero or a positive number of cm");
  if (!std::isfinite(p.end_margin_cm) || p.end_margin_cm < 0)
    return invalid_input("end_margin_cm", "must be zero or a positive number of cm");
  if (!positive(p.probe_half_width)) return invalid_input("probe_half_width", "must be positive");
  if (!positive(p.probe_height)) return invalid_input("probe_height", "must be positive");
  return std::nullopt;
}

KernelResult<NavigationResult> navigate(const Mesh& cave,
                                        const std::vector<const Instances*>& obstacles,
                                        const std::vector<const Curve*>& curves,
                                        const NavigationParams& params) {
  if (auto e = check_navigation_params(params)) return *e;
  if (auto e = check_mesh(cave, "cave")) return *e;
  if (curves.empty())
    return invalid_input("curves", "no curve is connected; connect the Spline's curve");
  for (const Curve* c : curves)
    if (!c || c->positions.empty() || c->arc_lengths.size() != c->positions.size())
      return invalid_input("curves", "a curve has no samples");
  auto placed = place_obstacles(obstacles);
  if (!placed.ok()) return placed.error();
  auto built = build_polymesh(cave, placed.value(), params);
  if (!built.ok()) return built.error();
  const Built b = std::move(built).value();

  NavigationResult out;
  NavigationReport& r = out.report;
  double area_cm2 = 0;
  out.navmesh = detail_mesh(*b.dmesh, area_cm2);
  r.walkable_area_m2 = area_cm2 / 1e4;
  r.polygon_count = static_cast<std::size_t>(b.pmesh->npolys);
  const std::vector<std::uint32_t> comp = components(*b.pmesh, r.island_count);

  Navigator nav;
  if (b.pmesh->npolys > 0 && !nav.init(*b.pmesh, *b.dmesh, params))
    return KernelError{KernelErrc::kFailed, "", "Detour could not load the navigation mesh"};

  // Ends, and the component each lies on.
  std::vector<dtPolyRef> end_refs;
  for (std::size_t ci = 0; ci < curves.size(); ++ci)
    for (bool is_start : {true, false}) {
      dtPolyRef ref = 0;
      r.ends.push_back(find_end(nav, *curves[ci], ci, is_start, params.end_search_cm, ref));
      end_refs.push_back(ref);
    }

  // Routes between every pair of ends.
  bool is_all_reachable = r.ends.size() >= 2;
  const float mark = static_cast<float>(params.agent_height);
  for (std::size_t i = 0; i < r.ends.size(); ++i)
    for (std::size_t j = i + 1; j < r.ends.size(); ++j) {
      NavigationRoute route{i, j, false, 0.0};
      std::vector<glm::vec3> pts;
      if (end_refs[i] && end_refs[j])
        route.is_reachable =
            nav.route(end_refs[i], r.ends[i].position, end_refs[j], r.ends[j].position, pts);
      route.length_cm = polyline_length(pts);
      const glm::vec3 color = route.is_reachable ? kReachableColor : kPartialColor;
      for (std::size_t k = 1; k < pts.size(); ++k) {
        out.path.positions.insert(out.path.positions.end(), {pts[k - 1], pts[k]});
        out.path.colors.insert(out.path.colors.end(), 2, color);
      }
      is_all_reachable = is_all_reachable && route.is_reachable;
      r.routes.push_back(route);
    }
  r.is_passable = is_all_reachable;
  const Curve& first = *curves.front();
  r.path_length_cm = r.routes.empty() ? 0.0 : r.routes.front().length_cm;
  r.spline_length_cm =
      std::abs(first.arc_lengths[r.ends[1].sample] - first.arc_lengths[r.ends[0].sample]);
  r.length_ratio =
      r.spline_length_cm > 0 && r.path_length_cm > 0 ? r.path_length_cm / r.spline_length_cm : 0.0;

  // Samples reached from the first end; their clearance; where the walk is lost.
  const bool has_origin = end_refs[0] != 0;
  const std::uint32_t origin = has_origin ? comp[nav.poly_index(end_refs[0])] : 0;
  r.clearance_min_cm = std::numeric_limits<double>::max();
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const Curve& c = *curves[ci];
    const NavigationEnd& a = r.ends[2 * ci];
    const NavigationEnd& z = r.ends[2 * ci + 1];
    const std::size_t lo = a.is_on_navmesh ? a.sample : 0;
    const std::size_t hi = z.is_on_navmesh ? z.sample : c.positions.size() - 1;
    std::optional<std::size_t> last_reached;
    bool has_unreached_after = false;
    for (std::size_t s = lo; s <= hi && has_origin; ++s) {
      glm::vec3 on;
      const dtPolyRef ref = nav.project(c.positions[s], on);
      if (!ref || comp[nav.poly_index(ref)] != origin) {
        has_unreached_after = true;
        continue;
      }
      last_reached = s;
      has_unreached_after = false;
      // The floor ends at an open entrance: no across to measure there.
      const bool is_near_end = c.arc_lengths[s] - c.arc_lengths[lo] < params.end_margin_cm ||
                               c.arc_lengths[hi] - c.arc_lengths[s] < params.end_margin_cm;
      if (c.rotations.size() != c.positions.size() || is_near_end) continue;
      // Across the passage: half the walkable width there, plus the radius the floor was
      // eroded by. Where the curve runs vertically there is no across; skip it.
      const glm::vec3 tangent = c.rotations[s] * glm::vec3(0, 0, 1);
      glm::vec3 side = glm::cross(tangent, glm::vec3(0, 1, 0));
      if (glm::length(side) < 0.1f) continue;
      side = glm::normalize(side);
      const double clearance =
          0.5 * (nav.reach(ref, on, side) + nav.reach(ref, on, -side)) + params.agent_radius;
      if (clearance < r.clearance_min_cm) {
        r.clearance_min_cm = clearance;
        r.clearance_curve = ci;
        r.clearance_arc_cm = c.arc_lengths[s];
        r.clearance_position = on;
      }
    }
    if (!r.is_passable && !r.is_blocked && (has_unreached_after || !last_reached || !has_origin)) {
      const std::size_t s = last_reached ? std::min(*last_reached + 1, hi) : lo;
      r.is_blocked = true;
      r.blocked_curve = ci;
      r.blocked_arc_cm = c.arc_lengths[s];
      r.blocked_position = c.positions[s];
    }
  }
  if (!r.is_passable && !r.is_blocked) {
    // Every sample was reached, yet an end was not: the end itself is the blocked spot.
    for (std::size_t e = 0; e < r.ends.size() && !r.is_blocked; ++e)
      if (!end_refs[e] || comp[nav.poly_index(end_refs[e])] != origin) {
        const Curve& c = *curves[r.ends[e].curve];
        r.is_blocked = true;
        r.blocked_curve = r.ends[e].curve;
        r.blocked_arc_cm = c.arc_lengths[r.ends[e].sample];
        r.blocked_position = c.positions[r.ends[e].sample];
      }
  }
  if (!r.is_passable || r.clearance_min_cm == std::numeric_limits<double>::max()) {
    r.clearance_min_cm = 0.0;
    r.clearance_curve = r.blocked_curve;
    r.clearance_arc_cm = r.blocked_arc_cm;
    r.clearance_position = r.blocked_position;
  }
  if (r.is_blocked) add_mark(out.path, r.blocked_position, mark, kPartialColor);
  if (r.is_passable)
    add_mark(out.path, r.clearance_position + glm::vec3(0, 0.5f * mark, 0), mark, kClearanceColor);
  return out;
}

}  // namespace grotto::kernels
