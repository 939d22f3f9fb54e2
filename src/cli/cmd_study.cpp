// penumbra study SCENE --out DIR: the investigation harness (reference, matched leaf counts, Table 1,
// error per iteration, images, report.html).
#include <cstdio>
#include <sstream>

#include "cli/commands.h"
#include "cli/scene_input.h"
#include "core/error.h"
#include "pipeline/outputs.h"
#include "pipeline/solve.h"
#include "scene/scene.h"
#include "study/study.h"

namespace penumbra::cli {

Command addStudyCommand(CLI::App& app, const LoadOptions& load) {
  struct Options {
    std::string scene;
    bool contactSplit = true;
    bool dmMeshSplit = false;
    std::string out = "out/study";
    std::string configs;
    std::optional<int> targetLeaves;
    // irradiance: with ε_src fixed, the power criterion's source links alone make 11-12 k leaves on
    // desk_chair's exact rows, so they could not be matched (docs/results.md, issue 14)
    std::string srcRefine = "irradiance";
    std::string footprintLinks = "both";
    StudyOptions study;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("study", "Measure every configuration against a fine reference (the paper's Table 1)");
  sub->add_option("scene", opt->scene, "Scene file (.json or .obj)")->required();
  sub->add_option("--out", opt->out, "Output folder")->capture_default_str();
  sub->add_option("--configs", opt->configs,
                  "Comma-separated configurations (QT/RT, QT/exact, QT/BP, DM/RT, DM/BP); default: all available");
  sub->add_option("--target-leaves", opt->targetLeaves, "Leaves to match (default: QT/RT at the scene's ε_BF)")
      ->check(CLI::Range(1, 100000000));
  sub->add_option("--reference-level", opt->study.referenceLevel,
                  "Reference: A_ε and ε_BF divided by 4^level, τ by 10")->check(CLI::Range(0, 6))->capture_default_str();
  sub->add_option("--reference-rays", opt->study.referenceRays, "Rays per link of the ray-cast reference")
      ->check(CLI::Range(1, 4096))->capture_default_str();
  sub->add_option("--reference-gather", opt->study.referenceGather,
                  "Radiosity reference: its interreflected light by a final gather, N×N cosine rays per pixel "
                  "sample (0: the fine solution's own, vertex-interpolated)")
      ->check(CLI::Range(0, 64))->capture_default_str();
  sub->add_option("--reference-gather-bounces", opt->study.referenceGatherBounces,
                  "Bounces of that final gather (2: the display's interreflected light re-gathered at its vertices "
                  "first; 3: twice)")
      ->check(CLI::Range(1, 4))->capture_default_str();
  sub->add_option("--reference-gather-vertex-rays", opt->study.referenceGatherVertexRays,
                  "Rays per axis of the extra bounces' gathers at the fine solution's vertices (0: --reference-gather's)")
      ->check(CLI::Range(0, 64))->capture_default_str();
  sub->add_option("--reference-gather-hit-direct", opt->study.referenceGatherHitDirect,
                  "Final gather: the direct light at each ray's hit by a shadow ray to each light (false: the fine "
                  "solution's vertex-interpolated display)")
      ->capture_default_str();
  sub->add_option("--reference-gather-short-hits", opt->study.referenceGatherShortHits,
                  "Final gather: a pixel ray that hits a surface nearer than this × the hit leaf's side gathers "
                  "again at the hit (--reference-gather-vertex-rays² rays) instead of taking the vertex values "
                  "(slits, concave corners, contact lines; 0: off)")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  sub->add_option("--reference-gather-short-levels", opt->study.referenceGatherShortLevels,
                  "Final gather at short hits: levels of it (a short hit of that gather gathers again, with half "
                  "the rays per axis)")
      ->check(CLI::Range(1, 4))->capture_default_str();
  sub->add_option("--samples", opt->study.pixelSamples, "Pixel samples per axis of every image")
      ->check(CLI::Range(1, 16))->capture_default_str();
  sub->add_option("--reference-samples", opt->study.referenceSamples,
                  "Pixel samples per axis of the radiosity reference row alone (its exact direct image and final "
                  "gather; 0: twice --samples); with --reference-gather lowered in proportion the gather's rays "
                  "per pixel stay the same")
      ->check(CLI::Range(0, 16))->capture_default_str();
  sub->add_option("--max-tuning-runs", opt->study.maxTuningRuns, "Solver runs of the ε_BF bisection at most")
      ->check(CLI::Range(1, 100))->capture_default_str();
  sub->add_option("--truth-target-error", opt->study.truthTargetError,
                  "Path-traced truth: add batches until the standard error of E is at most this")
      ->check(positiveNumber())->capture_default_str();
  sub->add_option("--truth-batch-spp", opt->study.truthBatchSpp, "Path-traced truth: samples per pixel and batch")
      ->check(CLI::Range(1, 4096))->capture_default_str();
  sub->add_option("--truth-max-spp", opt->study.truthMaxSpp, "Path-traced truth: samples per pixel at most")
      ->check(CLI::Range(2L, 1L << 24))->capture_default_str();
  sub->add_option("--cache", opt->study.cacheDir, "Folder of cached reference solutions")->capture_default_str();
  sub->add_option("--contact-split", opt->contactSplit,
                  "Split receivers along hidden contact footprints before meshing (docs/algorithms.md)")
      ->capture_default_str();
  sub->add_option("--dm-mesh-split", opt->dmMeshSplit,
                  "The DM rows mesh the contact-split scene too (default: the input, whose discontinuity mesh is "
                  "far cheaper; docs/decisions.md, docs/results.md)")
      ->capture_default_str();
  sub->add_option("--src-eps", opt->study.srcEps,
                  "Refinement threshold of links from the light sources, a fraction of the emitted power, fixed "
                  "while ε_BF is tuned (default: the scene's src_eps, else its bf_eps / its emitted power, else 2e-4; 0: judged by ε_BF)")
      ->check(CLI::Range(0.0, 0.999999));
  sub->add_option("--src-refine", opt->srcRefine,
                  "What links from the light sources are refined on: power, or irradiance (the exact "
                  "configurations: the exact irradiance's departure from the element's interpolation)")
      ->check(CLI::IsMember({"power", "irradiance"}))->capture_default_str();
  sub->add_option("--dm-depth", opt->study.hierarchy.maxDepth,
                  "DM rows' mixed hierarchy: maximum quadtree depth around shadows (default: the deepest whose "
                  "cells are at least --dm-cell-factor A_eps)")
      ->check(CLI::Range(0, 12));
  sub->add_option("--dm-cell-factor", opt->study.hierarchy.cellAreaFactor,
                  "DM rows' mixed hierarchy: its finest cells around shadows are at least this × A_eps")
      ->check(CLI::Range(1.0, 1e6))->capture_default_str();
  sub->add_option("--dm-snap", opt->study.hierarchy.snapTolerance,
                  "DM rows' mixed hierarchy: discontinuity-mesh vertices closer than this × sqrt(A_eps) are merged")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--dm-eee-tolerance", opt->study.hierarchy.eeeTolerance,
                  "DM rows' mixed hierarchy: EEE polylines are meshed within this × sqrt(A_eps)")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--dm-footprints", opt->study.hierarchy.contactFootprints,
                  "DM rows' mixed hierarchy: the hidden contact footprints' outlines as constraints, so that no "
                  "element straddles one (when the DM rows mesh the input: --contact-split true, --dm-mesh-split false)")
      ->capture_default_str();
  sub->add_option("--dm-footprint-cell-factor", opt->study.hierarchy.footprintCellFactor,
                  "DM rows' mixed hierarchy: cells crossed by a footprint's outline alone are triangulated along it "
                  "once at most this × A_eps")
      ->check(CLI::Range(1.0, 1e9))->capture_default_str();
  sub->add_option("--dm-footprint-links", opt->footprintLinks,
                  "DM rows' mixed hierarchy with --dm-footprints: no link stays on an element straddling a footprint, "
                  "as receiver or source (both), as receiver (receivers), as receiver and as a source where its hidden "
                  "share misplaces at least eps_BF of power (power), or the rule is off (none)")
      ->check(CLI::IsMember({"none", "receivers", "both", "power"}))->capture_default_str();
  sub->add_option("--seed", opt->study.seed, "Random seed")->capture_default_str();
  sub->add_option("--points", opt->study.points,
                  "Error-cost curves: thresholds per configuration, the matched (ε_BF, ε_src) times "
                  "step^j (1: the matched run alone; 2 adds a coarser one, 3 a coarser and a finer one, ...)")
      ->check(CLI::Range(1, 32))->capture_default_str();
  sub->add_option("--sweep-step", opt->study.sweepStep, "Error-cost curves: the factor between neighbouring thresholds")
      ->check(CLI::Range(1.01, 100.0))->capture_default_str();
  sub->add_option("--extend", opt->study.extendThresholds,
                  "Error-cost curves (--points 2 or more): thresholds at most added beyond the end of a curve whose runs "
                  "do not reach the matched T (the median of the matched runs' T) on both sides, a --sweep-step apart "
                  "(0: off)")
      ->check(CLI::Range(0, 16))->capture_default_str();
  sub->add_option("--seeds", opt->study.seeds,
                  "Error-cost curves: solver seeds per threshold of the ray-cast configurations (QT/RT, DM/RT)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  return {sub, [opt, &load]() {
            const Scene input = loadInput(opt->scene, load);
            StudyOptions so = opt->study;
            Scene scene = solverScene(input, opt->contactSplit, &so.dmScenePolygon);
            // the DM rows mesh the input (docs/decisions.md), unless told to mesh the split scene; QT/BP's
            // backprojections and the exact direct image's come from the input's DM, mapped to the split
            // polygons
            if (opt->contactSplit && !opt->dmMeshSplit) so.dmScene = &input;
            else so.dmScenePolygon.clear();
            so.hierarchy.contactFootprints = so.hierarchy.contactFootprints && so.dmScene != nullptr;
            using Links = DmHierarchyOptions::FootprintLinks;
            so.hierarchy.footprintLinks = opt->footprintLinks == "none"        ? Links::kNone
                                          : opt->footprintLinks == "receivers" ? Links::kReceivers
                                               : opt->footprintLinks == "power" ? Links::kPower
                                                                               : Links::kBoth;
            so.targetLeaves = opt->targetLeaves;
            so.sourceRefinement = *parseSourceRefinement(opt->srcRefine);
            std::stringstream ss(opt->configs);
            std::string name;
            while (std::getline(ss, name, ',')) {
              if (name.empty()) continue;
              std::optional<Configuration> c = parseConfiguration(name);
              if (!c) throw InputError("--configs", 0, "unknown configuration '" + name + "' (QT/RT, QT/exact, QT/BP, DM/RT, DM/BP)");
              so.configs.push_back(*c);
            }
            const std::string dir = prepareOutputDir(opt->out);
            const StudyResult result = runStudy(scene, so);
            writeStudy(result, scene, dir);
            std::fprintf(stderr, "penumbra: study of %s in %.1f s: open %s/report.html (tables: table.md, table.csv)\n",
                         scene.name.c_str(), result.seconds, dir.c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
