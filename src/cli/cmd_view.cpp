// penumbra view DIR: a browser viewer of a solve's output folder, DIR/viewer/index.html: one page with
// three.js (from npm) and DIR/solution.glb embedded, opening from the scene's cameras, no server needed.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "cli/viewer_page.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/outputs.h"
#include "radiosity/output.h"
#include "scene/scene.h"

namespace fs = std::filesystem;

namespace penumbra::cli {
namespace {

/// The files of the three.js npm package the page embeds (relative to the package folder), by page id.
constexpr std::pair<const char*, const char*> kThreeFiles[] = {
    {"three-core", "build/three.core.js"},
    {"three-module", "build/three.module.js"},
    {"gltf-loader", "examples/jsm/loaders/GLTFLoader.js"},
    {"buffer-geometry-utils", "examples/jsm/utils/BufferGeometryUtils.js"},
    {"skeleton-utils", "examples/jsm/utils/SkeletonUtils.js"},
    {"orbit-controls", "examples/jsm/controls/OrbitControls.js"},
};

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The cameras and exposure solve recorded in stats.json (none when the file is older than `view`).
nlohmann::json viewsFrom(const fs::path& statsPath, double& exposure, std::string& name) {
  nlohmann::json cameras = nlohmann::json::array();
  exposure = 0;
  std::ifstream in(statsPath);
  if (!in) return cameras;
  nlohmann::json stats;
  try {
    stats = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(statsPath.string(), 0, std::string("invalid JSON: ") + e.what());
  }
  if (stats.contains("exposure") && stats["exposure"].is_number()) exposure = stats["exposure"].get<double>();
  if (stats.contains("cameras") && stats["cameras"].is_array()) cameras = stats["cameras"];
  if (stats.contains("scene") && stats["scene"].is_string()) name = stats["scene"].get<std::string>();
  return cameras;
}

}  // namespace

Command addViewCommand(CLI::App& app, const LoadOptions&) {
  struct Options {
    std::string dir;
    std::string three = PENUMBRA_THREE_DIR;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub =
      app.add_subcommand("view", "Write DIR/viewer/index.html: the solution in a browser (three.js inside, offline)");
  sub->add_option("dir", opt->dir, "Output folder of penumbra solve (holds solution.glb)")->required();
  sub->add_option("--three", opt->three, "The three.js npm package folder (node_modules/three)")->capture_default_str();
  return {sub, [opt]() {
            // Check everything before writing anything
            const fs::path dir(opt->dir), glb = dir / "solution.glb";
            if (!fs::is_regular_file(glb))
              throw InputError(glb.string(), 0, "no solution here (penumbra solve SCENE --out DIR writes it)");
            const fs::path three(opt->three);
            for (const auto& [id, f] : kThreeFiles)
              if (!fs::is_regular_file(three / f))
                throw InputError((three / f).string(), 0,
                                 "three.js not found (scripts/install-npm-tools.sh installs it into build/npm; "
                                 "or give --three node_modules/three)");
            // The scene's name, exposure and cameras from stats.json (else the folder's name, a framing view)
            double exposure = 0;
            std::string name = dir.filename().string();
            if (name.empty()) name = dir.parent_path().filename().string();
            nlohmann::json cameras = viewsFrom(dir / "stats.json", exposure, name);
            nlohmann::json cfg = {{"name", name},          {"exposure", exposure},
                                  {"efficacy", kDefaultLuminousEfficacy}, {"cameras", cameras}};
            // JSON inside a script element: no "</" may end it early
            std::string json = cfg.dump();
            for (size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 2))
              json.replace(at, 2, "<\\/");

            // One page with three.js and the solution in it, three.js's licence beside it
            std::vector<EmbeddedFile> files;
            for (const auto& [id, f] : kThreeFiles) files.push_back({id, readBytes(three / f)});
            files.push_back({"solution-glb", readBytes(glb)});
            const std::string page = viewerPage(json, files);
            const std::string licence = fs::is_regular_file(three / "LICENSE") ? readBytes(three / "LICENSE") : "";
            const fs::path out = dir / "viewer";
            prepareOutputDir(out.string());
            writeFileAtomically((out / "index.html").string(), page);
            if (!licence.empty()) writeFileAtomically((out / "three.js-LICENSE").string(), licence);
            std::fprintf(stderr,
                         "penumbra: viewer in %s/index.html (%.1f MB, three.js and the solution inside): open it in a "
                         "browser, e.g. xdg-open %s/index.html; no server or network needed\n",
                         out.string().c_str(), static_cast<double>(page.size()) / 1e6, out.string().c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
