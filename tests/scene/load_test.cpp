// Loader tests: good files load with the right content; every bad case raises InputError naming the
// right file and line. Inputs are written to a fresh temporary folder so each line number is known here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "geometry/polygon.h"
#include "scene/scene.h"
#include "scene/snap.h"

namespace fs = std::filesystem;
using namespace penumbra;

namespace {

class LoadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() /
            ("penumbra_load_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
    write("m.mtl",
          "# materials\n"
          "newmtl white\n"
          "Kd 0.5 0.5 0.5\n"
          "newmtl light\n"
          "Kd 0 0 0\n"
          "Ke 10 10 10\n");
  }
  void TearDown() override { fs::remove_all(m_dir); }

  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(m_dir / name) << text;
    return (m_dir / name).string();
  }

  /// Expects loadScene(path) to throw InputError at `line` of `file` with `fragment` in its message.
  void expectError(const std::string& path, const std::string& file, int line, const std::string& fragment,
                   LoadOptions options = {}) {
    try {
      loadScene(path, options);
      FAIL() << "no InputError for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(fs::path(e.file()).filename().string(), file) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
    }
  }

  fs::path m_dir;
};

const LoadOptions kStrict{true};

const char* kGoodObj =
    "# a floor and a light\n"
    "mtllib m.mtl\n"
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 0 1\n"
    "v 0 0 1\n"
    "v 0 1 0\n"
    "v 1 1 0\n"
    "v 1 1 1\n"
    "v 0 1 1\n"
    "o floor\n"
    "usemtl white\n"
    "f 1 4 3 2\n"
    "o light\n"
    "usemtl light\n"
    "f 5 6 7 8\n";

TEST_F(LoadTest, GoodObjLoads) {
  Scene s = loadScene(write("good.obj", kGoodObj));
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_EQ(s.lights, std::vector<int>{1});
  EXPECT_EQ(s.polygons[0].sourceLine, 13);
  EXPECT_EQ(s.polygons[1].sourceLine, 16);
  EXPECT_EQ(s.polygons[0].object, "floor");
  // Floor listed counter-clockwise seen from above: normal +y. Light seen from below: normal -y.
  EXPECT_NEAR(s.polygons[0].normal.y, 1.0, 1e-15);
  EXPECT_NEAR(s.polygons[1].normal.y, -1.0, 1e-15);
  EXPECT_NEAR(s.polygons[0].area, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.materialOf(0).reflectance.g, 0.5);
  EXPECT_DOUBLE_EQ(s.materialOf(1).emission.r, 10.0);
  EXPECT_EQ(s.distinctEdgeCount(), 8);
  EXPECT_NEAR(s.totalArea(), 2.0, 1e-15);
  ASSERT_EQ(s.cameras.size(), 1u);  // the default camera
  EXPECT_TRUE(s.warnings.empty());
}

TEST_F(LoadTest, CoordinatesKeepDoublePrecision) {
  // 0.1 is not representable in float: a float loader would give 0.100000001490116.
  Scene s = loadScene(write("p.obj", "v 0 0 0\nv 0.1 0 0\nv 0.1 0 0.1\nf 1 3 2\n"));
  EXPECT_EQ(s.polygons[0].vertices[1].x, 0.1);
}

TEST_F(LoadTest, NonConvexFaceIsTriangulated) {
  // An L-shaped hexagon in the plane y=0, area 3.
  Scene s = loadScene(write("l.obj",
                            "v 0 0 0\nv 0 0 2\nv 1 0 2\nv 1 0 1\nv 2 0 1\nv 2 0 0\n"
                            "f 1 2 3 4 5 6\n"));
  ASSERT_EQ(s.polygons.size(), 4u);
  double area = 0;
  for (const Polygon& p : s.polygons) {
    EXPECT_EQ(p.vertices.size(), 3u);
    EXPECT_EQ(p.sourceLine, 7);
    EXPECT_NEAR(p.normal.y, 1.0, 1e-15);  // orientation kept (counter-clockwise seen from +y)
    area += p.area;
  }
  EXPECT_NEAR(area, 3.0, 1e-14);
  EXPECT_FALSE(s.warnings.empty());  // faces without material
}

TEST_F(LoadTest, JsonSceneWithCameraAndSolver) {
  write("good.obj", kGoodObj);
  Scene s = loadScene(write("scene.json",
                            "{\n"
                            "  \"description\": \"test\",\n"
                            "  \"obj\": \"good.obj\",\n"
                            "  \"cameras\": [{\"name\": \"a\", \"position\": [0.5, 0.5, -2], \"look_at\": [0.5, 0.5, 0],\n"
                            "                \"fov_y_deg\": 40, \"width\": 64, \"height\": 32}],\n"
                            "  \"exposure\": -1.5,\n"
                            "  \"solver\": {\"bf_eps\": 0.01, \"src_eps\": 0.0005, \"min_area\": 0.001, \"rays\": 9}\n"
                            "}\n"));
  EXPECT_EQ(s.name, "scene");
  EXPECT_DOUBLE_EQ(*s.solver.srcEps, 0.0005);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].name, "a");
  EXPECT_EQ(s.cameras[0].width, 64);
  EXPECT_EQ(s.cameras[0].height, 32);
  EXPECT_DOUBLE_EQ(s.cameras[0].fovYDeg, 40);
  EXPECT_DOUBLE_EQ(s.exposure, -1.5);
  EXPECT_DOUBLE_EQ(*s.solver.bfEps, 0.01);
  EXPECT_EQ(*s.solver.rays, 9);
  EXPECT_FALSE(s.solver.maxIterations.has_value());
}

// --- bad OBJ input: each names the line of the offending statement

