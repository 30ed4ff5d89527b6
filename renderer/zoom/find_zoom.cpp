#include "renderer/zoom/find_zoom.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "base/error.h"
#include "base/format.h"
#include "renderer/image/look.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene_json.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

Json vec_json(const Vec3d& v) { return Json::array({v.x, v.y, v.z}); }

// One scale of the path: the camera looks along `dir` at `target` (a point on the surface) from
// `distance` away.
struct Level {
  Vec3d target, dir;
  double distance = 1;
  Vec3d camera() const { return target - dir * distance; }
};

// A fractal leaf whose iterations ramp with depth: resolving detail at scale s takes about
// log(1/s) / log(growth) more iterations (growth: the power of a bulb, |scale| of a box).
struct FractalLeaf {
  std::string pointer;  // JSON pointer of its "iterations"
  int base = 12;
  double growth = 8;
};

void collect_fractals(const Object& o, const std::string& pointer, std::vector<FractalLeaf>* out) {
  if (const auto* csg = std::get_if<Csg>(&o.node)) {
    for (size_t i = 0; i < csg->children.size(); ++i)
      collect_fractals(csg->children[i], pointer + "/objects/" + std::to_string(i), out);
    return;
  }
  if (const auto* f = std::get_if<Fractal>(&std::get<ShapeParams>(o.node)))
    out->push_back({pointer + "/iterations", f->iterations, f->growth()});
}

std::vector<FractalLeaf> fractals_of(const Scene& scene) {
  std::vector<FractalLeaf> out;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    collect_fractals(scene.objects[i], "/objects/" + std::to_string(i), &out);
  return out;
}

// The tree with its plain leaves (spheres, boxes) taken out, and CSG nodes left with no child: what the
// zoom may dive into. Its DE at a surface point says whether that point is on a fractal.
std::vector<Object> fractals_only(const std::vector<Object>& objects) {
  std::vector<Object> kept;
  for (const Object& o : objects) {
    if (const auto* csg = std::get_if<Csg>(&o.node)) {
      Object node = o;
      std::get<Csg>(node.node).children = fractals_only(csg->children);
      if (!std::get<Csg>(node.node).children.empty()) kept.push_back(std::move(node));
    } else if (std::holds_alternative<Fractal>(std::get<ShapeParams>(o.node))) {
      kept.push_back(o);
    }
  }
  return kept;
}

// A surface point is a fractal's when the fractals alone come this close to it, in units of the view
// distance there (a blend of a smooth union passes; a sphere beside the fractal does not).
constexpr double kOnFractal = 0.02;

int iterations_at(const FractalLeaf& leaf, double scale) {
  if (!(scale > 0 && scale <= 1)) return leaf.base;  // NaN would reach the int cast below
  const double extra = std::ceil(std::log(1 / scale) / std::log(leaf.growth) - 1e-9);
  return static_cast<int>(std::clamp(leaf.base + std::max(extra, 0.0), 1.0, 1000.0));
}

// Sets every ramped leaf's iterations for a view at `scale` of the start distance.
void set_iterations(Object& o, double scale) {
  if (auto* csg = std::get_if<Csg>(&o.node)) {
    for (Object& child : csg->children) set_iterations(child, scale);
    return;
  }
  if (auto* f = std::get_if<Fractal>(&std::get<ShapeParams>(o.node))) {
    f->iterations = iterations_at({"", f->iterations, f->growth()}, scale);
    f->finish();
  }
}

// splitmix64: the candidates' jitter, a pure function of (seed, level, candidate).
double jitter(uint64_t seed, int level, int candidate) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(level) * 0xBF58476D1CE4E5B9ull +
               static_cast<uint64_t>(candidate) * 0x94D049BB133111EBull;
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) / 9007199254740992.0 - 0.5;  // [-0.5, 0.5)
}

struct Candidate {
  double u = 0.5, v = 0.5;  // centre, as fractions of the probe's width and height
  double score = -std::numeric_limits<double>::infinity();
  double coverage = 0, coherence = 0, breaks = 0;
  Vec3d dir;
  double t = 0;  // where the centre ray meets the surface
};

