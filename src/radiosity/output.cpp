#include "radiosity/output.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"

namespace penumbra {
namespace {

void writeAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path, 0, "cannot write file");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError(path, 0, "cannot write file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path, 0, "cannot write file");
  }
}

nlohmann::json rgbJson(const Rgb& c) { return nlohmann::json::array({c.r, c.g, c.b}); }

/// Display colour: radiance B/π scaled by 2^exposure, clamped, sRGB-encoded, 8 bits.
uint8_t displayByte(double radiosity, double exposure) {
  double v = std::clamp(radiosity / M_PI * std::exp2(exposure), 0.0, 1.0);
  v = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  return static_cast<uint8_t>(std::lround(v * 255));
}

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

void writeTextFile(const std::string& path, const std::string& text) { writeAtomically(path, text); }

nlohmann::json solverStatsJson(const Solver& solver) {
  const SolverStats& st = solver.stats();
  const SolverOptions& o = solver.options();
  nlohmann::json j;
  j["leaves"] = solver.mesh().leafCount();
  j["elements"] = solver.mesh().elementCount();
  j["links"] = solver.links().size();
  j["links_by_class"] = {{"unoccluded", solver.linkCount(LinkClass::Unoccluded)},
                         {"partial", solver.linkCount(LinkClass::Partial)},
                         {"occluded", solver.linkCount(LinkClass::Occluded)}};
  j["rays"] = st.rays;
  j["iterations"] = st.iterations.size();
  j["converged"] = st.converged;
  j["time_s"] = {{"total", st.totalSeconds},
                 {"initial_linking", st.linkSeconds},
                 {"refine", st.refineSeconds},
                 {"solve", st.solveSeconds}};
  j["emitted_power"] = rgbJson(solver.emittedPower());
  j["total_power"] = rgbJson(solver.totalPower());
  j["options"] = {{"bf_eps", o.bfEps},     {"min_area", o.minArea},         {"rays", o.rays},
                  {"max_iterations", o.maxIterations}, {"tolerance", o.tolerance}, {"seed", o.seed}};
  return j;
}

void writeConvergenceCsv(const std::string& path, const Solver& solver) {
  std::ostringstream s;
  s << "iteration,links,leaves,new_links,rays,sweeps,time_s,max_delta_b\n";
  for (const IterationRecord& r : solver.stats().iterations)
    s << r.iteration << ',' << r.links << ',' << r.leaves << ',' << r.newLinks << ',' << r.rays << ','
      << r.sweeps << ',' << r.seconds << ',' << r.maxDeltaB << '\n';
  writeAtomically(path, s.str());
}

void writeSolutionPly(const std::string& path, const Solver& solver, double exposure) {
  const Mesh& mesh = solver.mesh();
  const std::vector<Rgb> vertexValues = solver.vertexRadiosity();
  std::vector<int> leaves = mesh.leaves();
  // Compact vertex numbering over the vertices the leaves use.
  std::vector<int> remap(mesh.vertexCount(), -1);
  std::vector<int> used;
  for (int e : leaves) {
    const Element& el = mesh.element(e);
    for (int k = 0; k < el.cornerCount; ++k)
      if (remap[el.corners[k]] < 0) {
        remap[el.corners[k]] = static_cast<int>(used.size());
        used.push_back(el.corners[k]);
      }
  }
  size_t faces = 0;
  for (int e : leaves) faces += mesh.element(e).cornerCount >= 3 ? 1 : 0;
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment penumbra radiosity solution: radiosity in W/m^2\n"
    << "element vertex " << used.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "property float radiosity_r\nproperty float radiosity_g\nproperty float radiosity_b\n"
    << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    << "element face " << faces << "\nproperty list uchar int vertex_indices\n"
    << "property float radiosity_r\nproperty float radiosity_g\nproperty float radiosity_b\nend_header\n";
  std::string bytes = h.str();
  for (int v : used) {
    const Vec3& p = mesh.vertex(v);
    const Rgb& b = vertexValues[v];
    put<float>(bytes, static_cast<float>(p.x));
    put<float>(bytes, static_cast<float>(p.y));
    put<float>(bytes, static_cast<float>(p.z));
    put<float>(bytes, static_cast<float>(b.r));
    put<float>(bytes, static_cast<float>(b.g));
    put<float>(bytes, static_cast<float>(b.b));
    put<uint8_t>(bytes, displayByte(b.r, exposure));
    put<uint8_t>(bytes, displayByte(b.g, exposure));
    put<uint8_t>(bytes, displayByte(b.b, exposure));
  }
  for (int e : leaves) {
    const Element& el = mesh.element(e);
    if (el.cornerCount < 3) continue;
    put<uint8_t>(bytes, el.cornerCount);
    for (int k = 0; k < el.cornerCount; ++k) put<int32_t>(bytes, remap[el.corners[k]]);
    const Rgb& b = solver.radiosity(e);
    put<float>(bytes, static_cast<float>(b.r));
    put<float>(bytes, static_cast<float>(b.g));
    put<float>(bytes, static_cast<float>(b.b));
  }
  writeAtomically(path, bytes);
}

}  // namespace penumbra
