// penumbra view DIR: a browser viewer of a solve's output folder, DIR/viewer/index.html with three.js
// (from npm, copied beside it: no network needed) opening DIR/solution.glb from the scene's cameras.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "cli/output_dir.h"
#include "cli/viewer_page.h"
#include "core/error.h"
#include "radiosity/output.h"
#include "scene/scene.h"

namespace fs = std::filesystem;

namespace penumbra::cli {
namespace {

/// The files of the three.js npm package the page imports, relative to the package folder.
constexpr const char* kThreeFiles[] = {
    "build/three.module.js",           "build/three.core.js",          "examples/jsm/loaders/GLTFLoader.js",
    "examples/jsm/utils/BufferGeometryUtils.js", "examples/jsm/utils/SkeletonUtils.js",
    "examples/jsm/controls/OrbitControls.js",     "LICENSE",
};

/// The cameras and exposure solve recorded in stats.json (none when the file is older than `view`).
nlohmann::json viewsFrom(const fs::path& statsPath, double& exposure) {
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
  return cameras;
}

}  // namespace

Command addViewCommand(CLI::App& app, const LoadOptions&) {
  struct Options {
    std::string dir;
    std::string three = PENUMBRA_THREE_DIR;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("view", "Write DIR/viewer/index.html: the solution in a browser (three.js, offline)");
  sub->add_option("dir", opt->dir, "Output folder of penumbra solve (holds solution.glb)")->required();
  sub->add_option("--three", opt->three, "The three.js npm package folder (node_modules/three)")->capture_default_str();
  return {sub, [opt]() {
            // Check everything before writing anything
            const fs::path dir(opt->dir), glb = dir / "solution.glb";
            if (!fs::is_regular_file(glb))
              throw InputError(glb.string(), 0, "no solution here (penumbra solve SCENE --out DIR writes it)");
            const fs::path three(opt->three);
            for (const char* f : kThreeFiles)
              if (!fs::is_regular_file(three / f))
                throw InputError((three / f).string(), 0,
                                 "three.js not found (scripts/install-npm-tools.sh installs it into build/npm; "
                                 "or give --three node_modules/three)");
            double exposure = 0;
            nlohmann::json cameras = viewsFrom(dir / "stats.json", exposure);
            std::string name = dir.filename().string();
            if (name.empty()) name = dir.parent_path().filename().string();
            nlohmann::json cfg = {{"name", name},          {"exposure", exposure},
                                  {"efficacy", kDefaultLuminousEfficacy}, {"cameras", cameras},
                                  {"glb", "../solution.glb"}};
            // JSON inside a script element: no "</" may end it early
            std::string json = cfg.dump();
            for (size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 2)) json.replace(at, 2, "<\\/");

            // The page and three.js beside it
            const fs::path out = dir / "viewer";
            prepareOutputDir(out.string());
            for (const char* f : kThreeFiles) {
              std::error_code ec;
              fs::create_directories((out / "three" / f).parent_path(), ec);
              fs::copy_file(three / f, out / "three" / f, fs::copy_options::overwrite_existing, ec);
              if (ec) throw InputError((out / "three" / f).string(), 0, "cannot write: " + ec.message());
            }
            writeTextFile((out / "index.html").string(), viewerPage(json));
            std::fprintf(stderr,
                         "penumbra: viewer in %s/index.html. Browsers do not run module scripts from file:// pages, so "
                         "serve the folder: python3 -m http.server --directory %s 8000, then open "
                         "http://localhost:8000/viewer/ (or: chromium --allow-file-access-from-files %s/index.html)\n",
                         out.string().c_str(), dir.string().c_str(), out.string().c_str());
            return 0;
          }};
}

}  // namespace penumbra::cli
