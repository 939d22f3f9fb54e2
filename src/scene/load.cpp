// Scene loading: OBJ/MTL through tinyobjloader, JSON scene files through nlohmann-json, and the
// validation that gives every bad input one message naming its file and line.
//
// tinyobjloader reports neither line numbers nor bad numbers (it reads "nan" as 0), so a light pre-scan
// of the OBJ and MTL text records the line of every `v`, `f`, `mtllib`, `usemtl`, `newmtl`, `Kd` and `Ke`
// statement and checks the numbers itself; tinyobjloader does the parsing proper. The JSON scanner below
// does the same for JSON keys, which nlohmann-json does not locate.
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"
#include "scene/scene.h"

namespace fs = std::filesystem;

namespace penumbra {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      if (!cur.empty() && cur.back() == '\r') cur.pop_back();
      lines.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream ss(line);
  std::string t;
  while (ss >> t) {
    if (t[0] == '#') break;
    out.push_back(t);
  }
  return out;
}

/// Parses a whole token as a double; nullopt if it is not a number at all.
std::optional<double> parseNumber(const std::string& t) {
  const char* begin = t.c_str();
  char* end = nullptr;
  double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0') return std::nullopt;
  return v;
}

// ---------------------------------------------------------------------------------------------------
// OBJ / MTL pre-scan: line numbers and number checks

struct ObjIndex {
  std::vector<int> vertexLines;  ///< line of the k-th `v`
  std::vector<int> faceLines;    ///< line of the k-th `f`
  std::vector<std::pair<int, std::string>> usemtl;  ///< (line, name)
  std::vector<std::pair<int, std::string>> mtllib;  ///< (line, file)
};

ObjIndex scanObj(const std::string& path, const std::string& text) {
  ObjIndex idx;
  std::vector<std::string> lines = splitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int lineNo = static_cast<int>(i) + 1;
    std::vector<std::string> t = tokens(lines[i]);
    if (t.empty()) continue;
    if (t[0] == "v") {
      if (t.size() < 4) throw InputError(path, lineNo, "vertex needs three coordinates");
      for (int k = 1; k <= 3; ++k) {
        std::optional<double> x = parseNumber(t[k]);
        if (!x) throw InputError(path, lineNo, "vertex coordinate '" + t[k] + "' is not a number");
        if (!std::isfinite(*x)) throw InputError(path, lineNo, "vertex coordinate '" + t[k] + "' is not finite");
      }
      idx.vertexLines.push_back(lineNo);
    } else if (t[0] == "f") {
      if (t.size() < 4) throw InputError(path, lineNo, "face needs at least three vertices");
      if (t.size() - 1 > 255) throw InputError(path, lineNo, "face has more than 255 vertices");
      idx.faceLines.push_back(lineNo);
    } else if (t[0] == "usemtl") {
      idx.usemtl.emplace_back(lineNo, t.size() > 1 ? t[1] : "");
    } else if (t[0] == "mtllib") {
      for (size_t k = 1; k < t.size(); ++k) idx.mtllib.emplace_back(lineNo, t[k]);
    }
  }
  return idx;
}

struct MtlLines {
  int newmtl = 0, kd = 0, ke = 0;
};

