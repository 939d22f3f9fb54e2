#include "render/glb.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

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

void pad(std::string& s, char with) {
  while (s.size() % 4) s.push_back(with);
}

}  // namespace

void writeSolutionGlb(const std::string& path, const Solver& solver, double exposure) {
  const Mesh& mesh = solver.mesh();
  const Scene& scene = mesh.scene();
  const double scale = std::exp2(exposure);

  const LeafMesh lm = buildLeafMesh(solver);
  const std::vector<Vec3>& positions = lm.positions;
  const std::vector<Rgb>& values = lm.values;
  const std::vector<int>& polygonOf = lm.polygonOf;
  std::vector<Vec3> normals;
  for (int p : polygonOf) normals.push_back(scene.polygons[p].normal);
  // Every boundary point a triangle vertex: no T-junction between neighbouring leaves, hence no crack
  std::vector<uint32_t> indices;
  for (const std::vector<int>& ring : lm.rings) {
    std::vector<Vec3> points;
    for (int v : ring) points.push_back(positions[v]);
    for (const auto& t : triangulateLeafRing(points))
      for (int k : t) indices.push_back(static_cast<uint32_t>(ring[k]));
  }
  const size_t n = positions.size();

  // Binary chunk: one buffer view per attribute, each 4-byte aligned.
  std::string bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  auto view = [&](size_t begin, int target) {
    views.push_back({{"buffer", 0}, {"byteOffset", begin}, {"byteLength", bin.size() - begin}, {"target", target}});
    return static_cast<int>(views.size()) - 1;
  };
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  size_t begin = bin.size();
  for (const Vec3& p : positions) {
    const float c[3] = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    for (int k = 0; k < 3; ++k) {
      put<float>(bin, c[k]);
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"},
                       {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}});
  begin = bin.size();
  for (const Vec3& nv : normals)
    for (double x : {nv.x, nv.y, nv.z}) put<float>(bin, static_cast<float>(x));
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  begin = bin.size();
  for (const Rgb& b : values)
    for (int k = 0; k < 3; ++k) put<float>(bin, static_cast<float>(std::clamp(b[k] / M_PI * scale, 0.0, 1.0)));
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  begin = bin.size();
  for (const Rgb& b : values) {
    for (int k = 0; k < 3; ++k) put<uint8_t>(bin, toneMapValue(b[k] / M_PI, scale));
    put<uint8_t>(bin, 255);
  }
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5121}, {"normalized", true},
                       {"count", n}, {"type", "VEC4"}});
  begin = bin.size();
  for (const Rgb& b : values)
    for (int k = 0; k < 3; ++k) put<float>(bin, static_cast<float>(b[k]));
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  // Irradiance H = (B − Ke) / ρ per channel (B = Ke + ρ H), 0 where a channel reflects nothing
  begin = bin.size();
  for (size_t i = 0; i < n; ++i) {
    const Material& m = scene.materialOf(polygonOf[i]);
    for (int k = 0; k < 3; ++k) {
      const double rho = m.reflectance[k];
      put<float>(bin, static_cast<float>(rho > 0 ? std::max(0.0, values[i][k] - m.emission[k]) / rho : 0.0));
    }
  }
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  // One-sided: 1 where the vertex's polygon has no twin (its back is black and opaque, as in image.png),
  // 0 on two-sided faces, whose back is the twin's front (viewers draw nothing there)
  begin = bin.size();
  for (size_t i = 0; i < n; ++i) put<float>(bin, scene.polygons[polygonOf[i]].twin < 0 ? 1.0f : 0.0f);
  accessors.push_back({{"bufferView", view(begin, 34962)}, {"componentType", 5126}, {"count", n}, {"type", "SCALAR"}});
  begin = bin.size();
  for (uint32_t i : indices) put<uint32_t>(bin, i);
  accessors.push_back({{"bufferView", view(begin, 34963)}, {"componentType", 5125}, {"count", indices.size()},
                       {"type", "SCALAR"}});
  pad(bin, '\0');

  // JSON chunk
  nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "penumbra (hierarchical radiosity)"}}},
      {"extensionsUsed", {"KHR_materials_unlit"}},
      {"scene", 0},
      {"scenes", {{{"name", scene.name}, {"nodes", {0}}}}},
      {"nodes", {{{"name", scene.name}, {"mesh", 0}}}},
      {"materials",
       {{{"name", "radiosity (unlit vertex colours)"},
         {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 1}}},
         {"extensions", {{"KHR_materials_unlit", nlohmann::json::object()}}}}}},
      {"meshes",
       {{{"name", "leaves"},
         {"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"COLOR_0", 2}, {"_COLOR_SRGB", 3}, {"_RADIOSITY", 4}, {"_IRRADIANCE", 5}, {"_ONE_SIDED", 6}}},
            {"indices", 7},
            {"material", 0},
            {"mode", 4}}}}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", views},
      {"accessors", accessors},
  };
  std::string json = gltf.dump();
  pad(json, ' ');

  // GLB container: header, JSON chunk, BIN chunk
  std::string glb;
  put<uint32_t>(glb, 0x46546C67);  // "glTF"
  put<uint32_t>(glb, 2);
  put<uint32_t>(glb, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  put<uint32_t>(glb, static_cast<uint32_t>(json.size()));
  put<uint32_t>(glb, 0x4E4F534A);  // "JSON"
  glb += json;
  put<uint32_t>(glb, static_cast<uint32_t>(bin.size()));
  put<uint32_t>(glb, 0x004E4942);  // "BIN\0"
  glb += bin;
  writeFileAtomically(path, glb);
}

}  // namespace penumbra
