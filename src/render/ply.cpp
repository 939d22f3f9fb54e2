#include "render/ply.h"

#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "radiosity/output.h"
#include "render/leaf_mesh.h"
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
  const double scale = std::exp2(exposure);
  // A face per leaf over its whole boundary (corners, T-vertices and other polygons' vertices on its edges:
  // LeafMesh), so the PLY has no T-junction; boundaries longer than a PLY list of uchar length are written
  // as triangles with every boundary point a vertex (triangulateLeafRing).
  const LeafMesh lm = buildLeafMesh(solver);
  std::vector<std::vector<std::array<int, 3>>> split(lm.rings.size());
  size_t faces = 0;
  for (size_t r = 0; r < lm.rings.size(); ++r) {
    if (lm.rings[r].size() <= 255) {
      ++faces;
      continue;
    }
    std::vector<Vec3> points;
    for (int v : lm.rings[r]) points.push_back(lm.positions[v]);
    split[r] = triangulateLeafRing(points);
    faces += split[r].size();
  }
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment penumbra radiosity solution: radiosity in W/m^2\n"
    << "element vertex " << lm.positions.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "property float radiosity_r\nproperty float radiosity_g\nproperty float radiosity_b\n"
    << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    << "element face " << faces << "\nproperty list uchar int vertex_indices\n"
    << "property float radiosity_r\nproperty float radiosity_g\nproperty float radiosity_b\nend_header\n";
  std::string bytes = h.str();
  for (size_t v = 0; v < lm.positions.size(); ++v) {
    const Vec3& p = lm.positions[v];
    const Rgb& b = lm.values[v];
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
  for (size_t r = 0; r < lm.rings.size(); ++r) {
    const std::vector<int>& ring = lm.rings[r];
    const Rgb& b = solver.radiosity(lm.leaves[r]);
    auto face = [&](std::initializer_list<int> ids) {
      put<uint8_t>(bytes, static_cast<uint8_t>(ids.size()));
      for (int v : ids) put<int32_t>(bytes, v);
      put<float>(bytes, static_cast<float>(b.r));
      put<float>(bytes, static_cast<float>(b.g));
      put<float>(bytes, static_cast<float>(b.b));
    };
    if (ring.size() <= 255) {
      put<uint8_t>(bytes, static_cast<uint8_t>(ring.size()));
      for (int v : ring) put<int32_t>(bytes, v);
      put<float>(bytes, static_cast<float>(b.r));
      put<float>(bytes, static_cast<float>(b.g));
      put<float>(bytes, static_cast<float>(b.b));
    } else {
      for (const auto& t : split[r]) face({ring[t[0]], ring[t[1]], ring[t[2]]});
    }
  }
  writeFileAtomically(path, bytes);
}

}  // namespace penumbra