/// Checks Kd and Ke of every material in an MTL file and records their lines, by material name.
std::map<std::string, MtlLines> scanMtl(const std::string& path) {
  std::map<std::string, MtlLines> out;
  std::vector<std::string> lines = splitLines(readFile(path));
  std::string current;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int lineNo = static_cast<int>(i) + 1;
    std::vector<std::string> t = tokens(lines[i]);
    if (t.empty()) continue;
    if (t[0] == "newmtl") {
      if (t.size() < 2) throw InputError(path, lineNo, "newmtl without a name");
      current = t[1];
      out[current].newmtl = lineNo;
    } else if (t[0] == "Kd" || t[0] == "Ke") {
      if (current.empty()) throw InputError(path, lineNo, t[0] + " before any newmtl");
      if (t.size() != 4) throw InputError(path, lineNo, t[0] + " needs three values (r g b)");
      for (int k = 1; k <= 3; ++k) {
        std::optional<double> x = parseNumber(t[k]);
        if (!x || !std::isfinite(*x)) throw InputError(path, lineNo, t[0] + " value '" + t[k] + "' is not a finite number");
        if (t[0] == "Kd" && (*x < 0 || *x >= 1))
          throw InputError(path, lineNo, "Kd value " + t[k] + " outside [0, 1): a diffuse reflectance must be below 1");
        if (t[0] == "Ke" && *x < 0) throw InputError(path, lineNo, "Ke value " + t[k] + " is negative");
      }
      (t[0] == "Kd" ? out[current].kd : out[current].ke) = lineNo;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Polygon validation

/// Validates one OBJ face and appends the polygon(s) it becomes: itself if convex, else its triangles.
void addFace(const std::string& path, int line, std::vector<Vec3> v, int material, const std::string& object,
             std::vector<Polygon>& out) {
  const double diameter = polygonDiameter(v);
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = i + 1; j < v.size(); ++j)
      if (v[i] == v[j])
        throw InputError(path, line, "face repeats a vertex (positions " + std::to_string(i + 1) + " and " +
                                         std::to_string(j + 1) + " coincide)");
  const double area = polygonArea(v);
  if (!(area > tol::kDegenerateArea * diameter * diameter))
    throw InputError(path, line, "face has zero area");
  const double deviation = planarityDeviation(v);
  if (deviation > tol::kPlanarity * diameter) {
    std::ostringstream msg;
    msg << "face is not planar: a vertex lies " << deviation << " from its plane (" << deviation / diameter
        << " of the face size; tolerance " << tol::kPlanarity << ")";
    throw InputError(path, line, msg.str());
  }
  const Vec3 normal = normalize(newellNormal(v));
  auto push = [&](std::vector<Vec3> verts) {
    Polygon p;
    p.area = polygonArea(verts);
    p.vertices = std::move(verts);
    p.normal = normal;
    p.material = material;
    p.object = object;
    p.sourceLine = line;
    out.push_back(std::move(p));
  };
  if (v.size() == 3 || isConvex(v)) {
    push(std::move(v));
    return;
  }
  // Non-convex: triangulate (ear clipping), keeping the face's orientation.
  std::optional<std::vector<std::array<int, 3>>> tris = triangulatePolygon(v);
  if (!tris) throw InputError(path, line, "non-convex face is not a simple polygon (self-intersecting?)");
  for (const auto& t : *tris) {
    std::vector<Vec3> tri{v[t[0]], v[t[1]], v[t[2]]};
    if (polygonArea(tri) > tol::kDegenerateArea * diameter * diameter) push(std::move(tri));
  }
}

Scene loadObj(const std::string& path) {
  Scene scene;
  scene.path = path;
  scene.name = fs::path(path).stem().string();
  const std::string text = readFile(path);
  ObjIndex index = scanObj(path, text);
  const fs::path dir = fs::path(path).parent_path();

  // Check material libraries exist and their numbers before tinyobjloader reads them.
  std::map<std::string, MtlLines> mtlLines;
  for (const auto& [line, file] : index.mtllib) {
    fs::path mtl = dir / file;
    if (!fs::exists(mtl)) throw InputError(path, line, "material library '" + file + "' not found");
    std::map<std::string, MtlLines> m = scanMtl(mtl.string());
    mtlLines.insert(m.begin(), m.end());
  }
  for (const auto& [line, name] : index.usemtl)
    if (!mtlLines.count(name)) throw InputError(path, line, "material '" + name + "' is not defined in any mtllib");

  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;
  config.mtl_search_path = dir.string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
    throw InputError(path, 0, "cannot parse OBJ: " + err);
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const std::vector<tinyobj::material_t>& mats = reader.GetMaterials();
  PENUMBRA_CHECK(attrib.vertices.size() == 3 * index.vertexLines.size(),
                 "OBJ pre-scan and tinyobjloader disagree on the vertex count");

  // Materials: ours are Kd and Ke; a default grey for faces without one.
  for (const tinyobj::material_t& m : mats)
    scene.materials.push_back({m.name, Rgb(m.diffuse[0], m.diffuse[1], m.diffuse[2]),
                               Rgb(m.emission[0], m.emission[1], m.emission[2])});
  int defaultMaterial = -1;

  // Faces, in file order; the k-th face is the k-th `f` line.
  size_t faceCounter = 0;
  int facesWithoutMaterial = 0;
  const int vertexCount = static_cast<int>(index.vertexLines.size());
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++faceCounter) {
      PENUMBRA_CHECK(faceCounter < index.faceLines.size(), "OBJ pre-scan found fewer faces than tinyobjloader");
      const int line = index.faceLines[faceCounter];
      const size_t n = shape.mesh.num_face_vertices[f];
      std::vector<Vec3> v;
      for (size_t k = 0; k < n; ++k) {
        const int vi = shape.mesh.indices[offset + k].vertex_index;
        if (vi < 0 || vi >= vertexCount) throw InputError(path, line, "face refers to a vertex that does not exist");
        v.push_back({attrib.vertices[3 * vi], attrib.vertices[3 * vi + 1], attrib.vertices[3 * vi + 2]});
      }
      offset += n;
      int material = shape.mesh.material_ids[f];
      if (material < 0) {
        if (defaultMaterial < 0) {
          defaultMaterial = static_cast<int>(scene.materials.size());
          scene.materials.push_back({"(default grey)", Rgb(0.5), Rgb(0.0)});
        }
        material = defaultMaterial;
        ++facesWithoutMaterial;
      }
      addFace(path, line, std::move(v), material, shape.name, scene.polygons);
    }
  }
  PENUMBRA_CHECK(faceCounter == index.faceLines.size(), "OBJ pre-scan found more faces than tinyobjloader");
  if (facesWithoutMaterial > 0)
    scene.warnings.push_back(std::to_string(facesWithoutMaterial) + " faces have no material: grey Kd 0.5 used");
  if (scene.polygons.empty()) throw InputError(path, 0, "the OBJ file has no faces");

  for (int i = 0; i < static_cast<int>(scene.polygons.size()); ++i)
    if (scene.isLight(i)) scene.lights.push_back(i);
  if (scene.lights.empty()) scene.warnings.push_back("no light source (no material with Ke > 0)");
  return scene;
}