TEST_F(LoadTest, NonPlanarFaceIsRefusedWhenStrict) {
  expectError(write("bad.obj", "# quad with a lifted corner\nv 0 0 0\nv 1 0 0\nv 1 0.01 1\nv 0 0 1\n\nf 1 4 3 2\n"),
              "bad.obj", 7, "not planar", kStrict);
}

TEST_F(LoadTest, SlightlyNonPlanarWithinToleranceIsAccepted) {
  // 1e-9 off over a unit quad: far below the 1e-6 relative tolerance.
  EXPECT_NO_THROW(loadScene(write("ok.obj", "v 0 0 0\nv 1 0 0\nv 1 1e-9 1\nv 0 0 1\nf 1 4 3 2\n")));
}

TEST_F(LoadTest, ZeroAreaFaceIsRefusedWhenStrict) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\n# collinear\nf 1 2 3\n"), "bad.obj", 5, "zero area", kStrict);
}

TEST_F(LoadTest, RepeatedVertexIndexIsRefusedWhenStrict) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 2 3\n"), "bad.obj", 5, "repeats a vertex", kStrict);
}

TEST_F(LoadTest, RepeatedVertexPositionIsRefusedWhenStrict) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 1 0 0\nf 1 2 3 4\n"), "bad.obj", 5, "repeats a vertex", kStrict);
}

TEST_F(LoadTest, NanCoordinate) {
  expectError(write("bad.obj", "v 0 0 0\nv nan 0 0\nv 1 0 1\nf 1 2 3\n"), "bad.obj", 2, "not finite");
}

TEST_F(LoadTest, InfCoordinate) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 inf 1\nf 1 2 3\n"), "bad.obj", 3, "not finite");
}

TEST_F(LoadTest, NotANumberCoordinate) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 x 0\nv 1 0 1\nf 1 2 3\n"), "bad.obj", 2, "not a number");
}

TEST_F(LoadTest, FaceWithTwoVerticesIsRefusedWhenStrict) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), "bad.obj", 3, "at least three", kStrict);
}

TEST_F(LoadTest, VertexIndexOutOfRange) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 2 7\n"), "bad.obj", 4, "does not exist");
}

TEST_F(LoadTest, ReflectanceOfOneIsRejectedInTheMtlIsRefusedWhenStrict) {
  write("k.mtl", "newmtl a\n# too bright\nKd 1.0 0.5 0.5\n");
  expectError(write("bad.obj", "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl a\nf 1 3 2\n"), "k.mtl", 3, "Kd", kStrict);
}

TEST_F(LoadTest, NegativeEmission) {
  write("k.mtl", "newmtl a\nKd 0.5 0.5 0.5\nKe 1 -1 1\n");
  expectError(write("bad.obj", "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl a\nf 1 3 2\n"), "k.mtl", 3, "negative");
}

TEST_F(LoadTest, MissingMaterialLibraryIsRefusedWhenStrict) {
  expectError(write("bad.obj", "# no such library\nmtllib nothere.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 3 2\n"),
              "bad.obj", 2, "not found", kStrict);
}

TEST_F(LoadTest, UnknownMaterialIsRefusedWhenStrict) {
  expectError(write("bad.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl nosuch\nf 1 3 2\n"), "bad.obj", 5,
              "not defined", kStrict);
}

TEST_F(LoadTest, SelfIntersectingFaceIsRefusedWhenStrict) {
  // A bow tie: non-convex and not simple.
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 1\nv 1 0 0\nv 0 0 1\nf 1 2 3 4\n"), "bad.obj", 5, "", kStrict);
}

// --- bad JSON input

TEST_F(LoadTest, UnknownJsonKey) {
  write("good.obj", kGoodObj);
  expectError(write("s.json", "{\n  \"obj\": \"good.obj\",\n  \"exposre\": 1\n}\n"), "s.json", 3, "unknown key 'exposre'");
}

TEST_F(LoadTest, UnknownJsonKeyInsideCamera) {
  write("good.obj", kGoodObj);
  expectError(write("s.json",
                    "{\n  \"obj\": \"good.obj\",\n  \"cameras\": [\n    {\"position\": [0,0,-1], \"look_at\": [0,0,0]},\n"
                    "    {\"name\": \"b\", \"position\": [0,0,-1], \"look_at\": [0,0,0],\n     \"fov\": 3}\n  ]\n}\n"),
              "s.json", 6, "unknown key 'fov'");
}

TEST_F(LoadTest, JsonSyntaxError) {
  write("good.obj", kGoodObj);
  expectError(write("s.json", "{\n  \"obj\": \"good.obj\",\n  \"exposure\": 1,,\n}\n"), "s.json", 3, "invalid JSON");
}

TEST_F(LoadTest, JsonMissingObj) {
  expectError(write("s.json", "{\n  \"exposure\": 1,\n  \"obj\": \"missing.obj\"\n}\n"), "s.json", 3, "not found");
}

TEST_F(LoadTest, JsonWrongType) {
  write("good.obj", kGoodObj);
  expectError(write("s.json", "{\n  \"obj\": \"good.obj\",\n  \"solver\": {\n    \"rays\": 2.5\n  }\n}\n"), "s.json",
              4, "integer");
}

TEST_F(LoadTest, JsonCameraUpParallelToView) {
  write("good.obj", kGoodObj);
  expectError(write("s.json",
                    "{\n  \"obj\": \"good.obj\",\n  \"cameras\": [{\"position\": [0,0,0], \"look_at\": [0,1,0],\n"
                    "     \"up\": [0,2,0]}]\n}\n"),
              "s.json", 4, "parallel");
}

