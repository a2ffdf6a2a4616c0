// The only translation unit that sees Recast and Detour (STYLE.md §1).
#include "nodes/kernels/navigation.hpp"
#include "nodes/kernels/math.hpp"
#include "nodes/kernels/mesh_checks.hpp"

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

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

namespace grotto::kernels {
namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "positions are passed to Recast as floats");

constexpr int kVertsPerPoly = 6;  // Detour's DT_VERTS_PER_POLYGON
constexpr float kClearanceSearchCm = 2000.0f;  // findDistanceToWall radius
constexpr int kMaxQueryNodes = 65534;  // Detour's 16-bit node pool limit
// Tile width in cells (25.6 m at the default 20 cm): small enough that a meandering passage
// leaves most of its bounding box unbuilt, large enough that the border (agent radius + 3
// cells each side) costs little. Measured in docs/benchmarks.md ("Navigation").
constexpr int kTileCells = 128;
constexpr double kMaxGridTiles = 1 << 22;  // tiles over the bounding box (binning counters)
constexpr int kMaxRefBits = 22;  // 32-bit polygon refs: tile + polygon bits, >= 10 for the salt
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

std::optional<KernelError> check_mesh(const Mesh& m, const std::string& field) {
  MeshRequirements needs;
  needs.max_vertex_count = static_cast<std::size_t>(std::numeric_limits<int>::max());
  switch (find_mesh_defect(m, needs)) {
    case MeshDefect::kNone:
      return std::nullopt;
    case MeshDefect::kTooManyVertices:
      return too_large(field, "the mesh has more vertices than Recast can index");
    case MeshDefect::kIndexPastVertices:
      return invalid_input(field, "a triangle index is out of range");
    case MeshDefect::kNonFinitePosition:
      return invalid_input(field, "a vertex position is not finite");
    case MeshDefect::kNormalCount:
    case MeshDefect::kUvCount:
      return invalid_input(field, "the mesh has a different number of normals and positions");
    case MeshDefect::kNoTriangles:
    case MeshDefect::kPartialTriangle:
      break;
  }
  return invalid_input(field, "the mesh has no triangles; connect a cave mesh with triangles");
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
    std::vector<bool> is_checked(in->assets.size(), false);
    for (std::size_t i = 0; i < in->transforms.size(); ++i) {
      const std::uint32_t a = in->asset_index[i];
      if (a >= in->assets.size() || !in->assets[a])
        return invalid_input("instances", "an instance refers to an asset that is not there");
      const Mesh& asset = *in->assets[a];
      if (!is_checked[a]) {
        if (auto e = check_mesh(asset, "instances")) return *e;
        is_checked[a] = true;
      }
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

// Rasterises an obstacle as solid: in every cell whose centre its outline covers, one span from
// its lowest to its highest surface there, walkable when the topmost triangle is no steeper than
// `walkable_cos` (the cosine of max_slope_deg, Recast's test). Surfaces are sampled at cell
// centres, as a GPU rasteriser does: a rock keeps its own outline (Recast's clipping would grow
// it to every cell it touches), and a 1,280-triangle boulder costs about one cell test per
// triangle instead of a clipped span per triangle and cell.
bool add_solid(Context& ctx, rcHeightfield& hf, const Obstacle& o, float walkable_cos, int climb) {
  auto cell = [&](float v, int k, int n) {
    return std::clamp(static_cast<int>(std::floor((v - hf.bmin[k]) / hf.cs)), 0, n - 1);
  };
  const int x0 = cell(o.lo.x, 0, hf.width), x1 = cell(o.hi.x, 0, hf.width);
  const int z0 = cell(o.lo.z, 2, hf.height), z1 = cell(o.hi.z, 2, hf.height);
  const int w = x1 - x0 + 1;
  const std::size_t cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(z1 - z0 + 1);
  constexpr float kNone = std::numeric_limits<float>::max();
  std::vector<float> lo(cells, kNone), hi(cells, -kNone);
  std::vector<unsigned char> top(cells, RC_NULL_AREA);
  const std::vector<std::uint32_t>& idx = *o.indices;
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::vec3& a = o.positions[idx[t]];
    const glm::vec3& b = o.positions[idx[t + 1]];
    const glm::vec3& c = o.positions[idx[t + 2]];
    // Twice the signed area of the outline seen from above; 0: the triangle is edge-on.
    // The cell centres inside the triangle's bounds; most of a fine rock's triangles hold none.
    const glm::vec3 tlo = glm::min(a, glm::min(b, c)), thi = glm::max(a, glm::max(b, c));
    const int cx0 = std::max(x0, static_cast<int>(std::ceil((tlo.x - hf.bmin[0]) / hf.cs - 0.5f)));
    const int cx1 = std::min(x1, static_cast<int>(std::floor((thi.x - hf.bmin[0]) / hf.cs - 0.5f)));
    const int cz0 = std::max(z0, static_cast<int>(std::ceil((tlo.z - hf.bmin[2]) / hf.cs - 0.5f)));
    const int cz1 = std::min(z1, static_cast<int>(std::floor((thi.z - hf.bmin[2]) / hf.cs - 0.5f)));
    if (cx0 > cx1 || cz0 > cz1) continue;
    const float area2 = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    if (area2 == 0.0f) continue;
    const glm::vec3 n = glm::cross(b - a, c - a);
    const unsigned char area =
        n.y > walkable_cos * glm::length(n) ? RC_WALKABLE_AREA : RC_NULL_AREA;
    for (int z = cz0; z <= cz1; ++z)
      for (int x = cx0; x <= cx1; ++x) {
        const float px = hf.bmin[0] + (static_cast<float>(x) + 0.5f) * hf.cs;
        const float pz = hf.bmin[2] + (static_cast<float>(z) + 0.5f) * hf.cs;
        // Barycentric weights of the centre in the outline; all of one sign: inside.
        const float wa = ((b.x - px) * (c.z - pz) - (c.x - px) * (b.z - pz)) / area2;
        const float wb = ((c.x - px) * (a.z - pz) - (a.x - px) * (c.z - pz)) / area2;
        const float wc = 1.0f - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const float y = wa * a.y + wb * b.y + wc * c.y;
        const std::size_t i = static_cast<std::size_t>(z - z0) * w + (x - x0);
        lo[i] = std::min(lo[i], y);
        if (y > hi[i]) {
          hi[i] = y;
          top[i] = area;
        }
      }
  }
  for (std::size_t i = 0; i < cells; ++i) {
    if (lo[i] == kNone) continue;
    auto span_y = [&](float y, bool is_up) {
      const float v = (y - hf.bmin[1]) / hf.ch;
      return std::clamp(static_cast<int>(is_up ? std::ceil(v) : std::floor(v)), 0,
                        RC_SPAN_MAX_HEIGHT);
    };
    const int smin = span_y(lo[i], false);
    const int smax = std::max(span_y(hi[i], true), smin + 1);
    const int x = x0 + static_cast<int>(i % static_cast<std::size_t>(w));
    const int z = z0 + static_cast<int>(i / static_cast<std::size_t>(w));
    if (!rcAddSpan(&ctx, hf, x, z, static_cast<unsigned short>(smin),
                   static_cast<unsigned short>(std::min(smax, RC_SPAN_MAX_HEIGHT)), top[i], climb))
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

// Recast's settings shared by every tile, and the grid of tiles over the cave's bounds. Tile
// (tx, tz) covers cells [tx * kTileCells, (tx + 1) * kTileCells) of one global cell grid from
// `origin`, so a column is voxelised the same whichever tile holds it; each tile's heightfield
// reaches cfg.borderSize cells further, so erosion and regions near its edge see the same
// neighbourhood as the whole cave would.
struct TileGrid {
  rcConfig cfg{};  // width, height, bmin and bmax are set per tile by tile_config
  float origin[3] = {0, 0, 0};  // the cave's (and obstacles') lower bound, cm
  float top = 0;  // upper y bound, cm
  float tile_size = 0;  // kTileCells * cell size, cm
  int tiles_x = 0, tiles_z = 0;
};

rcConfig tile_config(const TileGrid& g, int tx, int tz) {
  rcConfig cfg = g.cfg;
  const float border = static_cast<float>(cfg.borderSize) * cfg.cs;
  cfg.width = cfg.height = cfg.tileSize + 2 * cfg.borderSize;
  cfg.bmin[0] = g.origin[0] + static_cast<float>(tx) * g.tile_size - border;
  cfg.bmin[1] = g.origin[1];
  cfg.bmin[2] = g.origin[2] + static_cast<float>(tz) * g.tile_size - border;
  cfg.bmax[0] = g.origin[0] + static_cast<float>(tx + 1) * g.tile_size + border;
  cfg.bmax[1] = g.top;
  cfg.bmax[2] = g.origin[2] + static_cast<float>(tz + 1) * g.tile_size + border;
  return cfg;
}

// Items (triangles, obstacles) by the tiles their horizontal bounds touch, border included:
// tile t holds items[first[t] .. first[t + 1]), in increasing item order.
struct TileBins {
  std::vector<std::size_t> first;
  std::vector<std::uint32_t> items;
};

template <class Bounds>
TileBins bin_by_tile(const TileGrid& g, std::size_t item_count, const Bounds& bounds) {
  const float border = static_cast<float>(g.cfg.borderSize) * g.cfg.cs;
  auto range = [&](float lo, float hi, float origin, int tiles, int& t0, int& t1) {
    t0 = std::clamp(static_cast<int>(std::floor((lo - border - origin) / g.tile_size)), 0,
                    tiles - 1);
    t1 = std::clamp(static_cast<int>(std::floor((hi + border - origin) / g.tile_size)), 0,
                    tiles - 1);
  };
  TileBins bins;
  bins.first.assign(static_cast<std::size_t>(g.tiles_x) * g.tiles_z + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::size_t> next;
    if (pass == 1) {
      for (std::size_t t = 1; t < bins.first.size(); ++t) bins.first[t] += bins.first[t - 1];
      bins.items.resize(bins.first.back());
      next.assign(bins.first.begin(), bins.first.end() - 1);
    }
    for (std::size_t i = 0; i < item_count; ++i) {
      glm::vec3 lo, hi;
      bounds(i, lo, hi);
      int x0, x1, z0, z1;
      range(lo.x, hi.x, g.origin[0], g.tiles_x, x0, x1);
      range(lo.z, hi.z, g.origin[2], g.tiles_z, z0, z1);
      for (int z = z0; z <= z1; ++z)
        for (int x = x0; x <= x1; ++x) {
          const std::size_t t = static_cast<std::size_t>(z) * g.tiles_x + x;
          if (pass == 0)
            ++bins.first[t + 1];
          else
            bins.items[next[t]++] = static_cast<std::uint32_t>(i);
        }
    }
  }
  return bins;
}

struct DetourDataDeleter {
  void operator()(unsigned char* p) const { dtFree(p); }
};

// One tile's Detour data (null when it has no walkable floor) and its detail triangles.
struct Tile {
  int tx = 0, tz = 0;
  std::unique_ptr<unsigned char, DetourDataDeleter> data;
  int data_size = 0;
  int poly_count = 0;
  Owned<rcPolyMeshDetail> dmesh;
  std::optional<KernelError> error;
};

// The cave's triangles and the obstacles the tile's bins hold, voxelised and turned into a
// Detour tile. Reads only its inputs: tiles can be built in any order, on any thread.
void build_tile(const TileGrid& g, const Mesh& cave, const std::vector<unsigned char>& areas,
                const std::vector<std::uint32_t>& triangles,
                const std::vector<const Obstacle*>& obstacles, const NavigationParams& p,
                Tile& tile) {
  Context ctx;
  rcConfig cfg = tile_config(g, tile.tx, tile.tz);
  auto fail = [&](const std::string& what) { tile.error = failed(what, ctx); };
  const float walkable_cos = std::cos(cfg.walkableSlopeAngle / 180.0f * RC_PI);
  Owned<rcHeightfield> hf(rcAllocHeightfield());
  if (!hf ||
      !rcCreateHeightfield(&ctx, *hf, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    return fail("heightfield");
  std::vector<int> tris;
  std::vector<unsigned char> tri_areas;
  tris.reserve(3 * triangles.size());
  tri_areas.reserve(triangles.size());
  for (std::uint32_t t : triangles) {
    for (int k = 0; k < 3; ++k) tris.push_back(static_cast<int>(cave.indices[3 * t + k]));
    tri_areas.push_back(areas[t]);
  }
  if (!rcRasterizeTriangles(&ctx, floats(cave.positions), static_cast<int>(cave.positions.size()),
                            tris.data(), tri_areas.data(), static_cast<int>(triangles.size()), *hf,
                            cfg.walkableClimb))
    return fail("rasterising the cave");
  for (const Obstacle* o : obstacles)
    if (!add_solid(ctx, *hf, *o, walkable_cos, cfg.walkableClimb))
      return fail("rasterising the instances");
  drop_open_sky(*hf);
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *hf);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *hf);

  Owned<rcCompactHeightfield> chf(rcAllocCompactHeightfield());
  if (!chf || !rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf, *chf))
    return fail("compact heightfield");
  hf.reset();
  if (chf->spanCount == 0) return;
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *chf)) return fail("erosion");
  if (!rcBuildDistanceField(&ctx, *chf)) return fail("distance field");
  if (!rcBuildRegions(&ctx, *chf, cfg.borderSize, cfg.minRegionArea, cfg.mergeRegionArea))
    return fail("regions");
  Owned<rcContourSet> cset(rcAllocContourSet());
  if (!cset || !rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset))
    return fail("contours");
  if (cset->nconts == 0) return;
  Owned<rcPolyMesh> pmesh(rcAllocPolyMesh());
  if (!pmesh || !rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *pmesh)) {
    tile.error = too_large("cell_size", "a navigation tile has too many polygons (" +
                                            ctx.last_error + "); raise cell_size");
    return;
  }
  if (pmesh->npolys == 0) return;
  tile.dmesh.reset(rcAllocPolyMeshDetail());
  if (!tile.dmesh || !rcBuildPolyMeshDetail(&ctx, *pmesh, *chf, cfg.detailSampleDist,
                                            cfg.detailSampleMaxError, *tile.dmesh))
    return fail("detail mesh");
  for (int i = 0; i < pmesh->npolys; ++i) pmesh->flags[i] = 1;

  dtNavMeshCreateParams c{};
  c.verts = pmesh->verts;
  c.vertCount = pmesh->nverts;
  c.polys = pmesh->polys;
  c.polyAreas = pmesh->areas;
  c.polyFlags = pmesh->flags;
  c.polyCount = pmesh->npolys;
  c.nvp = pmesh->nvp;
  c.detailMeshes = tile.dmesh->meshes;
  c.detailVerts = tile.dmesh->verts;
  c.detailVertsCount = tile.dmesh->nverts;
  c.detailTris = tile.dmesh->tris;
  c.detailTriCount = tile.dmesh->ntris;
  c.walkableHeight = static_cast<float>(p.agent_height);
  c.walkableRadius = static_cast<float>(p.agent_radius);
  c.walkableClimb = static_cast<float>(p.max_climb);
  c.tileX = tile.tx;
  c.tileY = tile.tz;
  rcVcopy(c.bmin, pmesh->bmin);
  rcVcopy(c.bmax, pmesh->bmax);
  c.cs = cfg.cs;
  c.ch = cfg.ch;
  c.buildBvTree = true;
  unsigned char* data = nullptr;
  if (!dtCreateNavMeshData(&c, &data, &tile.data_size))
    return fail("Detour tile " + std::to_string(tile.tx) + ", " + std::to_string(tile.tz));
  tile.data.reset(data);
  tile.poly_count = pmesh->npolys;
}