// How much fine structure the window shows (see find_zoom.h). Every term is in [0, 1].
void score_window(const Film& film, const LumaPlane& luma, const PixelRect& r, Candidate* c) {
  double alpha = 0, dark = 0, n = 0, hits = 0, log_z = 0, log_z2 = 0;
  Vec3d normal_sum;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      n += 1;
      alpha += film.at(Film::kA, x, y);
      dark += luma.at(x, y) < kDarkLuminance;
      const float z = film.at(Film::kZ, x, y);
      if (!std::isfinite(z)) continue;
      hits += 1;
      log_z += std::log(z);
      log_z2 += std::log(z) * std::log(z);
      normal_sum =
          normal_sum + Vec3d{film.at(Film::kNX, x, y), film.at(Film::kNY, x, y), film.at(Film::kNZ, x, y)};
    }
  // Depth breaks: pixels whose right or lower neighbour is much nearer or farther, or hit/miss across. A
  // clean silhouette has a line of them; a tangle of thin filaments (which alias into noise in motion)
  // has them everywhere.
  double breaks = 0;
  for (int y = r.y0; y + 1 < r.y1; ++y)
    for (int x = r.x0; x + 1 < r.x1; ++x) {
      const float z = film.at(Film::kZ, x, y);
      for (const float zn : {film.at(Film::kZ, x + 1, y), film.at(Film::kZ, x, y + 1)})
        if (std::isfinite(z) != std::isfinite(zn) ||
            (std::isfinite(z) && std::fabs(std::log(zn / z)) > 0.1)) {
          breaks += 1;
          break;
        }
    }
  c->coverage = alpha / n;
  const double coverage_term = 1 - 2 * std::fabs(c->coverage - 0.5);
  double depth_term = 0, normal_term = 0;
  if (hits > 1) {
    const double mean = log_z / hits;
    depth_term = std::min(1.0, std::sqrt(std::max(log_z2 / hits - mean * mean, 0.0)) / 0.35);
    normal_term = 1 - std::sqrt(dot(normal_sum, normal_sum)) / hits;
  }
  c->coherence = gradient_coherence(luma, r);
  const double offset = std::hypot(c->u - 0.5, c->v - 0.5) / 0.5;
  c->breaks = breaks / n;
  c->score = coverage_term + 0.5 * depth_term + 0.5 * normal_term - 1.2 * c->coherence - dark / n -
             0.25 * offset - 3 * std::max(0.0, c->breaks - 0.12);
}

// The probe's view of a level: the scene from the level's camera at the probe's size, iterations for
// its depth.
Scene probe_scene(const Scene& base, const Level& level, double scale, const ZoomPlanOptions& o) {
  Scene s = base;
  s.output.width = o.probe_width;
  s.output.height = o.probe_height;
  s.output.samples = 1;
  s.camera.position = level.camera();
  s.camera.target = level.target;
  for (Object& obj : s.objects) set_iterations(obj, scale);
  return s;
}

// The distance from p to the nearest surface, as the renderer estimates it (its view distance there).
double clearance(const Scene& scene, const Vec3d& p) {
  Scene at = scene;
  at.camera.position = p;
  return view_distance(at);
}
// How clear of the surface a camera must stay, in units of its distance to the target.
constexpr double kClearance = 0.1;

// A probe's view: its coverage, and the regions one step smaller, best first (none when no candidate's
// centre ray meets the surface).
struct ProbeResult {
  double coverage = 0;
  double coherence = 0;  // of the whole view, as `look` measures a frame
  std::vector<Candidate> ranked;
  int on_plain = 0;  // candidates refused because their centre ray met a plain shape
};

