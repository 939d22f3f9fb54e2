#include "dm/eee.h"

namespace penumbra::dm {

void traceEeeEvents(const LightContext&, EventSet&) {}

}  // namespace penumbra::dm
