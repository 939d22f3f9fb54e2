// penumbra info SCENE: what the loader made of a scene.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "pipeline/solve.h"
#include "scene/scene.h"

namespace penumbra::cli {

Command addInfoCommand(CLI::App& app, const LoadOptions& load) {
  struct Options {
    std::string scene;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("info", "Polygons, distinct edges, light sources, bounds, area, warnings");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_flag("--json", opt->json, "Print as JSON");
  return {sub, [opt, &load]() {
    Scene scene = loadInput(opt->scene, load, false);
    Bounds3 b = scene.bounds();
    double lightArea = 0;
    for (int l : scene.lights) lightArea += scene.polygons[l].area;
    size_t twinned = 0;  // polygons that are the added back side (twin) of a two-sided face
    for (size_t i = 0; i < scene.polygons.size(); ++i) {
      const int twin = scene.polygons[i].twin;
      twinned += twin >= 0 && twin < static_cast<int>(i) ? 1 : 0;
    }
    if (opt->json) {
      nlohmann::json j;
      j["scene"] = scene.name;
      j["polygons"] = scene.polygons.size();
      j["two_sided_faces"] = twinned;
      j["distinct_edges"] = scene.distinctEdgeCount();
      j["light_sources"] = scene.lights.size();
      j["light_area"] = lightArea;
      j["materials"] = scene.materials.size();
      j["cameras"] = scene.cameras.size();
      j["bounds"] = {{"min", {b.lo.x, b.lo.y, b.lo.z}}, {"max", {b.hi.x, b.hi.y, b.hi.z}}};
      j["total_area"] = scene.totalArea();
      j["warnings"] = warningsJson(scene);
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    std::printf("scene           %s (%s)\n", scene.name.c_str(), scene.path.c_str());
    std::printf("polygons        %zu", scene.polygons.size());
    if (twinned > 0) std::printf(" (%zu two-sided faces, each counted with its back side)", twinned);
    std::printf("\n");
    std::printf("distinct edges  %d\n", scene.distinctEdgeCount());
    std::printf("light sources   %zu (total area %.6g)\n", scene.lights.size(), lightArea);
    for (int l : scene.lights) {
      const Material& m = scene.materialOf(l);
      const int line = scene.polygons[l].sourceLine;  // 0: a glTF file, which has no lines
      const std::string where = line > 0 ? ", line " + std::to_string(line) : "";
      std::printf("  polygon %d (%s%s): area %.6g, Ke %.6g %.6g %.6g\n", l, m.name.c_str(), where.c_str(),
                  scene.polygons[l].area, m.emission.r, m.emission.g, m.emission.b);
    }
    std::printf("materials       %zu\n", scene.materials.size());
    std::printf("cameras         %zu\n", scene.cameras.size());
    std::printf("bounding box    [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g]\n", b.lo.x, b.lo.y, b.lo.z, b.hi.x,
                b.hi.y, b.hi.z);
    std::printf("total area      %.6g\n", scene.totalArea());
    std::printf("warnings        %zu\n", scene.warnings.size());
    for (const LoadWarning& w : scene.warnings) std::printf("  %s\n", w.text().c_str());
    return 0;
  }};
}

}  // namespace penumbra::cli
