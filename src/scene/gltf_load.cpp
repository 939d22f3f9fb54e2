// glTF 2.0 import through tinygltf (Debian's libtinygltf-dev, header only): meshes under their node
// transforms, base colours (factor × the base colour texture's mean over the surfaces × COLOR_0),
// emissive materials, perspective cameras. Images are decoded by stb_image (Debian's libstb).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "core/error.h"
#include "scene/load_text.h"

namespace fs = std::filesystem;

namespace penumbra::detail {
namespace {

/// Column-major 4×4 affine matrix, as glTF stores it.
using Mat4 = std::array<double, 16>;

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row)
      for (int k = 0; k < 4; ++k) c[col * 4 + row] += a[k * 4 + row] * b[col * 4 + k];
  return c;
}

Vec3 transformPoint(const Mat4& m, const Vec3& p) {
  return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
          m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}

double determinant3(const Mat4& m) {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
}

/// The node's local matrix: `matrix`, or translation × rotation × scale.
Mat4 localMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
    return m;
  }
  Mat4 t = identity(), r = identity(), s = identity();
  if (n.translation.size() == 3) t[12] = n.translation[0], t[13] = n.translation[1], t[14] = n.translation[2];
  if (n.rotation.size() == 4) {
    const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
    r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
         2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
         2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
         0,                       0,                       0,                       1};
  }
  if (n.scale.size() == 3) s[0] = n.scale[0], s[5] = n.scale[1], s[10] = n.scale[2];
  return multiply(t, multiply(r, s));
}

/// Element k of an accessor as doubles (float or normalised/unnormalised integer components).
class AccessorReader {
 public:
  AccessorReader(const std::string& path, const tinygltf::Model& model, int index, const std::string& what)
      : m_path(path) {
    if (index < 0 || index >= static_cast<int>(model.accessors.size()))
      throw InputError(path, 0, what + " accessor " + std::to_string(index) + " does not exist");
    m_acc = &model.accessors[index];
    if (m_acc->sparse.isSparse) throw InputError(path, 0, what + ": sparse accessors are not supported");
    if (m_acc->bufferView < 0 || m_acc->bufferView >= static_cast<int>(model.bufferViews.size()))
      throw InputError(path, 0, what + " accessor " + std::to_string(index) + " has no buffer view");
    const tinygltf::BufferView& view = model.bufferViews[m_acc->bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
      throw InputError(path, 0, what + ": buffer view names no buffer");
    const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
    m_components = tinygltf::GetNumComponentsInType(m_acc->type);
    m_size = tinygltf::GetComponentSizeInBytes(m_acc->componentType);
    if (m_components <= 0 || m_size <= 0) throw InputError(path, 0, what + ": unknown accessor type");
    m_stride = view.byteStride ? view.byteStride : static_cast<size_t>(m_components * m_size);
    m_begin = view.byteOffset + m_acc->byteOffset;
    const size_t need = m_acc->count ? m_begin + (m_acc->count - 1) * m_stride + m_components * m_size : m_begin;
    if (need > data.size() || need > view.byteOffset + view.byteLength)
      throw InputError(path, 0, what + " accessor " + std::to_string(index) + " reaches beyond its buffer");
    m_data = data.data();
  }
  size_t count() const { return m_acc->count; }
  int components() const { return m_components; }
  double get(size_t k, int c) const {
    const unsigned char* p = m_data + m_begin + k * m_stride + c * m_size;
    double v = 0;
    switch (m_acc->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); v = f; break; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = *p; break;
      case TINYGLTF_COMPONENT_TYPE_BYTE: v = static_cast<signed char>(*p); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t u; std::memcpy(&u, p, 2); v = u; break; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t u; std::memcpy(&u, p, 2); v = u; break; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t u; std::memcpy(&u, p, 4); v = u; break; }
      default: throw InputError(m_path, 0, "unsupported accessor component type");
    }
    return v;
  }

 private:
  std::string m_path;
  const tinygltf::Accessor* m_acc = nullptr;
  const unsigned char* m_data = nullptr;
  size_t m_begin = 0, m_stride = 0;
  int m_components = 0, m_size = 0;
};

