// The pipeline: the standard outputs of solve, the probes, the names the command line reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "dm/discontinuity_mesh.h"
#include "pipeline/configuration.h"
#include "pipeline/dm_outputs.h"
#include "pipeline/outputs.h"
#include "pipeline/probe.h"
#include "pipeline/solve.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "support/built_dm.h"

using namespace penumbra;

namespace {

std::string sceneFile(const std::string& name) {
  return std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + name + "/" + name + ".json";
}

std::string scratchDir(const std::string& name) {
  const std::string dir = std::string(PENUMBRA_BINARY_DIR) + "/tests/pipeline_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Pipeline, DirectVerticesNamesRoundTrip) {
  for (const char* name : {"all", "dm"}) EXPECT_EQ(directVerticesName(*parseDirectVertices(name)), name);
  EXPECT_FALSE(parseDirectVertices("DM").has_value());
}

TEST(Pipeline, CameraFileNames) {
  EXPECT_EQ(cameraFile("image", 0, "front", ".png"), "image.png");
  EXPECT_EQ(cameraFile("mesh", 1, "top", ".png"), "mesh_top.png");
}

// Every standard output of solve, and stats.json's fields from the run (not the command line).
TEST(Pipeline, SolveToFolderWritesTheStandardOutputs) {
  const Scene scene = solverScene(loadScene(sceneFile("occluder")), true);
  SolveRequest request;
  request.config = {MeshChoice::kDm, VisibilityChoice::kBp};
  request.solver = sceneSolverOptions(scene);
  request.solver.directVertices = SolverOptions::DirectVertices::kMarkedAndLinked;
  request.samplesPerAxis = 1;
  const std::string dir = scratchDir("solve");
  const SolveSummary s = solveToFolder(scene, request, dir);
  EXPECT_GT(s.leaves, 0);
  EXPECT_GT(s.links, 0u);
  for (const char* f : {"image.png", "image.exr", "mesh.png", "mesh_initial.png", "solution.ply", "solution.glb",
                        "convergence.csv", "stats.json"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + f)) << f;
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/hierarchy"));
  std::ifstream in(dir + "/stats.json");
  const nlohmann::json stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["config"], "DM/BP");
  EXPECT_EQ(stats["mesh"], "dm");
  EXPECT_EQ(stats["visibility"], "bp");
  EXPECT_EQ(stats["direct_vertices"], "dm");
  EXPECT_EQ(stats["leaves"], s.leaves);
  EXPECT_TRUE(stats.contains("dm_hierarchy"));
  // The phases after the solver: the display vertex gather (inside Solver::run, outside `total`), the
  // images and the other outputs all fall within the command's time
  const nlohmann::json& t = stats["time_s"];
  for (const char* k : {"vertex_gather", "images", "outputs"}) EXPECT_GE(t[k].get<double>(), 0) << k;
  EXPECT_LE(t["total"].get<double>() + t["vertex_gather"].get<double>() + t["images"].get<double>() +
                t["outputs"].get<double>(),
            t["command"].get<double>());
}

// The occluder scene's analytic values (scenes/occluder/README.md, the design's oracle table: source [-1,1]² at z=2,
// occluder [-0.25,0.25]² at z=1): F = 0.165979 at the origin, 0.175585 at (0.6, 0.3, 0), to the 6 digits
// they are known to; the probe finds the floor under each point.
TEST(Pipeline, ProbeGivesTheOccludedFormFactors) {
  const Scene scene = loadScene(sceneFile("occluder"));
  ProbeOptions po;
  po.visibility = VisibilityChoice::kExact;
  const ProbeResult r = runProbe(scene, {{{0, 0, 0}, {0, 0, 1}}, {{0.6, 0.3, 0}, {0, 0, 1}}}, po);
  ASSERT_EQ(r.irradiance.size(), 2u);
  std::istringstream csv(r.csv);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "x,y,z,nx,ny,nz,light,form_factor,visible_fraction,E_r,E_g,E_b,E_W_m2,E_lux");
  std::vector<double> ff;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string field;
    for (int k = 0; k < 8; ++k) std::getline(row, field, ',');
    ff.push_back(std::stod(field));
  }
  ASSERT_EQ(ff.size(), 2u);
  EXPECT_NEAR(ff[0], 0.165979, 5e-7);
  EXPECT_NEAR(ff[1], 0.175585, 5e-7);
}

