#include "pipeline/dm_outputs.h"

#include <nlohmann/json.hpp>

namespace penumbra {

nlohmann::json dmStatsJson(const DiscontinuityMesh& dm) {
  using nlohmann::json;
  json out;
  json lights = json::array();
  uint64_t surfaces[kDmEventTypes] = {}, traces[kDmEventTypes] = {};
  uint64_t totalSegments = 0, totalFaces = 0, totalEdges = 0, totalNonFinite = 0, totalClosed = 0;
  for (const DmLight& l : dm.lights()) {
    json jl;
    jl["light"] = l.light;
    json ev;
    for (int t = 1; t < kDmEventTypes; ++t) {
      ev[toString(static_cast<DmEventType>(t))] = {{"surfaces", l.events.counts.surfaces[t]}, {"traces", l.events.counts.traces[t]}};
      surfaces[t] += l.events.counts.surfaces[t];
      traces[t] += l.events.counts.traces[t];
    }
    jl["events"] = ev;
    jl["candidates"] = l.events.counts.candidates;
    jl["eee_triples"] = l.events.counts.eeeTriples;
    jl["eee_chord_tolerance"] = l.events.eeeChord;
    jl["time_s"] = {{"pencils", l.events.counts.secondsPencils},
                    {"coplanar_planes", l.events.counts.secondsCoplanar},
                    {"in_plane", l.events.counts.secondsInPlane},
                    {"eee", l.events.counts.secondsEee}};
    json recs = json::array();
    for (const DmReceiver& r : l.receivers) {
      int shades[3] = {};
      for (const DmFace& f : r.faces) shades[static_cast<int>(f.shade)]++;
      recs.push_back({{"polygon", r.polygon},
                      {"object", dm.scene().polygons[r.polygon].object},
                      {"segments", r.segments},
                      {"dropped_non_finite_segments", r.droppedNonFinite},
                      {"closed_gaps", r.closedGaps},
                      {"edges", r.edges.size()},
                      {"vertices", r.vertices},
                      {"faces", r.faces.size()},
                      {"merged_faces", r.mergedFaces},
                      {"dropped_edges", r.droppedEdges},
                      {"lit_faces", shades[0]},
                      {"penumbra_faces", shades[1]},
                      {"umbra_faces", shades[2]}});
      totalSegments += r.segments;
      totalNonFinite += r.droppedNonFinite;
      totalClosed += r.closedGaps;
      totalFaces += r.faces.size();
      totalEdges += r.edges.size();
    }
    jl["receivers"] = recs;
    lights.push_back(jl);
  }
  out["lights"] = lights;
  json ev;
  for (int t = 1; t < kDmEventTypes; ++t)
    ev[toString(static_cast<DmEventType>(t))] = {{"surfaces", surfaces[t]}, {"traces", traces[t]}};
  out["events"] = ev;
  out["segments"] = totalSegments;
  out["dropped_non_finite_segments"] = totalNonFinite;
  out["closed_gaps"] = totalClosed;
  out["edges"] = totalEdges;
  out["faces"] = totalFaces;
  out["time_s"] = {{"events", dm.timings().events},
                   {"arrangements", dm.timings().arrangements},
                   {"backprojections", dm.timings().backprojections},
                   {"merge", dm.timings().merge},
                   {"total", dm.timings().total}};
  out["fallbacks"] = dm.fallbacks();
  out["boundary_queries"] = dm.boundaryQueries();
  out["inconsistent_queries"] = dm.inconsistentQueries();
  return out;
}

nlohmann::json dmCheckJson(const DmCheckResult& r) {
  nlohmann::json j;
  j["faces"] = r.faces;
  j["points"] = r.points;
  j["mismatched_points"] = r.mismatchedPoints;
  j["mismatched_faces"] = r.mismatchedFaces;
  j["mismatched_area_fraction"] = r.mismatchedAreaFraction();
  j["form_factor_wrong_points"] = r.formFactorWrongPoints;
  j["label_only_points"] = r.labelOnlyPoints;
  j["within_resolution_points"] = r.withinResolutionPoints;
  j["max_mismatch_form_factor_difference_of_unoccluded"] = r.maxMismatchFormFactorDiff;
  j["excused_points_near_eee"] = r.excusedPoints;
  j["max_relative_form_factor_difference"] = r.maxRelativeFormFactorDiff;
  j["max_form_factor_difference_of_unoccluded"] = r.maxFormFactorDiffOfUnoccluded;
  j["horizon_equivalent_points"] = r.horizonEquivalentPoints;
  j["collinear_equivalent_points"] = r.collinearEquivalentPoints;
  j["edge_on_points"] = r.edgeOnPoints;
  j["sliver_faces"] = r.sliverFaces;
  j["sliver_area"] = r.sliverArea;
  j["structural_regions"] = r.structuralRegions;
  j["over_splitting"] = r.overSplitting();
  nlohmann::json sup;
  for (int t = 0; t < kDmEventTypes; ++t) sup[toString(static_cast<DmEventType>(t))] = r.superfluousEdges[t];
  j["superfluous_edges"] = sup;
  j["seconds"] = r.seconds;
  j["passed"] = r.passed();
  nlohmann::json list = nlohmann::json::array();
  for (const DmCheckMismatch& m : r.mismatches)
    list.push_back({{"light", m.light}, {"receiver", m.receiver}, {"face", m.face}, {"area", m.area},
                    {"point", {m.point.x, m.point.y, m.point.z}}, {"expected", m.expected}, {"found", m.found},
                    {"form_factor_face", m.formFactorFace}, {"form_factor_oracle", m.formFactorOracle},
                    {"form_factor_unoccluded", m.unoccluded}, {"form_factor_wrong", m.formFactorWrong},
                    {"edge_distance_over_diagonal", m.edgeDistance}});
  j["mismatches"] = list;
  return j;
}

}  // namespace penumbra
