// snell trace / view / demo — whole scenes through the non-sequential tracer, drawn by snell::viz
// (docs/CLI.md, docs/SCENES.md).
//
//   snell trace SCENE [--png F] [--vtp F] [--vtm F] [--camera-png F] [view and trace options]
//   snell view SCENE [view and trace options]       an interactive window
//   snell demo [--out DIR]                          every built-in scene into DIR (./snell-out)
//
// SCENE is a scene file, or the name of a built-in scene (snell trace prism) when no file of that
// name exists.
#include "commands.hpp"

#include <snell/core/error.hpp>
#include <snell/core/trace.hpp>
#if SNELL_CLI_HAVE_GEOMETRY
#include <snell/geometry/scene_file.hpp>
#endif
#if SNELL_CLI_HAVE_VIZ
#include <snell/viz.hpp>
#endif

#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace snell::cli {
namespace {

constexpr std::string_view common_options =
    "view options (the PNG and the window):\n"
    "  --view cross-section|perspective   default cross-section (the x-z plane, seen from -y)\n"
    "  --plane xz|xy|yz                    the cross-section's plane (default xz)\n"
    "  --color wavelength|weight|depth     what a ray's colour shows (default wavelength)\n"
    "  --background dark|white             default dark\n"
    "  --size WxH                          pixels (default 1200x800)\n"
    "  --draw-min-weight W                 leave out segments lighter than W (default 0.05:\n"
    "                                      weak Fresnel reflections; 0 draws every segment)\n"
    "trace options:\n"
    "  --max-depth N      interfaces a path may meet (default 32)\n"
    "  --min-weight W     drop children lighter than W (default 1e-3)\n"
    "  --no-fresnel       follow the refracted child only (TIR still reflects)\n"
    "  --threads N        at most N threads (default: all); results do not depend on it\n";

[[noreturn]] void usage_error(const std::string& message) { throw std::invalid_argument(message); }

template <class T> T parse_number(std::string_view option, std::string_view text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size())
    usage_error(std::string(option) + ": not a number: '" + std::string(text) + "'");
  return value;
}

#if SNELL_CLI_HAVE_VIZ
// What the pictures leave out by default: the weak Fresnel reflections (2 % at water, 4 % at
// glass at normal incidence) that would otherwise double every ray drawn; TIR and strong
// grazing reflections stay. The tracer still traces them (the summary counts them).
FanOptions drawing_defaults() {
  FanOptions f;
  f.min_weight = 0.05;
  return f;
}
#endif

struct Settings {
  std::string scene;  // file or built-in name
  std::string png, vtp, vtm, camera_png, out_dir = "snell-out";
  TraceOptions trace;
#if SNELL_CLI_HAVE_VIZ
  ViewOptions view;
  FanOptions fan = drawing_defaults();
#endif
};

// Parses the options every scene command shares; `extra` handles the command's own (returns
// true if it took the option, advancing i past its value).
template <class Extra>
Settings parse(std::string_view command, Args args, bool want_scene, Extra extra) {
  Settings s;
  bool have_scene = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= args.size()) usage_error(std::string(a) + " needs a value");
      return args[++i];
    };
    if (extra(a, value, s)) continue;
#if SNELL_CLI_HAVE_VIZ
    if (a == "--view") {
      const std::string_view v = value();
      if (v == "cross-section") s.view.view = View::cross_section;
      else if (v == "perspective") s.view.view = View::perspective;
      else usage_error("--view: expected cross-section or perspective, got '" + std::string(v) + "'");
      continue;
    }
    if (a == "--plane") {
      const std::string_view v = value();
      if (v == "xz") s.view.plane = SectionPlane::xz;
      else if (v == "xy") s.view.plane = SectionPlane::xy;
      else if (v == "yz") s.view.plane = SectionPlane::yz;
      else usage_error("--plane: expected xz, xy or yz, got '" + std::string(v) + "'");
      continue;
    }
    if (a == "--color" || a == "--colour") {
      const std::string_view v = value();
      if (v == "wavelength") s.view.color_by = ColorBy::wavelength;
      else if (v == "weight") s.view.color_by = ColorBy::weight;
      else if (v == "depth") s.view.color_by = ColorBy::depth;
      else usage_error(std::string(a) + ": expected wavelength, weight or depth, got '" + std::string(v) + "'");
      continue;
    }
    if (a == "--background") {
      const std::string_view v = value();
      if (v == "dark") s.view.background = Background::dark;
      else if (v == "white") s.view.background = Background::white;
      else usage_error("--background: expected dark or white, got '" + std::string(v) + "'");
      continue;
    }
    if (a == "--draw-min-weight") {
      s.fan.min_weight = parse_number<double>(a, value());
      continue;
    }
    if (a == "--size") {
      const std::string_view v = value();
      const std::size_t x = v.find('x');
      if (x == std::string_view::npos) usage_error("--size: expected WxH, got '" + std::string(v) + "'");
      s.view.width = parse_number<int>("--size", v.substr(0, x));
      s.view.height = parse_number<int>("--size", v.substr(x + 1));
      continue;
    }