TEST(Pipeline, ProbePointsFileNamesTheBadLine) {
  const std::string dir = scratchDir("points");
  std::ofstream(dir + "/p.csv") << "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n0,0,0,0,0,2\n";
  try {
    readProbePoints(dir + "/p.csv");
    FAIL() << "a non-unit normal was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
  }
}

// dm_stats.json and dm_check.json from the discontinuity mesh's data.
TEST(Pipeline, DmStatsAndCheckJson) {
  const auto b = shipped("occluder");
  const nlohmann::json stats = dmStatsJson(*b->dm);
  EXPECT_EQ(stats["faces"].get<size_t>(), b->dm->faceCount());
  EXPECT_GT(stats["events"]["VE"]["surfaces"].get<int>(), 0);
  EXPECT_GT(stats["events"]["EV"]["surfaces"].get<int>(), 0);
  EXPECT_TRUE(stats["time_s"].contains("arrangements"));
  const DmCheckResult r = checkDiscontinuityMesh(*b->dm, {2, 7, 10});
  const nlohmann::json check = dmCheckJson(r);
  EXPECT_EQ(check["faces"].get<uint64_t>(), r.faces);
  EXPECT_EQ(check["passed"].get<bool>(), r.passed());
  EXPECT_EQ(check["mismatches"].size(), r.mismatches.size());
}

}  // namespace

// QT/BP of a contact-split scene with its backprojections from the input scene's discontinuity mesh
// (VisibilityCache's second constructor) is the solution of the split scene's own DM: the same leaves and
// links, every element's radiosity and every vertex's display to 1e-9 of the largest (the two DMs give
// the same visible source to rounding; the pieces' boundaries go to the same oracle in both).
TEST(Pipeline, QtBpOfASplitSceneFromTheInputsDmIsTheSplitDmsSolution) {
  const Scene input = loadScene(sceneFile("degenerate_contact"));
  std::vector<int> inputPolygon;
  const Scene split = solverScene(input, true, &inputPolygon);
  ASSERT_GT(split.polygons.size(), input.polygons.size());  // the boxes' footprints were split off the floor
  ASSERT_EQ(inputPolygon.size(), split.polygons.size());
  const RayCaster caster(split), inputCaster(input);
  SolverOptions o = sceneSolverOptions(split);
  o.bfEps *= 4;  // a coarser solution than the scene's: a fast test, the same comparison
  const Configuration qtbp{MeshChoice::kQuadtree, VisibilityChoice::kBp};

  ConfiguredRun own(split, caster, qtbp, o);  // the split scene's own DM
  own.run();
  VisibilityCache inputCache(input, inputCaster);
  VisibilityCache cache(split, caster, inputCache, inputPolygon);
  ASSERT_TRUE(cache.mapped());
  ConfiguredRun mapped(split, caster, qtbp, o, &cache);
  mapped.run();
  EXPECT_EQ(&mapped.discontinuityMesh()->scene(), &input);
  EXPECT_GT(cache.splitBoundaryQueries(), 0u);  // element corners on the footprints' outlines

  ASSERT_EQ(mapped.mesh().leafCount(), own.mesh().leafCount());
  EXPECT_EQ(mapped.mesh().leaves(), own.mesh().leaves());
  EXPECT_EQ(mapped.solver().links().size(), own.solver().links().size());
  double largest = 0, worst = 0;
  for (int e = 0; e < own.mesh().elementCount(); ++e)
    for (int c = 0; c < 3; ++c) largest = std::max(largest, std::fabs(own.solver().radiosity(e)[c]));
  ASSERT_GT(largest, 0);
  for (int e = 0; e < own.mesh().elementCount(); ++e)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::fabs(mapped.solver().radiosity(e)[c] - own.solver().radiosity(e)[c]));
  EXPECT_LE(worst, 1e-9 * largest);
  const std::vector<Rgb> a = own.solver().vertexRadiosity(), b = mapped.solver().vertexRadiosity();
  ASSERT_EQ(a.size(), b.size());
  double worstVertex = 0;
  for (size_t v = 0; v < a.size(); ++v)
    for (int c = 0; c < 3; ++c) worstVertex = std::max(worstVertex, std::fabs(a[v][c] - b[v][c]));
  EXPECT_LE(worstVertex, 1e-9 * largest);

  // A map that does not fit the scene (another size) falls back to the scene's own DM
  VisibilityCache unfit(split, caster, inputCache, std::vector<int>(input.polygons.size(), 0));
  EXPECT_FALSE(unfit.mapped());
}