TEST_F(LoadTest, ErrorInObjNamedByJsonNamesTheObjIsRefusedWhenStrict) {
  write("bad.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expectError(write("s.json", "{\"obj\": \"bad.obj\"}\n"), "bad.obj", 4, "zero area", kStrict);
}

TEST_F(LoadTest, MissingFile) { expectError((m_dir / "none.json").string(), "none.json", 0, "no such file"); }

// --- tolerant loading: imperfect input is repaired, one warning per kind with a count

/// The warning of `kind`, or nullptr.
const LoadWarning* findWarning(const Scene& s, const std::string& kind) {
  for (const LoadWarning& w : s.warnings)
    if (w.kind == kind) return &w;
  return nullptr;
}

const char* kFloorAndLight =  // lines 1-9: a light quad at y = 1 facing down, vertices 1-4
    "mtllib m.mtl\n"
    "v 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\n"
    "usemtl light\n"
    "f 1 2 3 4\n"
    "usemtl white\n"
    "# below: the faces of each test\n";

TEST_F(LoadTest, RepeatedVerticesAreRemovedAndCountedOnce) {
  Scene s = loadScene(write("r.obj", std::string(kFloorAndLight) +
                                         "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\n"  // lines 10-13, vertices 5-8
                                         "f 5 8 8 7\n"                            // line 14: a triangle
                                         "f 5 5 7 6 6\n"));                       // line 15: a triangle
  ASSERT_EQ(s.polygons.size(), 3u);
  EXPECT_EQ(s.polygons[1].vertices.size(), 3u);
  EXPECT_NEAR(s.polygons[1].area + s.polygons[2].area, 1.0, 1e-15);
  const LoadWarning* w = findWarning(s, "repeated_vertex");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->count, 2);
  EXPECT_EQ(w->line, 14);
  EXPECT_EQ(s.warnings.size(), 1u) << s.warnings[0].text();
  EXPECT_EQ(w->message.substr(0, 23), "2 faces repeat a vertex");
  EXPECT_NE(w->text().find("r.obj:14: warning: 2 faces repeat a vertex"), std::string::npos) << w->text();
}

TEST_F(LoadTest, ZeroAreaAndTwoVertexFacesAreDropped) {
  Scene s = loadScene(write("z.obj", std::string(kFloorAndLight) +
                                         "v 0 0 0\nv 0.5 0 0\nv 1 0 0\nv 0 0 1\n"
                                         "f 5 8 6\n"      // line 14: kept
                                         "f 5 6 7\n"      // line 15: collinear
                                         "f 5 6\n"));     // line 16: two vertices
  ASSERT_EQ(s.polygons.size(), 2u);
  const LoadWarning* z = findWarning(s, "zero_area_face");
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(z->count, 1);
  EXPECT_EQ(z->line, 15);
  const LoadWarning* d = findWarning(s, "degenerate_face");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->line, 16);
}

TEST_F(LoadTest, NonPlanarFaceIsSplitIntoTriangles) {
  // The quad of LoadTest.NonPlanarFace, 0.01 off over a unit side.
  Scene s = loadScene(write("n.obj", std::string(kFloorAndLight) +
                                         "v 0 0 0\nv 1 0 0\nv 1 0.01 1\nv 0 0 1\nf 5 8 7 6\n"));
  ASSERT_EQ(s.polygons.size(), 3u);
  double area = 0;
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(s.polygons[i].vertices.size(), 3u);
    EXPECT_GT(s.polygons[i].normal.y, 0.99);  // orientation kept (counter-clockwise seen from +y)
    EXPECT_EQ(s.polygons[i].sourceLine, 14);
    // Each triangle is planar by construction: its normal is its own.
    EXPECT_LT(planarityDeviation(s.polygons[i].vertices), 1e-15);
    area += s.polygons[i].area;
  }
  EXPECT_GT(area, 1.0);
  EXPECT_LT(area, 1.0001);
  const LoadWarning* w = findWarning(s, "non_planar_face");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->line, 14);
  EXPECT_NE(w->message.find("largest deviation"), std::string::npos) << w->message;
}

TEST_F(LoadTest, UndefinedMaterialsAndMissingLibraryGetTheDefault) {
  Scene s = loadScene(write("u.obj",
                            "mtllib m.mtl nothere.mtl\n"
                            "v 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\n"
                            "usemtl light\nf 1 2 3 4\n"
                            "usemtl My material with spaces\n"  // line 8
                            "f 1 3 2\nf 1 4 3\n"));
  ASSERT_EQ(s.polygons.size(), 3u);
  EXPECT_EQ(s.materialOf(1).name, "(default grey)");
  EXPECT_DOUBLE_EQ(s.materialOf(1).reflectance.g, 0.5);
  const LoadWarning* u = findWarning(s, "undefined_material");
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->count, 2);
  EXPECT_EQ(u->line, 9);
  EXPECT_NE(u->message.find("'My material with spaces'"), std::string::npos) << u->message;
  const LoadWarning* m = findWarning(s, "missing_mtllib");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->line, 1);
}

TEST_F(LoadTest, ReflectanceOfOneIsClampedToTheStatedMaximum) {
  write("k.mtl", "newmtl a\n# too bright\nKd 1.0 0.5 1.7\nnewmtl b\nKd 0.25\n");
  Scene s = loadScene(write("k.obj", "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl a\nf 1 3 2\nusemtl b\nf 1 3 2\n"));
  EXPECT_DOUBLE_EQ(s.materialOf(0).reflectance.r, kMaxReflectance);
  EXPECT_DOUBLE_EQ(s.materialOf(0).reflectance.g, 0.5);
  EXPECT_DOUBLE_EQ(s.materialOf(0).reflectance.b, kMaxReflectance);
  EXPECT_DOUBLE_EQ(s.materialOf(1).reflectance.b, 0.25);  // one value: grey
  const LoadWarning* w = findWarning(s, "reflectance_clamped");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(fs::path(w->file).filename(), "k.mtl");
  EXPECT_EQ(w->line, 3);
  EXPECT_NE(w->message.find("clamped to 0.95"), std::string::npos) << w->message;
}

