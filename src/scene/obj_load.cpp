// OBJ/MTL loading: our own reader, so that every statement keeps its line, every number is checked
// (no wrap-around of indices, no NaN read as 0), and every encoding and line end of real files is read.
// Repairs of imperfect faces and materials are counted per kind (LoadWarning), or refused with --strict.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"
#include "scene/load_text.h"

namespace fs = std::filesystem;

namespace penumbra::detail {
namespace {

constexpr const char* kDefaultMaterialName = "(default grey)";
constexpr double kDefaultReflectance = 0.5;

std::string formatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// ---------------------------------------------------------------------------------------------------
// MTL

struct MtlMaterial {
  Material material;
  std::string file;
  int line = 0;  ///< the newmtl line
};

/// Parses the colour of a `Kd` or `Ke` statement: 1 value (grey; tolerant only) or 3.
Rgb readColour(const std::string& path, int line, const std::vector<std::string>& t, const LoadOptions& options,
               WarningSink& warnings, bool* ignored) {
  *ignored = false;
  const std::string& key = t[0];
  if (t.size() >= 2 && (t[1] == "spectral" || t[1] == "xyz")) {
    if (options.strict) throw InputError(path, line, key + " needs three values (r g b)");
    warnings.add("unsupported_colour", path, line, "colour given as spectral or xyz", "colours given as spectral or xyz",
                 "ignored");
    *ignored = true;
    return Rgb();
  }
  const size_t n = t.size() - 1;
  if (!(n == 3 || (n == 1 && !options.strict))) throw InputError(path, line, key + " needs three values (r g b)");
  double c[3];
  for (size_t k = 0; k < n; ++k) {
    NumberError err;
    std::optional<double> x = parseDouble(t[k + 1], &err);
    if (!x) throw InputError(path, line, key + " value '" + t[k + 1] + "' is not a finite number");
    c[k] = *x;
  }
  if (n == 1) c[1] = c[2] = c[0];
  return Rgb(c[0], c[1], c[2]);
}

/// Reads the materials of an MTL file, checking Kd and Ke; appends them to `out` (first definition of a
/// name wins).
void readMtl(const std::string& path, const LoadOptions& options, WarningSink& warnings,
             std::vector<MtlMaterial>& out, std::map<std::string, int>& byName) {
  int current = -1;
  for (const TextLine& l : readLines(path, true)) {
    std::vector<std::string> t = tokens(l.text);
    if (t.empty()) continue;
    const std::string& key = t[0];
    if (key == "newmtl") {
      const std::string name = restAfterKeyword(l.text);
      if (name.empty()) {
        if (options.strict) throw InputError(path, l.number, "newmtl without a name");
        warnings.add("nameless_material", path, l.number, "material without a name", "materials without a name",
                     "used by 'usemtl' without a name");
      }
      // A duplicate's statements are still checked, but apply to a discarded copy (line < 0).
      const bool duplicate = byName.count(name) > 0;
      if (duplicate)
        warnings.add("duplicate_material", path, l.number, "material defined twice", "materials defined twice",
                     "the first definition kept");
      else
        byName[name] = static_cast<int>(out.size());
      MtlMaterial m;
      m.material.name = name;
      m.file = path;
      m.line = duplicate ? -l.number : l.number;
      out.push_back(std::move(m));
      current = static_cast<int>(out.size()) - 1;
    } else if (key == "Kd" || key == "Ke") {
      if (current < 0) throw InputError(path, l.number, key + " before any newmtl");
      bool ignored = false;
      Rgb c = readColour(path, l.number, t, options, warnings, &ignored);
      if (ignored) continue;
      Material& m = out[current].material;
      if (key == "Kd") {
        for (int k = 0; k < 3; ++k) {
          if (c[k] < 0) throw InputError(path, l.number, "Kd value " + t[std::min<size_t>(k + 1, t.size() - 1)] + " is negative");
          if (c[k] >= 1) {
            if (options.strict)
              throw InputError(path, l.number, "Kd value " + t[std::min<size_t>(k + 1, t.size() - 1)] +
                                                   " outside [0, 1): a diffuse reflectance must be below 1");
          }
        }
        if (c.maxComponent() >= 1) {
          warnings.add("reflectance_clamped", path, l.number, "material has a Kd channel >= 1",
                       "materials have a Kd channel >= 1", "clamped to " + formatNumber(kMaxReflectance));
          for (int k = 0; k < 3; ++k) c[k] = std::min(c[k], kMaxReflectance);
        }
        m.reflectance = c;
      } else {
        for (int k = 0; k < 3; ++k) {
          const std::string& text = t[std::min<size_t>(k + 1, t.size() - 1)];
          if (c[k] < 0) throw InputError(path, l.number, "Ke value " + text + " is negative");
          if (c[k] > kMaxEmission)
            throw InputError(path, l.number, "Ke value " + text + " is beyond " + formatNumber(kMaxEmission) +
                                                 " W/m² (an absurd magnitude)");
        }
        m.emission = c;
      }
    }
    // Every other MTL statement (Ka, Ks, Ns, d, illum, maps, ...) describes what we do not simulate.
  }
}

// ---------------------------------------------------------------------------------------------------
// OBJ statements

struct RawFace {
  int line = 0;
  std::vector<long long> vertices;  ///< 0-based indices (negative ones already resolved)
  int materialName = -1;            ///< index into the usemtl names, -1 for none
  std::string object;
};

/// The vertex index of a face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, 0-based; `count` vertices are
/// defined so far (for negative, relative indices).
long long parseCorner(const std::string& path, int line, const std::string& corner, long long count) {
  const std::string v = corner.substr(0, corner.find('/'));
  long long index = 0;
  const char* begin = v.data();
  const char* end = v.data() + v.size();
  if (begin != end && *begin == '+') ++begin;
  const std::from_chars_result r = std::from_chars(begin, end, index);
  if (v.empty() || r.ec == std::errc::invalid_argument || r.ptr != end) {
    NumberError err;
    if (!v.empty() && parseDouble(v, &err))
      throw InputError(path, line, "vertex index '" + v + "' is not an integer");
    throw InputError(path, line, "face corner '" + corner + "' is not a vertex index");
  }
  if (r.ec == std::errc::result_out_of_range)
    throw InputError(path, line, "vertex index " + v + " is out of range");
  if (index == 0) throw InputError(path, line, "vertex index 0 does not exist (OBJ indices start at 1)");
  if (index < 0) {
    if (-index > count)
      throw InputError(path, line, "relative vertex index " + v + " refers before the first vertex (" +
                                       std::to_string(count) + " defined so far)");
    return count + index;
  }
  return index - 1;
}

// ---------------------------------------------------------------------------------------------------
// Faces: repairs and checks

/// Removes repeated positions from a vertex loop: consecutive repeats (cyclically), and a loop traversed
/// several times is reduced to one traversal. Other repeats remain (a hole joined by a bridge visits the
/// bridge ends twice; a pinched loop visits the pinch twice). Returns whether anything repeated at all.
bool removeRepeats(std::vector<Vec3>& v) {
  bool repeated = false;
  std::vector<Vec3> u;
  for (const Vec3& p : v)
    if (u.empty() || !(u.back() == p)) u.push_back(p);
    else repeated = true;
  while (u.size() > 1 && u.front() == u.back()) {
    u.pop_back();
    repeated = true;
  }
  // Several traversals of one loop: the smallest period
  const size_t n = u.size();
  for (size_t period = 1; period < n; ++period) {
    if (n % period) continue;
    bool periodic = true;
    for (size_t i = period; i < n && periodic; ++i) periodic = u[i] == u[i - period];
    if (periodic) {
      u.resize(period);
      repeated = true;
      break;
    }
  }
  for (size_t i = 0; i < u.size() && !repeated; ++i)
    for (size_t j = i + 1; j < u.size() && !repeated; ++j) repeated = u[i] == u[j];
  v = std::move(u);
  return repeated;
}

/// Cuts a loop at positions it visits twice into loops without repeats (the fallback when the whole
/// loop cannot be triangulated).
std::vector<std::vector<Vec3>> splitAtRepeats(const std::vector<Vec3>& u) {
  std::vector<std::vector<Vec3>> loops;
  std::vector<Vec3> stack;
  for (const Vec3& p : u) {
    auto it = std::find(stack.begin(), stack.end(), p);
    if (it != stack.end()) {
      loops.emplace_back(it, stack.end());
      stack.erase(it + 1, stack.end());
    } else {
      stack.push_back(p);
    }
  }
  loops.push_back(stack);
  return loops;
}

struct FaceContext {
  const std::string& path;
  const LoadOptions& options;
  WarningSink& warnings;
  double maxDeviation = 0;  ///< largest relative non-planarity repaired
};

void pushPolygon(std::vector<Vec3> verts, const Vec3& normal, int line, int material, const std::string& object,
                 std::vector<Polygon>& out) {
  Polygon p;
  p.area = polygonArea(verts);
  p.vertices = std::move(verts);
  p.normal = normal;
  p.material = material;
  p.object = object;
  p.sourceLine = line;
  out.push_back(std::move(p));
}

/// One vertex loop without repeats: checks area and planarity and appends the polygon(s) it becomes:
/// itself if planar and convex, else its triangles.
void addLoop(FaceContext& ctx, int line, std::vector<Vec3> v, int material, const std::string& object,
             std::vector<Polygon>& out) {
  if (v.size() < 3) {
    ctx.warnings.add("degenerate_face", ctx.path, line, "face has fewer than 3 distinct vertices",
                     "faces have fewer than 3 distinct vertices", "dropped");
    return;
  }
  const double diameter = polygonDiameter(v);
  const double area = polygonArea(v);
  if (!(area > tol::kDegenerateArea * diameter * diameter)) {
    if (ctx.options.strict) throw InputError(ctx.path, line, "face has zero area");
    ctx.warnings.add("zero_area_face", ctx.path, line, "face has zero area", "faces have zero area", "dropped");
    return;
  }
  const double deviation = planarityDeviation(v);
  const bool planar = deviation <= tol::kPlanarity * diameter;
  if (!planar && ctx.options.strict) {
    std::ostringstream msg;
    msg << "face is not planar: a vertex lies " << deviation << " from its plane (" << deviation / diameter
        << " of the face size; tolerance " << tol::kPlanarity << ")";
    throw InputError(ctx.path, line, msg.str());
  }
  const Vec3 normal = normalize(newellNormal(v));
  if (planar && (v.size() == 3 || isConvex(v))) {
    pushPolygon(std::move(v), normal, line, material, object, out);
    return;
  }
  // Non-convex or non-planar: triangulate (ear clipping in the plane of the dominant axis), keeping the
  // face's orientation; the triangles of a non-planar face each get their own plane.
  std::optional<std::vector<std::array<int, 3>>> tris = triangulatePolygon(v);
  if (!tris) {
    if (ctx.options.strict)
      throw InputError(ctx.path, line, "non-convex face is not a simple polygon (self-intersecting?)");
    ctx.warnings.add("non_simple_face", ctx.path, line, "face is not a simple polygon",
                     "faces are not simple polygons (self-intersecting)", "dropped");
    return;
  }
  if (!planar) {
    ctx.warnings.add("non_planar_face", ctx.path, line, "face is not planar", "faces are not planar",
                     "split into triangles");
    ctx.maxDeviation = std::max(ctx.maxDeviation, deviation / diameter);
  }
  for (const auto& t : *tris) {
    std::vector<Vec3> tri{v[t[0]], v[t[1]], v[t[2]]};
    if (!(polygonArea(tri) > tol::kDegenerateArea * diameter * diameter)) continue;
    const Vec3 n = planar ? normal : normalize(newellNormal(tri));
    pushPolygon(std::move(tri), n, line, material, object, out);
  }
}

void addFace(FaceContext& ctx, int line, std::vector<Vec3> v, int material, const std::string& object,
             std::vector<Polygon>& out) {
  if (ctx.options.strict) {
    for (size_t i = 0; i < v.size(); ++i)
      for (size_t j = i + 1; j < v.size(); ++j)
        if (v[i] == v[j])
          throw InputError(ctx.path, line, "face repeats a vertex (positions " + std::to_string(i + 1) + " and " +
                                               std::to_string(j + 1) + " coincide)");
    addLoop(ctx, line, std::move(v), material, object, out);
    return;
  }
  if (!removeRepeats(v)) {
    addLoop(ctx, line, std::move(v), material, object, out);
    return;
  }
  ctx.warnings.add("repeated_vertex", ctx.path, line, "face repeats a vertex", "faces repeat a vertex",
                   "the repeats removed");
  bool twice = false;  // a position still visited twice: a bridged hole or a pinch
  for (size_t i = 0; i < v.size() && !twice; ++i)
    for (size_t j = i + 1; j < v.size() && !twice; ++j) twice = v[i] == v[j];
  if (twice && v.size() >= 3 && !triangulatePolygon(v)) {
    for (std::vector<Vec3>& loop : splitAtRepeats(v)) addLoop(ctx, line, std::move(loop), material, object, out);
    return;
  }
  addLoop(ctx, line, std::move(v), material, object, out);
}

}  // namespace

void addModelFace(const std::string& path, int line, std::vector<Vec3> v, int material, const std::string& object,
                  const LoadOptions& options, WarningSink& warnings, std::vector<Polygon>& out) {
  FaceContext ctx{path, options, warnings};
  addFace(ctx, line, std::move(v), material, object, out);
}

Scene loadObj(const std::string& path, const LoadOptions& options, WarningSink& warnings) {
  Scene scene;
  scene.path = path;
  scene.name = fs::path(path).stem().string();
  const fs::path dir = fs::path(path).parent_path();
  bool converted = false;
  int lastLine = 0;
  const std::vector<TextLine> lines = readLines(path, true, &converted, &lastLine);
  if (converted)
    warnings.add("utf16", path, 0, "", "", "the file is UTF-16 text: read as converted to UTF-8");

  // Statements
  std::vector<Vec3> positions;
  std::vector<RawFace> faces;
  std::vector<std::string> materialNames;          // usemtl names, in order of first use
  std::vector<int> materialNameLines;              // their first usemtl line
  std::map<std::string, int> materialNameIndex;
  std::vector<std::pair<int, std::string>> mtllibs;  // (line, file)
  int currentMaterial = -1;
  std::string currentObject;
  int firstPointOrLine = 0;
  static const std::set<std::string> kIgnored = {"vt", "vn", "vp", "s", "lod", "usemap", "maplib", "shadow_obj",
                                                 "trace_obj", "bevel", "c_interp", "d_interp", "mg"};
  static const std::set<std::string> kFreeForm = {"cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm",
                                                  "trim", "hole", "scrv", "sp", "end", "con"};
  // The vertex count first, so that a face naming a later vertex is accepted and errors come in file order.
  long long totalVertices = 0;
  for (const TextLine& l : lines) {
    const size_t i = l.text.find_first_not_of(" \t\v\f");
    totalVertices += i != std::string::npos && l.text[i] == 'v' && i + 1 < l.text.size() &&
                     std::string(" \t\v\f").find(l.text[i + 1]) != std::string::npos;
  }
  for (const TextLine& l : lines) {
    const std::vector<std::string> t = tokens(l.text);
    if (t.empty()) continue;
    const std::string& key = t[0];
    if (key == "v") {
      if (t.size() < 4) throw InputError(path, l.number, "vertex needs three coordinates");
      double c[3];
      for (int k = 0; k < 3; ++k) {
        NumberError err;
        std::optional<double> x = parseDouble(t[k + 1], &err);
        if (!x)
          throw InputError(path, l.number, "vertex coordinate '" + t[k + 1] + "' is " +
                                               (err == NumberError::kNotFinite ? "not finite" : "not a number"));
        if (std::fabs(*x) > kMaxCoordinate)
          throw InputError(path, l.number, "vertex coordinate " + t[k + 1] + " is beyond ±" +
                                               formatNumber(kMaxCoordinate) + " (an absurd magnitude: rescale the model)");
        c[k] = *x;
      }
      positions.push_back({c[0], c[1], c[2]});
    } else if (key == "f" || key == "fo") {
      RawFace f;
      f.line = l.number;
      f.materialName = currentMaterial;
      f.object = currentObject;
      for (size_t k = 1; k < t.size(); ++k) {
        const long long i = parseCorner(path, l.number, t[k], static_cast<long long>(positions.size()));
        if (i >= totalVertices)
          throw InputError(path, l.number, "face refers to vertex " + std::to_string(i + 1) +
                                               ", which does not exist (the file has " +
                                               std::to_string(totalVertices) + " vertices)");
        f.vertices.push_back(i);
      }
      if (options.strict && f.vertices.size() < 3) throw InputError(path, l.number, "face needs at least three vertices");
      if (options.strict && f.vertices.size() > 255) throw InputError(path, l.number, "face has more than 255 vertices");
      faces.push_back(std::move(f));
    } else if (key == "usemtl") {
      const std::string name = restAfterKeyword(l.text);
      if (name.empty() && options.strict) {
        currentMaterial = -1;
        continue;
      }
      auto [it, inserted] = materialNameIndex.emplace(name, static_cast<int>(materialNames.size()));
      if (inserted) {
        materialNames.push_back(name);
        materialNameLines.push_back(l.number);
      }
      currentMaterial = it->second;
    } else if (key == "mtllib") {
      // File names are separated by spaces; a single name that contains spaces is tried whole too.
      const std::string whole = restAfterKeyword(l.text);
      if (t.size() > 2 && fs::exists(dir / whole)) mtllibs.emplace_back(l.number, whole);
      else
        for (size_t k = 1; k < t.size(); ++k) mtllibs.emplace_back(l.number, t[k]);
    } else if (key == "o" || key == "g") {
      currentObject = restAfterKeyword(l.text);
    } else if (key == "p" || key == "l") {
      if (!firstPointOrLine) firstPointOrLine = l.number;
      warnings.add("points_and_lines", path, l.number, "point or line statement", "point and line statements",
                   "ignored (only faces receive and emit light)");
    } else if (kFreeForm.count(key)) {
      warnings.add("free_form", path, l.number, "free-form geometry statement", "free-form geometry statements",
                   "ignored (curves and surfaces are not supported)");
    } else if (!kIgnored.count(key)) {
      warnings.add("unknown_statement", path, l.number, "unknown statement", "unknown statements",
                   "ignored (first '" + key.substr(0, 24) + "')");
    }
  }

  // Material libraries, in the order named
  std::vector<MtlMaterial> mtl;
  std::map<std::string, int> mtlByName;
  for (const auto& [line, file] : mtllibs) {
    const fs::path p = dir / file;
    if (!fs::is_regular_file(p)) {
      if (options.strict) throw InputError(path, line, "material library '" + file + "' not found");
      warnings.add("missing_mtllib", path, line, "material library not found", "material libraries not found",
                   "their materials get the default (grey Kd " + formatNumber(kDefaultReflectance) + ")");
      continue;
    }
    readMtl(p.string(), options, warnings, mtl, mtlByName);
  }
  for (const MtlMaterial& m : mtl)
    if (m.line > 0) scene.materials.push_back(m.material);
  std::vector<int> nameToMaterial(materialNames.size(), -1);
  for (size_t i = 0; i < materialNames.size(); ++i) {
    auto it = mtlByName.find(materialNames[i]);
    if (it != mtlByName.end()) {
      // Index among the kept materials
      int kept = 0;
      for (int k = 0; k < it->second; ++k) kept += mtl[k].line > 0;
      nameToMaterial[i] = kept;
    } else if (options.strict) {
      throw InputError(path, materialNameLines[i], "material '" + materialNames[i] + "' is not defined in any mtllib");
    } else if (materialNames[i].empty()) {
      nameToMaterial[i] = -2;  // `usemtl` without a name and no nameless material: no material
    }
  }
  int defaultMaterial = -1;
  auto defaultIndex = [&]() {
    if (defaultMaterial < 0) {
      defaultMaterial = static_cast<int>(scene.materials.size());
      scene.materials.push_back({kDefaultMaterialName, Rgb(kDefaultReflectance), Rgb(0.0)});
    }
    return defaultMaterial;
  };

  // Faces, in file order
  FaceContext ctx{path, options, warnings};
  const long long vertexCount = static_cast<long long>(positions.size());
  std::set<std::string> undefinedNames;
  for (const RawFace& f : faces) {
    std::vector<Vec3> v;
    v.reserve(f.vertices.size());
    for (long long i : f.vertices) {
      PENUMBRA_CHECK(i >= 0 && i < vertexCount, "vertex pre-count and vertices disagree");
      v.push_back(positions[static_cast<size_t>(i)]);
    }
    int material = f.materialName >= 0 ? nameToMaterial[f.materialName] : -1;
    if (material < 0) {
      if (f.materialName < 0 || material == -2) {
        material = defaultIndex();
        warnings.add("no_material", path, f.line, "face has no material", "faces have no material",
                     "grey Kd " + formatNumber(kDefaultReflectance) + " used");
      } else {
        material = defaultIndex();
        warnings.add("undefined_material", path, f.line, "face uses an undefined material",
                     "faces use undefined materials", "grey Kd " + formatNumber(kDefaultReflectance) + " used");
        undefinedNames.insert(materialNames[f.materialName]);
      }
    }
    addFace(ctx, f.line, std::move(v), material, f.object, scene.polygons);
  }
  if (ctx.maxDeviation > 0) {
    std::ostringstream d;
    d << "largest deviation " << ctx.maxDeviation << " of the face size; tolerance " << tol::kPlanarity;
    warnings.setDetail("non_planar_face", d.str());
  }
  if (!undefinedNames.empty()) {
    std::string names;
    int shown = 0;
    for (const std::string& n : undefinedNames)
      if (shown++ < 3) names += (names.empty() ? "'" : ", '") + n + "'";
    if (undefinedNames.size() > 3) names += ", ...";
    warnings.setDetail("undefined_material", names);
  }

  // Nothing to light: name the best line there is.
  if (scene.polygons.empty()) {
    if (!faces.empty())
      throw InputError(path, faces.front().line, "no usable face: all " + std::to_string(faces.size()) +
                                                     " faces are degenerate (this is the first)");
    if (firstPointOrLine)
      throw InputError(path, firstPointOrLine, "the OBJ file has no faces, only points and lines (the first here)");
    if (lastLine == 0) throw InputError(path, 0, "the OBJ file is empty");
    throw InputError(path, lastLine, "the OBJ file has no faces (end of file reached after " +
                                         std::to_string(vertexCount) + " vertices)");
  }
  return scene;
}

}  // namespace penumbra::detail
