// belay view: one self-contained HTML page that animates a result (scene.hpp computes its data).
// The page's JavaScript (three.js and the viewer, bundled by esbuild when belay is built) is
// read from the viewer's asset directory and inlined, with the data, into the page, so the page
// needs nothing but a browser with WebGL. Exit codes: 0 written, 1 the assets are missing or the
// page cannot be written, 2 bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "../commands.hpp"
#include "scene.hpp"

namespace belay::app {

namespace fs = std::filesystem;

namespace {

struct ViewArgs {
  std::string file, out, urdf;
};

constexpr const char* script_name = "belay_view.js";
constexpr const char* template_name = "viewer.html";

bool has_assets(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / script_name, ec) && fs::is_regular_file(dir / template_name, ec);
}

// The directory holding belay_view.js and viewer.html: $BELAY_VIEW_DIR, else the installed
// share/belay/view next to this executable, else the build tree's. Empty if none has both.
fs::path find_assets(std::vector<std::string>& tried) {
  if (const char* env = std::getenv("BELAY_VIEW_DIR"); env && *env) {
    tried.emplace_back(env);
    return has_assets(env) ? fs::path(env) : fs::path();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = (exe.parent_path() / BELAY_VIEW_ASSETS_INSTALLED).lexically_normal();
    tried.push_back(installed.string());
    if (has_assets(installed)) return installed;
  }
  tried.emplace_back(BELAY_VIEW_ASSETS_BUILD);
  return has_assets(BELAY_VIEW_ASSETS_BUILD) ? fs::path(BELAY_VIEW_ASSETS_BUILD) : fs::path();
}

// Why there are no assets: the note the build's asset step left (unavailable.txt) in one of the
// directories tried, else what configuring found.
std::string missing_reason(const std::vector<std::string>& tried) {
  std::vector<std::string> dirs = tried;
  dirs.emplace_back(BELAY_VIEW_ASSETS_BUILD);
  for (const auto& dir : dirs) {
    std::ifstream is(fs::path(dir) / "unavailable.txt");
    if (!is) continue;
    std::ostringstream ss;
    ss << is.rdbuf();
    std::string why = ss.str();
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    if (!why.empty()) return why;
  }
  const std::string note = BELAY_VIEW_CONFIGURE_NOTE;
  return note.empty() ? "the build step belay_view_assets has not run (build the target belay)"
                      : note;
}

std::string slurp(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  if (!is) throw std::runtime_error(p.string() + ": cannot read");
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

}  // namespace

Command add_view(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "view", "Write one self-contained HTML page animating a result.json (3D robot, plots)");
  auto a = std::make_shared<ViewArgs>();
  cmd->add_option("result", a->file, "A result.json written by belay solve")->required();
  cmd->add_option("-o,--output", a->out,
                  "The page to write (default: view.html next to the result)");
  cmd->add_option("--urdf", a->urdf,
                  "The robot's URDF, instead of the one the result's model describes (its q "
                  "must be the result's states q[0..nq-1], free-flyer root)");
  cmd->footer(
      "Models that describe a URDF in the result get the 3D view; every model gets the "
      "plots. Environment: BELAY_VIEW_DIR (the directory of belay_view.js and viewer.html).");
  return [a] {
    const nlohmann::json result = view::load_result(a->file);
    std::string why;
    const std::optional<view::Robot> robot = view::find_robot(result, a->file, a->urdf, why);
    const nlohmann::json data = view::view_data(result, a->file, robot, why);
    std::vector<std::string> tried;
    const fs::path assets = find_assets(tried);
    if (assets.empty()) {
      std::cerr << "belay: view cannot write a page: the viewer's JavaScript (" << script_name
                << ") was not built into this installation.\n  Why: " << missing_reason(tried)
                << "\n  Looked in:\n";
      for (const auto& t : tried) std::cerr << "    " << t << "\n";
      return 1;
    }
    const std::string page =
        view::assemble_page(slurp(assets / template_name), slurp(assets / script_name), data);
    const fs::path out =
        a->out.empty() ? fs::path(a->file).parent_path() / "view.html" : fs::path(a->out);
    {
      std::ofstream os(out, std::ios::binary);
      os << page;
      if (!os.flush()) {
        std::cerr << fmt::format("belay: cannot write {}\n", out.string());
        return 1;
      }
    }
    if (!robot) std::cerr << "belay: no 3D view (" << why << "): the page has the plots only\n";
    for (const auto& note : data["notes"])
      std::cerr << "belay: note: " << note.get<std::string>() << "\n";
    std::cout << fmt::format("belay: viewer written to {} ({} nodes, {}; {:.0f} kB)\n",
                             out.string(), data["time"].size(),
                             robot ? fmt::format("3D view of {} visuals from {}",
                                                 robot->visuals.size(), robot->urdf_source)
                                   : std::string("plots only"),
                             static_cast<double>(page.size()) / 1024.0);
    return 0;
  };
}

}  // namespace belay::app
