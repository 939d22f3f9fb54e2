// Scene loading: JSON scene files through nlohmann-json, OBJ/MTL through our reader (obj_load.cpp), and
// the validation that gives every bad input one message naming its file and line. The JSON scanner below
// locates JSON keys, which nlohmann-json does not.

#include <algorithm>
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
#include "scene/load_text.h"
#include "scene/scene.h"
#include "scene/snap.h"

namespace fs = std::filesystem;

namespace penumbra {
namespace {

using detail::WarningSink;

/// Deepest nesting of arrays and objects a scene file may have (ours need 4); checked on the text
/// before parsing, so that a hostile file costs neither time nor memory.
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
  /// A number of magnitude at most `limit` (an absurd magnitude is an error, not a NaN later).
  double bounded(const nlohmann::json& v, const std::string& pointer, double limit) const {
    double x = number(v, pointer);
    if (std::fabs(x) > limit) {
      std::ostringstream s;
      s << "'" << pointer << "' is " << x << ", beyond ±" << limit;
      fail(pointer, s.str());
    }
    return x;
  }
  int integer(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_number_integer()) fail(pointer, "'" + pointer + "' must be an integer");
    // Range first: get<int> of a larger integer wraps.
    if (v.is_number_unsigned() ? v.get<uint64_t>() > static_cast<uint64_t>(INT32_MAX)
                               : (v.get<int64_t>() > INT32_MAX || v.get<int64_t>() < INT32_MIN))
      fail(pointer, "'" + pointer + "' is out of range");
    return v.get<int>();
  }
  Vec3 vec3(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_array() || v.size() != 3) fail(pointer, "'" + pointer + "' must be an array of three numbers");
    return {bounded(v[0], pointer, kMaxCoordinate), bounded(v[1], pointer, kMaxCoordinate),
            bounded(v[2], pointer, kMaxCoordinate)};
  }
  std::string string(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_string()) fail(pointer, "'" + pointer + "' must be a string");
    return v.get<std::string>();
  }
  bool boolean(const nlohmann::json& v, const std::string& pointer) const {
    if (!v.is_boolean()) fail(pointer, "'" + pointer + "' must be true or false");
    return v.get<bool>();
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

/// A scene file's change to a material or to the materials of an OBJ object: reflectance, emission.
struct MaterialOverride {
  std::string pointer;  ///< "/materials/<name>" or "/objects/<name>"
  std::string name;
  std::optional<Rgb> reflectance;
  std::optional<bool> twoSided;
  enum class Emission { kNone, kRadiosity, kPower, kFlux } emission = Emission::kNone;
  Rgb radiosity;        ///< kRadiosity: W/m²
  double amount = 0;    ///< kPower: W; kFlux: lm
  double efficacy = kDefaultLuminousEfficacy;  ///< kFlux: lm/W
  Rgb colour{1, 1, 1};  ///< kPower/kFlux: relative spectrum, normalised to luminance 1
};

/// A colour: one number (grey) or [r, g, b], each in [lo, hi].
Rgb readColour(const JsonReader& r, const nlohmann::json& v, const std::string& p, double lo, double hi,
               bool hiExclusive) {
  Rgb c;
  if (v.is_number()) {
    c = Rgb(r.number(v, p));
  } else {
    const Vec3 x = r.vec3(v, p);
    c = Rgb(x.x, x.y, x.z);
  }
  for (int k = 0; k < 3; ++k)
    if (c[k] < lo || (hiExclusive ? c[k] >= hi : c[k] > hi)) {
      std::ostringstream s;
      s << "'" << p << "' must be in [" << lo << ", " << hi << (hiExclusive ? ")" : "]");
      r.fail(p, s.str());
    }
  return c;
}

MaterialOverride readOverride(const JsonReader& r, const nlohmann::json& j, const std::string& p,
                              const std::string& name) {
  r.allowOnly(j, p, {"reflectance", "radiosity", "power", "flux", "efficacy", "colour", "color", "two_sided"});
  MaterialOverride o;
  o.pointer = p;
  o.name = name;
  if (j.contains("reflectance")) o.reflectance = readColour(r, j["reflectance"], p + "/reflectance", 0, 1, true);
  if (j.contains("two_sided")) o.twoSided = r.boolean(j["two_sided"], p + "/two_sided");
  int kinds = 0;
  if (j.contains("radiosity")) {
    o.emission = MaterialOverride::Emission::kRadiosity;
    o.radiosity = readColour(r, j["radiosity"], p + "/radiosity", 0, kMaxEmission, false);
    ++kinds;
  }
  auto positive = [&](const char* key, double limit) {
    const std::string q = p + "/" + key;
    const double x = r.bounded(j[key], q, limit);
    if (!(x >= 0)) r.fail(q, "'" + q + "' must not be negative");
    return x;
  };
  if (j.contains("power")) {
    o.emission = MaterialOverride::Emission::kPower;
    o.amount = positive("power", 1e15);
    ++kinds;
  }
  if (j.contains("flux")) {
    o.emission = MaterialOverride::Emission::kFlux;
    o.amount = positive("flux", 1e17);
    ++kinds;
  }
  if (kinds > 1) r.fail(p, "'" + p + "' gives more than one of radiosity, power and flux");
  if (j.contains("efficacy")) {
    if (o.emission != MaterialOverride::Emission::kFlux) r.fail(p + "/efficacy", "'efficacy' applies to 'flux' only");
    o.efficacy = positive("efficacy", 683);
    if (!(o.efficacy > 0)) r.fail(p + "/efficacy", "'efficacy' must be positive (lm/W, at most 683)");
  }
  for (const char* key : {"colour", "color"})
    if (j.contains(key)) {
      const std::string q = p + "/" + key;
      if (o.emission != MaterialOverride::Emission::kPower && o.emission != MaterialOverride::Emission::kFlux)
        r.fail(q, "'" + std::string(key) + "' applies to 'power' and 'flux' only");
      o.colour = readColour(r, j[key], q, 0, 1e6, false);
      const double y = 0.2126 * o.colour.r + 0.7152 * o.colour.g + 0.0722 * o.colour.b;
      if (!(y > 0)) r.fail(q, "'" + q + "' has zero luminance");
      o.colour = o.colour / y;
    }
  return o;
}

/// Applies an override to material m; `area` is the one-sided area the emitted power is spread over (m²),
/// doubled when m is two-sided (both sides emit).
void applyOverride(const JsonReader& r, const MaterialOverride& o, Material& m, double area) {
  if (o.reflectance) m.reflectance = *o.reflectance;
  if (o.twoSided) m.twoSided = *o.twoSided;
  if (m.twoSided) area *= 2;
  switch (o.emission) {
    case MaterialOverride::Emission::kNone: break;
    case MaterialOverride::Emission::kRadiosity: m.emission = o.radiosity; break;
    case MaterialOverride::Emission::kPower:
    case MaterialOverride::Emission::kFlux: {
      if (!(area > 0)) r.fail(o.pointer, "'" + o.name + "' has no faces to spread its power over");
      const double watts = o.emission == MaterialOverride::Emission::kPower ? o.amount : o.amount / o.efficacy;
      m.emission = o.colour * (watts / area);
      if (m.emission.maxComponent() > kMaxEmission)
        r.fail(o.pointer, "'" + o.name + "' would emit more than 1e12 W/m² (power over a tiny area)");
      break;
    }
  }
}

/// The model a scene names, by extension: OBJ or glTF.
Scene loadModel(const std::string& path, const LoadOptions& options, WarningSink& warnings) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".gltf" || ext == ".glb") return detail::loadGltf(path, options, warnings);
  return detail::loadObj(path, options, warnings);
}

