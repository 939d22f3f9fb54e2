#include "render/ply.h"

#include <cmath>
#include <sstream>

#include "radiosity/output.h"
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
  // Compact vertex numbering over the vertices the leaves use.
  std::vector<int> remap(mesh.vertexCount(), -1);
  std::vector<int> used;
  for (int e : leaves) {
    const Element& el = mesh.element(e);
    for (int k = 0; k < el.cornerCount; ++k)
      if (remap[el.corners[k]] < 0) {
        remap[el.corners[k]] = static_cast<int>(used.size());
        used.push_back(el.corners[k]);
      }
  }
  size_t faces = 0;
  for (int e : leaves) faces += mesh.element(e).cornerCount >= 3 ? 1 : 0;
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
    const Element& el = mesh.element(e);
    if (el.cornerCount < 3) continue;
    put<uint8_t>(bytes, el.cornerCount);
    for (int k = 0; k < el.cornerCount; ++k) put<int32_t>(bytes, remap[el.corners[k]]);
    const Rgb& b = solver.radiosity(e);
    put<float>(bytes, static_cast<float>(b.r));
    put<float>(bytes, static_cast<float>(b.g));
    put<float>(bytes, static_cast<float>(b.b));
  }
  writeBinaryFile(path, bytes);
}

}  // namespace penumbra
