// The study's outputs: tables (Markdown, CSV), study.json, images, the convergence plot and report.html.
#include <algorithm>
#include <cmath>
#include <map>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "radiosity/output.h"
#include "render/tonemap.h"
#include "render/plot.h"
#include "study/study.h"

namespace penumbra {
namespace {

/// 8-bit difference per pixel (RMS over channels) mapped to a perceptual ramp, black (0) → purple →
/// orange → yellow (≥ kDiffScale). Makes where each configuration errs visible at a glance.
constexpr double kDiffScale = 32;

std::vector<uint8_t> differenceImage(const Image& a, const Image& b, double exposure) {
  const std::vector<uint8_t> qa = toneMap(a, exposure), qb = toneMap(b, exposure);
  static const double kRamp[5][3] = {{0, 0, 0}, {0.34, 0.06, 0.43}, {0.73, 0.21, 0.33}, {0.98, 0.55, 0.04}, {0.99, 0.99, 0.64}};
  std::vector<uint8_t> out(qa.size());
  for (size_t p = 0; p < qa.size() / 3; ++p) {
    double s = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(qa[3 * p + c]) - static_cast<double>(qb[3 * p + c]);
      s += d * d;
    }
    const double t = std::clamp(std::sqrt(s / 3) / kDiffScale, 0.0, 1.0) * 4;
    const int i = std::min(static_cast<int>(t), 3);
    const double f = t - i;
    for (int c = 0; c < 3; ++c)
      out[3 * p + c] = static_cast<uint8_t>(std::lround(255 * (kRamp[i][c] * (1 - f) + kRamp[i + 1][c] * f)));
  }
  return out;
}

std::string fmt(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : (c == '>' ? "&gt;" : (c == '&' ? "&amp;" : std::string(1, c)));
  return o;
}

/// "3.15 ± 0.01 (seeds ± 0.05)" or "— (range a–b)".
std::string curveCell(const CurvePoint& p) {
  if (!p.inRange) {
    if (!(p.endX > 0)) return "—";
    return "— (measured " + fmt(p.xMin, 3) + "–" + fmt(p.xMax, 3) + "; at its end " + fmt(p.endX, 3) + ": " +
           fixed(p.endETrue, 2) + " ± " + fixed(p.endETrueSigma, 2) + ")";
  }
  std::string s = fixed(p.eTrue, 2) + " ± " + fixed(p.eTrueSigma, 2);
  if (p.seedSpread > 0) s += " (seeds sd " + fixed(p.seedSpread, 2) + ")";
  return s;
}

const char* costName(CurveCost c) {
  switch (c) {
    case CurveCost::kLeaves: return "N";
    case CurveCost::kLinks: return "links";
    case CurveCost::kSeconds: return "T (s)";
  }
  return "";
}

/// The curves' section of table.md: matched N, matched T, the Pareto fronts (Markdown).
std::string curvesMarkdown(const StudyResult& r) {
  std::ostringstream md;
  const double tStar = matchedSeconds(r);
  md << "\n## Error–cost curves (" << r.points << " threshold" << (r.points > 1 ? "s" : "") << " per configuration, step "
     << fmt(r.sweepStep, 3) << ", " << r.seeds << " seed" << (r.seeds > 1 ? "s" : "") << " for the ray-cast ones; "
     << r.curves.size() << " runs, curves.csv)\n\n"
     << "Interpolated on each configuration's curve (seeds averaged), linearly in (log cost, log E); '—': the cost lies "
     << "outside the measured range (10 % beyond an end is extrapolated). ± is the truth's noise; seeds sd the standard "
     << "deviation over solver seeds.";
  std::string extended;
  for (const ConfigResult& c : r.configs)
    if (c.extensionThresholds > 0)
      extended += (extended.empty() ? "" : ", ") + c.config.name() + " +" + std::to_string(c.extensionThresholds);
  if (!extended.empty())
    md << " Curves extended towards the matched T (thresholds a step beyond their end, --extend): " << extended << ".";
  md << "\n\n"
     << "| configuration | E_true at N = " << r.targetLeaves << " | E_direct at N | E_true at T = " << fmt(tStar, 3)
     << " s | E_direct at T |\n|---|---:|---:|---:|---:|\n";
  for (const ConfigResult& c : r.configs) {
    const CurvePoint n = interpolateCurve(r.curves, c.config, CurveCost::kLeaves, r.targetLeaves);
    const CurvePoint t = interpolateCurve(r.curves, c.config, CurveCost::kSeconds, tStar);
    md << "| " << c.config.name() << " | " << curveCell(n) << " | " << (n.inRange ? fixed(n.eDirect, 2) : "")
       << " | " << curveCell(t) << " | " << (t.inRange ? fixed(t.eDirect, 2) : "") << " |\n";
  }
  for (CurveCost cost : {CurveCost::kLeaves, CurveCost::kSeconds}) {
    md << "\nPareto front in (" << costName(cost) << ", E_true): the runs no other run beats on both\n\n"
       << "| configuration | seed | ε_src | ε_BF | N | links | T (s) | E_true | E_direct |\n"
       << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const CurveRun& f : paretoFront(r.curves, cost))
      md << "| " << f.config.name() << " | " << f.seed << " | " << fmt(f.srcEps, 3) << " | " << fmt(f.bfEps, 3) << " | "
         << f.leaves << " | " << f.links << " | " << fixed(f.seconds, 2) << " | " << fixed(f.truth.eTrue, 2) << " ± "
         << fixed(f.truth.eTrueSigma, 2) << " | " << fixed(f.truth.eDirect, 2) << " |\n";
  }
  return md.str();
}

