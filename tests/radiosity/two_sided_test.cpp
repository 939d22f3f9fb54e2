// Two-sided surfaces (issue 16 item 2): a room modelled with outward normals, made two-sided in its scene
// file, is lit inside like the same room modelled with inward normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "radiosity/solver.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using namespace penumbra;

namespace {

/// tests/data/closed_box (unit box, ρ 0.5, the lamp the centre ninth of the ceiling) written to `dir` with
/// every face reversed (outward normals) and a scene file with the given extra top-level JSON.
std::string writeOutwardBox(const fs::path& dir, const std::string& extraJson) {
  const fs::path box = fs::path(PENUMBRA_SOURCE_DIR) / "tests/data/closed_box";
  fs::create_directories(dir);
  std::ifstream in(box / "closed_box.obj");
  std::ofstream out(dir / "closed_box.obj");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("f ", 0) == 0) {
      std::istringstream ss(line.substr(2));
      std::vector<std::string> ids;
      for (std::string t; ss >> t;) ids.push_back(t);
      std::ostringstream reversed;
      reversed << 'f';
      for (auto it = ids.rbegin(); it != ids.rend(); ++it) reversed << ' ' << *it;
      line = reversed.str();
    }
    out << line << "\n";
  }
  fs::copy_file(box / "closed_box.mtl", dir / "closed_box.mtl", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "closed_box.json")
      << "{\"obj\": \"closed_box.obj\", " << extraJson
      << " \"cameras\": [{\"name\": \"main\", \"position\": [0.5, 0.05, 0.5], \"look_at\": [0.5, 1, 0.5], "
         "\"up\": [0, 0, 1], \"fov_y_deg\": 80, \"width\": 64, \"height\": 64}]}\n";
  return (dir / "closed_box.json").string();
}

struct Solved {
  Scene scene;
  std::optional<Mesh> mesh;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<Solver> solver;
};

std::unique_ptr<Solved> solve(const std::string& path) {
  auto s = std::make_unique<Solved>();
  s->scene = loadScene(path);
  SolverOptions o = sceneSolverOptions(s->scene);
  o.bfEps = 1e-3;
  o.minArea = 1e-3;
  o.tolerance = 1e-5;
  o.progress = false;
  s->mesh.emplace(Mesh::fromScene(s->scene, o.minArea));
  s->caster = std::make_unique<RayCaster>(s->scene);
  s->solver = std::make_unique<Solver>(*s->mesh, *s->caster, o);
  s->solver->run();
  return s;
}

const LoadWarning* findWarning(const Scene& s, const std::string& kind) {
  for (const LoadWarning& w : s.warnings)
    if (w.kind == kind) return &w;
  return nullptr;
}

TEST(TwoSided, OutwardRoomMatchesInwardRoom) {
  const fs::path dir = fs::temp_directory_path() / "penumbra_two_sided_test";
  fs::remove_all(dir);
  auto inward = solve((fs::path(PENUMBRA_SOURCE_DIR) / "tests/data/closed_box/closed_box.json").string());
  auto outward = solve(writeOutwardBox(dir, "\"two_sided\": true,"));
  const int n = static_cast<int>(inward->scene.polygons.size());
  ASSERT_EQ(static_cast<int>(outward->scene.polygons.size()), 2 * n);  // every face and its twin
  EXPECT_EQ(findWarning(outward->scene, "faces_outward"), nullptr);
  // Each face of the inward box against the inside (twin) side of the same face of the outward box:
  // radiosity per face and the power inside. 3 % per face: both are ray-cast estimates with different
  // sample points (the twins are reversed polygons, elements and seeds differ); at ε_BF 1e-2 the inward
  // box's own symmetric faces differ by up to 15 %, so ε_BF is 1e-3 here (measured: walls within 0.3 %,
  // the small ceiling tiles within 2.2 %, the power within 0.1 %).
  double inwardPower = 0, outwardPower = 0, worst = 0;
  for (int i = 0; i < n; ++i) {
    const int inside = outward->scene.polygons[i].twin;
    ASSERT_GE(inside, n);
    const double a = inward->solver->radiosity(inward->mesh->root(i)).g;
    const double b = outward->solver->radiosity(outward->mesh->root(inside)).g;
    EXPECT_NEAR(b, a, 0.03 * a + 1e-9) << "face " << i;
    worst = std::max(worst, std::fabs(b - a) / a);
    inwardPower += a * inward->scene.polygons[i].area;
    outwardPower += b * outward->scene.polygons[inside].area;
    // The outer side sees nothing: only the lamp's outer side carries (its own) emission.
    const double outer = outward->solver->radiosity(outward->mesh->root(i)).g;
    EXPECT_NEAR(outer, outward->scene.materialOf(i).emission.g, 1e-12) << "face " << i;
  }
  EXPECT_GT(inwardPower, 1.9);  // Φ_e / (1 − ρ) = 2 W inside
  EXPECT_NEAR(outwardPower, inwardPower, 0.01 * inwardPower);
  std::printf("two-sided outward box against the inward box: largest face difference %.2f %%, power %.4f W / %.4f W\n",
              100 * worst, outwardPower, inwardPower);
  fs::remove_all(dir);
}

TEST(TwoSided, OneSidedOutwardRoomIsDarkAndWarned) {
  // Without two_sided the same model gets the warning and nothing is lit inside.
  const fs::path dir = fs::temp_directory_path() / "penumbra_one_sided_test";
  fs::remove_all(dir);
  auto outward = solve(writeOutwardBox(dir, ""));
  EXPECT_NE(findWarning(outward->scene, "faces_outward"), nullptr);
  double reflected = 0;
  for (int i = 0; i < static_cast<int>(outward->scene.polygons.size()); ++i)
    reflected += outward->solver->radiosity(outward->mesh->root(i)).g - outward->scene.materialOf(i).emission.g;
  EXPECT_NEAR(reflected, 0, 1e-12);
  fs::remove_all(dir);
}

TEST(TwoSided, MaterialSettingOverridesTheSceneWide) {
  const fs::path dir = fs::temp_directory_path() / "penumbra_two_sided_material_test";
  fs::remove_all(dir);
  const Scene s = loadScene(writeOutwardBox(dir, "\"two_sided\": true, \"materials\": {\"lamp\": {\"two_sided\": false}},"));
  int twins = 0, lampTwins = 0;
  for (const Polygon& p : s.polygons) {
    twins += p.twin >= 0 ? 1 : 0;
    lampTwins += p.twin >= 0 && s.materials[p.material].isEmitter() ? 1 : 0;
  }
  EXPECT_GT(twins, 0);
  EXPECT_EQ(lampTwins, 0);
  fs::remove_all(dir);
}

TEST(TwoSided, NotABooleanIsAnErrorAtItsLine) {
  const fs::path dir = fs::temp_directory_path() / "penumbra_two_sided_error_test";
  fs::remove_all(dir);
  writeOutwardBox(dir, "");
  std::ofstream(dir / "bad.json") << "{\n  \"obj\": \"closed_box.obj\",\n  \"two_sided\": 1\n}\n";
  try {
    loadScene((dir / "bad.json").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("true or false"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