TEST_F(LoadTest, BridgedHoleAndRepeatedTraversalAreRepaired) {
  // A unit square (1-4) with a square hole (5-8, 0.5 wide) joined by a bridge 1-5: corners 1 and 5 are
  // visited twice. Area 1 - 0.25, one face, triangulated whole. Then the square traversed three times.
  Scene s = loadScene(write("hole.obj",
                            "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\n"
                            "v 0.25 0 0.25\nv 0.25 0 0.75\nv 0.75 0 0.75\nv 0.75 0 0.25\n"
                            "f 1 4 3 2 1 5 8 7 6 5\n"
                            "f 1 4 3 2 1 4 3 2 1 4 3 2\n"));
  double holed = 0, square = 0;
  for (const Polygon& p : s.polygons) {
    EXPECT_GT(p.normal.y, 0.99);
    (p.sourceLine == 9 ? holed : square) += p.area;
  }
  EXPECT_NEAR(holed, 0.75, 1e-14);
  EXPECT_NEAR(square, 1.0, 1e-14);
  const LoadWarning* w = findWarning(s, "repeated_vertex");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->count, 2);
}

TEST_F(LoadTest, FaceOfAnyVertexCount) {
  // A regular 300-gon of radius 1 in the plane y = 0: one convex polygon.
  std::string obj;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const double a = -2 * M_PI * i / n;
    obj += "v " + std::to_string(std::cos(a)) + " 0 " + std::to_string(std::sin(a)) + "\n";
  }
  obj += "f";
  for (int i = 1; i <= n; ++i) obj.append(" ").append(std::to_string(i));  // (char* + string: -Wrestrict noise)
  obj += "\n";
  Scene s = loadScene(write("big.obj", obj));
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].vertices.size(), 300u);
  EXPECT_NEAR(s.polygons[0].area, 0.5 * n * std::sin(2 * M_PI / n), 1e-5);
  expectError(write("big2.obj", obj), "big2.obj", n + 1, "more than 255", kStrict);
}

// Issue 11, reproduction 3: an OBJ with old-Mac CR-only line ends aborted every command with
// "internal error: CHECK(...) failed at src/scene/load.cpp:221" (tinyobjloader saw one line, our pre-scan
// none of its statements). CR, CRLF and LF files, with or without a UTF-8 BOM, load identically.
TEST_F(LoadTest, Issue11OldMacCrOnlyLineEndsAbortedWithAnInternalCheck) {
  auto withEnds = [](std::string text, const std::string& end) {
    std::string out;
    for (char c : text) out += c == '\n' ? end : std::string(1, c);
    return out;
  };
  const Scene lf = loadScene(write("lf.obj", kGoodObj));
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"cr.obj", withEnds(kGoodObj, "\r")},
           {"crlf.obj", withEnds(kGoodObj, "\r\n")},
           {"bom.obj", "\xEF\xBB\xBF" + withEnds(kGoodObj, "\r")},
       }) {
    Scene s = loadScene(write(name, text), kStrict);
    ASSERT_EQ(s.polygons.size(), lf.polygons.size()) << name;
    for (size_t i = 0; i < s.polygons.size(); ++i) {
      EXPECT_EQ(s.polygons[i].vertices, lf.polygons[i].vertices) << name;
      EXPECT_EQ(s.polygons[i].sourceLine, lf.polygons[i].sourceLine) << name;
    }
    EXPECT_EQ(s.lights, lf.lights) << name;
    EXPECT_TRUE(s.warnings.empty()) << name;
  }
  // Errors in a CR-only file name the right line too.
  expectError(write("crbad.obj", withEnds("v 0 0 0\nv 1 0 0\n# x\nv 1 nan 1\nf 1 2 3\n", "\r")), "crbad.obj", 4,
              "not finite");
}

// --- numbers that overflow, absurd magnitudes: errors in both modes

TEST_F(LoadTest, VertexIndexThatWouldWrapIsAnError) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\n";
  // 4294967301 = 2^32 + 5 wrapped to 5 in 32 bits.
  expectError(write("a.obj", v + "f 5 6 7 4294967301\n"), "a.obj", 8, "does not exist");
  expectError(write("b.obj", v + "f 5 6 99999999999999999999999\n"), "b.obj", 8, "out of range");
  expectError(write("c.obj", v + "f 5 6 8.5\n"), "c.obj", 8, "not an integer");
  expectError(write("d.obj", v + "f 5 6 0\n"), "d.obj", 8, "start at 1");
  expectError(write("e.obj", v + "f 1 2 -9\n"), "e.obj", 8, "before the first vertex");
  Scene s = loadScene(write("f.obj", v + "f -3 -2 -1\n"));  // relative indices: vertices 5, 6, 7
  EXPECT_EQ(s.polygons[0].vertices[0], (Vec3{0, 1, 0}));
}

TEST_F(LoadTest, AbsurdMagnitudesAreErrors) {
  write("k.mtl", "newmtl a\nKd 0.5 0.5 0.5\nKe 1e308 1 1\n");
  expectError(write("k.obj", "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl a\nf 1 3 2\n"), "k.mtl", 3, "absurd");
  expectError(write("big.obj", "v 0 0 0\nv 1e150 0 0\nv 1 0 1\nf 1 3 2\n"), "big.obj", 2, "absurd");
  expectError(write("ovf.obj", "v 0 0 0\nv 1e400 0 0\nv 1 0 1\nf 1 3 2\n"), "ovf.obj", 2, "not finite");
}

