#include "render/ply.h"

#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "radiosity/output.h"
#include "render/leaf_triangles.h"
#include "render/tonemap.h"

namespace penumbra {
namespace {

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

void writeSolutionPly(const std::string& path, const Solver& solver, double exposure) {
  const Mesh& mesh = solver.mesh();
  const std::vector<Rgb> vertexValues = solver.vertexRadiosity();
  const double scale = std::exp2(exposure);
  std::vector<int> leaves = mesh.leaves();
  // A face per leaf over its boundary (corners and T-vertices, so that the PLY has no cracks either);
  // boundaries longer than a PLY list of uchar length are written as triangles (triangulateLeafRing:
  // every boundary point a triangle vertex).
  const LeafBoundaries& lb = mesh.leafBoundaries();
  // Compact vertex numbering over the vertices the leaves use.
  std::vector<int> remap(mesh.vertexCount(), -1);
  std::vector<int> used;
  size_t faces = 0;
  std::map<int, std::vector<std::array<int, 3>>> long_rings;
  for (int e : leaves) {
    const auto ring = lb.of(e);
    if (ring.size() < 3) continue;
    if (ring.size() <= 255) {
      ++faces;
    } else {
      std::vector<Vec3> points;
      for (int v : ring) points.push_back(mesh.vertex(v));
      long_rings[e] = triangulateLeafRing(points);
      faces += long_rings[e].size();
    }
    for (int v : ring)
      if (remap[v] < 0) {
        remap[v] = static_cast<int>(used.size());
        used.push_back(v);
      }
  }
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment penumbra radiosity solution: radiosity in W/m^2\n"
    << "element vertex " << used.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "property float radiosity_r\nproperty float radiosity_g\nproperty float radiosity_b\n"
    << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    << "element face " << faces << "\nproperty list uchar int vertex_indices\n"
    << "property float radiosity_r\nproperty float radiosity_g\nproperty float radiosity_b\nend_header\n";
  std::string bytes = h.str();
  for (int v : used) {
    const Vec3& p = mesh.vertex(v);
    const Rgb& b = vertexValues[v];
    put<float>(bytes, static_cast<float>(p.x));
    put<float>(bytes, static_cast<float>(p.y));
    put<float>(bytes, static_cast<float>(p.z));
    put<float>(bytes, static_cast<float>(b.r));
    put<float>(bytes, static_cast<float>(b.g));
    put<float>(bytes, static_cast<float>(b.b));
    put<uint8_t>(bytes, toneMapValue(b.r / M_PI, scale));
    put<uint8_t>(bytes, toneMapValue(b.g / M_PI, scale));
    put<uint8_t>(bytes, toneMapValue(b.b / M_PI, scale));
  }
  for (int e : leaves) {
    const auto ring = lb.of(e);
    if (ring.size() < 3) continue;
    const Rgb& b = solver.radiosity(e);
    auto face = [&](std::initializer_list<int> ids, std::span<const int> all) {
      if (!all.empty()) {
        put<uint8_t>(bytes, static_cast<uint8_t>(all.size()));
        for (int v : all) put<int32_t>(bytes, remap[v]);
      } else {
        put<uint8_t>(bytes, static_cast<uint8_t>(ids.size()));
        for (int v : ids) put<int32_t>(bytes, remap[v]);
      }
      put<float>(bytes, static_cast<float>(b.r));
      put<float>(bytes, static_cast<float>(b.g));
      put<float>(bytes, static_cast<float>(b.b));
    };
    if (ring.size() <= 255) face({}, ring);
    else
      for (const auto& t : long_rings[e]) face({ring[t[0]], ring[t[1]], ring[t[2]]}, {});
  }
  writeFileAtomically(path, bytes);
}

}  // namespace penumbra