int bits_for(int n) {
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  return bits;
}

struct Built {
  TileGrid grid;
  std::vector<Tile> tiles;  // the tiles with walkable floor, in (tz, tx) order
  std::size_t poly_count = 0;
  int max_tile_polys = 0;
};

KernelResult<Built> build_tiles(const Mesh& cave, const std::vector<Obstacle>& obstacles,
                                const NavigationParams& p) {
  Built b;
  TileGrid& g = b.grid;
  rcConfig& cfg = g.cfg;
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
  cfg.tileSize = kTileCells;
  cfg.borderSize =
      cfg.walkableRadius + 3;  // Recast's advice: erosion and regions see past the edge

  const int nv = static_cast<int>(cave.positions.size());
  const std::size_t nt = cave.triangle_count();
  float bmin[3], bmax[3];
  rcCalcBounds(floats(cave.positions), nv, bmin, bmax);
  for (const Obstacle& o : obstacles)
    for (int k = 0; k < 3; ++k) {
      bmin[k] = std::min(bmin[k], o.lo[k]);
      bmax[k] = std::max(bmax[k], o.hi[k]);
    }
  bmax[1] += cfg.ch;  // room for the topmost span
  rcVcopy(g.origin, bmin);
  g.top = bmax[1];
  g.tile_size = static_cast<float>(kTileCells) * cfg.cs;
  const double tiles_x = std::floor((bmax[0] - bmin[0]) / g.tile_size) + 1;
  const double tiles_z = std::floor((bmax[2] - bmin[2]) / g.tile_size) + 1;
  if (tiles_x * tiles_z > static_cast<double>(kMaxGridTiles))
    return too_large("cell_size", "the cave spans " + std::to_string(tiles_x * kTileCells) + " x " +
                                      std::to_string(tiles_z * kTileCells) +
                                      " cells; raise cell_size");
  g.tiles_x = static_cast<int>(tiles_x);
  g.tiles_z = static_cast<int>(tiles_z);
  if ((bmax[1] - bmin[1]) / cfg.ch >= RC_SPAN_MAX_HEIGHT)
    return too_large("cell_height", "the cave is too tall for this cell_height; raise cell_height");

  const TileBins tris = bin_by_tile(g, nt, [&](std::size_t t, glm::vec3& lo, glm::vec3& hi) {
    const glm::vec3& a = cave.positions[cave.indices[3 * t]];
    const glm::vec3& b2 = cave.positions[cave.indices[3 * t + 1]];
    const glm::vec3& c = cave.positions[cave.indices[3 * t + 2]];
    lo = glm::min(a, glm::min(b2, c));
    hi = glm::max(a, glm::max(b2, c));
  });
  const TileBins obs =
      bin_by_tile(g, obstacles.size(), [&](std::size_t i, glm::vec3& lo, glm::vec3& hi) {
        lo = obstacles[i].lo;
        hi = obstacles[i].hi;
      });
  std::vector<std::size_t> used;
  for (std::size_t t = 0; t + 1 < tris.first.size(); ++t)
    if (tris.first[t + 1] > tris.first[t]) used.push_back(t);
  const double side = kTileCells + 2.0 * cfg.borderSize;
  if (static_cast<double>(used.size()) * side * side > static_cast<double>(p.max_cell_count))
    return too_large("cell_size", "the cave covers " + std::to_string(used.size()) + " tiles of " +
                                      std::to_string(kTileCells) + " x " +
                                      std::to_string(kTileCells) + " cells; raise cell_size");

  std::vector<unsigned char> areas(nt, RC_NULL_AREA);
  {
    Context ctx;
    rcMarkWalkableTriangles(&ctx, cfg.walkableSlopeAngle, floats(cave.positions), nv,
                            ints(cave.indices), static_cast<int>(nt), areas.data());
  }
  std::vector<Tile> tiles(used.size());
  auto build = [&](std::size_t i) {
    const std::size_t t = used[i];
    tiles[i].tx = static_cast<int>(t % static_cast<std::size_t>(g.tiles_x));
    tiles[i].tz = static_cast<int>(t / static_cast<std::size_t>(g.tiles_x));
    const std::vector<std::uint32_t> mine(tris.items.begin() + tris.first[t],
                                          tris.items.begin() + tris.first[t + 1]);
    std::vector<const Obstacle*> near;
    for (std::size_t k = obs.first[t]; k < obs.first[t + 1]; ++k)
      near.push_back(&obstacles[obs.items[k]]);
    build_tile(g, cave, areas, mine, near, p, tiles[i]);
  };
  // Each tile reads only shared inputs and writes only its own slot: the same bytes on any
  // number of threads.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) build(i);
                    });
  for (Tile& t : tiles) {
    if (t.error) return *t.error;
    if (!t.data) continue;
    b.poly_count += static_cast<std::size_t>(t.poly_count);
    b.max_tile_polys = std::max(b.max_tile_polys, t.poly_count);
    b.tiles.push_back(std::move(t));
  }
  if (bits_for(static_cast<int>(b.tiles.size())) + bits_for(b.max_tile_polys) > kMaxRefBits)
    return too_large("cell_size", "the navigation mesh has " + std::to_string(b.tiles.size()) +
                                      " tiles of up to " + std::to_string(b.max_tile_polys) +
                                      " polygons, more than Detour can number; raise cell_size");
  return b;
}