/// Decodes an image with tinygltf's stb_image loader; an image that cannot be decoded is left empty (its
/// textures are then ignored with a warning) instead of failing the whole file.
bool decodeImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int w, int h,
                 const unsigned char* bytes, int size, void* user) {
  std::string e;
  if (!tinygltf::LoadImageData(image, index, &e, warn, w, h, bytes, size, user)) {
    image->image.clear();
    image->width = image->height = 0;
  }
  (void)err;
  return true;
}

double srgbToLinear(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

/// A decoded base colour texture: linear RGB texel lookup (sRGB-encoded, as glTF stores base colours), nearest
/// texel, repeat wrapping.
class Texture {
 public:
  explicit Texture(const tinygltf::Image& im) : m_im(&im) {}
  bool usable() const {
    const size_t bytesPer = m_im->bits == 16 ? 2 : 1;
    return m_im->width > 0 && m_im->height > 0 && m_im->component >= 1 && (m_im->bits == 8 || m_im->bits == 16) &&
           m_im->image.size() >= static_cast<size_t>(m_im->width) * m_im->height * m_im->component * bytesPer;
  }
  Rgb at(double u, double v) const {
    const int w = m_im->width, h = m_im->height;
    auto wrap = [](double t, int n) {
      if (!std::isfinite(t)) t = 0;
      int i = static_cast<int>(std::floor((t - std::floor(t)) * n));
      return std::clamp(i, 0, n - 1);
    };
    return texel(wrap(u, w), wrap(v, h));
  }
  Rgb mean() const {
    if (m_mean) return *m_mean;
    Rgb sum(0.0);
    for (int y = 0; y < m_im->height; ++y)
      for (int x = 0; x < m_im->width; ++x) sum = sum + texel(x, y);
    m_mean = sum * (1.0 / (static_cast<double>(m_im->width) * m_im->height));
    return *m_mean;
  }

 private:
  Rgb texel(int x, int y) const {
    const size_t k = (static_cast<size_t>(y) * m_im->width + x) * m_im->component;
    auto channel = [&](int c) {
      const int cc = std::min(c, m_im->component >= 3 ? 2 : 0);  // grey (and grey + alpha) images
      const double q = m_im->bits == 16 ? (m_im->image[2 * (k + cc)] | m_im->image[2 * (k + cc) + 1] << 8) / 65535.0
                                        : m_im->image[k + cc] / 255.0;
      return srgbToLinear(q);
    };
    return Rgb(channel(0), channel(1), channel(2));
  }
  const tinygltf::Image* m_im;
  mutable std::optional<Rgb> m_mean;
};

}  // namespace