// ---------------------------------------------------------------------------------------------------
// JSON scene files

/// Maps the JSON pointer of every object key ("/cameras/0/fov_y_deg") to the 1-based line of the key.
/// A small scanner over the text; it assumes the text already parsed as JSON.
std::map<std::string, int> jsonKeyLines(const std::string& text) {
  struct Frame {
    bool isObject;
    std::string path;
    int index = 0;           // arrays: index of the next element
    std::string pendingKey;  // objects: last key read
    bool expectKey = true;
  };
  std::map<std::string, int> lines;
  std::vector<Frame> stack;
  int line = 1;
  auto escape = [](std::string s) {
    std::string out;
    for (char c : s) out += c == '~' ? "~0" : (c == '/' ? "~1" : std::string(1, c));
    return out;
  };
  auto childPath = [&]() -> std::string {
    Frame& f = stack.back();
    return f.isObject ? f.path + "/" + escape(f.pendingKey) : f.path + "/" + std::to_string(f.index);
  };
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '\n') ++line;
    else if (c == '"') {
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
        if (i < text.size()) s.push_back(text[i]);
      }
      if (!stack.empty() && stack.back().isObject && stack.back().expectKey) {
        stack.back().pendingKey = s;
        stack.back().expectKey = false;
        lines[childPath()] = line;
      }
    } else if (c == '{' || c == '[') {
      std::string p = stack.empty() ? "" : childPath();
      stack.push_back(Frame{c == '{', p, 0, "", true});
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == ',') {
      if (!stack.empty()) {
        if (stack.back().isObject) stack.back().expectKey = true;
        else ++stack.back().index;
      }
    }
  }
  return lines;
}

