// penumbra probe SCENE --points FILE.csv | --grid POLYGON --spacing D: direct irradiance and the
// point-to-visible-source form factor of every light at given points (illuminance probes), optionally
// with the interreflected light of a solved solution.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "cli/solver_setup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rng.h"
#include "dm/discontinuity_mesh.h"
#include "geometry/polygon.h"
#include "radiosity/output.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "render/photometric.h"
#include "scene/scene.h"
#include "study/configuration.h"
#include "visibility/ray_visibility.h"

namespace penumbra::cli {
namespace {

struct ProbePoint {
  Vec3 x, n;
  int polygon = -1;  ///< the polygon the point lies on, -1 if none
};

std::vector<ProbePoint> readPoints(const std::string& path) {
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

/// The polygon a point lies on: the closest hit of a short ray from just above the point, back along
/// its normal, on a polygon facing the same way. -1 when the point is not on a surface.
int polygonUnder(const Scene& scene, const RayCaster& caster, const Vec3& x, const Vec3& n) {
  const double delta = 1e-6 * length(scene.bounds().diagonal());
  const Hit h = caster.closestHit(x + n * delta, -n, 0, 2 * delta);
  if (h.polygon < 0 || dot(scene.polygons[h.polygon].normal, n) <= 0) return -1;
  return h.polygon;
}

/// Grid points at spacing d over the polygons of object `name`, cell centres inside each polygon.
std::vector<ProbePoint> gridPoints(const Scene& scene, const std::string& name, double d) {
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

}  // namespace

Command addProbeCommand(CLI::App& app, const LoadOptions& load) {
  struct Options {
    std::string scene;
    std::string points;
    std::string grid;
    double spacing = 0;
    std::string visibility = "exact";
    int samples = 16;
    std::string out;
    bool solve = false;
    uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("probe", "Direct irradiance and visible-source form factors at points or on a grid");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  CLI::Option* points = sub->add_option("--points", opt->points, "CSV of points: header x,y,z,nx,ny,nz");
  CLI::Option* grid = sub->add_option("--grid", opt->grid, "Object name (OBJ o/g) whose polygons carry a calculation grid");
  points->excludes(grid);
  sub->add_option("--spacing", opt->spacing, "Grid spacing (scene units)")->check(positiveNumber())->needs(grid);
  sub->add_option("--visibility", opt->visibility,
                  "rays, exact (the oracle) or bp (the same exact answers from the backprojections of the "
                  "complete discontinuity mesh, built once)")
      ->check(CLI::IsMember(visibilityNames()))->capture_default_str();
  sub->add_option("--rays", opt->samples, "Shadow rays per light with --visibility rays (a square)")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  sub->add_option("--out", opt->out, "Write the CSV here instead of stdout");
  sub->add_flag("--solve", opt->solve, "Also solve the scene (QT, same visibility) and add the total irradiance");
  sub->add_option("--seed", opt->seed, "Random seed")->capture_default_str();
  return {sub, [opt, points, grid, &load]() {
            if (!*points && !*grid) throw CLI::RequiredError("--points or --grid");
            if (*grid && opt->spacing <= 0) throw CLI::RequiredError("--spacing");
            Scene scene = loadInput(opt->scene, load);
            const VisibilityChoice visibility = *parseVisibilityChoice(opt->visibility);  // checked by CLI11
            RayCaster caster(scene);
            std::vector<ProbePoint> pts = *points ? readPoints(opt->points) : gridPoints(scene, opt->grid, opt->spacing);
            for (ProbePoint& p : pts)
              if (p.polygon < 0) p.polygon = polygonUnder(scene, caster, p.x, p.n);

            const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(opt->samples)))));
            // Visibility of the sources: exact and bp as solve's (bp is the oracle's answer from the
            // backprojections); rays point-sample the light (`--rays` per light)
            VisibilityCache cache(scene, caster);
            std::unique_ptr<RayVisibility> rays;
            const SourceVisibility* sources = cache.exactSources(visibility);
            if (!sources) sources = (rays = std::make_unique<RayVisibility>(scene, caster, RayVisibilityOptions{side})).get();

            // Optional global solution (QT, the same visibility): the interreflected irradiance at each point.
            std::unique_ptr<ConfiguredRun> run;
            std::vector<Rgb> gathered;
            if (opt->solve) {
              SolverOptions so = solverOptionsFor(scene, {});
              so.seed = opt->seed;
              run = std::make_unique<ConfiguredRun>(scene, caster, Configuration{MeshChoice::kQuadtree, visibility}, so,
                                                    &cache);
              run->run();
              gathered = run->solver().gatheredFromReflectors();
            }

            const Solver* solver = run ? &run->solver() : nullptr;
            std::ostringstream csv;
            csv.precision(9);
            csv << "x,y,z,nx,ny,nz,light,form_factor,visible_fraction,E_r,E_g,E_b,E_W_m2,E_lux";
            if (opt->solve) csv << ",E_total_r,E_total_g,E_total_b,E_total_W_m2,E_total_lux";
            csv << '\n';
            std::vector<double> totals;
            for (size_t i = 0; i < pts.size(); ++i) {
              const ProbePoint& p = pts[i];
              std::vector<SourceSample> samples;
              Rgb direct;
              for (int light : scene.lights) {
                samples.push_back(sources->evaluate(p.x, p.n, p.polygon, light, mixSeed(opt->seed, i, light)));
                direct += scene.materialOf(light).emission * samples.back().formFactor;
              }
              Rgb total = direct;
              if (opt->solve && p.polygon >= 0) total += solver->indirectIrradianceAt(p.polygon, p.x, gathered);
              totals.push_back(luminanceWeighted(total));
              for (size_t k = 0; k < scene.lights.size(); ++k) {
                const Rgb e = scene.materialOf(scene.lights[k]).emission * samples[k].formFactor;
                csv << p.x.x << ',' << p.x.y << ',' << p.x.z << ',' << p.n.x << ',' << p.n.y << ',' << p.n.z << ','
                    << scene.lights[k] << ',' << samples[k].formFactor << ',' << samples[k].visibleFraction << ','
                    << e.r << ',' << e.g << ',' << e.b << ',' << luminanceWeighted(e) << ',' << illuminanceLux(e);
                if (opt->solve)
                  csv << ',' << total.r << ',' << total.g << ',' << total.b << ',' << luminanceWeighted(total) << ','
                      << illuminanceLux(total);
                csv << '\n';
              }
            }
            if (!opt->out.empty()) writeFileAtomically(opt->out, csv.str());
            else if (!*grid) std::fputs(csv.str().c_str(), stdout);

            if (*grid) {
              // The figures lighting designers read, on the luminance-weighted irradiance.
              double sum = 0, lo = INFINITY, hi = -INFINITY;
              for (double t : totals) sum += t, lo = std::fmin(lo, t), hi = std::fmax(hi, t);
              const double avg = totals.empty() ? 0 : sum / static_cast<double>(totals.size());
              std::printf("grid '%s': %zu points at spacing %g, %s irradiance (%s visibility), luminance-weighted W/m²\n",
                          opt->grid.c_str(), totals.size(), opt->spacing, opt->solve ? "total" : "direct",
                          opt->visibility.c_str());
              std::printf("average    %.6g\nminimum    %.6g\nmaximum    %.6g\nuniformity %.4f (min/avg)\n", avg, lo,
                          hi, avg > 0 ? lo / avg : 0.0);
              // Illuminance: the luminance-weighted irradiance at the luminous efficacy the scene file's
              // `flux` uses (kDefaultLuminousEfficacy, lm/W).
              std::printf("illuminance average %.6g lux, minimum %.6g lux, maximum %.6g lux (%g lm/W)\n",
                          avg * kDefaultLuminousEfficacy, lo * kDefaultLuminousEfficacy, hi * kDefaultLuminousEfficacy,
                          kDefaultLuminousEfficacy);
            }
            return 0;
          }};
}

}  // namespace penumbra::cli
