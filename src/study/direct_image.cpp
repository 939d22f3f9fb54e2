// The exact direct image of the study: its own file, because its cache key hashes the sources that can
// change it (src/study/CMakeLists.txt) and a change to the final gather (truth.cpp) must not recompute it.
#include <numbers>

#include "study/truth.h"

namespace penumbra {

Image exactDirectImage(const Scene& scene, const RayCaster& caster, const SourceVisibility& exact,
                       const CameraDesc& camera, const RenderOptions& options) {
  const RadianceFunction radiance = [&](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    const Material& m = scene.materialOf(sp.polygon);
    Rgb e;
    for (int light : scene.lights) {
      if (light == sp.polygon) continue;
      const Polygon& lp = scene.polygons[light];
      // One-sided lights: a point behind the light's plane receives nothing
      if (!(dot(lp.normal, sp.point - lp.vertices[0]) > 0)) continue;
      e += scene.materialOf(light).emission * exact.evaluate(sp.point, sp.normal, sp.polygon, light, 0).formFactor;
    }
    return (m.emission + m.reflectance * e) / std::numbers::pi;
  };
  return renderImage(scene, caster, camera, options, radiance);
}

}  // namespace penumbra