ProbeResult rank_regions(const Scene& output, const Scene& probe, const Level& level, int index,
                         double next_distance, const ZoomPlanOptions& o) {
  const Film film = render_frame(probe, 0, RenderOptions{o.threads});
  const LumaPlane luma = display_luminance(film);
  const int ww = std::max(4, static_cast<int>(std::lround(o.probe_width / o.step)));
  const int wh = std::max(4, static_cast<int>(std::lround(o.probe_height / o.step)));
  const Vec3d up = normalized(probe.camera.up);
  constexpr int kGrid = 9;
  ProbeResult result;
  const FrameLook look = measure_look(film);
  result.coverage = look.coverage;
  result.coherence = look.coherence;
  Scene fractals = probe;
  fractals.objects = fractals_only(probe.objects);
  std::vector<Candidate>& ranked = result.ranked;
  for (int gy = 0; gy < kGrid; ++gy)
    for (int gx = 0; gx < kGrid; ++gx) {
      const int id = gy * kGrid + gx;
      const double cell = 0.6 / (kGrid - 1);
      Candidate c;
      c.u = std::clamp(0.2 + gx * cell + cell * jitter(o.seed, index, 2 * id), 0.15, 0.85);
      c.v = std::clamp(0.2 + gy * cell + cell * jitter(o.seed, index, 2 * id + 1), 0.15, 0.85);
      const double cx = c.u * o.probe_width, cy = c.v * o.probe_height;
      const PixelRect r{static_cast<int>(cx - ww / 2.0), static_cast<int>(cy - wh / 2.0),
                        static_cast<int>(cx - ww / 2.0) + ww, static_cast<int>(cy - wh / 2.0) + wh};
      if (r.x0 < 0 || r.y0 < 0 || r.x1 > o.probe_width || r.y1 > o.probe_height) continue;
      c.dir = pixel_direction(probe, cx, cy);
      if (std::fabs(dot(c.dir, up)) > 0.97) continue;  // the camera's up would be along the view
      // The surface as the output frames at the next level resolve it.
      const std::optional<double> t =
          cast_ray(probe, level.camera(), c.dir, epsilon_at(output, next_distance));
      // The next camera sits on this ray, next_distance before the surface: it must stay ahead of this one.
      if (!t || *t < 1.5 * next_distance) continue;
      c.t = *t;
      if (!o.allow_plain) {
        if (fractals.objects.empty() ||
            clearance(fractals, level.camera() + c.dir * c.t) > kOnFractal * next_distance) {
          ++result.on_plain;
          continue;
        }
      }
      // The camera must stay clear of the surface on its way in, or the surface's relative lengths
      // shrink with it and filaments sweep past the lens.
      const Vec3d next_camera = level.camera() + c.dir * (c.t - next_distance);
      const Vec3d halfway = level.camera() + c.dir * (0.5 * (c.t - next_distance));
      if (clearance(probe, next_camera) < kClearance * next_distance ||
          clearance(probe, halfway) < kClearance * (c.t - 0.5 * (c.t - next_distance)))
        continue;
      score_window(film, luma, r, &c);
      ranked.push_back(c);
    }
  // Stable: equal scores keep grid order, so the plan never depends on the sort's implementation.
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return result;
}

// Catmull-Rom through p[k-1..k+2] (clamped at the ends) at u in [0, 1] of segment k.
template <class V>
V catmull_rom(const std::vector<V>& p, int k, double u) {
  const int last = static_cast<int>(p.size()) - 1;
  const V& p0 = p[std::max(k - 1, 0)];
  const V& p1 = p[k];
  const V& p2 = p[std::min(k + 1, last)];
  const V& p3 = p[std::min(k + 2, last)];
  const double u2 = u * u, u3 = u2 * u;
  return (p1 * 2 + (p2 - p0) * u + (p0 * 2 - p1 * 5 + p2 * 4 - p3) * u2 + (p1 * 3 - p0 - p2 * 3 + p3) * u3) *
         0.5;
}

}  // namespace

