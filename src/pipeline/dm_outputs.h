#pragma once
/// The JSON of `penumbra dm`'s outputs: dm_stats.json (what the discontinuity mesh holds and cost) and
/// dm_check.json (its completeness check). The discontinuity mesh and its check only expose data.
#include <nlohmann/json_fwd.hpp>

#include "dm/check.h"
#include "dm/discontinuity_mesh.h"

namespace penumbra {

/// dm_stats.json: events by type (surfaces and trace pieces), segments, faces and vertices per receiver,
/// time per phase, the point-location fallbacks.
nlohmann::json dmStatsJson(const DiscontinuityMesh& dm);

/// dm_check.json: the check's counts, its verdict and every mismatch.
nlohmann::json dmCheckJson(const DmCheckResult& r);

}  // namespace penumbra