TEST_F(LoadTest, NoFacesNamesTheBestLine) {
  expectError(write("nf.obj", "# just vertices\nv 0 0 0\nv 1 0 0\n"), "nf.obj", 3, "no faces");
  expectError(write("pl.obj", "v 0 0 0\nv 1 0 0\n\nl 1 2\np 1\n"), "pl.obj", 4, "only points and lines");
  expectError(write("dg.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\n\nf 1 2 3\nf 1 1 2\n"), "dg.obj", 5, "degenerate");
}

TEST_F(LoadTest, JsonNumberBeyondDoubleRangeNamesItsLine) {
  write("good.obj", kGoodObj);
  expectError(write("s.json", "{\n  \"obj\": \"good.obj\",\n  \"exposure\": 1e400\n}\n"), "s.json", 3, "1e400");
  expectError(write("t.json", "{\n  \"obj\": \"good.obj\",\n  \"exposure\": 1e300\n}\n"), "t.json", 3, "beyond");
  expectError(write("w.json",
                    "{\n  \"obj\": \"good.obj\",\n  \"cameras\": [{\"position\": [0,0,-1], \"look_at\": [0,0,0],\n"
                    "    \"width\": 4294967808}]\n}\n"),
              "w.json", 4, "out of range");
}

TEST_F(LoadTest, DeeplyNestedJsonIsRejectedEarly) {
  const std::string deep = "{\n\"obj\": " + std::string(30000, '[') + std::string(30000, ']') + "\n}\n";
  expectError(write("deep.json", deep), "deep.json", 2, "nested deeper");
}

// --- lights and materials from the scene file

