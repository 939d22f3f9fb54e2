#include "render/solution_view.h"

#include <cmath>

#include "render/camera.h"

namespace penumbra {

RadianceFunction solutionRadiance(const Solver& solver, const std::vector<Rgb>& vertexValues) {
  return [&solver, &vertexValues](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    return solver.radiosityAt(sp.polygon, sp.point, vertexValues) / M_PI;
  };
}

Image meshImage(const Scene& scene, const RayCaster& caster, const Mesh& mesh, const CameraDesc& camera,
                const Image& shaded, double exposure) {
  // Leaf id at each pixel centre (-1 for background and back faces).
  const Camera cam(camera);
  const int w = camera.width, h = camera.height;
  std::vector<int> ids(static_cast<size_t>(w) * h, -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 d = cam.direction(x + 0.5, y + 0.5);
      const Hit hit = caster.closestHit(camera.position, d);
      if (hit.polygon < 0 || dot(d, scene.polygons[hit.polygon].normal) >= 0) continue;
      ids[static_cast<size_t>(y) * w + x] = mesh.locateLeaf(hit.polygon, hit.point);
    }
  // Outline where the leaf changes.
  Image out = shaded;
  const Rgb line = Rgb(0.9, 0.08, 0.04) * std::exp2(-exposure);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int id = ids[static_cast<size_t>(y) * w + x];
      const bool edge = (x + 1 < w && ids[static_cast<size_t>(y) * w + x + 1] != id) ||
                        (y + 1 < h && ids[static_cast<size_t>(y + 1) * w + x] != id);
      if (edge) out.at(x, y) = line;
    }
  return out;
}

}  // namespace penumbra