// The detail triangles of every tile as one mesh, front faces up; also sums their area.
Mesh detail_mesh(const std::vector<Tile>& tiles, double& area_cm2) {
  Mesh m;
  area_cm2 = 0.0;
  for (const Tile& tile : tiles) {
    const rcPolyMeshDetail& dm = *tile.dmesh;
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (int i = 0; i < dm.nverts; ++i)
      m.positions.emplace_back(dm.verts[3 * i], dm.verts[3 * i + 1], dm.verts[3 * i + 2]);
    m.normals.resize(m.positions.size(), glm::vec3(0.0f));
    for (int s = 0; s < dm.nmeshes; ++s) {
      const unsigned int* sub = &dm.meshes[4 * s];
      for (unsigned int t = 0; t < sub[3]; ++t) {
        const unsigned char* tri = &dm.tris[4 * (sub[2] + t)];
        std::uint32_t a = base + sub[0] + tri[0], b = base + sub[0] + tri[1],
                      c = base + sub[0] + tri[2];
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
  }
  for (glm::vec3& n : m.normals) n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 1, 0);
  return m;
}

// Detour queries on the tiled navmesh. Polygons are numbered 0 .. poly_count - 1, tile by tile
// in the order the tiles were added.
class Navigator {
 public:
  // Takes the tiles' Detour data (their count and polygons fit kMaxRefBits); false, with nothing
  // leaked, when Detour refuses it.
  bool init(Built& b, const NavigationParams& p) {
    dtNavMeshParams np{};
    rcVcopy(np.orig, b.grid.origin);
    np.tileWidth = np.tileHeight = b.grid.tile_size;
    np.maxTiles = static_cast<int>(b.tiles.size());
    np.maxPolys = b.max_tile_polys;
    nav_.reset(dtAllocNavMesh());
    if (!nav_ || dtStatusFailed(nav_->init(&np))) return false;
    base_.assign(b.tiles.size(), 0);
    std::size_t next = 0;
    for (Tile& t : b.tiles) {
      dtTileRef ref = 0;
      if (dtStatusFailed(nav_->addTile(t.data.get(), t.data_size, DT_TILE_FREE_DATA, 0, &ref)))
        return false;
      t.data.release();  // the navmesh frees it
      base_[nav_->decodePolyIdTile(static_cast<dtPolyRef>(ref))] = next;
      next += static_cast<std::size_t>(t.poly_count);
    }
    query_.reset(dtAllocNavMeshQuery());
    // A polygon reached across a tile edge takes one search node per side it is entered from.
    const int nodes = static_cast<int>(std::min<std::size_t>(kMaxQueryNodes, 4 * next + 64));
    if (!query_ || dtStatusFailed(query_->init(nav_.get(), nodes))) return false;
    poly_count_ = next;
    half_[0] = half_[2] = static_cast<float>(p.probe_half_width);
    half_[1] = static_cast<float>(p.probe_height);
    return true;
  }

  std::size_t poly_index(dtPolyRef ref) const {
    unsigned int salt = 0, it = 0, ip = 0;
    nav_->decodePolyId(ref, salt, it, ip);
    return base_[it] + ip;
  }

  // Connected components of the polygons (by poly_index), through Detour's links, which join
  // neighbours within a tile and across tile edges.
  std::vector<std::uint32_t> components(std::size_t& count) const {
    constexpr auto kUnset = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> comp(poly_count_, kUnset);
    count = 0;
    if (!nav_) return comp;
    std::vector<dtPolyRef> stack;
    for (int ti = 0; ti < nav_->getMaxTiles(); ++ti) {
      const dtMeshTile* tile = static_cast<const dtNavMesh&>(*nav_).getTile(ti);
      if (!tile || !tile->header) continue;
      const dtPolyRef base = nav_->getPolyRefBase(tile);
      for (int pi = 0; pi < tile->header->polyCount; ++pi) {
        const dtPolyRef seed = base | static_cast<dtPolyRef>(pi);
        if (comp[poly_index(seed)] != kUnset) continue;
        comp[poly_index(seed)] = static_cast<std::uint32_t>(count);
        stack.push_back(seed);
        while (!stack.empty()) {
          const dtMeshTile* t = nullptr;
          const dtPoly* poly = nullptr;
          nav_->getTileAndPolyByRefUnsafe(stack.back(), &t, &poly);
          stack.pop_back();
          for (unsigned int k = poly->firstLink; k != DT_NULL_LINK; k = t->links[k].next) {
            const dtPolyRef nei = t->links[k].ref;
            if (nei && comp[poly_index(nei)] == kUnset) {
              comp[poly_index(nei)] = static_cast<std::uint32_t>(count);
              stack.push_back(nei);
            }
          }
        }
        ++count;
      }
    }
    return comp;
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

  // The straight path from a to b; false when it stops short of b.
  bool route(dtPolyRef ra, const glm::vec3& a, dtPolyRef rb, const glm::vec3& b,
             std::vector<glm::vec3>& points) const {
    std::vector<dtPolyRef> polys(poly_count_ + 2);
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
  std::vector<std::size_t> base_;  // by tile index: poly_index of its first polygon
  std::size_t poly_count_ = 0;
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
  auto built = build_tiles(cave, placed.value(), params);
  if (!built.ok()) return built.error();
  Built b = std::move(built).value();

  NavigationResult out;
  NavigationReport& r = out.report;
  double area_cm2 = 0;
  out.navmesh = detail_mesh(b.tiles, area_cm2);
  r.walkable_area_m2 = area_cm2 / 1e4;
  r.polygon_count = b.poly_count;

  Navigator nav;
  if (b.poly_count > 0 && !nav.init(b, params))
    return KernelError{KernelErrc::kFailed, "", "Detour could not load the navigation mesh"};
  const std::vector<std::uint32_t> comp = nav.components(r.island_count);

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
