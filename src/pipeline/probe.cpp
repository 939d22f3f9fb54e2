#include "pipeline/probe.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "geometry/polygon.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "render/photometric.h"

namespace penumbra {

std::vector<ProbePoint> readProbePoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open points file");
  std::string line;
  int lineNo = 0;
  std::vector<ProbePoint> points;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string compact;
    for (char c : line)
      if (c != ' ' && c != '\t') compact += c;
    if (compact.empty() || compact[0] == '#') continue;
    if (!header) {
      if (compact != "x,y,z,nx,ny,nz") throw InputError(path, lineNo, "header must be x,y,z,nx,ny,nz");
      header = true;
      continue;
    }
    std::vector<double> v;
    std::stringstream ss(compact);
    std::string field;
    while (std::getline(ss, field, ',')) {
      char* end = nullptr;
      const double d = std::strtod(field.c_str(), &end);
      if (field.empty() || *end != '\0') throw InputError(path, lineNo, "'" + field + "' is not a number");
      if (!std::isfinite(d)) throw InputError(path, lineNo, "'" + field + "' is not finite");
      v.push_back(d);
    }
    if (v.size() != 6) throw InputError(path, lineNo, "expected 6 values (x,y,z,nx,ny,nz), got " + std::to_string(v.size()));
    ProbePoint p;
    p.x = {v[0], v[1], v[2]};
    p.n = {v[3], v[4], v[5]};
    const double len = length(p.n);
    if (std::fabs(len - 1) > 1e-3) throw InputError(path, lineNo, "the normal is not a unit vector");
    p.n = p.n / len;
    points.push_back(p);
  }
  if (!header) throw InputError(path, 0, "empty points file (header x,y,z,nx,ny,nz expected)");
  return points;
}

std::vector<ProbePoint> gridProbePoints(const Scene& scene, const std::string& name, double d) {
  std::vector<ProbePoint> out;
  bool found = false;
  for (int i = 0; i < static_cast<int>(scene.polygons.size()); ++i) {
    const Polygon& poly = scene.polygons[i];
    if (poly.object != name) continue;
    found = true;
    // Frame: u along the first edge, v = n × u, origin at the first vertex.
    const Vec3 o = poly.vertices[0];
    const Vec3 u = normalize(poly.vertices[1] - o), v = cross(poly.normal, u);
    double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
    for (const Vec3& p : poly.vertices) {
      u0 = std::fmin(u0, dot(p - o, u)), u1 = std::fmax(u1, dot(p - o, u));
      v0 = std::fmin(v0, dot(p - o, v)), v1 = std::fmax(v1, dot(p - o, v));
    }
    for (double a = u0 + 0.5 * d; a < u1; a += d)
      for (double b = v0 + 0.5 * d; b < v1; b += d) {
        const Vec3 x = o + u * a + v * b;
        bool inside = true;
        for (size_t k = 0; k < poly.vertices.size() && inside; ++k) {
          const Vec3& p = poly.vertices[k];
          const Vec3& q = poly.vertices[(k + 1) % poly.vertices.size()];
          inside = dot(cross(q - p, x - p), poly.normal) > 0;
        }
        if (inside) out.push_back({x, poly.normal, i});
      }
  }
  if (!found) throw InputError(scene.path, 0, "no polygon of object '" + name + "' (see the OBJ's o/g names)");
  return out;
}

namespace {

/// The polygon a point lies on: the closest hit of a short ray from just above the point, back along
/// its normal, on a polygon facing the same way. -1 when the point is not on a surface.
int polygonUnder(const Scene& scene, const RayCaster& caster, const Vec3& x, const Vec3& n) {
  const double delta = 1e-6 * length(scene.bounds().diagonal());
  const Hit h = caster.closestHit(x + n * delta, -n, 0, 2 * delta);
  if (h.polygon < 0 || dot(scene.polygons[h.polygon].normal, n) <= 0) return -1;
  return h.polygon;
}

}  // namespace

ProbeResult runProbe(const Scene& scene, std::vector<ProbePoint> pts, const ProbeOptions& options) {
  RayCaster caster(scene);
  for (ProbePoint& p : pts)
    if (p.polygon < 0) p.polygon = polygonUnder(scene, caster, p.x, p.n);

  // Visibility of the sources: exact and bp as solve's (bp is the oracle's answer from the
  // backprojections); rays point-sample the light (`rays` per light)
  const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(options.rays)))));
  VisibilityCache cache(scene, caster);
  const SourceVisibility* sources = &cache.pointSources(options.visibility, side);

  // Optional global solution (QT, the same visibility): the interreflected irradiance at each point.
  std::unique_ptr<ConfiguredRun> run;
  std::vector<Rgb> gathered;
  if (options.solve) {
    SolverOptions so = options.solver;
    so.seed = options.seed;
    run = std::make_unique<ConfiguredRun>(scene, caster, Configuration{MeshChoice::kQuadtree, options.visibility}, so,
                                          &cache);
    run->run();
    gathered = run->solver().gatheredFromReflectors();
  }

  // The table: one row per point and light
  const Solver* solver = run ? &run->solver() : nullptr;
  ProbeResult result;
  std::ostringstream csv;
  csv.precision(9);
  csv << "x,y,z,nx,ny,nz,light,form_factor,visible_fraction,E_r,E_g,E_b,E_W_m2,E_lux";
  if (options.solve) csv << ",E_total_r,E_total_g,E_total_b,E_total_W_m2,E_total_lux";
  csv << '\n';
  for (size_t i = 0; i < pts.size(); ++i) {
    const ProbePoint& p = pts[i];
    std::vector<SourceSample> samples;
    Rgb direct;
    for (int light : scene.lights) {
      samples.push_back(sources->evaluate(p.x, p.n, p.polygon, light, mixSeed(options.seed, i, light)));
      direct += scene.materialOf(light).emission * samples.back().formFactor;
    }
    Rgb total = direct;
    if (options.solve && p.polygon >= 0) total += solver->indirectIrradianceAt(p.polygon, p.x, gathered);
    result.irradiance.push_back(luminanceWeighted(total));
    for (size_t k = 0; k < scene.lights.size(); ++k) {
      const Rgb e = scene.materialOf(scene.lights[k]).emission * samples[k].formFactor;
      csv << p.x.x << ',' << p.x.y << ',' << p.x.z << ',' << p.n.x << ',' << p.n.y << ',' << p.n.z << ','
          << scene.lights[k] << ',' << samples[k].formFactor << ',' << samples[k].visibleFraction << ',' << e.r
          << ',' << e.g << ',' << e.b << ',' << luminanceWeighted(e) << ',' << illuminanceLux(e);
      if (options.solve)
        csv << ',' << total.r << ',' << total.g << ',' << total.b << ',' << luminanceWeighted(total) << ','
            << illuminanceLux(total);
      csv << '\n';
    }
  }
  result.csv = csv.str();
  return result;
}

}  // namespace penumbra
