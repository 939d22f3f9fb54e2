// Loader tests: good files load with the right content; every bad case raises InputError naming the
// right file and line. Inputs are written to a fresh temporary folder so each line number is known here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scene/scene.h"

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
  void expectError(const std::string& path, const std::string& file, int line, const std::string& fragment) {
    try {
      loadScene(path);
      FAIL() << "no InputError for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(fs::path(e.file()).filename().string(), file) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
    }
  }

  fs::path m_dir;
};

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
                            "  \"solver\": {\"bf_eps\": 0.01, \"min_area\": 0.001, \"rays\": 9}\n"
                            "}\n"));
  EXPECT_EQ(s.name, "scene");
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

TEST_F(LoadTest, NonPlanarFace) {
  expectError(write("bad.obj", "# quad with a lifted corner\nv 0 0 0\nv 1 0 0\nv 1 0.01 1\nv 0 0 1\n\nf 1 4 3 2\n"),
              "bad.obj", 7, "not planar");
}

TEST_F(LoadTest, SlightlyNonPlanarWithinToleranceIsAccepted) {
  // 1e-9 off over a unit quad: far below the 1e-6 relative tolerance.
  EXPECT_NO_THROW(loadScene(write("ok.obj", "v 0 0 0\nv 1 0 0\nv 1 1e-9 1\nv 0 0 1\nf 1 4 3 2\n")));
}

TEST_F(LoadTest, ZeroAreaFace) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\n# collinear\nf 1 2 3\n"), "bad.obj", 5, "zero area");
}

TEST_F(LoadTest, RepeatedVertexIndex) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 2 3\n"), "bad.obj", 5, "repeats a vertex");
}

TEST_F(LoadTest, RepeatedVertexPosition) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 1 0 0\nf 1 2 3 4\n"), "bad.obj", 5, "repeats a vertex");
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

TEST_F(LoadTest, FaceWithTwoVertices) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), "bad.obj", 3, "at least three");
}

TEST_F(LoadTest, VertexIndexOutOfRange) {
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 2 7\n"), "bad.obj", 4, "does not exist");
}

TEST_F(LoadTest, ReflectanceOfOneIsRejectedInTheMtl) {
  write("k.mtl", "newmtl a\n# too bright\nKd 1.0 0.5 0.5\n");
  expectError(write("bad.obj", "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl a\nf 1 3 2\n"), "k.mtl", 3, "Kd");
}

TEST_F(LoadTest, NegativeEmission) {
  write("k.mtl", "newmtl a\nKd 0.5 0.5 0.5\nKe 1 -1 1\n");
  expectError(write("bad.obj", "mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl a\nf 1 3 2\n"), "k.mtl", 3, "negative");
}

TEST_F(LoadTest, MissingMaterialLibrary) {
  expectError(write("bad.obj", "# no such library\nmtllib nothere.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 3 2\n"),
              "bad.obj", 2, "not found");
}

TEST_F(LoadTest, UnknownMaterial) {
  expectError(write("bad.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nusemtl nosuch\nf 1 3 2\n"), "bad.obj", 5,
              "not defined");
}

TEST_F(LoadTest, SelfIntersectingFace) {
  // A bow tie: non-convex and not simple.
  expectError(write("bad.obj", "v 0 0 0\nv 1 0 1\nv 1 0 0\nv 0 0 1\nf 1 2 3 4\n"), "bad.obj", 5, "");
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

TEST_F(LoadTest, ErrorInObjNamedByJsonNamesTheObj) {
  write("bad.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expectError(write("s.json", "{\"obj\": \"bad.obj\"}\n"), "bad.obj", 4, "zero area");
}

TEST_F(LoadTest, MissingFile) { expectError((m_dir / "none.json").string(), "none.json", 0, "no such file"); }

// --- the shipped scenes load without warnings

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
