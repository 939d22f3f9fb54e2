#pragma once
// Shipped scenes, and a scene with its ray caster, oracle and discontinuity mesh (for the tests of the
// discontinuity mesh and of what is built on it).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "dm/check.h"
#include "dm/discontinuity_mesh.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {

/// scenes/NAME/NAME.json of the source tree.
inline Scene shippedScene(const std::string& name) {
  return loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json");
}

/// Not copyable or movable: the oracle and the discontinuity mesh refer to `scene` and to each other.
struct Built {
  Built() = default;
  Built(const Built&) = delete;
  Built& operator=(const Built&) = delete;
  Scene scene;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<ExactVisibility> oracle;
  std::unique_ptr<DiscontinuityMesh> dm;
  /// Builds the caster, the oracle and the discontinuity mesh of `scene`.
  void build(const DmOptions& options = {}) {
    caster = std::make_unique<RayCaster>(scene);
    oracle = std::make_unique<ExactVisibility>(scene, *caster);
    dm = std::make_unique<DiscontinuityMesh>(scene, *oracle, options);
  }
};

/// The completeness check of b's mesh (built), K points per face drawn with `seed`, up to five mismatches
/// reported; prints the reported ones (for the failure's log).
inline DmCheckResult checkPrintingMismatches(const Built& b, int k, uint64_t seed = 11) {
  const DmCheckResult r = checkDiscontinuityMesh(*b.dm, {k, seed, 5});
  for (const DmCheckMismatch& m : r.mismatches)
    std::printf("  mismatch (%s) receiver %d face %d at (%.17g %.17g %.17g): F face %.6g oracle %.6g\n    face:   %s\n"
                "    oracle: %s\n",
                m.formFactorWrong ? "form factor" : "label only", m.receiver, m.face, m.point.x, m.point.y, m.point.z,
                m.formFactorFace, m.formFactorOracle, m.expected.c_str(), m.found.c_str());
  return r;
}

/// A shipped scene, built.
inline std::unique_ptr<Built> shipped(const std::string& name) {
  auto b = std::make_unique<Built>();
  b->scene = shippedScene(name);
  b->build();
  return b;
}

}  // namespace penumbra
