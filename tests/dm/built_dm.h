#pragma once
// A scene with its ray caster, oracle and discontinuity mesh, for the dm tests.
#include <memory>

#include "dm/discontinuity_mesh.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/exact_visibility.h"

namespace penumbra {

struct Built {
  Scene scene;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<ExactVisibility> oracle;
  std::unique_ptr<DiscontinuityMesh> dm;
  /// Builds the caster, the oracle and the discontinuity mesh of `scene`.
  void build() {
    caster = std::make_unique<RayCaster>(scene);
    oracle = std::make_unique<ExactVisibility>(scene, *caster);
    dm = std::make_unique<DiscontinuityMesh>(scene, *oracle);
  }
};

}  // namespace penumbra