/// The same as HTML.
std::string curvesHtml(const StudyResult& r) {
  std::ostringstream h;
  const double tStar = matchedSeconds(r);
  h << "<h2>Error–cost curves</h2>\n<p>" << r.points << " threshold" << (r.points > 1 ? "s" : "")
    << " per configuration (the matched pair (ε<sub>BF</sub>, ε<sub>src</sub>) times " << fmt(r.sweepStep, 3)
    << "<sup>j</sup>), " << r.seeds << " solver seed" << (r.seeds > 1 ? "s" : "") << " for the ray-cast configurations; "
    << r.curves.size() << " runs (<a href=\"curves.csv\">curves.csv</a>). Solid: E<sub>true</sub> (band ± its σ from the "
    << "truth's noise, bars the range over seeds); dashed: E<sub>direct</sub>; grey: the radiosity reference's "
    << "E<sub>true</sub>.</p>\n<img src=\"curves.svg\" alt=\"error-cost curves\" width=\"1380\">\n"
    << "<p>Interpolated on the curves (seeds averaged, linear in log cost and log E; — outside the measured range):</p>\n"
    << "<table><tr><th>configuration</th><th>E<sub>true</sub> at N = " << r.targetLeaves
    << "</th><th>E<sub>direct</sub> at N</th><th>E<sub>true</sub> at T = " << fmt(tStar, 3)
    << " s</th><th>E<sub>direct</sub> at T</th></tr>\n";
  for (const ConfigResult& c : r.configs) {
    const CurvePoint n = interpolateCurve(r.curves, c.config, CurveCost::kLeaves, r.targetLeaves);
    const CurvePoint t = interpolateCurve(r.curves, c.config, CurveCost::kSeconds, tStar);
    h << "<tr><td>" << c.config.name() << "</td><td>" << curveCell(n) << "</td><td>"
      << (n.inRange ? fixed(n.eDirect, 2) : "") << "</td><td>" << curveCell(t) << "</td><td>"
      << (t.inRange ? fixed(t.eDirect, 2) : "") << "</td></tr>\n";
  }
  h << "</table>\n";
  for (CurveCost cost : {CurveCost::kLeaves, CurveCost::kSeconds}) {
    h << "<p>Pareto front in (" << costName(cost) << ", E<sub>true</sub>):</p>\n<table><tr><th>configuration</th>"
      << "<th>seed</th><th>ε<sub>src</sub></th><th>ε<sub>BF</sub></th><th>N</th><th>links</th><th>T (s)</th>"
      << "<th>E<sub>true</sub></th><th>E<sub>direct</sub></th></tr>\n";
    for (const CurveRun& f : paretoFront(r.curves, cost))
      h << "<tr><td>" << f.config.name() << "</td><td>" << f.seed << "</td><td>" << fmt(f.srcEps, 3) << "</td><td>"
        << fmt(f.bfEps, 3) << "</td><td>" << f.leaves << "</td><td>" << f.links << "</td><td>" << fixed(f.seconds, 2)
        << "</td><td>" << fixed(f.truth.eTrue, 2) << " ± " << fixed(f.truth.eTrueSigma, 2) << "</td><td>"
        << fixed(f.truth.eDirect, 2) << "</td></tr>\n";
    h << "</table>\n";
  }
  return h.str();
}

