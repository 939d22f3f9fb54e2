#pragma once
#include <string>

#include "dm/events_internal.h"

namespace penumbra::dm {

/// EEE surfaces of the light: candidate triples, traced as adaptive polylines on their receivers.
void traceEeeEvents(const LightContext& ctx, EventSet& out);

/// Diagnostics: whether `triple` was tagged / traced, its seeds, and its runs of valid lines found by
/// `samples` uniform samples.
std::string describeTriple(const LightContext& ctx, const std::array<int, 3>& triple, int samples,
                           const Vec3* x = nullptr);

}  // namespace penumbra::dm