#endif
    if (a == "--max-depth") { s.trace.max_depth = parse_number<int>(a, value()); continue; }
    if (a == "--min-weight") { s.trace.min_weight = parse_number<double>(a, value()); continue; }
    if (a == "--threads") { s.trace.threads = parse_number<int>(a, value()); continue; }
    if (a == "--no-fresnel") { s.trace.fresnel_reflections = false; continue; }
    if (a.size() > 1 && a[0] == '-') usage_error("unknown option '" + std::string(a) + "'");
    if (!want_scene || have_scene) usage_error("unexpected argument '" + std::string(a) + "'");
    s.scene = a, have_scene = true;
  }
  if (want_scene && !have_scene) usage_error("no scene given (a scene file or a built-in name)");
  std::string why;
  if (!s.trace.IsValid(&why)) usage_error(why);
#if SNELL_CLI_HAVE_VIZ
  if (!s.view.IsValid(&why)) usage_error(why);
  if (!s.fan.IsValid(&why)) usage_error(why);
#endif
  (void)command;
  return s;
}

// What trace and demo need (built only with both snell::geometry and snell::viz).
#if SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ
std::string builtin_names() {
  std::string names;
  for (const BuiltinScene& b : builtin_scenes()) names += (names.empty() ? "" : ", ") + std::string(b.name);
  return names;
}

/// A scene file, or a built-in scene by name when no such file exists.
Scene load_scene(const std::string& name) {
  if (std::filesystem::exists(name)) return read_scene(name);
  for (const BuiltinScene& b : builtin_scenes())
    if (b.name == name) return parse_scene(b.json, "builtin:" + name);
  throw InvalidInput(name + ": no such file, and no built-in scene of that name (built in: " +
                     builtin_names() + ")");
}

/// "straw: 61 rays, 388 segments (120 refracted, 150 reflected, 12 TIR), 14 escaped, 30 cut, 2.1 ms".
void print_summary(const std::string& name, const TraceResult& r) {
  const TraceStats& s = r.stats;
  std::printf("%-10s %6zu rays %8zu segments  %6zu refracted %6zu reflected %6zu TIR  %6zu escaped"
              " %6zu cut  %8.2f ms\n",
              name.c_str(), s.rays, s.segments, s.refractions, s.reflections,
              s.total_internal_reflections, s.escaped, s.depth_cut + s.weight_cut, s.seconds * 1e3);
  for (std::size_t i = 0; i < r.rays.size(); ++i)
    if (!r.rays[i].error.empty()) std::fprintf(stderr, "  %s: %s\n", name.c_str(), r.rays[i].error.c_str());
}
#endif

int run_guarded(std::string_view command, std::string_view usage, const auto& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    if (dynamic_cast<const InvalidInput*>(&e)) {
      std::fprintf(stderr, "snell %.*s: %s\n", static_cast<int>(command.size()), command.data(), e.what());
      return exit_bad_input;
    }
    std::fprintf(stderr, "snell %.*s: %s\n%.*s", static_cast<int>(command.size()), command.data(),
                 e.what(), static_cast<int>(usage.size()), usage.data());
    return exit_usage;
  } catch (const std::runtime_error& e) {  // no display for the PNG or the window
    std::fprintf(stderr, "snell %.*s: %s\n", static_cast<int>(command.size()), command.data(), e.what());
    return exit_bad_input;
  }
}