/// curves.svg / curves.png: E_true (solid, band ± σ, bars over seeds) and E_direct (dashed) against N,
/// links and T, one colour per configuration; the radiosity reference's E_true as a grey level.
void writeCurvesFigure(const std::string& path, const StudyResult& r) {
  std::vector<PlotPanel> panels;
  for (CurveCost cost : {CurveCost::kLeaves, CurveCost::kLinks, CurveCost::kSeconds}) {
    PlotPanel p;
    p.spec.title = cost == CurveCost::kLeaves ? "E against N: " + r.scene : std::string("E against ") + costName(cost);
    p.spec.xLabel = cost == CurveCost::kLeaves ? "N (leaves)" : costName(cost);
    p.spec.yLabel = "L2 image error (8-bit sRGB)";
    p.spec.logX = true;
    p.spec.width = 460;
    p.spec.height = 440;
    p.spec.legend = cost == CurveCost::kSeconds;
    if (p.spec.legend) p.spec.width += 170;
    const TruthError& ref = r.reference.truth;
    p.spec.levels.push_back({"radiosity reference", ref.eTrue, ref.eTrue - ref.eTrueSigma, ref.eTrue + ref.eTrueSigma});
    for (size_t k = 0; k < r.configs.size(); ++k) {
      const Configuration& c = r.configs[k].config;
      // Per threshold: the mean over seeds and the range
      std::map<double, std::vector<const CurveRun*>> byFactor;
      for (const CurveRun& run : r.curves)
        if (run.config == c) byFactor[run.factor].push_back(&run);
      struct Node { double x, e, lo, hi, s, d; };
      std::vector<Node> nodes;
      for (const auto& [f, g] : byFactor) {
        Node n{0, 0, INFINITY, -INFINITY, 0, 0};
        for (const CurveRun* run : g) {
          const double x = cost == CurveCost::kLeaves ? run->leaves : (cost == CurveCost::kLinks ? run->links : run->seconds);
          n.x += x / g.size(), n.e += run->truth.eTrue / g.size(), n.s += run->truth.eTrueSigma / g.size();
          n.d += run->truth.eDirect / g.size();
          n.lo = std::min(n.lo, run->truth.eTrue), n.hi = std::max(n.hi, run->truth.eTrue);
        }
        nodes.push_back(n);
      }
      std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.x < b.x; });
      PlotSeries e, d;
      e.label = c.name() + " E_true";
      d.label = c.name() + " E_direct";
      e.colour = d.colour = static_cast<int>(k);
      d.dashed = true;
      for (const Node& n : nodes) {
        e.x.push_back(n.x), e.y.push_back(n.e), e.yLo.push_back(n.lo), e.yHi.push_back(n.hi);
        e.bandLo.push_back(n.e - n.s), e.bandHi.push_back(n.e + n.s);
        d.x.push_back(n.x), d.y.push_back(n.d);
      }
      p.series.push_back(e);
      p.series.push_back(d);
    }
    panels.push_back(p);
  }
  writePlotPanels(path, panels);
}

}  // namespace

