#pragma once
/// A link of the hierarchical radiosity solver: what one element gathers from another.
#include <cstdint>

namespace penumbra {

enum class LinkClass : uint8_t { Unoccluded, Partial, Occluded };

/// Energy flows from `source` to `receiver`: the receiver gathers F · B_source (irradiance, W/m²).
/// The fields are ordered so that the struct packs into 40 bytes (the byte-sized ones last; 48 in the
/// declaration order before issue 15's session 15): links are most of a large solve's memory.
struct Link {
  int receiver = -1;
  int source = -1;
  double formFactor = 0;   ///< F_receiver→source with visibility, the fraction of the receiver's view
  double unoccluded = 0;   ///< the same estimate without visibility
  /// Links from a light source with SourceRefinement::kIrradiance: mean |F(x) − F_interpolated(x)| over
  /// the receiver's interior points (form-factor units), or -1 when not estimated.
  double interpolationError = -1;
  int frontier = -1;       ///< the solver's weighted source frontier (SolverOptions::sourceFrontier), or -1
  LinkClass cls = LinkClass::Unoccluded;
  /// The estimator stopped before its accurate part (LinkEstimator::estimateOrSplit): good for deciding
  /// that the link is split, not for gathering.
  bool provisional = false;
};
static_assert(sizeof(Link) <= 40, "Link packs into 40 bytes");

}  // namespace penumbra
