#pragma once
#include "dm/events_internal.h"

namespace penumbra::dm {

/// EEE surfaces of the light: candidate triples, traced as adaptive polylines on their receivers.
void traceEeeEvents(const LightContext& ctx, EventSet& out);

}  // namespace penumbra::dm