Scene loadGltf(const std::string& path, const LoadOptions& options, WarningSink& warnings) {
  Scene scene;
  scene.path = path;
  scene.name = fs::path(path).stem().string();
  const bool binary = fs::path(path).extension() == ".glb" || fs::path(path).extension() == ".GLB";
  if (!binary) checkJsonText(path, readText(path));  // syntax errors with their line

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(decodeImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err) c = c == '\n' ? ';' : c;
    throw InputError(path, 0, "cannot read glTF: " + (err.empty() ? std::string("unknown error") : err));
  }

  std::vector<Texture> textures;
  std::vector<int> materialTexture, materialTexCoord;
  // Materials: base colour (linear) as the reflectance, emissive × strength as the radiosity (W/m²).
  for (const tinygltf::Material& m : model.materials) {
    Material mat;
    mat.name = m.name.empty() ? "material " + std::to_string(scene.materials.size()) : m.name;
    const std::vector<double>& base = m.pbrMetallicRoughness.baseColorFactor;
    mat.reflectance = base.size() >= 3 ? Rgb(base[0], base[1], base[2]) : Rgb(1.0);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mat.reflectance[k]) || mat.reflectance[k] < 0)
        throw InputError(path, 0, "material '" + mat.name + "': baseColorFactor must be finite and not negative");
    if (mat.reflectance.maxComponent() >= 1) {
      if (options.strict)
        throw InputError(path, 0, "material '" + mat.name + "': a base colour channel is 1 or more (a diffuse reflectance must be below 1)");
      warnings.add("reflectance_clamped", path, 0, "material has a base colour channel >= 1",
                   "materials have a base colour channel >= 1", "clamped to 0.95");
      for (int k = 0; k < 3; ++k) mat.reflectance[k] = std::min(mat.reflectance[k], kMaxReflectance);
    }
    double strength = 1;
    auto ext = m.extensions.find("KHR_materials_emissive_strength");
    if (ext != m.extensions.end() && ext->second.Has("emissiveStrength"))
      strength = ext->second.Get("emissiveStrength").GetNumberAsDouble();
    if (m.emissiveFactor.size() == 3) mat.emission = Rgb(m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]) * strength;
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mat.emission[k]) || mat.emission[k] < 0 || mat.emission[k] > kMaxEmission)
        throw InputError(path, 0, "material '" + mat.name + "': emissive colour × strength must be in [0, 1e12]");
    // The base colour texture (and COLOR_0) multiply the factor: averaged over the triangles below
    const int t = m.pbrMetallicRoughness.baseColorTexture.index;
    const int source = t >= 0 && t < static_cast<int>(model.textures.size()) ? model.textures[t].source : -1;
    if (t >= 0 && source >= 0 && source < static_cast<int>(model.images.size()) && Texture(model.images[source]).usable()) {
      textures.push_back(Texture(model.images[source]));
      materialTexture.push_back(static_cast<int>(textures.size()) - 1);
      materialTexCoord.push_back(m.pbrMetallicRoughness.baseColorTexture.texCoord);
    } else {
      if (t >= 0)
        warnings.add("texture_ignored", path, 0, "base colour texture that cannot be read",
                     "base colour textures that cannot be read", "ignored (the base colour factor is used)");
      materialTexture.push_back(-1);
      materialTexCoord.push_back(0);
    }
    scene.materials.push_back(mat);
  }
  // Per material, Σ area × (texture × COLOR_0 at the triangle's points) and Σ area, for the mean colour
  std::vector<Rgb> colourSum(scene.materials.size(), Rgb(0.0));
  std::vector<double> colourArea(scene.materials.size(), 0.0);
  std::vector<bool> coloured(scene.materials.size(), false);
  int defaultMaterial = -1;

  // Nodes of the default scene, depth first, with their world matrices.
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[s].nodes;
  } else {
    for (size_t i = 0; i < model.nodes.size(); ++i) roots.push_back(static_cast<int>(i));
  }
  std::vector<std::pair<int, Mat4>> stack;
  std::vector<std::pair<const tinygltf::Node*, Mat4>> cameraNodes;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, identity());
  size_t visited = 0;
  while (!stack.empty()) {
    auto [ni, parent] = stack.back();
    stack.pop_back();
    if (ni < 0 || ni >= static_cast<int>(model.nodes.size())) throw InputError(path, 0, "node " + std::to_string(ni) + " does not exist");
    if (++visited > 16 * model.nodes.size() + 16) throw InputError(path, 0, "the node hierarchy has a cycle");
    const tinygltf::Node& node = model.nodes[ni];
    const Mat4 world = multiply(parent, localMatrix(node));
    for (double x : world)
      if (!std::isfinite(x)) throw InputError(path, 0, "node '" + node.name + "' has a non-finite transform");
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
    if (node.camera >= 0) cameraNodes.emplace_back(&node, world);
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(model.meshes.size())) throw InputError(path, 0, "mesh " + std::to_string(node.mesh) + " does not exist");
    const tinygltf::Mesh& mesh = model.meshes[node.mesh];
    const std::string object = !node.name.empty() ? node.name : mesh.name;
    const bool mirrored = determinant3(world) < 0;  // glTF: a mirroring transform reverses the winding
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        warnings.add("points_and_lines", path, 0, "point or line primitive", "point and line primitives",
                     "ignored (only faces receive and emit light)");
        continue;
      }
      auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) throw InputError(path, 0, "mesh '" + mesh.name + "' has a primitive without POSITION");
      AccessorReader positions(path, model, pos->second, "POSITION");
      if (positions.components() != 3) throw InputError(path, 0, "POSITION must be VEC3");
      std::vector<Vec3> points(positions.count());
      for (size_t k = 0; k < points.size(); ++k) {
        const Vec3 p{positions.get(k, 0), positions.get(k, 1), positions.get(k, 2)};
        points[k] = transformPoint(world, p);
        for (double x : {points[k].x, points[k].y, points[k].z})
          if (!std::isfinite(x) || std::fabs(x) > kMaxCoordinate)
            throw InputError(path, 0, "mesh '" + mesh.name + "': a vertex is not finite or beyond ±1e12");
      }
      std::vector<size_t> idx;
      if (prim.indices >= 0) {
        AccessorReader indices(path, model, prim.indices, "indices");
        for (size_t k = 0; k < indices.count(); ++k) {
          const double i = indices.get(k, 0);
          if (!(i >= 0 && i < static_cast<double>(points.size())))
            throw InputError(path, 0, "mesh '" + mesh.name + "': index " + std::to_string(static_cast<long long>(i)) +
                                          " names no vertex (" + std::to_string(points.size()) + " vertices)");
          idx.push_back(static_cast<size_t>(i));
        }
      } else {
        for (size_t k = 0; k < points.size(); ++k) idx.push_back(k);
      }
      int material = prim.material;
      if (material < 0 || material >= static_cast<int>(scene.materials.size())) {
        if (defaultMaterial < 0) {
          defaultMaterial = static_cast<int>(scene.materials.size());
          scene.materials.push_back({"(default grey)", Rgb(0.5), Rgb(0.0)});
        }
        material = defaultMaterial;
        warnings.add("no_material", path, 0, "primitive has no material", "primitives have no material",
                     "grey Kd 0.5 used");
      }
      // The colour that multiplies the base colour factor: the texture at TEXCOORD_n, COLOR_0
      const int texture = material < static_cast<int>(materialTexture.size()) ? materialTexture[material] : -1;
      std::optional<AccessorReader> uvs, colours;
      if (texture >= 0) {
        auto uv = prim.attributes.find("TEXCOORD_" + std::to_string(materialTexCoord[material]));
        if (uv != prim.attributes.end()) uvs.emplace(path, model, uv->second, "TEXCOORD");
        if (uvs && (uvs->components() != 2 || uvs->count() != points.size()))
          throw InputError(path, 0, "mesh '" + mesh.name + "': TEXCOORD must be VEC2 with one per vertex");
      }
      auto col = prim.attributes.find("COLOR_0");
      if (col != prim.attributes.end()) {
        colours.emplace(path, model, col->second, "COLOR_0");
        if (colours->components() < 3 || colours->count() != points.size())
          throw InputError(path, 0, "mesh '" + mesh.name + "': COLOR_0 must be VEC3 or VEC4 with one per vertex");
      }
      const tinygltf::Accessor* colourAccessor = colours ? &model.accessors[col->second] : nullptr;
      auto vertexColour = [&](size_t v) {
        Rgb c(1.0);
        if (!colours) return c;
        double scale = 1;  // normalised integer colours
        if (colourAccessor->componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) scale = 1 / 255.0;
        if (colourAccessor->componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) scale = 1 / 65535.0;
        for (int k = 0; k < 3; ++k) c[k] = std::clamp(colours->get(v, k) * scale, 0.0, 1.0);
        return c;
      };
      // Triangles of the primitive
      auto add = [&](size_t a, size_t b, size_t c) {
        if (texture >= 0 || colours) {
          // Three interior points (barycentric 2/3, 1/6, 1/6: exact for quadratics), weighted by area
          const size_t tri[3] = {idx[a], idx[b], idx[c]};
          Rgb mean(0.0);
          for (int q = 0; q < 3; ++q) {
            double w[3] = {1 / 6.0, 1 / 6.0, 1 / 6.0};
            w[q] = 2 / 3.0;
            Rgb colour(0.0);
            for (int k = 0; k < 3; ++k) colour = colour + vertexColour(tri[k]) * w[k];
            if (texture >= 0) {
              Rgb tex = textures[texture].mean();
              if (uvs) {
                double u = 0, v = 0;
                for (int k = 0; k < 3; ++k) u += w[k] * uvs->get(tri[k], 0), v += w[k] * uvs->get(tri[k], 1);
                tex = textures[texture].at(u, v);
              }
              for (int k = 0; k < 3; ++k) colour[k] *= tex[k];
            }
            mean = mean + colour * (1 / 3.0);
          }
          const double area = 0.5 * length(cross(points[idx[b]] - points[idx[a]], points[idx[c]] - points[idx[a]]));
          colourSum[material] = colourSum[material] + mean * area;
          colourArea[material] += area;
          coloured[material] = true;
        }
        if (mirrored) std::swap(b, c);
        addModelFace(path, 0, {points[idx[a]], points[idx[b]], points[idx[c]]}, material, object, options, warnings,
                     scene.polygons);
      };
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (size_t k = 0; k + 2 < idx.size(); k += 3) add(k, k + 1, k + 2);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t k = 0; k + 2 < idx.size(); ++k) k % 2 ? add(k + 1, k, k + 2) : add(k, k + 1, k + 2);
      } else {
        for (size_t k = 1; k + 1 < idx.size(); ++k) add(0, k, k + 1);
      }
    }
  }
  if (scene.polygons.empty()) throw InputError(path, 0, "the glTF file has no usable triangles in its scene");

  // Base colours from textures and vertex colours: the factor × their area-weighted mean (one reflectance
  // per material: the solver has no texture)
  int averaged = 0;
  for (size_t m = 0; m < scene.materials.size(); ++m) {
    if (!coloured[m] || !(colourArea[m] > 0)) continue;
    const Rgb mean = colourSum[m] * (1 / colourArea[m]);
    for (int k = 0; k < 3; ++k) scene.materials[m].reflectance[k] *= mean[k];
    ++averaged;
  }
  if (averaged)
    warnings.add("colour_averaged", path, 0, "material with a base colour texture or vertex colours",
                 "materials with base colour textures or vertex colours",
                 "each given one reflectance: its base colour factor × the texture (and COLOR_0) averaged over its "
                 "surfaces, area-weighted, in linear units", averaged);

  // Perspective cameras of the default scene (glTF: looking along the node's −z, +y up), 512 pixels high
  const Bounds3 bounds = scene.bounds();
  std::set<std::string> names;
  for (const auto& [node, world] : cameraNodes) {
    if (node->camera >= static_cast<int>(model.cameras.size()))
      throw InputError(path, 0, "node '" + node->name + "' names camera " + std::to_string(node->camera) + ", which does not exist");
    const tinygltf::Camera& c = model.cameras[node->camera];
    if (c.type != "perspective") {
      warnings.add("orthographic_camera", path, 0, "orthographic camera", "orthographic cameras", "ignored");
      continue;
    }
    CameraDesc cam;
    cam.name = !c.name.empty() ? c.name : !node->name.empty() ? node->name : "camera " + std::to_string(node->camera);
    for (int k = 2; !names.insert(cam.name).second; ++k) cam.name = (c.name.empty() ? node->name : c.name) + " " + std::to_string(k);
    cam.fovYDeg = c.perspective.yfov * 180 / M_PI;
    if (!(cam.fovYDeg > 0 && cam.fovYDeg < 180))
      throw InputError(path, 0, "camera '" + cam.name + "': yfov must be in (0, π)");
    cam.height = 512;
    const double aspect = c.perspective.aspectRatio > 0 ? c.perspective.aspectRatio : 1;
    cam.width = static_cast<int>(std::lround(std::clamp(512 * aspect, 1.0, 8192.0)));
    cam.position = transformPoint(world, {0, 0, 0});
    Vec3 forward = transformPoint(world, {0, 0, -1}) - cam.position, up = transformPoint(world, {0, 1, 0}) - cam.position;
    if (!(length(forward) > 0) || !(length(cross(forward, up)) > 0))
      throw InputError(path, 0, "camera '" + cam.name + "': its node's transform collapses the view direction");
    forward = normalize(forward);
    // Look at the point of the view axis nearest the scene's centre (orbiting viewers turn about it)
    const double along = std::max(dot(bounds.center() - cam.position, forward), 1e-3 * length(bounds.diagonal()));
    cam.lookAt = cam.position + forward * along;
    cam.up = normalize(up);
    scene.cameras.push_back(cam);
  }
  return scene;
}

}  // namespace penumbra::detail
