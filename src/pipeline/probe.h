#pragma once
/// `penumbra probe` as a call: the direct irradiance and the point-to-visible-source form factor of every
/// light at given points (illuminance probes), optionally with the interreflected light of a solved
/// solution (QT, the same visibility).
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/vec3.h"
#include "pipeline/configuration.h"
#include "radiosity/solver.h"
#include "scene/scene.h"

namespace penumbra {

struct ProbePoint {
  Vec3 x, n;         ///< position and unit normal
  int polygon = -1;  ///< the polygon the point lies on, -1 if none (runProbe finds it when -1)
};

/// The points of a CSV file with header x,y,z,nx,ny,nz (blank lines and # comments skipped). Throws
/// InputError with the file's line on anything else, a non-finite value or a normal that is not unit
/// (to 1e-3; it is then normalised).
std::vector<ProbePoint> readProbePoints(const std::string& path);

/// Grid points at spacing `spacing` over the polygons of object `object` (OBJ o/g name): the cell centres
/// inside each polygon, in a frame along its first edge. Throws InputError if the object has no polygon.
std::vector<ProbePoint> gridProbePoints(const Scene& scene, const std::string& object, double spacing);

struct ProbeOptions {
  VisibilityChoice visibility = VisibilityChoice::kExact;
  int rays = 16;      ///< shadow rays per light with kRays (rounded to a square)
  uint64_t seed = 1;  ///< the rays' seed and the solver's
  bool solve = false;  ///< also solve (QT, the same visibility) and add the interreflected irradiance
  SolverOptions solver;  ///< the solve's options (its seed is replaced by `seed`)
};

/// The probes' table and the luminance-weighted irradiance (W/m²) of each point: direct, or total with
/// ProbeOptions::solve.
struct ProbeResult {
  /// One row per point and light: x,y,z,nx,ny,nz,light,form_factor,visible_fraction,E_r,E_g,E_b,E_W_m2,
  /// E_lux, and with solve E_total_r,E_total_g,E_total_b,E_total_W_m2,E_total_lux.
  std::string csv;
  std::vector<double> irradiance;  ///< per point
};

/// Evaluates every light's visibility at `points` (exact and bp as solve's; rays point-sample the light).
ProbeResult runProbe(const Scene& scene, std::vector<ProbePoint> points, const ProbeOptions& options);

}  // namespace penumbra
