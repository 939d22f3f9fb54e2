// penumbra probe SCENE --points FILE.csv | --grid POLYGON --spacing D: direct irradiance and the
// point-to-visible-source form factor of every light at given points (illuminance probes), optionally
// with the interreflected light of a solved solution.
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "cli/solver_setup.h"
#include "core/atomic_file.h"
#include "pipeline/configuration.h"
#include "pipeline/probe.h"
#include "render/photometric.h"
#include "scene/scene.h"

namespace penumbra::cli {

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
            // Parse and validate: the scene and its points
            if (!*points && !*grid) throw CLI::RequiredError("--points or --grid");
            if (*grid && opt->spacing <= 0) throw CLI::RequiredError("--spacing");
            const Scene scene = loadInput(opt->scene, load);
            ProbeOptions po;
            po.visibility = *parseVisibilityChoice(opt->visibility);  // checked by CLI11
            po.rays = opt->samples;
            po.seed = opt->seed;
            po.solve = opt->solve;
            if (po.solve) po.solver = solverOptionsFor(scene, {});
            std::vector<ProbePoint> pts =
                *points ? readProbePoints(opt->points) : gridProbePoints(scene, opt->grid, opt->spacing);

            // Call
            const ProbeResult result = runProbe(scene, std::move(pts), po);

            // Report: the table to --out or stdout (not with --grid, which prints its summary)
            if (!opt->out.empty()) writeFileAtomically(opt->out, result.csv);
            else if (!*grid) std::fputs(result.csv.c_str(), stdout);
            const std::vector<double>& totals = result.irradiance;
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