class JsonReader {
 public:
  JsonReader(std::string path, const std::string& text) : m_path(std::move(path)), m_lines(jsonKeyLines(text)) {}

  int lineOf(const std::string& pointer) const {
    auto it = m_lines.find(pointer);
    return it == m_lines.end() ? 0 : it->second;
  }
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw InputError(m_path, lineOf(pointer), message);
  }
  void allowOnly(const nlohmann::json& obj, const std::string& pointer, const std::set<std::string>& keys) const {
    if (!obj.is_object()) fail(pointer, "'" + pointer + "' must be an object");
    for (const auto& [key, value] : obj.items())
      if (!keys.count(key)) {
        std::string allowed;
        for (const std::string& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
        fail(pointer + "/" + key, "unknown key '" + key + "' (allowed: " + allowed + ")");
      }
  }
  double number(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_number()) fail(pointer, "'" + pointer + "' must be a number");
    double x = v.get<double>();
    if (!std::isfinite(x)) fail(pointer, "'" + pointer + "' must be finite");
    return x;
  }
  int integer(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_number_integer()) fail(pointer, "'" + pointer + "' must be an integer");
    return v.get<int>();
  }
  Vec3 vec3(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_array() || v.size() != 3) fail(pointer, "'" + pointer + "' must be an array of three numbers");
    return {number(v[0], pointer), number(v[1], pointer), number(v[2], pointer)};
  }
  std::string string(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_string()) fail(pointer, "'" + pointer + "' must be a string");
    return v.get<std::string>();
  }

 private:
  std::string m_path;
  std::map<std::string, int> m_lines;
};

CameraDesc readCamera(const JsonReader& r, const nlohmann::json& j, const std::string& p) {
  r.allowOnly(j, p, {"name", "position", "look_at", "up", "fov_y_deg", "width", "height"});
  CameraDesc cam;
  if (j.contains("name")) cam.name = r.string(j["name"], p + "/name");
  if (!j.contains("position")) r.fail(p, "camera needs 'position'");
  if (!j.contains("look_at")) r.fail(p, "camera needs 'look_at'");
  cam.position = r.vec3(j["position"], p + "/position");
  cam.lookAt = r.vec3(j["look_at"], p + "/look_at");
  if (j.contains("up")) cam.up = r.vec3(j["up"], p + "/up");
  if (j.contains("fov_y_deg")) cam.fovYDeg = r.number(j["fov_y_deg"], p + "/fov_y_deg");
  if (j.contains("width")) cam.width = r.integer(j["width"], p + "/width");
  if (j.contains("height")) cam.height = r.integer(j["height"], p + "/height");
  // Checks: a usable frame and image
  Vec3 view = cam.lookAt - cam.position;
  if (length(view) == 0) r.fail(p + "/look_at", "camera 'look_at' equals its 'position'");
  if (length(cross(normalize(view), cam.up)) < 1e-6 * length(cam.up) || length(cam.up) == 0)
    r.fail(p + "/up", "camera 'up' is zero or parallel to the viewing direction");
  if (!(cam.fovYDeg > 0 && cam.fovYDeg < 180)) r.fail(p + "/fov_y_deg", "'fov_y_deg' must be in (0, 180)");
  if (cam.width < 1 || cam.width > 16384) r.fail(p + "/width", "'width' must be in [1, 16384]");
  if (cam.height < 1 || cam.height > 16384) r.fail(p + "/height", "'height' must be in [1, 16384]");
  return cam;
}

