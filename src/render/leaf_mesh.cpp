#include "render/leaf_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace penumbra {

LeafMesh buildLeafMesh(const Solver& solver) {
  const Mesh& mesh = solver.mesh();
  const Scene& scene = mesh.scene();
  const std::vector<Rgb> vertexValues = solver.vertexRadiosity();
  const LeafBoundaries& lb = mesh.leafBoundaries();
  // The mesh vertices the leaves use, in order of first use
  std::vector<int> remap(mesh.vertexCount(), -1), used, polygonOf;
  for (int e : mesh.leaves()) {
    const auto ring = lb.of(e);
    if (ring.size() < 3) continue;
    for (int v : ring)
      if (remap[v] < 0) {
        remap[v] = static_cast<int>(used.size());
        used.push_back(v);
        polygonOf.push_back(mesh.element(e).polygon);
      }
  }
  // Then the points of other polygons' vertices that lie inside a leaf's edge
  std::vector<Vec3> positions;
  std::vector<Rgb> values;
  for (int v : used) positions.push_back(mesh.vertex(v)), values.push_back(vertexValues[v]);
  const size_t plyCount = used.size();
  const Bounds3 box = scene.bounds();
  const double diag = length(box.diagonal());
  const double onEdge = 1e-9 * diag;
  const double cell = diag / std::max(1.0, std::cbrt(static_cast<double>(plyCount)));
  auto cellOf = [&](const Vec3& p) {
    return std::array<long, 3>{std::lround(std::floor((p.x - box.lo.x) / cell)),
                               std::lround(std::floor((p.y - box.lo.y) / cell)),
                               std::lround(std::floor((p.z - box.lo.z) / cell))};
  };
  std::map<std::array<long, 3>, std::vector<int>> grid;
  for (size_t i = 0; i < plyCount; ++i) grid[cellOf(positions[i])].push_back(static_cast<int>(i));
  std::map<std::pair<int, int>, int> inserted;  // (polygon, exported vertex on its edge) → exported vertex
  LeafMesh out;
  for (int e : mesh.leaves()) {
    const auto ring = lb.of(e);
    if (ring.size() < 3) continue;
    const int polygon = mesh.element(e).polygon;
    std::vector<int> full;  // exported vertex ids around the leaf, foreign points inserted in order
    for (size_t k = 0; k < ring.size(); ++k) {
      const int a = remap[ring[k]], b = remap[ring[(k + 1) % ring.size()]];
      full.push_back(a);
      const Vec3 pa = positions[a], d = positions[b] - pa;
      const double len2 = lengthSquared(d);
      if (!(len2 > 0)) continue;
      std::vector<std::pair<double, int>> on;
      const auto c0 = cellOf(componentMin(pa, positions[b]) - Vec3{onEdge, onEdge, onEdge});
      const auto c1 = cellOf(componentMax(pa, positions[b]) + Vec3{onEdge, onEdge, onEdge});
      for (long x = c0[0]; x <= c1[0]; ++x)
        for (long y = c0[1]; y <= c1[1]; ++y)
          for (long z = c0[2]; z <= c1[2]; ++z) {
            auto it = grid.find({x, y, z});
            if (it == grid.end()) continue;
            for (int i : it->second) {
              if (polygonOf[i] == polygon) continue;  // the polygon's own T-vertices are in the ring
              const double t = dot(positions[i] - pa, d) / len2;
              if (!(t * t * len2 > onEdge * onEdge && (1 - t) * (1 - t) * len2 > onEdge * onEdge && t > 0 && t < 1)) continue;
              if (length(positions[i] - (pa + d * t)) > onEdge) continue;
              on.emplace_back(t, i);
            }
          }
      std::sort(on.begin(), on.end());
      double last = -1;
      for (const auto& [t, i] : on) {
        if ((t - last) * (t - last) * len2 <= onEdge * onEdge) continue;  // coincident foreign points: one
        last = t;
        auto [it, fresh] = inserted.try_emplace({polygon, i}, static_cast<int>(positions.size()));
        if (fresh) {
          positions.push_back(positions[i]);
          values.push_back(values[a] * (1 - t) + values[b] * t);
          polygonOf.push_back(polygon);
        }
        full.push_back(it->second);
      }
    }
    out.leaves.push_back(e);
    out.rings.push_back(std::move(full));
  }
  out.positions = std::move(positions);
  out.values = std::move(values);
  out.polygonOf = std::move(polygonOf);
  out.meshVertices = plyCount;
  return out;

}

}  // namespace penumbra