Json plan_zoom(const Timeline& source, const ZoomPlanOptions& o) {
  if (!(o.depth >= kMinZoomDepth && o.depth < 1))
    throw bad_input(
        "--depth must be in [" + significant(kMinZoomDepth, 3) + ", 1), got " + significant(o.depth, 3),
        "depth is the end distance over the start distance: 1e-5 zooms in 100,000 times");
  if (o.frames < 2) throw bad_input("--frames must be at least 2, got " + std::to_string(o.frames));
  if (!(o.step > 1)) throw bad_input("the zoom step must be > 1, got " + significant(o.step, 3));

  // The scene as at the source's first frame, with a zoom's default shadow reach made explicit.
  Json base = source.evaluate_json(source.first_frame());
  if (!base.contains("render")) base["render"] = Json::object();
  if (!base["render"].contains("shadow_reach")) base["render"]["shadow_reach"] = Json{{"relative", 4}};
  Scene scene = parse_scene(JsonDoc::parse_text(base.dump(), source.file()));
  const std::vector<FractalLeaf> fractals = fractals_of(scene);
  if (fractals.empty() && !o.allow_plain)
    throw bad_input("the scene has no fractal to zoom into (only spheres and boxes)",
                    "add a fractal object, or pass --allow-plain to zoom into a plain shape's surface");

  // Levels from the start view down to the depth, an equal zoom factor apart.
  const int levels =
      std::max(1, static_cast<int>(std::ceil(std::log(1 / o.depth) / std::log(o.step) - 1e-9)));
  const double step = std::pow(1 / o.depth, 1.0 / levels);
  const Vec3d start_dir = normalized(scene.camera.target - scene.camera.position);
  const double start = std::sqrt(
      dot(scene.camera.target - scene.camera.position, scene.camera.target - scene.camera.position));
  const std::optional<double> t0 =
      cast_ray(scene, scene.camera.position, start_dir, epsilon_at(scene, start));
  // A camera inside a surface sees it at t = 0, and every scale below would be 0/0.
  if (!(view_distance(scene) > 0) || (t0 && !(*t0 > 0)))
    throw bad_input("the camera is inside a surface: there is no view to zoom from",
                    "move camera.position out of the objects (bulbfarm render FILE and look)");
  const double d0 = t0 ? *t0 : start;
  // Epsilon never drops below render.epsilon_floor (1e-12 by default): past a zoom of about 1e-10 the floor
  // would hold the last frames' epsilon, at the output's resolution, above their pixels and flatten them,
  // and the probes' views with them. The plan lowers it to a power of ten a hundred times below that
  // epsilon, for its probes and in the timeline it writes.
  Scene unfloored = scene;
  unfloored.render.epsilon_floor = 0;
  const double end_epsilon = epsilon_at(unfloored, d0 * o.depth);
  if (scene.render.epsilon_floor > end_epsilon / 100) {
    const double floor = std::pow(10.0, std::floor(std::log10(end_epsilon / 100)));
    if (o.report) {
      o.report->scene_floor = scene.render.epsilon_floor;
      o.report->lowered_floor = floor;
    }
    scene.render.epsilon_floor = floor;
    base["render"]["epsilon_floor"] = floor;
  }
  std::vector<Level> path{{scene.camera.position + start_dir * d0, start_dir, d0}};
  // A depth-first search over levels. At each level the best few regions are looked at one level ahead
  // (the next view rendered whole) and ranked by their own score, the next view's coverage and the best
  // score on from there. A region is taken only if the view it leads to is watchable (coverage within
  // kCoverage, coherence below kCoherence, and a way on); where none is, the search backs up a level and
  // takes that level's next region. The views between levels are interpolations of these, so a path of
  // watchable levels makes watchable frames. The search is bounded (about max_probes views: the bound is
  // checked between levels); if it finds no such path it returns the greedy one (each level's best region,
  // as if every view were watchable) and says so.
  auto ranked_at = [&](const Level& level, int k) {
    return rank_regions(scene, probe_scene(scene, level, level.distance / d0, o), level, k,
                        level.distance / step, o);
  };
  auto next_level = [&](const Level& level, const Candidate& c) {
    return Level{level.camera() + c.dir * c.t, c.dir, level.distance / step};
  };
  constexpr size_t kLookAhead = 6;
  constexpr double kCoverage[2] = {0.22, 0.88}, kCoherence = 0.62;
  const int max_probes = 12 * levels + 24;
  struct Option {
    Candidate region;
    ProbeResult after;  // the view it leads to (the next level's probe, reused when it is taken)
    double total;
    bool watchable;
  };
  struct Step {
    Level level;
    std::vector<Option> options;  // best first
    size_t taken = 0;
  };
  int probes = 0;
  // The options at `level` (index k): its best regions, each with the view it leads to scored.
  auto options_at = [&](const Level& level, int k, const ProbeResult& here) {
    std::vector<Option> options;
    for (size_t i = 0; i < here.ranked.size() && i < kLookAhead; ++i) {
      // The next view itself, whole: its coverage is what the frames there will show.
      ProbeResult after = ranked_at(next_level(level, here.ranked[i]), k + 1);
      ++probes;
      const double view_term = 1 - 2 * std::fabs(after.coverage - 0.5);
      const double total = here.ranked[i].score + 2 * view_term - (view_term < 0.25 ? 5 : 0) +
                           (after.ranked.empty() ? -10.0 : after.ranked.front().score);
      const bool way_on = k + 1 == levels || !after.ranked.empty();
      const bool watchable = after.coverage >= kCoverage[0] && after.coverage <= kCoverage[1] &&
                             after.coherence < kCoherence && way_on;
      options.push_back({here.ranked[i], std::move(after), total, watchable});
    }
    std::stable_sort(options.begin(), options.end(),
                     [](const Option& a, const Option& b) { return a.total > b.total; });
    return options;
  };
  const ProbeResult first = ranked_at(path.back(), 0);
  ++probes;
  if (first.ranked.empty()) {
    if (first.on_plain > 0)
      throw bad_input(
          "no fractal in view: the camera's probe rays meet only plain shapes (spheres, boxes)",
          "point the camera at the fractal (bulbfarm render FILE and look), or pass --allow-plain "
          "to zoom into a plain shape's surface");
    throw bad_input("no surface in view: no probe ray of the scene's camera meets the fractal",
                    "point the camera at the fractal (bulbfarm render FILE and look)");
  }
  const std::vector<Option> first_options = options_at(path.back(), 0, first);
  std::vector<Step> steps{{path.back(), first_options}};
  bool found = false;
  while (!steps.empty() && probes <= max_probes) {
    Step& at = steps.back();
    const int k = static_cast<int>(steps.size()) - 1;
    while (at.taken < at.options.size() && !at.options[at.taken].watchable) ++at.taken;
    if (at.taken == at.options.size()) {
      steps.pop_back();  // no watchable way on from here: back up and take the level above's next
      if (!steps.empty()) ++steps.back().taken;
      continue;
    }
    const Level next = next_level(at.level, at.options[at.taken].region);
    if (k + 1 == levels) {
      found = true;
      break;
    }
    std::vector<Option> options = options_at(next, k + 1, at.options[at.taken].after);
    steps.push_back({next, std::move(options)});
  }
  std::vector<Candidate> regions;  // regions[k] leads from path[k] to path[k + 1]
  if (found) {
    path.clear();
    for (const Step& st : steps) {
      path.push_back(st.level);
      regions.push_back(st.options[st.taken].region);
    }
    path.push_back(next_level(steps.back().level, regions.back()));
  } else {
    // No watchable path within the bound: each level's best region (the views each leads to are already
    // rendered, so a level costs only its own look-ahead).
    std::vector<Option> options = first_options;
    for (int k = 0; k < levels; ++k) {
      const Level& level = path.back();
      if (options.empty())
        throw bad_input("the zoom lost the surface at level " + std::to_string(k) + " (distance " +
                            significant(level.distance, 3) + ")",
                        "try another --seed");
      regions.push_back(options.front().region);
      path.push_back(next_level(level, regions.back()));
      if (k + 1 < levels) options = options_at(path.back(), k + 1, options.front().after);
    }
  }
  if (o.report) {
    o.report->watchable = found;
    o.report->probes = probes;
  }
  for (size_t k = 0; k < regions.size() && o.progress; ++k) {
    const Candidate& c = regions[k];
    o.progress(static_cast<int>(k) + 1, levels,
               "distance " + significant(path[k + 1].distance, 3) + ", region (" + significant(c.u, 3) +
                   ", " + significant(c.v, 3) + "), coverage " + significant(c.coverage, 3) + ", coherence " +
                   significant(c.coherence, 3) + ", depth breaks " + significant(c.breaks, 3) + ", score " +
                   significant(c.score, 3));
  }

  // The path between levels: the target's offset from the final target in units of the level's distance,
  // and the view direction, each a Catmull-Rom curve over levels; the distance falls at a constant rate.
  // In world units the targets' steps shrink by the zoom factor per level and a spline through them
  // would swing out of the view; in units of the distance they are all of one size.
  const Vec3d final_target = path.back().target;
  std::vector<Vec3d> offsets, dirs;
  for (const Level& l : path) {
    offsets.push_back((l.target - final_target) * (1 / l.distance));
    dirs.push_back(l.dir);
  }
  Json position_keys = Json::array(), target_keys = Json::array();
  for (int f = 0; f < o.frames; ++f) {
    const double lambda = static_cast<double>(levels) * f / (o.frames - 1);
    const int k = std::min(static_cast<int>(lambda), levels - 1);
    const double u = lambda - k;
    const double distance = d0 * std::pow(step, -lambda);
    const Vec3d target =
        f == o.frames - 1 ? final_target : final_target + catmull_rom(offsets, k, u) * distance;
    const Vec3d dir = normalized(catmull_rom(dirs, k, u));
    position_keys.push_back({{"frame", f}, {"value", vec_json(target - dir * distance)}});
    target_keys.push_back({{"frame", f}, {"value", vec_json(target)}});
  }

  Json out = {{"version", 1}};
  for (auto it = base.begin(); it != base.end(); ++it) out[it.key()] = it.value();
  out["output"]["frames"] = Json::array({0, o.frames - 1});
  out["camera"]["position"] = position_keys[0]["value"];
  out["camera"]["target"] = target_keys[0]["value"];
  Json tracks = Json::array({{{"path", "/camera/position"}, {"keys", position_keys}},
                             {{"path", "/camera/target"}, {"keys", target_keys}}});
  for (const FractalLeaf& leaf : fractals) {
    const int end = iterations_at(leaf, o.depth);
    if (end == leaf.base) continue;
    // A track needs its path in the scene: a fractal that left `iterations` at its default gets it written.
    const Json::json_pointer at(leaf.pointer);
    if (!out.contains(at)) out[at] = leaf.base;
    tracks.push_back({{"path", leaf.pointer},
                      {"keys", Json::array({{{"frame", 0}, {"value", leaf.base}},
                                            {{"frame", o.frames - 1}, {"value", end}}})}});
  }
  out["tracks"] = tracks;
  return out;
}

}  // namespace bulbfarm