TEST_F(LoadTest, SceneFileMakesEmittersByRadiosityPowerAndFlux) {
  write("good.obj", kGoodObj);  // floor (white, area 1) and light (area 1, Ke 10)
  // The floor becomes a 5 W emitter (B = 5 W/m² on its 1 m²); the light gets a reflectance and 179 lm:
  // 1 W at the default efficacy of 179 lm/W.
  Scene s = loadScene(write("s.json",
                            "{\n  \"obj\": \"good.obj\",\n"
                            "  \"objects\": {\"floor\": {\"power\": 5}},\n"
                            "  \"materials\": {\"light\": {\"flux\": 179, \"reflectance\": 0.25}}\n}\n"));
  EXPECT_EQ(s.lights, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(s.materialOf(0).emission.g, 5.0);
  EXPECT_DOUBLE_EQ(s.materialOf(0).reflectance.g, 0.5);  // the copy keeps white's Kd
  EXPECT_EQ(s.materialOf(0).name, "white@floor");
  EXPECT_DOUBLE_EQ(s.materialOf(1).emission.r, 1.0);
  EXPECT_DOUBLE_EQ(s.materialOf(1).reflectance.b, 0.25);
  // A coloured 10 W: luminance-normalised, so 0.2126 R + 0.7152 G + 0.0722 B carries the 10 W/m².
  Scene c = loadScene(write("c.json",
                            "{\n  \"obj\": \"good.obj\",\n"
                            "  \"materials\": {\"light\": {\"power\": 10, \"colour\": [1, 0.5, 0]},\n"
                            "                \"white\": {\"radiosity\": [0, 0, 0], \"reflectance\": [0.1, 0.2, 0.3]}}\n}\n"));
  const Rgb e = c.materialOf(1).emission;
  EXPECT_NEAR(0.2126 * e.r + 0.7152 * e.g + 0.0722 * e.b, 10.0, 1e-12);
  EXPECT_NEAR(e.g / e.r, 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(c.materialOf(0).reflectance.b, 0.3);
  // Efficacy given: 683 lm at 683 lm/W is 1 W.
  Scene f = loadScene(write("f.json", "{\"obj\": \"good.obj\", \"materials\": {\"light\": {\"flux\": 683, \"efficacy\": 683}}}"));
  EXPECT_DOUBLE_EQ(f.materialOf(1).emission.r, 1.0);
}

TEST_F(LoadTest, SceneFileLightsOnAnUnlitModel) {
  // An OBJ with no light: the scene file names one, so there is no no_light warning.
  write("dark.obj", "o lamp\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\no floor\nv 0 0 0\nv 0 0 1\nv 1 0 1\nv 1 0 0\nf 5 6 7 8\n");
  Scene s = loadScene(write("s.json", "{\"obj\": \"dark.obj\", \"objects\": {\"lamp\": {\"radiosity\": 20}}}"));
  EXPECT_EQ(s.lights, std::vector<int>{0});
  EXPECT_EQ(findWarning(s, "no_light"), nullptr);
  EXPECT_DOUBLE_EQ(s.materialOf(1).reflectance.r, 0.5);  // the default grey
}

TEST_F(LoadTest, SceneFileMaterialErrorsNameTheirLine) {
  write("good.obj", kGoodObj);
  expectError(write("a.json", "{\n  \"obj\": \"good.obj\",\n  \"materials\": {\n    \"nosuch\": {\"power\": 1}\n  }\n}\n"),
              "a.json", 4, "not defined");
  expectError(write("b.json", "{\n  \"obj\": \"good.obj\",\n  \"objects\": {\n    \"nosuch\": {\"power\": 1}\n  }\n}\n"),
              "b.json", 4, "no face");
  expectError(write("c.json", "{\n  \"obj\": \"good.obj\",\n  \"materials\": {\n    \"light\": {\"power\": 1, \"flux\": 3}\n  }\n}\n"),
              "c.json", 4, "more than one");
  expectError(write("d.json", "{\n  \"obj\": \"good.obj\",\n  \"materials\": {\n    \"light\": {\n      \"reflectance\": 1.0}\n  }\n}\n"),
              "d.json", 5, "[0, 1)");
  expectError(write("e.json", "{\n  \"obj\": \"good.obj\",\n  \"materials\": {\n    \"light\": {\n      \"power\": -1}\n  }\n}\n"),
              "e.json", 5, "negative");
  expectError(write("g.json", "{\n  \"obj\": \"good.obj\",\n  \"materials\": {\n    \"light\": {\n      \"watts\": 1}\n  }\n}\n"),
              "g.json", 5, "unknown key 'watts'");
}

// --- one-sided faces: a room with outward normals is found and named

TEST_F(LoadTest, RoomWithOutwardNormalsIsWarnedAbout) {
  const fs::path box = fs::path(PENUMBRA_SOURCE_DIR) / "tests/data/closed_box";
  Scene inward = loadScene((box / "closed_box.json").string());
  EXPECT_EQ(findWarning(inward, "faces_outward"), nullptr);
  // The same box with every face reversed (the lamp then faces up, out of the box).
  std::ifstream in(box / "closed_box.obj");
  std::string line, obj;
  while (std::getline(in, line)) {
    if (line.rfind("f ", 0) == 0) {
      std::istringstream ss(line.substr(2));
      std::vector<std::string> ids;
      for (std::string t; ss >> t;) ids.push_back(t);
      line = "f";
      for (auto it = ids.rbegin(); it != ids.rend(); ++it) line += " " + *it;
    }
    obj += line + "\n";
  }
  fs::copy_file(box / "closed_box.mtl", m_dir / "closed_box.mtl");
  fs::copy_file(box / "closed_box.json", m_dir / "closed_box.json");
  write("closed_box.obj", obj);
  Scene outward = loadScene((m_dir / "closed_box.json").string());
  const LoadWarning* w = findWarning(outward, "faces_outward");
  ASSERT_NE(w, nullptr);
  EXPECT_NE(w->message.find("camera 'main'"), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("100% of the area"), std::string::npos) << w->message;
}

// --- glTF 2.0 import

TEST_F(LoadTest, GltfMeshesUnderNodeTransformsWithMaterialsAndEmission) {
  // One unit quad in y = 0, counter-clockwise seen from +y (two triangles, 16-bit indices), used twice:
  // node "floor" as is (base colour 0.5), node "lamp" moved up 2 and scaled by (2, -1, 2): a mirroring
  // transform, so the winding is reversed and the lamp faces down; emissive 1 × strength 5.
  std::string bin;
  for (float x : {0.f, 0.f, 0.f, 0.f, 0.f, 1.f, 1.f, 0.f, 1.f, 1.f, 0.f, 0.f}) bin.append(reinterpret_cast<char*>(&x), 4);
  for (uint16_t i : {0, 1, 2, 0, 2, 3}) bin.append(reinterpret_cast<char*>(&i), 2);
  std::ofstream(m_dir / "quad.bin", std::ios::binary) << bin;
  const std::string gltf = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1]}],
  "nodes": [{"name": "floor", "mesh": 0},
            {"name": "lamp", "mesh": 1, "translation": [0, 2, 0], "scale": [2, -1, 2]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]},
             {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 1}]}],
  "materials": [{"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1]}},
                {"name": "light", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]},
                 "emissiveFactor": [1, 1, 1], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 5}}}],
  "extensionsUsed": ["KHR_materials_emissive_strength"],
  "buffers": [{"uri": "quad.bin", "byteLength": 60}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 0, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}]
})";
  Scene s = loadScene(write("two.gltf", gltf));
  ASSERT_EQ(s.polygons.size(), 4u);
  EXPECT_EQ(s.lights, (std::vector<int>{2, 3}));
  double floorArea = 0, lampArea = 0;
  for (int i = 0; i < 4; ++i) {
    const Polygon& p = s.polygons[i];
    (i < 2 ? floorArea : lampArea) += p.area;
    EXPECT_NEAR(p.normal.y, i < 2 ? 1.0 : -1.0, 1e-15) << i;
    EXPECT_EQ(p.object, i < 2 ? "floor" : "lamp");
    for (const Vec3& v : p.vertices) EXPECT_EQ(v.y, i < 2 ? 0.0 : 2.0);
  }
  EXPECT_NEAR(floorArea, 1.0, 1e-15);
  EXPECT_NEAR(lampArea, 4.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.materialOf(0).reflectance.g, 0.5);
  EXPECT_DOUBLE_EQ(s.materialOf(2).emission.b, 5.0);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings[0].text();
  // The same through a scene file, which sets the lamp's power instead: 8 W over 4 m² is 2 W/m².
  Scene j = loadScene(write("two.json", "{\"obj\": \"two.gltf\", \"objects\": {\"lamp\": {\"power\": 8}}}"));
  EXPECT_DOUBLE_EQ(j.materialOf(2).emission.r, 2.0);
  // A broken glTF names the line of its syntax error; an index beyond the vertices is an error.
  expectError(write("bad.gltf", "{\n  \"asset\": {\"version\": \"2.0\"},,\n}\n"), "bad.gltf", 2, "invalid JSON");
  std::string wrong = gltf;
  wrong.replace(wrong.find("\"count\": 6"), 10, "\"count\": 7");
  EXPECT_THROW(loadScene(write("wrong.gltf", wrong)), InputError);
}