Scene loadJson(const std::string& path, const LoadOptions& options, WarningSink& warnings) {
  const std::string text = detail::readText(path);
  detail::checkJsonDepth(path, text);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Line of the byte where parsing stopped.
    const int line = detail::lineOfByte(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string what = e.what();
    size_t pos = what.find("syntax error");
    throw InputError(path, line, "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::exception& e) {
    // A number beyond double range ("number overflow parsing '1e400'"): nlohmann gives no position, so
    // find the quoted token in the text.
    std::string what = e.what();
    size_t q1 = what.find('\''), q2 = what.rfind('\'');
    int line = 0;
    if (q1 != std::string::npos && q2 > q1) {
      size_t at = text.find(what.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) line = detail::lineOfByte(text, at);
    }
    size_t pos = what.find("] ");
    throw InputError(path, line, "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
  JsonReader r(path, text);
  r.allowOnly(j, "", {"description", "obj", "cameras", "exposure", "solver", "materials", "objects", "two_sided"});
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
  if (j.contains("exposure")) exposure = r.bounded(j["exposure"], "/exposure", 64);
  const bool twoSided = j.contains("two_sided") && r.boolean(j["two_sided"], "/two_sided");
  SolverDefaults solver;
  if (j.contains("solver")) {
    const nlohmann::json& s = j["solver"];
    r.allowOnly(s, "/solver", {"bf_eps", "src_eps", "min_area", "rays", "max_iterations", "tolerance"});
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
    solver.srcEps = positive("src_eps");
    if (solver.srcEps && *solver.srcEps >= 1) r.fail("/solver/src_eps", "'src_eps' (a fraction of the emitted power) must be below 1");
    solver.minArea = positive("min_area");
    solver.tolerance = positive("tolerance");
    if (solver.tolerance && *solver.tolerance >= 1) r.fail("/solver/tolerance", "'tolerance' must be below 1");
    solver.rays = atLeastOne("rays");
    solver.maxIterations = atLeastOne("max_iterations");
  }

  std::vector<MaterialOverride> materialOverrides, objectOverrides;
  for (const char* block : {"materials", "objects"}) {
    if (!j.contains(block)) continue;
    const std::string p = std::string("/") + block;
    if (!j[block].is_object()) r.fail(p, "'" + p + "' must be an object (names to settings)");
    for (const auto& [name, value] : j[block].items()) {
      std::string escaped;
      for (char c : name) escaped += c == '~' ? "~0" : (c == '/' ? "~1" : std::string(1, c));
      (block[0] == 'm' ? materialOverrides : objectOverrides).push_back(readOverride(r, value, p + "/" + escaped, name));
    }
  }

  Scene scene = loadModel(objPath.string(), options, warnings);
  // Scene-wide two-sidedness first: the materials and objects blocks may turn it off again.
  for (Material& m : scene.materials) m.twoSided = twoSided;

  // Materials named in the scene file: reflectance, emission spread over all faces of the material.
  for (const MaterialOverride& o : materialOverrides) {
    int m = -1;
    for (size_t k = 0; k < scene.materials.size(); ++k)
      if (scene.materials[k].name == o.name) m = static_cast<int>(k);
    if (m < 0) r.fail(o.pointer, "material '" + o.name + "' is not defined in the OBJ's libraries");
    double area = 0;
    for (const Polygon& poly : scene.polygons) area += poly.material == m ? poly.area : 0;
    applyOverride(r, o, scene.materials[m], area);
  }
  // Objects: each (object, material) pair gets its own copy of the material, changed.
  for (const MaterialOverride& o : objectOverrides) {
    double area = 0;
    std::map<int, int> copies;  // material -> its copy for this object
    for (const Polygon& poly : scene.polygons)
      if (poly.object == o.name) {
        area += poly.area;
        copies.emplace(poly.material, -1);
      }
    if (copies.empty()) r.fail(o.pointer, "no face belongs to an OBJ object or group named '" + o.name + "'");
    for (auto& [original, copy] : copies) {
      Material m = scene.materials[original];
      m.name += "@" + o.name;
      applyOverride(r, o, m, area);
      copy = static_cast<int>(scene.materials.size());
      scene.materials.push_back(m);
    }
    for (Polygon& poly : scene.polygons)
      if (poly.object == o.name) poly.material = copies.at(poly.material);
  }
  scene.path = path;
  scene.name = fs::path(path).stem().string();
  // The scene file's cameras, else the model's (glTF), else the default one
  if (!cameras.empty()) scene.cameras = cameras;
  else if (scene.cameras.empty()) scene.cameras = {defaultCamera(scene)};
  scene.exposure = exposure;
  scene.solver = solver;
  return scene;
}

}  // namespace

namespace {

/// Every face of a two-sided material gets its twin: the same polygon reversed, appended after the
/// model's faces (so the model's polygon indices stay as they were).
void addTwins(Scene& scene) {
  const int n = static_cast<int>(scene.polygons.size());
  for (int i = 0; i < n; ++i) {
    if (!scene.materials[scene.polygons[i].material].twoSided) continue;
    Polygon back = scene.polygons[i];
    std::reverse(back.vertices.begin(), back.vertices.end());
    back.normal = -back.normal;
    back.twin = i;
    scene.polygons[i].twin = static_cast<int>(scene.polygons.size());
    scene.polygons.push_back(std::move(back));
  }
}

/// Near-coincident coordinates made equal (snap.cpp), reported as one counted warning.
void snapOnLoad(Scene& scene, const LoadOptions& options, WarningSink& warnings) {
  const detail::SnapReport r = detail::snapCoordinates(scene.polygons, options.snap);
  if (r.movedVertices == 0) return;
  std::ostringstream what, detail;
  what << "coordinates within " << options.snap << " of the scene's diagonal (" << r.distance
       << " scene units) of each other made equal, so that near contacts are exact";
  detail << "largest move " << r.largestMove << " in " << r.snappedPolygons << " polygons";
  if (r.keptPolygons > 0) detail << "; " << r.keptPolygons << " polygons kept as given, snapping would bend them";
  if (r.ambiguousRuns > 0) detail << "; " << r.ambiguousRuns << " runs of close coordinates wider than 4 snap distances left alone";
  detail << "; --snap 0 turns it off";
  warnings.add("snapped_coordinates", scene.path, 0, "vertex moved", "vertices moved", what.str(),
               r.movedVertices);
  warnings.setDetail("snapped_coordinates", detail.str());
}

/// Faces are one-sided: a room modelled as a box with outward normals receives nothing inside. Seen from
/// inside the scene's bounding box — from the largest light source (just in front of it) and from every
/// camera — most of a room's surface must face the viewer; warns when more than half of the area faces
/// away from such a point. Two-sided surfaces face every way: they count once, never as facing away.
void checkOrientation(const Scene& scene, WarningSink& warnings) {
  const Bounds3 b = scene.bounds();
  const double eps = 1e-6 * length(b.diagonal());
  std::vector<std::pair<Vec3, std::string>> points;
  int largest = -1;
  for (int l : scene.lights)
    if (largest < 0 || scene.polygons[l].area > scene.polygons[largest].area) largest = l;
  if (largest >= 0) {
    const Polygon& p = scene.polygons[largest];
    points.emplace_back(polygonCentroid(p.vertices) + p.normal * (1e3 * eps), "the largest light source");
  }
  for (const CameraDesc& c : scene.cameras) points.emplace_back(c.position, "camera '" + c.name + "'");
  double total = 0;
  for (const Polygon& p : scene.polygons) total += p.twin < 0 ? p.area : 0.5 * p.area;
  for (const auto& [x, what] : points) {
    const bool inside = x.x > b.lo.x + eps && x.x < b.hi.x - eps && x.y > b.lo.y + eps && x.y < b.hi.y - eps &&
                        x.z > b.lo.z + eps && x.z < b.hi.z - eps;
    if (!inside) continue;
    double away = 0;
    for (const Polygon& p : scene.polygons)
      if (p.twin < 0 && dot(x - polygonCentroid(p.vertices), p.normal) < 0) away += p.area;
    if (away > 0.5 * total) {
      std::ostringstream msg;
      msg << "most of the surface (" << std::lround(100 * away / total) << "% of the area) faces away from " << what
          << ", inside the scene: a room modelled with outward normals? Faces receive and emit on their front only (reverse them, or "
             "set \"two_sided\": true in a scene file)";
      warnings.add("faces_outward", scene.path, 0, "", "", msg.str());
      return;
    }
  }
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

Scene loadScene(const std::string& path, const LoadOptions& options) {
  if (!fs::exists(path)) throw InputError(path, 0, "no such file");
  if (fs::is_directory(path)) throw InputError(path, 0, "is a folder, not a scene file");
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  WarningSink warnings;
  Scene scene;
  if (ext == ".json") {
    scene = loadJson(path, options, warnings);
  } else if (ext == ".obj" || ext == ".gltf" || ext == ".glb") {
    scene = loadModel(path, options, warnings);
    if (scene.cameras.empty()) scene.cameras = {defaultCamera(scene)};
  } else {
    throw InputError(path, 0, "unknown scene file type '" + ext + "' (expected .json, .obj, .gltf or .glb)");
  }
  snapOnLoad(scene, options, warnings);
  // Two-sided faces and light sources, once every material is final
  addTwins(scene);
  for (int i = 0; i < static_cast<int>(scene.polygons.size()); ++i)
    if (scene.isLight(i)) scene.lights.push_back(i);
  if (scene.lights.empty())
    warnings.add("no_light", scene.path, 0, "", "",
                 "no light source (no material with Ke > 0): the solution is black, solve stops early");
  checkOrientation(scene, warnings);
  scene.warnings = warnings.finish();
  return scene;
}

}  // namespace penumbra