#if SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ
/// Traces the camera's pixels (camera_trace_options: the refracted path only) and writes its PNG.
void write_camera(const Tracer& tracer, const Camera& camera, const std::string& path) {
  const TraceResult r = tracer.trace(camera_rays(camera), camera_trace_options());
  write_camera_png(tracer.scene(), camera, r, path);
  std::printf("%-10s camera '%s': %dx%d pixels, %zu segments, %.2f ms -> %s\n", "",
              camera.name.c_str(), camera.width, camera.height, r.stats.segments,
              r.stats.seconds * 1e3, path.c_str());
}

/// A camera's name reduced to letters, digits, '-' and '_' (for a file name).
std::string file_part(const std::string& name) {
  std::string out;
  for (const char c : name)
    out.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_');
  return out.empty() ? std::string("camera") : out;
}
#endif

bool wants_help(Args args) {
  for (std::string_view a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}

#if !(SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ)
int unavailable(const char* command) {
  std::fprintf(stderr, "snell %s: this snell was built without snell::geometry or snell::viz\n", command);
  return exit_usage;
}
#endif

}  // namespace

int trace_main(Args args) {
  const std::string usage = std::string(
      "usage: snell trace SCENE [--png FILE] [--vtp FILE] [--vtm FILE] [options]\n\n"
      "Traces a scene (a scene file, docs/SCENES.md, or a built-in scene's name) and prints a\n"
      "summary: rays, segments, refractions, reflections, total internal reflections, time.\n"
      "  --png FILE   the picture (off-screen VTK: needs an X server, e.g. xvfb-run -a)\n"
      "  --vtp FILE   the rays as VTK polydata (ParaView)\n"
      "  --vtm FILE   the rays and every object's surface as a VTK multiblock (ParaView)\n"
      "  --camera-png FILE  what the scene's first camera sees (one ray per pixel, traced\n"
      "               backwards; no X server needed); an error if the scene has no camera\n") +
      std::string(common_options) + "\nexit status: 0 done, 1 a ray refused or an output failed, 2 bad option or scene\n";
  if (wants_help(args)) return std::fputs(usage.c_str(), stdout), exit_ok;
#if !(SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ)
  return unavailable("trace");
#else
  return run_guarded("trace", usage, [&] {
    const Settings s = parse("trace", args, true, [](std::string_view a, auto value, Settings& out) {
      if (a == "--png") return out.png = value(), true;
      if (a == "--vtp") return out.vtp = value(), true;
      if (a == "--vtm") return out.vtm = value(), true;
      if (a == "--camera-png") return out.camera_png = value(), true;
      return false;
    });
    std::optional<Tracer> loaded;
    try {  // a scene that cannot be read, or that the tracer refuses (an open mesh)
      loaded.emplace(load_scene(s.scene));
    } catch (const InvalidInput& e) {
      std::fprintf(stderr, "snell trace: %s\n", e.what());
      return exit_usage;
    }
    const Tracer& tracer = *loaded;
    if (!s.camera_png.empty() && tracer.scene().cameras.empty()) {
      std::fprintf(stderr, "snell trace: %s: --camera-png: the scene has no camera (add one to its "
                   "\"cameras\", docs/SCENES.md)\n", s.scene.c_str());
      return exit_usage;
    }
    const TraceResult result = tracer.trace(s.trace);
    print_summary(std::filesystem::path(s.scene).stem().string(), result);
    if (!s.camera_png.empty()) write_camera(tracer, tracer.scene().cameras.front(), s.camera_png);
    if (!s.png.empty() || !s.vtp.empty() || !s.vtm.empty()) {
      const RayFan fan = ray_fan_from_trace(tracer.scene(), result, s.fan);
      if (!s.vtp.empty()) write_ray_fan_vtp(fan, s.vtp);
      if (!s.vtm.empty()) write_ray_fan_vtm(fan, s.vtm);
      if (!s.png.empty()) write_ray_fan_png(fan, s.png, s.view);
    }
    return result.stats.refused ? exit_bad_input : exit_ok;
  });
#endif
}