TEST_F(LoadTest, GltfCamerasTexturesAndVertexColours) {
  // The unit quad of the test above with UVs u = x / 2, v = z (the left half of a 2 × 1 texture whose left
  // texel is sRGB 188, linear 0.50289, and right texel black) as "floor"; the same quad with COLOR_0
  // (0.5, 0.25, 1) as "wall"; a perspective camera (yfov 0.8 rad, aspect 1.5) at (0.5, 1, 3) looking along −z.
  std::string bin;
  for (float x : {0.f, 0.f, 0.f, 0.f, 0.f, 1.f, 1.f, 0.f, 1.f, 1.f, 0.f, 0.f}) bin.append(reinterpret_cast<char*>(&x), 4);
  for (uint16_t i : {0, 1, 2, 0, 2, 3}) bin.append(reinterpret_cast<char*>(&i), 2);
  for (float x : {0.f, 0.f, 0.f, 1.f, .5f, 1.f, .5f, 0.f}) bin.append(reinterpret_cast<char*>(&x), 4);
  for (int k = 0; k < 4; ++k)
    for (float x : {.5f, .25f, 1.f}) bin.append(reinterpret_cast<char*>(&x), 4);
  std::ofstream(m_dir / "tex.bin", std::ios::binary) << bin;
  const std::string gltf = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [{"name": "floor", "mesh": 0}, {"name": "wall", "mesh": 1, "translation": [0, 1, 0]},
            {"name": "eye", "camera": 0, "translation": [0.5, 1, 3]}],
  "cameras": [{"name": "view", "type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 1.5, "znear": 0.01}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 1, "material": 0}]},
             {"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 3}, "indices": 1, "material": 1}]}],
  "materials": [{"name": "parquet", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "baseColorTexture": {"index": 0}}},
                {"name": "paint", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1]}}],
  "textures": [{"source": 0}],
  "images": [{"uri": "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAIAAAABCAIAAAB7QOjdAAAAD0lEQVR4nGPYs2cPAwMDAAsLAjV9T/1pAAAAAElFTkSuQmCC"}],
  "buffers": [{"uri": "tex.bin", "byteLength": 140}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12},
                  {"buffer": 0, "byteOffset": 60, "byteLength": 32}, {"buffer": 0, "byteOffset": 92, "byteLength": 48}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 0, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
                {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC3"}]
})";
  Scene s = loadScene(write("tex.gltf", gltf));
  ASSERT_EQ(s.polygons.size(), 4u);
  // The texture over the part the UVs cover (the left texel), not the image's mean (half that)
  EXPECT_NEAR(s.materialOf(0).reflectance.r, 0.8 * 0.5028864580325687, 1e-12);
  EXPECT_NEAR(s.materialOf(2).reflectance.r, 0.4, 1e-7);
  EXPECT_NEAR(s.materialOf(2).reflectance.g, 0.2, 1e-7);
  EXPECT_NEAR(s.materialOf(2).reflectance.b, 0.8, 1e-7);
  const LoadWarning* w = findWarning(s, "colour_averaged");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->count, 2);
  ASSERT_EQ(s.cameras.size(), 1u);
  const CameraDesc& c = s.cameras[0];
  EXPECT_EQ(c.name, "view");
  EXPECT_NEAR(c.fovYDeg, 0.8 * 180 / M_PI, 1e-12);
  EXPECT_EQ(c.width, 768);
  EXPECT_EQ(c.height, 512);
  EXPECT_EQ(c.position.x, 0.5);
  EXPECT_EQ(c.position.y, 1.0);
  EXPECT_EQ(c.position.z, 3.0);
  EXPECT_NEAR(c.lookAt.z, 0.5, 1e-12);  // the point of the view axis nearest the centre (0.5, 0.5, 0.5)
  EXPECT_EQ(c.lookAt.x, 0.5);
  EXPECT_NEAR(c.up.y, 1.0, 1e-15);
  // A scene file without cameras keeps the model's; with cameras, its own
  EXPECT_EQ(loadScene(write("tex.json", "{\"obj\": \"tex.gltf\"}")).cameras[0].name, "view");
  EXPECT_EQ(loadScene(write("tex2.json", "{\"obj\": \"tex.gltf\", \"cameras\": [{\"name\": \"mine\", \"position\": [0, 1, 5], "
                                         "\"look_at\": [0, 0, 0]}]}")).cameras[0].name, "mine");
  // An image that cannot be decoded: the factor alone, with a warning
  std::string broken = gltf;
  broken.replace(broken.find("iVBOR"), 5, "AAAAA");
  Scene b = loadScene(write("broken.gltf", broken));
  EXPECT_DOUBLE_EQ(b.materialOf(0).reflectance.r, 0.8);
  EXPECT_NE(findWarning(b, "texture_ignored"), nullptr);
}

// --- the shipped scenes load without warnings

