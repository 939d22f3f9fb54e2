#pragma once
/// The mixed discontinuity-mesh hierarchy (Drettakis & Sillion 1996, §3.2–3.3; ARCHITECTURE §6): regular
/// quadtrees where a receiver is unoccluded, the triangles of the complete discontinuity mesh around its
/// shadows, clustered bottom-up into the quadtree, before the solver runs. The solver works on it
/// unchanged (Mesh::subdivide descends into pre-built children, and splits triangles into 4 later).
///
/// Per receiver polygon with penumbra or umbra (for any light), in the discontinuity mesh's 2D frame:
///  1. quadtree subdivision: a cell that overlaps no penumbra/umbra face stops (a lit leaf); one that
///     does continues to the maximum depth D;
///  2. the shadow region R = the union of the depth-D cells that overlap penumbra/umbra: a constrained
///     Delaunay triangulation (CGAL, exact intersections) of R's boundary and of the discontinuity-mesh
///     edges with penumbra on a side (EEE polylines simplified, see DmHierarchyOptions::eeeTolerance).
///     Its triangles inside R are the DM triangles (in penumbra/umbra faces) and the fill triangles of the
///     lit part of R;
///  3. clustering: each triangle attaches to the deepest shadow cell that wholly contains it (so elongated
///     triangles attach higher up); a cell whose own cell area is exactly covered by what lies under it
///     keeps its quad (or triangle) shape, any other becomes a Cluster of its contents; single-element
///     clusters collapse.
/// Every initial triangle lies in one discontinuity-mesh face (the DM's edges are constraints) except
/// within the EEE simplification tolerance of a simplified conic; backprojections are evaluated by point
/// location in the full discontinuity mesh, so they stay exact everywhere.
#include <cstdint>

#include "hierarchy/contact.h"
#include "hierarchy/mesh.h"

namespace penumbra {

class DiscontinuityMesh;

struct DmHierarchyOptions {
  /// Maximum depth D of the initial subdivision around shadows: the deepest D whose cells are still at
  /// least `cellAreaFactor` × A_ε (per receiver, relative to its root). `maxDepth` ≥ 0 overrides.
  double cellAreaFactor = 16;
  int maxDepth = -1;
  /// The EEE conics are meshed as polylines within this fraction of √A_ε (0: as the discontinuity mesh
  /// traced them, to 1e-6 of the scene). See meshing edges in dm_hierarchy.cpp.
  double eeeTolerance = 0.2;
  /// End points of the meshing edges closer than this fraction of √A_ε are merged (and onto the region's
  /// corners): tiny faces and slivers of the discontinuity mesh, much smaller than any element the solver
  /// may make, do not become elements (0: keep every vertex).
  double snapTolerance = 0.2;
  /// Hidden contact footprints as constraints (hierarchy/contact.h, contactFootprints): the cells a
  /// footprint's outline crosses are triangulated along it, so that no element straddles a footprint (the
  /// boundaries the contact split gives the quadtree, without splitting the scene: the discontinuity mesh
  /// stays the input's). Independent of visibility: an element inside a footprint is an element like any
  /// other, and receives what its links see (nearly nothing). false: the discontinuity mesh's edges only.
  bool contactFootprints = false;
  ContactSplitOptions contact;
  /// Cells crossed by a footprint's outline and by no penumbra are subdivided while their area is above
  /// this × A_ε (and not below the depth D of the shadows), then triangulated along the outline.
  double footprintCellFactor = 64;
  /// The elements that straddle a footprint's outline are marked (Mesh::markStraddling), so that the
  /// solver keeps no link on them: neither as receivers nor as sources (kBoth), as receivers only
  /// (kReceivers: far fewer links on books, docs/results.md "Session 12"), or not at all (kNone: they hold
  /// links like any other, averaging the hidden part in). kPower: none as receivers, and as sources those
  /// whose hidden share h of the source element misplaces at least ε_BF of power, h B F A_receiver ≥ ε_BF
  /// (a straddling source's mean radiosity and its rays' visibility both include the hidden part, so its
  /// link carries about (1 − h) of what the source's visible part sends; Mesh::hiddenShare).
  enum class FootprintLinks : uint8_t { kNone, kReceivers, kBoth, kPower };
  FootprintLinks footprintLinks = FootprintLinks::kBoth;
};

struct DmHierarchyStats {
  int receivers = 0;       ///< polygons with penumbra or umbra, given the mixed hierarchy
  int regionCells = 0;     ///< depth-D cells overlapping penumbra/umbra
  int litLeaves = 0;       ///< regular (unoccluded) quadtree leaves of those receivers
  int dmTriangles = 0;     ///< initial triangles inside penumbra/umbra faces
  int fillTriangles = 0;   ///< initial triangles in the lit part of the shadow region
  int clusters = 0;        ///< internal nodes grouping triangles
  int footprints = 0;      ///< contact footprints constrained (contactFootprints)
  int footprintCells = 0;  ///< region cells made for a footprint's outline alone (no penumbra in them)
  int slivers = 0;         ///< triangles dropped for zero area after rounding
  double sliverArea = 0;   ///< their total area (scene units²; rounding-sized)
  int maxDepth = 0;        ///< the largest D used
  double seconds = 0;      ///< t_C (wall clock)
};

/// Builds the mixed hierarchy on `mesh`, which must be fresh from Mesh::fromScene(scene, A_ε, false) (no
/// element split yet). Receivers without penumbra or umbra keep their plain root (polygons with more
/// than 4 vertices get their fan, as fromScene would). `dm` must be the discontinuity mesh of the same
/// scene.
DmHierarchyStats buildDmHierarchy(Mesh& mesh, const DiscontinuityMesh& dm, const DmHierarchyOptions& options = {});

}  // namespace penumbra
