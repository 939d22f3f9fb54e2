#pragma once
/// Hidden footprints as mesh boundaries (the D0 discontinuities of contact): before the solver meshes a
/// scene, every receiver polygon is split along the outline of each polygon lying on it or hanging just
/// in front of it, parallel to it (a box standing on the desk, a drawer under the desk top, a light 5 mm
/// below the ceiling), so that no element straddles the hidden footprint: the hidden part becomes
/// polygons of its own, which receive (almost) nothing, and the visible part no longer averages it in.
/// The world is unchanged (the pieces tile the receiver exactly: same material, same plane), so the
/// path-traced truth is the same; only the mesh gains boundaries. docs/algorithms.md, docs/decisions.md.
#include <vector>

#include "scene/scene.h"

namespace penumbra {

struct ContactSplitOptions {
  /// A polygon A parallel to receiver R cuts R when all its vertices lie in front of R at most
  /// gap × diameter(A) away (and not behind R by more than the planarity tolerance): the footprint is
  /// then hidden but for a slit of that relative width. 0.02: a 1 m light hangs within 2 cm.
  double gap = 0.02;
  /// |n_A · n_R| ≥ 1 − parallel: planes parallel to ~0.8°.
  double parallel = 1e-4;  // lint: literal (an option default, documented above)
};

struct ContactSplitStats {
  int receiversSplit = 0;   ///< input polygons cut into pieces
  int polygonsAdded = 0;    ///< pieces beyond the first of each
  int footprints = 0;       ///< (receiver, cutter) pairs applied
};

/// The hidden footprints on every polygon of `scene` (the rule of splitContactFootprints, below): per
/// polygon, the convex outlines of the polygons lying on it or hanging just in front of it, projected
/// onto its plane, clipped to it and counter-clockwise about its normal, in the order they are found.
/// Empty for polygons nothing covers, for two-sided ones (see the file comment of contact.cpp) and where
/// a footprint would cover all of the polygon or none of it. O(n²) over polygon pairs.
std::vector<std::vector<std::vector<Vec3>>> contactFootprints(const Scene& scene, const ContactSplitOptions& options = {});

/// The scene with its receivers split along hidden footprints (see the file comment). Polygon i of the
/// input stays polygon i (its first piece); further pieces are appended, with the same material, object
/// and source line; `inputPolygon` (size of the result) maps every polygon to the input polygon it is
/// part of. Light sources are listed anew. O(n²) over polygon pairs, with cheap rejections first.
Scene splitContactFootprints(const Scene& scene, const ContactSplitOptions& options = {},
                             ContactSplitStats* stats = nullptr, std::vector<int>* inputPolygon = nullptr);

}  // namespace penumbra