// A unit cube's floor face and a box side standing on it, both offset by noise of 1e-10 (the stress
// corpus's "noise" scenes, issue 11): the loader makes the contact exact.
TEST_F(LoadTest, NearContactsAreSnappedExact) {
  const std::string obj =
      "mtllib m.mtl\n"
      "v 0 0 0\nv 4 0 0\nv 4 0 4\nv 0 0 4\n"                                  // floor, y = 0
      "v 1 1.0000000001 1.0000000003\nv 2 1.0000000001 1.0000000003\n"      // box side's top edge
      "v 2 0.0000000001 1.0000000003\nv 1 0.0000000001 1.0000000003\n"      // its bottom, 1e-10 above
      "v 0 3 2\nv 1 3 2\nv 1 3 3\nv 0 3 3\n"                                  // light
      "usemtl white\nf 1 4 3 2\nf 5 6 7 8\nusemtl light\nf 9 10 11 12\n";
  Scene s = loadScene(write("contact.obj", obj));
  ASSERT_EQ(s.polygons.size(), 3u);
  // The side's bottom vertices are on the floor's plane exactly (the floor's y = 0 is held by more
  // vertices than 1e-10); its top edge, far from every other y, is kept as written.
  EXPECT_EQ(s.polygons[1].vertices[2].y, 0.0);
  EXPECT_EQ(s.polygons[1].vertices[3].y, 0.0);
  EXPECT_EQ(s.polygons[1].vertices[0].y, 1.0000000001);
  EXPECT_EQ(s.polygons[1].vertices[0].z, 1.0000000003);  // z: no other coordinate within the snap distance
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].kind, "snapped_coordinates");
  EXPECT_EQ(s.warnings[0].count, 2);  // the two bottom vertices, moved by 1e-10 each
  // The side is still a planar quad of its old area to rounding (1 × 1 - 1e-10).
  EXPECT_NEAR(s.polygons[1].area, 1.0000000001, 1e-15);
  EXPECT_NEAR(planarityDeviation(s.polygons[1].vertices), 0, 1e-15);
  // --snap 0 keeps the input as written.
  LoadOptions off;
  off.snap = 0;
  Scene raw = loadScene(write("contact.obj", obj), off);
  EXPECT_EQ(raw.polygons[1].vertices[2].y, 0.0000000001);
  EXPECT_TRUE(raw.warnings.empty());
}

TEST(Snap, RunsWiderThanFourSnapDistancesAndFarCoordinatesAreLeftAlone) {
  // Diagonal 10·√3 ≈ 17.3: snap distance 1.73e-5 at 1e-6. x = 5, 5 + 1e-5, 5 + 2e-5, …, 5 + 1e-4: a chain
  // of steps under the snap distance but 1e-4 wide (> 4 × 1.73e-5): no one value stands for it.
  std::vector<Polygon> ps;
  auto tri = [&](Vec3 a, Vec3 b, Vec3 c) {
    Polygon p;
    p.vertices = {a, b, c};
    p.normal = normalize(newellNormal(p.vertices));
    p.area = polygonArea(p.vertices);
    ps.push_back(p);
  };
  tri({0, 0, 0}, {10, 0, 0}, {10, 10, 10});
  for (int k = 0; k <= 10; ++k) tri({5 + 1e-5 * k, 1, 1}, {5 + 1e-5 * k, 2, 1}, {5 + 1e-5 * k, 1, 2});
  tri({7, 3, 3}, {7.0001, 4, 3}, {7, 3, 4});  // 1e-4 apart: farther than the snap distance
  const std::vector<Polygon> before = ps;
  const detail::SnapReport r = detail::snapCoordinates(ps, 1e-6);
  EXPECT_NEAR(r.distance, 1e-6 * std::sqrt(300.0), 1e-18);
  EXPECT_EQ(r.ambiguousRuns, 1);
  EXPECT_EQ(r.movedVertices, 0);
  for (size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(ps[i].vertices, before[i].vertices);
}

TEST(Snap, TiltedFaceThatWouldBendKeepsItsCoordinates) {
  // A tilted quad (plane x + z = 4) whose corner x = 3 + 1e-9 lies 1e-9 from another polygon's x = 3
  // (the quad's other corners are farther than the snap distance, 8.5e-6, from it): snapping that one
  // vertex would bend the quad out of its plane by ~5e-10, so the quad keeps its input; the triangle is
  // not moved either (its 3 is the value most vertices hold).
  std::vector<Polygon> ps(2);
  ps[0].vertices = {{3 + 1e-9, 0, 1 - 1e-9}, {4, 0, 0}, {4, 1, 0}, {3 + 3e-5, 1, 1 - 3e-5}};
  ps[1].vertices = {{3, 5, 5}, {3, 6, 5}, {3, 5, 6}};
  for (Polygon& p : ps) p.normal = normalize(newellNormal(p.vertices)), p.area = polygonArea(p.vertices);
  const std::vector<Polygon> before = ps;
  const detail::SnapReport r = detail::snapCoordinates(ps, 1e-6);
  EXPECT_EQ(r.keptPolygons, 1);
  EXPECT_EQ(r.movedVertices, 0);
  EXPECT_EQ(ps[0].vertices, before[0].vertices);
  EXPECT_EQ(ps[1].vertices, before[1].vertices);
}

TEST(ShippedScenes, LoadCleanly) {
  const fs::path scenes = fs::path(PENUMBRA_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scenes)) {
    if (!entry.is_directory() || entry.path().filename() == "bad") continue;
    const fs::path json = entry.path() / (entry.path().filename().string() + ".json");
    if (!fs::exists(json)) continue;
    SCOPED_TRACE(json.string());
    Scene s = loadScene(json.string());
    EXPECT_FALSE(s.lights.empty());
    EXPECT_TRUE(s.warnings.empty());
    ++count;
  }
  EXPECT_GE(count, 6);  // cornell_box, desk_chair, books, occluder, parallel_squares, perpendicular_squares
}

TEST(ShippedScenes, PaperScenesHaveThePapersSize) {
  // The paper: Desk+Chair 133 polygons / 268 distinct edges, Books 241 / 484.
  const fs::path scenes = fs::path(PENUMBRA_SOURCE_DIR) / "scenes";
  Scene desk = loadScene((scenes / "desk_chair/desk_chair.json").string());
  EXPECT_NEAR(static_cast<double>(desk.polygons.size()), 133, 15);
  EXPECT_NEAR(desk.distinctEdgeCount(), 268, 30);
  Scene books = loadScene((scenes / "books/books.json").string());
  EXPECT_NEAR(static_cast<double>(books.polygons.size()), 241, 25);
  EXPECT_NEAR(books.distinctEdgeCount(), 484, 50);
}

}  // namespace