Scene loadJson(const std::string& path) {
  const std::string text = readFile(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Line of the byte where parsing stopped.
    int line = 1;
    for (size_t i = 0; i < std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size()); ++i)
      if (text[i] == '\n') ++line;
    std::string what = e.what();
    size_t pos = what.find("syntax error");
    throw InputError(path, line, "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  }
  JsonReader r(path, text);
  r.allowOnly(j, "", {"description", "obj", "cameras", "exposure", "solver"});
  if (!j.contains("obj")) throw InputError(path, 0, "scene file needs 'obj' (the OBJ file, relative to the scene file)");
  if (j.contains("description")) r.string(j["description"], "/description");
  const std::string objName = r.string(j["obj"], "/obj");
  const fs::path objPath = fs::path(path).parent_path() / objName;
  if (!fs::exists(objPath)) r.fail("/obj", "OBJ file '" + objName + "' not found");

  // Read and check everything in the JSON before the (slower) OBJ, so that errors come in file order.
  std::vector<CameraDesc> cameras;
  if (j.contains("cameras")) {
    if (!j["cameras"].is_array()) r.fail("/cameras", "'cameras' must be an array");
    std::set<std::string> names;
    for (size_t i = 0; i < j["cameras"].size(); ++i) {
      std::string p = "/cameras/" + std::to_string(i);
      CameraDesc cam = readCamera(r, j["cameras"][i], p);
      if (!names.insert(cam.name).second) r.fail(p + "/name", "two cameras are named '" + cam.name + "'");
      cameras.push_back(cam);
    }
  }
  double exposure = 0;
  if (j.contains("exposure")) exposure = r.number(j["exposure"], "/exposure");
  SolverDefaults solver;
  if (j.contains("solver")) {
    const nlohmann::json& s = j["solver"];
    r.allowOnly(s, "/solver", {"bf_eps", "min_area", "rays", "max_iterations", "tolerance"});
    auto positive = [&](const char* key) -> std::optional<double> {
      if (!s.contains(key)) return std::nullopt;
      std::string p = std::string("/solver/") + key;
      double v = r.number(s[key], p);
      if (!(v > 0)) r.fail(p, std::string("'") + key + "' must be positive");
      return v;
    };
    auto atLeastOne = [&](const char* key) -> std::optional<int> {
      if (!s.contains(key)) return std::nullopt;
      std::string p = std::string("/solver/") + key;
      int v = r.integer(s[key], p);
      if (v < 1) r.fail(p, std::string("'") + key + "' must be at least 1");
      return v;
    };
    solver.bfEps = positive("bf_eps");
    solver.minArea = positive("min_area");
    solver.tolerance = positive("tolerance");
    if (solver.tolerance && *solver.tolerance >= 1) r.fail("/solver/tolerance", "'tolerance' must be below 1");
    solver.rays = atLeastOne("rays");
    solver.maxIterations = atLeastOne("max_iterations");
  }

  Scene scene = loadObj(objPath.string());
  scene.path = path;
  scene.name = fs::path(path).stem().string();
  scene.cameras = cameras.empty() ? std::vector<CameraDesc>{defaultCamera(scene)} : cameras;
  scene.exposure = exposure;
  scene.solver = solver;
  return scene;
}

}  // namespace

CameraDesc defaultCamera(const Scene& scene) {
  // Look along +z at the centre of the bounding box, far enough back that its bounding sphere fits.
  Bounds3 b = scene.bounds();
  CameraDesc cam;
  cam.name = "default";
  cam.fovYDeg = 45;
  const double radius = 0.5 * length(b.diagonal());
  const double dist = radius / std::sin(0.5 * cam.fovYDeg * M_PI / 180.0);
  cam.lookAt = b.center();
  cam.position = b.center() - Vec3{0, 0, dist};
  cam.up = {0, 1, 0};
  return cam;
}

Scene loadScene(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path, 0, "no such file");
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".json") return loadJson(path);
  if (ext == ".obj") {
    Scene s = loadObj(path);
    s.cameras = {defaultCamera(s)};
    return s;
  }
  throw InputError(path, 0, "unknown scene file type '" + ext + "' (expected .json or .obj)");
}

}  // namespace penumbra