int view_main(Args args) {
  const std::string usage = std::string(
      "usage: snell view SCENE [options]\n\n"
      "Traces a scene and shows it in an interactive VTK window: left drag rotates, middle drag\n"
      "pans, the wheel zooms, 'r' re-frames, 'q' closes.\n") +
      std::string(common_options) + "\nexit status: 0 closed, 1 no display or a ray refused, 2 bad option or scene\n";
  if (wants_help(args)) return std::fputs(usage.c_str(), stdout), exit_ok;
#if !(SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ)
  return unavailable("view");
#else
  return run_guarded("view", usage, [&] {
    const Settings s = parse("view", args, true, [](std::string_view, auto, Settings&) { return false; });
    std::optional<Tracer> loaded;
    try {  // a scene that cannot be read, or that the tracer refuses (an open mesh)
      loaded.emplace(load_scene(s.scene));
    } catch (const InvalidInput& e) {
      std::fprintf(stderr, "snell view: %s\n", e.what());
      return exit_usage;
    }
    const Tracer& tracer = *loaded;
    const TraceResult result = tracer.trace(s.trace);
    print_summary(std::filesystem::path(s.scene).stem().string(), result);
    show_ray_fan_window(ray_fan_from_trace(tracer.scene(), result, s.fan), s.view, "snell view " + s.scene);
    return result.stats.refused ? exit_bad_input : exit_ok;
  });
#endif
}

int demo_main(Args args) {
  const std::string usage = std::string(
      "usage: snell demo [--out DIR] [options]\n\n"
      "Traces every built-in scene (docs/SCENES.md: a straw in a glass of water, a coin in a pond,\n"
      "an optical fibre, a prism, a fan across the critical angle) and writes, into DIR\n"
      "(default ./snell-out), NAME.png (when an X server is reachable; run under xvfb-run -a\n"
      "headless), NAME.vtm with its NAME_*.vtp pieces (the rays and every surface, for\n"
      "ParaView), and for every camera of a scene NAME_CAMERA.png: what that eye sees, one ray\n"
      "per pixel traced backwards (no X server needed; straw_side.png shows the straw snap at\n"
      "the waterline, coin_eye.png the coin float up). Prints one summary line per scene.\n") +
      std::string(common_options) + "\nexit status: 0 done, 1 an output failed, 2 bad option\n";
  if (wants_help(args)) return std::fputs(usage.c_str(), stdout), exit_ok;
#if !(SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ)
  return unavailable("demo");
#else
  return run_guarded("demo", usage, [&] {
    const Settings s = parse("demo", args, false, [](std::string_view a, auto value, Settings& out) {
      if (a == "--out") return out.out_dir = value(), true;
      return false;
    });
    std::error_code ec;
    std::filesystem::create_directories(s.out_dir, ec);
    if (ec) throw InvalidInput(s.out_dir + ": cannot create the output directory: " + ec.message());
    const bool png = offscreen_rendering_available();
    std::printf("snell demo: the built-in scenes, traced, into %s/\n", s.out_dir.c_str());
    int status = exit_ok;
    double total_seconds = 0;
    std::size_t total_segments = 0;
    for (const BuiltinScene& b : builtin_scenes()) {
      const std::string name(b.name);
      const Tracer tracer(parse_scene(b.json, "builtin:" + name));
      const TraceResult result = tracer.trace(s.trace);
      print_summary(name, result);
      total_seconds += result.stats.seconds, total_segments += result.stats.segments;
      if (result.stats.refused) status = exit_bad_input;
      const RayFan fan = ray_fan_from_trace(tracer.scene(), result, s.fan);
      const std::string base = s.out_dir + "/" + name;
      write_ray_fan_vtm(fan, base + ".vtm");
      if (png) write_ray_fan_png(fan, base + ".png", s.view);
      for (const Camera& c : tracer.scene().cameras)
        write_camera(tracer, c, base + "_" + file_part(c.name) + ".png");
    }
    std::printf("%zu segments in %.2f ms of tracing\n", total_segments, total_seconds * 1e3);
    if (!png)
      std::printf("no X server (DISPLAY is not set): PNGs skipped; run under xvfb-run -a for them\n");
    return status;
  });
#endif
}

}  // namespace snell::cli
