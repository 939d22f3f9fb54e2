#include "render/renderer.h"

#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/rng.h"
#include "render/camera.h"

namespace penumbra {

namespace {

/// The surface point of a primary hit. The position is recomputed in double precision on the polygon's
/// plane (Embree's hit is float); a ray grazing the plane keeps Embree's point.
SurfacePoint surfacePointOf(const Scene& scene, const Hit& hit, const Vec3& origin, const Vec3& dir) {
  const Polygon& poly = scene.polygons[hit.polygon];
  SurfacePoint sp;
  sp.polygon = hit.polygon;
  sp.normal = poly.normal;
  const double cosine = dot(dir, poly.normal);
  sp.frontFacing = cosine < 0;
  sp.point = hit.point;
  const double t = dot(poly.vertices[0] - origin, poly.normal) / cosine;
  if (std::isfinite(t) && t > 0) sp.point = origin + dir * t;
  return sp;
}

}  // namespace

Image renderImage(const Scene& scene, const RayCaster& caster, const CameraDesc& cameraDesc,
                  const RenderOptions& options, const RadianceFunction& radiance) {
  PENUMBRA_CHECK(options.samplesPerAxis >= 1, "samplesPerAxis must be at least 1");
  const Camera camera(cameraDesc);
  const int width = camera.width(), height = camera.height();
  const int n = options.samplesPerAxis;
  const double invN = 1.0 / n;
  const double invSamples = 1.0 / (static_cast<double>(n) * n);
  Image image(width, height);

  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      for (int x = 0; x < width; ++x) {
        // One stream per pixel: the image is independent of scheduling
        const uint64_t pixelIndex = static_cast<uint64_t>(y) * static_cast<uint64_t>(width) + x;
        Rng rng(mixSeed(options.seed, pixelIndex));
        Rgb sum;
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            // Jittered sample in stratum (i, j) of the pixel
            const double px = x + (i + rng.uniform()) * invN;
            const double py = y + (j + rng.uniform()) * invN;
            const Vec3 dir = camera.direction(px, py);
            const Hit hit = caster.closestHit(camera.position(), dir);
            if (hit.polygon < 0) continue;  // miss: black
            sum += radiance(surfacePointOf(scene, hit, camera.position(), dir));
          }
        }
        image.at(x, y) = sum * invSamples;
      }
    }
  });
  return image;
}

}  // namespace penumbra