namespace {

/// The images: the references', the truth's, and each configuration's solution, mesh, difference and
/// ratio to the truth.
void writeStudyImages(const StudyResult& r, const Scene& scene, const std::string& dir) {
  const ReferenceResult& ref = r.reference;
  writePng(dir + "/reference.png", ref.exact, scene.exposure);
  writePng(dir + "/reference_rays.png", ref.rays, scene.exposure);
  const TruthResult& truth = r.truth;
  writePng(dir + "/truth.png", truth.mean, scene.exposure);
  writeExr(dir + "/truth.exr", truth.mean);
  writeExr(dir + "/truth_sigma.exr", truth.sigma);
  writePng(dir + "/direct.png", truth.direct, scene.exposure);
  // Linear images for measuring beside the study (tools/indirect_parts): the exact direct image, the
  // reference row, its indirect part and the fine solution's own display; each row's image and indirect part
  writeExr(dir + "/direct.exr", truth.direct);
  writeExr(dir + "/reference.exr", ref.exact);
  writeExr(dir + "/reference_indirect.exr", ref.gatherRaysPerAxis > 0 ? ref.gatherIndirect : ref.exactIndirect);
  writeExr(dir + "/reference_display.exr", ref.display);
  const int w = truth.mean.width, ht = truth.mean.height;
  writePng(dir + "/ratio_reference.png", w, ht, ratioImage(ref.exact, truth.mean, r.pixelRegion));
  writePng(dir + "/diff_reference.png", w, ht, differenceImage(ref.exact, truth.mean, scene.exposure));
  for (const ConfigResult& c : r.configs) {
    const std::string s = configSlug(c.config);
    writePng(dir + "/image_" + s + ".png", c.image, scene.exposure);
    writeExr(dir + "/image_" + s + ".exr", c.image);
    writeExr(dir + "/indirect_" + s + ".exr", c.indirect);
    writePng(dir + "/mesh_" + s + ".png", c.meshImage, scene.exposure);
    writePng(dir + "/diff_" + s + ".png", w, ht, differenceImage(c.image, truth.mean, scene.exposure));
    writePng(dir + "/ratio_" + s + ".png", w, ht, ratioImage(c.image, truth.mean, r.pixelRegion));
  }
}

/// regions.csv: mean radiance of each region against the truth, per row.
std::string regionsCsv(const StudyResult& r) {
  const ReferenceResult& ref = r.reference;
  std::ostringstream rc;
  rc << "region,pixels,truth_mean,truth_sigma,radiosity reference";
  for (const ConfigResult& c : r.configs) rc << ',' << c.config.name();
  if (ref.gatherRaysPerAxis > 0) rc << ",radiosity reference without final gather";
  rc << '\n';
  for (const RegionRatio& g : r.regions) {
    rc << g.region << ',' << g.pixels << ',' << fmt(g.truthMean, 6) << ',' << fmt(g.truthSigma, 3);
    for (double v : g.ratios) rc << ',' << fixed(v, 4);
    if (ref.gatherRaysPerAxis > 0) rc << ',' << fixed(g.linksRatio, 4);
    rc << '\n';
  }
  return rc.str();
}

/// The reference row's name: with a final gather its interreflected light is not the mesh's.
std::string referenceRowName(const ReferenceResult& ref, int studySamples) {
  if (ref.gatherRaysPerAxis <= 0) return "radiosity reference";
  return "radiosity reference (final gather, " + std::to_string(ref.gatherRaysPerAxis * ref.gatherRaysPerAxis) +
         " rays/sample" + (ref.samples != studySamples ? ", " + std::to_string(ref.samples) + "×" + std::to_string(ref.samples) + " samples" : std::string()) +
         (ref.gatherBounces > 1 ? ", " + std::to_string(ref.gatherBounces) + " bounces (" +
                                      std::to_string(ref.gatherVertexRays * ref.gatherVertexRays) + " rays/vertex)"
                                : "") +
         (ref.gatherHitDirect ? ", direct light at the hits" : "") +
         (ref.gatherShortHits > 0 ? ", gathered again at short hits" : "") + ")";
}

/// table.csv: the columns of the issue, one row per solution.
std::string tableCsv(const StudyResult& r) {
  const ReferenceResult& ref = r.reference;
  std::ostringstream csv;
  csv << "config,T_s,t_dm_s,t_c_s,N_init,N,links,rays,iterations,E,E_true,E_true_sigma,E_direct,E_indirect,"
         "mean_ratio\n";
  const auto truthCsv = [&](const TruthError& t) {
    return ',' + fmt(t.e, 6) + ',' + fmt(t.eTrue, 6) + ',' + fmt(t.eTrueSigma, 3) + ',' + fmt(t.eDirect, 6) + ',' +
           fmt(t.eIndirect, 6) + ',' + fmt(t.meanRatio, 6);
  };
  csv << "radiosity reference," << fmt(ref.secondsExact, 6) << ",,,," << ref.leavesExact << ",,,"
      << truthCsv(ref.truth) << '\n';
  for (const ConfigResult& c : r.configs)
    csv << c.config.name() << ',' << fmt(c.totalSeconds, 6) << ',' << fmt(c.dmSeconds, 6) << ','
        << fmt(c.hierarchySeconds, 6) << ',' << c.initialLeaves << ',' << c.leaves << ',' << c.links << ',' << c.rays
        << ',' << c.iterations << truthCsv(c.truth) << '\n';
  return csv.str();
}

/// table.md: laid out like the paper's Table 1, with the reference's and the truth's notes, the regions
/// and the curves.
std::string tableMarkdown(const StudyResult& r) {
  const ReferenceResult& ref = r.reference;
  const TruthResult& truth = r.truth;
  const std::string refName = referenceRowName(ref, r.pixelSamples);
  const auto truthMd = [&](const TruthError& t) {
    return fixed(t.e, 2) + " | **" + fixed(t.eTrue, 2) + "** ± " + fixed(t.eTrueSigma, 2) + " | " +
           fixed(t.eDirect, 2) + " | " + fixed(t.eIndirect, 2) + " | " + fixed(t.meanRatio, 4);
  };
  std::ostringstream md;
  md << "# Study: " << r.scene << "\n\n"
     << "Leaves matched to " << r.targetLeaves << " (±5%) by tuning ε_BF"
     << (r.targetRaisedFrom > 0 ? " (raised from QT/RT's " + std::to_string(r.targetRaisedFrom) +
                                      " at the scene's ε_BF, below what a DM row can reach)"
                                : std::string())
     << "; E is the L2 image error (RMS of 8-bit sRGB "
     << "differences, 0–255) against the path-traced truth (" << truth.spp << " spp, σ_E " << fixed(truth.sigmaE, 2)
     << "); E_true = sqrt(max(0, E² − σ_E²)) ± its standard error; E_direct: the direct part against the exact "
     << "direct image; E_indirect: the indirect part against truth − exact direct (debiased); ratio: mean radiance "
     << "/ truth.\n\n"
     << "| Solution | T (s) | t_DM (s) | t_C (s) | N_init | N | E | E_true | E_direct | E_indirect | ratio | links | "
        "rays | iterations | ε_BF |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
     << "| " << refName << " | " << fixed(ref.secondsExact, 2) << " | | | | " << ref.leavesExact << " | "
     << truthMd(ref.truth) << " | | | | " << fmt(ref.bfEps, 3) << " |\n";
  for (const ConfigResult& c : r.configs) {
    const bool dm = c.config.mesh == MeshChoice::kDm, bp = c.config.visibility == VisibilityChoice::kBp;
    md << "| " << c.config.name() << (c.matched ? "" : " (unmatched)") << " | " << fixed(c.totalSeconds, 2) << " | "
       << (bp || dm ? fixed(c.dmSeconds, 2) : "") << " | " << (dm ? fixed(c.hierarchySeconds, 3) : "") << " | "
       << (dm ? std::to_string(c.initialLeaves) : "") << " | " << c.leaves << " | " << truthMd(c.truth) << " | "
       << c.links << " | " << c.rays << " | " << c.iterations << (c.converged ? "" : " (cap)") << " | " << fmt(c.bfEps, 3)
       << " |\n";
  }
  md << "\nReference: quadtree with ε_BF " << fmt(ref.bfEps, 3) << ", A_ε " << fmt(ref.minArea, 3) << ": "
     << ref.leavesExact << " leaves with exact visibility of the sources (" << fixed(ref.secondsExact, 1) << " s), "
     << ref.leavesRays << " with ray casting (" << fixed(ref.secondsRays, 1) << " s). The L2 error between these two "
     << "radiosity references' displays: " << fixed(ref.uncertainty, 2) << ". The reference row is the exact direct "
     << "light at every pixel sample plus the fine solution's interreflected light; the fine solution's own display "
     << "(direct light at the vertices, interpolated): E " << fixed(ref.displayTruth.e, 2) << ", E_true "
     << fixed(ref.displayTruth.eTrue, 2) << ", E_direct " << fixed(ref.displayTruth.eDirect, 2) << ", mean ratio "
     << fixed(ref.displayTruth.meanRatio, 4) << ".";
  if (ref.gatherRaysPerAxis > 0)
    md << " Its interreflected light is a final gather at every pixel sample ("
       << ref.gatherRaysPerAxis * ref.gatherRaysPerAxis << " cosine rays into the fine solution's displayed "
       << (ref.gatherHitDirect ? "interreflected radiosity, with the direct light at each hit from a shadow ray to "
                                 "each light, "
                               : "radiosity, ") << fixed(ref.secondsGather, 1) << " s), not the fine solution's own (its links, "
       << "interpolated), which gives E_true " << fixed(ref.linksTruth.eTrue, 2) << ", E_indirect "
       << fixed(ref.linksTruth.eIndirect, 2) << ", mean ratio " << fixed(ref.linksTruth.meanRatio, 4)
       << " (regions.csv, last column).";
  if (ref.gatherRaysPerAxis > 0 && ref.samples != r.pixelSamples)
    md << " The reference row is rendered at " << ref.samples << "×" << ref.samples << " pixel samples (its exact direct "
       << "light and its gather), the other rows at " << r.pixelSamples << "×" << r.pixelSamples
       << "; the exact direct images at the two, each plus the same gather, differ by E " << fixed(ref.pixelSamplingError, 2)
       << ": the other rows' own pixel-sampling error at edges (with the row's), part of their E_true.";
  md << "\n\nTruth: " << truth.spp << " spp in "
     << truth.batches << " batches (" << fixed(truth.seconds, 1) << " s when computed" << (truth.fromCache ? ", cached" : "")
     << "), σ_E " << fixed(truth.sigmaE, 3) << " (from split halves " << fixed(truth.sigmaESplit, 3)
     << "), σ of the relative L2 error " << fmt(truth.sigmaRelative, 3) << ".\n";
  if (!r.regions.empty()) {
    md << "\n## Mean radiance / truth per region (pixel centres)\n\n| region | pixels | radiosity reference";
    for (const ConfigResult& c : r.configs) md << " | " << c.config.name();
    md << " |\n|---|---:|---:";
    for (size_t k = 0; k < r.configs.size(); ++k) md << "|---:";
    md << "|\n";
    for (const RegionRatio& g : r.regions) {
      md << "| " << g.region << " | " << g.pixels;
      for (double v : g.ratios) md << " | " << fixed(v, 3);
      md << " |\n";
    }
  }
  md << curvesMarkdown(r);
  return md.str();
}

/// curves.csv: one row per measured run (the table's and the sweeps'; the tuning runs are not measured).
std::string curvesCsv(const StudyResult& r) {
  std::ostringstream cc;
  cc << "config,seed,eps_src,eps_bf,N,links,T_s,E_true,E_true_sigma,E_direct\n";
  for (const CurveRun& c : r.curves)
    cc << c.config.name() << ',' << c.seed << ',' << fmt(c.srcEps, 6) << ',' << fmt(c.bfEps, 6) << ',' << c.leaves << ','
       << c.links << ',' << fmt(c.seconds, 6) << ',' << fmt(c.truth.eTrue, 6) << ',' << fmt(c.truth.eTrueSigma, 3) << ','
       << fmt(c.truth.eDirect, 6) << '\n';
  return cc.str();
}

/// study.json: everything the tables hold, with the options, the caches' keys and the per-iteration errors.
nlohmann::json studyJson(const StudyResult& r) {
  const ReferenceResult& ref = r.reference;
  const TruthResult& truth = r.truth;
  nlohmann::json j;
  j["scene"] = r.scene;
  j["target_leaves"] = r.targetLeaves;
  j["target_raised_from"] = r.targetRaisedFrom;
  j["seconds"] = r.seconds;
  j["base"] = {{"bf_eps", r.base.bfEps}, {"src_eps", r.base.srcEps},
               {"src_refine", sourceRefinementName(r.base.sourceRefinement)}, {"min_area", r.base.minArea}, {"rays", r.base.rays},
               {"tolerance", r.base.tolerance}, {"max_iterations", r.base.maxIterations}};
  const auto truthJson = [](const TruthError& t) {
    return nlohmann::json{{"E", t.e},           {"E_true", t.eTrue},         {"E_true_sigma", t.eTrueSigma},
                          {"relative_l2_linear", t.relative}, {"E_direct", t.eDirect}, {"E_indirect", t.eIndirect},
                          {"mean_ratio", t.meanRatio}};
  };
  j["reference"] = {{"key", ref.key},           {"from_cache", ref.fromCache},   {"bf_eps", ref.bfEps},
                    {"min_area", ref.minArea},  {"leaves_exact", ref.leavesExact}, {"leaves_rays", ref.leavesRays},
                    {"seconds_exact", ref.secondsExact}, {"seconds_rays", ref.secondsRays},
                    {"uncertainty", ref.uncertainty}, {"against_truth", truthJson(ref.truth)},
                    {"display_against_truth", truthJson(ref.displayTruth)},
                    {"gather_rays_per_axis", ref.gatherRaysPerAxis}, {"gather_bounces", ref.gatherBounces},
                    {"gather_hit_direct", ref.gatherHitDirect}, {"gather_short_hits", ref.gatherShortHits},
                    {"seconds_gather", ref.secondsGather},
                    {"gather_vertex_rays_per_axis", ref.gatherVertexRays},
                    {"gather_vertex_points", ref.gatherVertexPoints},
                    {"seconds_gather_vertex", ref.secondsGatherVertex},
                    {"cpu_seconds_gather", ref.cpuSecondsGather},
                    {"cpu_seconds_gather_vertex", ref.cpuSecondsGatherVertex},
                    {"without_final_gather_against_truth", truthJson(ref.linksTruth)},
                    {"samples_per_axis", ref.samples}, {"gather_key", ref.gatherKey},
                    {"gather_from_cache", ref.gatherFromCache}, {"direct_key", ref.directKey},
                    {"direct_from_cache", ref.directFromCache}, {"seconds_direct", ref.secondsDirect},
                    {"reference_direct_key", ref.referenceDirectKey},
                    {"reference_direct_from_cache", ref.referenceDirectFromCache},
                    {"seconds_reference_direct", ref.secondsReferenceDirect},
                    {"pixel_sampling_error", ref.pixelSamplingError},
                    {"pixel_sampling_error_direct_only", ref.pixelSamplingErrorDirect}};
  j["truth"] = {{"key", truth.key}, {"from_cache", truth.fromCache}, {"spp", truth.spp}, {"batches", truth.batches},
                {"seconds", truth.seconds}, {"sigma_E", truth.sigmaE}, {"sigma_E_split", truth.sigmaESplit},
                {"sigma_relative_l2", truth.sigmaRelative}};
  for (const RegionRatio& g : r.regions)
    j["regions"].push_back({{"region", g.region}, {"pixels", g.pixels}, {"truth_mean", g.truthMean},
                            {"truth_sigma", g.truthSigma}, {"ratios", g.ratios}});
  for (const ConfigResult& c : r.configs) {
    nlohmann::json cj = {{"config", c.config.name()}, {"bf_eps", c.bfEps},        {"matched", c.matched},
                         {"tuning_runs", c.tuningRuns}, {"extension_thresholds", c.extensionThresholds}, {"T_s", c.totalSeconds},  {"t_dm_s", c.dmSeconds},
                         {"t_c_s", c.hierarchySeconds}, {"N_init", c.initialLeaves}, {"N", c.leaves},
                         {"links", c.links},         {"rays", c.rays},            {"source_evaluations", c.sourceEvaluations},
                         {"iterations", c.iterations}, {"converged", c.converged}, {"E", c.error},
                         {"relative_l2_linear", c.relativeError}, {"against_truth", truthJson(c.truth)}};
    for (const IterationError& ie : c.perIteration)
      cj["per_iteration"].push_back(
          {{"iteration", ie.iteration}, {"seconds", ie.seconds}, {"leaves", ie.leaves}, {"E", ie.error}});
    j["configs"].push_back(cj);
  }
  j["curves"] = {{"points", r.points}, {"seeds", r.seeds}, {"sweep_step", r.sweepStep}, {"matched_T_s", matchedSeconds(r)}};
  for (const CurveRun& c : r.curves)
    j["curves"]["runs"].push_back({{"config", c.config.name()}, {"seed", c.seed}, {"eps_src", c.srcEps},
                                   {"eps_bf", c.bfEps}, {"factor", c.factor}, {"N", c.leaves}, {"links", c.links},
                                   {"T_s", c.seconds}, {"against_truth", truthJson(c.truth)}});
  return j;
}

/// Convergence plot: error per iteration, one line per configuration (the paper's Fig. 3), SVG and PNG.
void writeConvergenceFigure(const StudyResult& r, const std::string& dir) {
  std::vector<PlotSeries> series;
  for (const ConfigResult& c : r.configs) {
    PlotSeries s;
    s.label = c.config.name();
    for (const IterationError& ie : c.perIteration) {
      s.x.push_back(ie.iteration);
      s.y.push_back(ie.error);
    }
    series.push_back(s);
  }
  PlotSpec spec;
  spec.title = "Convergence: " + r.scene;
  spec.xLabel = "iteration";
  spec.yLabel = "L2 image error (8-bit sRGB)";
  writeLinePlot(dir + "/convergence.svg", spec, series);
  writeLinePlot(dir + "/convergence.png", spec, series);
}

/// report.html: everything side by side, offline (relative links only).
std::string reportHtml(const StudyResult& r) {
  const ReferenceResult& ref = r.reference;
  const TruthResult& truth = r.truth;
  const std::string refName = referenceRowName(ref, r.pixelSamples);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Penumbra study: "
    << htmlEscape(r.scene) << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1400px}"
    << "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:4px 8px;text-align:right}"
    << "th:first-child,td:first-child{text-align:left}figure{display:inline-block;margin:6px;vertical-align:top}"
    << "figure img{width:360px;display:block}figcaption{font-size:0.9em;text-align:center}</style></head><body>\n"
    << "<h1>Penumbra study: " << htmlEscape(r.scene) << "</h1>\n"
    << "<p>Every configuration tuned (ε<sub>BF</sub> by bisection) to " << r.targetLeaves
    << " leaves ±5%. E: L2 image error (RMS of 8-bit sRGB differences, 0–255) against the path-traced truth ("
    << truth.spp << " spp, σ<sub>E</sub> " << fixed(truth.sigmaE, 2) << "); E<sub>true</sub> = √max(0, E² − σ<sub>E</sub>²) "
    << "± its standard error; E<sub>direct</sub>: the direct part against the exact direct image; E<sub>indirect</sub>: "
    << "the indirect part against truth − exact direct; ratio: mean radiance / truth. Study time "
    << fixed(r.seconds, 1) << " s.</p>\n<table><tr><th>Solution</th><th>T (s)</th><th>t<sub>DM</sub> (s)</th>"
    << "<th>t<sub>C</sub> (s)</th><th>N<sub>init</sub></th><th>N</th><th>E</th><th>E<sub>true</sub></th>"
    << "<th>E<sub>direct</sub></th><th>E<sub>indirect</sub></th><th>ratio</th><th>links</th><th>rays</th>"
    << "<th>iterations</th><th>ε<sub>BF</sub></th></tr>\n";
  const auto truthHtml = [&](const TruthError& t) {
    return "<td>" + fixed(t.e, 2) + "</td><td><b>" + fixed(t.eTrue, 2) + "</b> ± " + fixed(t.eTrueSigma, 2) +
           "</td><td>" + fixed(t.eDirect, 2) + "</td><td>" + fixed(t.eIndirect, 2) + "</td><td>" +
           fixed(t.meanRatio, 4) + "</td>";
  };
  h << "<tr><td>" << htmlEscape(refName) << "</td><td>" << fixed(ref.secondsExact, 2) << "</td><td></td><td></td><td></td><td>"
    << ref.leavesExact << "</td>" << truthHtml(ref.truth) << "<td></td><td></td><td></td><td>" << fmt(ref.bfEps, 3)
    << "</td></tr>\n";
  for (const ConfigResult& c : r.configs) {
    // t_DM for the configurations that build the discontinuity mesh, t_C and N_init for the mixed hierarchy
    const bool dm = c.config.mesh == MeshChoice::kDm, bp = c.config.visibility == VisibilityChoice::kBp;
    h << "<tr><td>" << c.config.name() << (c.matched ? "" : " (unmatched)") << "</td><td>" << fixed(c.totalSeconds, 2)
      << "</td><td>" << (bp || dm ? fixed(c.dmSeconds, 2) : "") << "</td><td>"
      << (dm ? fixed(c.hierarchySeconds, 3) : "") << "</td><td>" << (dm ? std::to_string(c.initialLeaves) : "")
      << "</td><td>" << c.leaves << "</td>" << truthHtml(c.truth) << "<td>"
      << c.links << "</td><td>" << c.rays << "</td><td>" << c.iterations << "</td><td>" << fmt(c.bfEps, 3)
      << "</td></tr>\n";
  }
  h << "</table>\n";
  if (!r.regions.empty()) {
    h << "<h2>Mean radiance / truth per region</h2>\n<table><tr><th>region</th><th>pixels</th><th>radiosity reference</th>";
    for (const ConfigResult& c : r.configs) h << "<th>" << c.config.name() << "</th>";
    h << "</tr>\n";
    for (const RegionRatio& g : r.regions) {
      h << "<tr><td>" << htmlEscape(g.region) << "</td><td>" << g.pixels << "</td>";
      for (double v : g.ratios) h << "<td>" << fixed(v, 3) << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  h << curvesHtml(r);
  h << "<h2>Error per iteration</h2>\n<img src=\"convergence.svg\" alt=\"convergence plot\" width=\"720\">\n"
    << "<h2>Images</h2>\n<figure><img src=\"truth.png\" alt=\"truth\"><figcaption>truth (path traced, " << truth.spp
    << " spp)</figcaption></figure>\n<figure><img src=\"direct.png\" alt=\"exact direct\"><figcaption>exact direct "
    << "light</figcaption></figure>\n<figure><img src=\"reference.png\" alt=\"reference\"><figcaption>radiosity "
    << "reference (exact, " << ref.leavesExact << " leaves)</figcaption></figure>\n<figure><img src=\"ratio_reference.png\" "
    << "alt=\"ratio\"><figcaption>radiosity reference / truth per region, 9×9-pixel windows (blue −10 %, white 0, red +10 %)</figcaption></figure>\n"
    << "<figure><img src=\"reference_rays.png\" alt=\"reference rays\">"
    << "<figcaption>radiosity reference (rays, " << ref.leavesRays << " leaves)</figcaption></figure>\n";
  for (const ConfigResult& c : r.configs) {
    const std::string s = configSlug(c.config);
    h << "<h3>" << c.config.name() << ": " << c.leaves << " leaves, E = " << fixed(c.error, 2) << "</h3>\n"
      << "<figure><img src=\"image_" << s << ".png\" alt=\"" << c.config.name() << "\"><figcaption>solution</figcaption></figure>"
      << "<figure><img src=\"mesh_" << s << ".png\" alt=\"mesh\"><figcaption>mesh</figcaption></figure>"
      << "<figure><img src=\"diff_" << s << ".png\" alt=\"difference\"><figcaption>|difference| to the truth "
      << "(black 0, yellow ≥ " << kDiffScale << " of 255)</figcaption></figure>"
      << "<figure><img src=\"ratio_" << s << ".png\" alt=\"ratio\"><figcaption>ratio to the truth (blue −10 %, "
      << "red +10 %)</figcaption></figure>\n";
  }
  h << "<p>Files: <a href=\"table.md\">table.md</a>, <a href=\"table.csv\">table.csv</a>, "
    << "<a href=\"curves.csv\">curves.csv</a>, "
    << "<a href=\"study.json\">study.json</a>, <a href=\"regions.csv\">regions.csv</a>.</p>\n</body></html>\n";
  return h.str();
}

}  // namespace

void writeStudy(const StudyResult& r, const Scene& scene, const std::string& dir) {
  writeStudyImages(r, scene, dir);
  writeFileAtomically(dir + "/regions.csv", regionsCsv(r));
  writeFileAtomically(dir + "/table.csv", tableCsv(r));
  writeFileAtomically(dir + "/table.md", tableMarkdown(r));
  writeFileAtomically(dir + "/curves.csv", curvesCsv(r));
  writeCurvesFigure(dir + "/curves.svg", r);
  writeCurvesFigure(dir + "/curves.png", r);
  writeFileAtomically(dir + "/study.json", studyJson(r).dump(2) + "\n");
  writeConvergenceFigure(r, dir);
  writeFileAtomically(dir + "/report.html", reportHtml(r));
}

}  // namespace penumbra
