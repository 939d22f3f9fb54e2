#include "radiosity/output.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/memory.h"

namespace penumbra {
namespace {

nlohmann::json rgbJson(const Rgb& c) { return nlohmann::json::array({c.r, c.g, c.b}); }

}  // namespace


nlohmann::json solverStatsJson(const Solver& solver) {
  const SolverStats& st = solver.stats();
  const SolverOptions& o = solver.options();
  const bool exact = solver.linkEstimator().pointVisibility() != nullptr;  // exact visibility of the sources
  nlohmann::json j;
  j["leaves"] = solver.mesh().leafCount();
  j["elements"] = solver.mesh().elementCount();
  j["links"] = solver.links().size();
  j["cluster_links"] = solver.clusterLinks().size();
  j["links_by_class"] = {{"unoccluded", solver.linkCount(LinkClass::Unoccluded)},
                         {"partial", solver.linkCount(LinkClass::Partial)},
                         {"occluded", solver.linkCount(LinkClass::Occluded)}};
  j["rays"] = st.rays;
  j["source_evaluations"] = st.sourceEvaluations;
  j["iterations"] = st.iterations.size();
  j["converged"] = st.converged;
  j["time_s"] = {{"total", st.totalSeconds},
                 {"initial_linking", st.linkSeconds},
                 {"refine", st.refineSeconds},
                 {"solve", st.solveSeconds},
                 {"direct_at_vertices", st.directSeconds},
                 {"vertex_gather", st.invariantSeconds}};
  j["peak_memory_mb"] = peakMemoryMiB();  // the whole process so far (getrusage ru_maxrss)
  // --memory-limit: whether refinement stopped at it, the limit (MiB; null without one)
  j["memory_limited"] = st.memoryLimited;
  j["memory_limit_mb"] = st.memoryLimitBytes > 0 ? nlohmann::json(static_cast<double>(st.memoryLimitBytes) / (1024.0 * 1024.0))
                                                 : nlohmann::json(nullptr);
  if (st.memoryLimited) {
    j["memory_limited_iteration"] = st.memoryLimitedIteration;
    j["resident_at_limit_mb"] = st.residentAtLimitMiB;
  }
  j["emitted_power"] = rgbJson(solver.emittedPower());
  j["total_power"] = rgbJson(solver.totalPower());
  const SolutionInvariants& inv = solver.invariants();
  j["invariants"] = {{"ok", inv.ok()},
                     {"min_radiosity", inv.minRadiosity},
                     {"non_finite", inv.nonFinite},
                     {"rho_max", inv.rhoMax},
                     {"violations", inv.violations}};
  j["options"] = {{"bf_eps", o.bfEps},     {"src_eps", o.srcEps},
                  {"src_refine", sourceRefinementName(o.sourceRefinement)},
                  {"min_area", o.minArea},         {"rays", o.rays},
                  {"max_iterations", o.maxIterations}, {"tolerance", o.tolerance}, {"seed", o.seed},
                  {"clustering", o.clustering},
                  {"cluster_refine", o.clusterRefinement == SolverOptions::ClusterRefinement::kEstimate ? "estimate" : "bound"},
                  {"cluster_bound", o.clusterBound == SolverOptions::ClusterBound::kSphere ? "sphere" : "oriented"},
                  {"source_quadrature", exact ? o.sourceQuadrature : 0},
                  {"direct_at_vertices", exact && o.directAtVertices},
                  {"vertex_mean_leaves", exact && o.directAtVertices && o.vertexMeanLeaves}};
  return j;
}

void writeConvergenceCsv(const std::string& path, const Solver& solver) {
  std::ostringstream s;
  s << "iteration,links,leaves,new_links,rays,sweeps,time_s,max_delta_b\n";
  for (const IterationRecord& r : solver.stats().iterations)
    s << r.iteration << ',' << r.links << ',' << r.leaves << ',' << r.newLinks << ',' << r.rays << ','
      << r.sweeps << ',' << r.seconds << ',' << r.maxDeltaB << '\n';
  writeFileAtomically(path, s.str());
}

}  // namespace penumbra
