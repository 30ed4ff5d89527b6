#include "renderer/render/cell_shell.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <variant>

#include "base/measure.h"
#include "renderer/proxies/proxy_bvh.h"
#include "renderer/render/kernels.h"

namespace bulbfarm {
namespace {

std::atomic<uint64_t> g_builds{0};

// One node of the subdivision: its centre, and where its eight children start in the next level.
struct Node {
  double c[3];
  int64_t first_child = -1;
  enum State : uint8_t { kEmpty, kLeaf, kSplit } state = kEmpty;
  bool full = false;  // holds surface throughout: a leaf, or a split node of eight full children
};

// The shape's own DE (identity frame) at n points, by the scalar kernel in double: the reference path,
// so that no decision depends on the SIMD target the machine has.
struct ScalarDe {
  KernelScene ks;
  explicit ScalarDe(const ShapeParams& shape) {
    KernelNode node;
    node.shape = shape;
    ks.program.push_back(node);
    KernelRoot root;
    root.end = 1;
    ks.roots.push_back(root);
  }
  void operator()(const double* x, const double* y, const double* z, size_t n, double* d) const {
    kernel_entries().back().de_f64(ks, x, y, z, n, d);
  }
};

// Decides every node of one level (in parallel, each decision on its own) and appends the children of
// those that hold surface to `next`.
void decide_level(const ScalarDe& de, std::vector<Node>& level, double half, bool last, double halo,
                  std::vector<Node>* next) {
  const size_t n = level.size();
  std::vector<double> x(n), y(n), z(n), d(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = level[i].c[0];
    y[i] = level[i].c[1];
    z[i] = level[i].c[2];
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
    de(x.data() + r.begin(), y.data() + r.begin(), z.data() + r.begin(), r.size(), d.data() + r.begin());
  });
  // Every point of the cell is within the half-diagonal of its centre; the DE, divided by the safety
  // factor, is below the distance to the surface, so a cell passing this holds no point within the halo.
  const double reach = std::sqrt(3.0) * half + halo;
  for (size_t i = 0; i < n; ++i) {
    Node& node = level[i];
    if (d[i] / kCellSafety > reach) continue;  // NaN (never seen) keeps the cell: not > reach
    if (last) {
      node.state = Node::kLeaf;
      node.full = true;
      continue;
    }
    node.state = Node::kSplit;
    node.first_child = static_cast<int64_t>(next->size());
    const double q = half / 2;
    for (int k = 0; k < 8; ++k) {
      Node child;
      child.c[0] = node.c[0] + ((k & 1) ? q : -q);
      child.c[1] = node.c[1] + ((k & 2) ? q : -q);
      child.c[2] = node.c[2] + ((k & 4) ? q : -q);
      next->push_back(child);
    }
  }
}

void emit(const std::vector<std::vector<Node>>& levels, size_t level, size_t i, double half,
          std::vector<double>* boxes) {
  const Node& node = levels[level][i];
  if (node.state == Node::kEmpty) return;
  if (node.full) {
    for (int a = 0; a < 3; ++a) boxes->push_back(node.c[a] - half);
    for (int a = 0; a < 3; ++a) boxes->push_back(node.c[a] + half);
    return;
  }
  for (int k = 0; k < 8; ++k)
    emit(levels, level + 1, static_cast<size_t>(node.first_child) + k, half / 2, boxes);
}

std::vector<double> build_boxes(const ShapeParams& shape, double root_half, double halo, uint64_t* decided) {
  const ScalarDe de(shape);
  std::vector<std::vector<Node>> levels(kCellDepth + 1);
  levels[0].push_back(Node{{0, 0, 0}});
  double half = root_half;
  *decided = 0;
  for (int l = 0; l <= kCellDepth; ++l, half /= 2) {
    *decided += levels[l].size();
    decide_level(de, levels[l], half, l == kCellDepth, halo, l < kCellDepth ? &levels[l + 1] : nullptr);
  }
  // Bottom up: a split node whose eight children are full is full itself, and kept as one box.
  for (int l = kCellDepth - 1; l >= 0; --l)
    for (Node& node : levels[l]) {
      if (node.state != Node::kSplit) continue;
      bool all = true;
      for (int k = 0; k < 8 && all; ++k) all = levels[l + 1][static_cast<size_t>(node.first_child) + k].full;
      node.full = all;
    }
  std::vector<double> boxes;
  emit(levels, 0, 0, root_half, &boxes);
  return boxes;
}

// What identifies a shell: the shape's kind and every parameter its DE reads, then the cube, the halo and
// the reach.
std::vector<double> key_of(const ShapeParams& shape, double root_half, double halo, double reach) {
  std::vector<double> key{static_cast<double>(shape.index())};
  if (const auto* f = std::get_if<Fractal>(&shape)) {
    const double its = f->iterations;
    if (const auto* s = f->single<Mandelbox>()) {
      key.insert(key.end(), {0, s->scale, s->fold_limit, s->min_radius, s->fixed_radius, its, f->bailout});
    } else if (const auto* b = f->single<Mandelbulb>()) {
      key.insert(key.end(), {1, b->power, its, f->bailout, static_cast<double>(b->form)});
      if (f->julia) key.insert(key.end(), {f->c.x, f->c.y, f->c.z});
    }
  }
  key.insert(key.end(), {root_half, halo, reach, kCellSafety, static_cast<double>(kCellDepth)});
  return key;
}

float down(double v) {
  float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -INFINITY) : f;
}
float up(double v) {
  float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, INFINITY) : f;
}

// A scene's fractals (julia-field has 49 different ones, 98 MB) and an animation's last few parameter
// sets; past either limit the least recently used goes (a frame still using it keeps its shared_ptr).
constexpr size_t kCacheEntries = 128;
constexpr size_t kCacheBytes = size_t{512} << 20;
struct ShellCache {
  std::mutex mutex;
  std::map<std::vector<double>, std::pair<uint64_t, std::shared_ptr<const CellShell>>> shells;
  size_t bytes = 0;
  uint64_t clock = 0;
};
// Never destroyed: a shell's BVH released at exit would call into Embree's device (proxy_bvh.cpp), a
// function-local static that may already be gone by then.
ShellCache& cache() {
  static ShellCache* const c = new ShellCache;
  return *c;
}

}  // namespace

bool shape_has_cells(const ShapeParams& shape) {
  // The formulas whose shells were measured (cell_shell.h's safety factor): the plain Mandelbox and the
  // polar bulb, alone or in Julia mode.
  const auto* f = std::get_if<Fractal>(&shape);
  if (!f || f->fast == Fractal::Fast::kNone || f->clip) return false;  // (a cut face lies inside the shell)
  if (f->single<Mandelbox>()) return true;
  return f->single<Mandelbulb>()->power >= kCellMinPower;
}

std::vector<double> build_cell_boxes(const ShapeParams& shape, double root_half, double halo, int threads) {
  tbb::task_arena arena(threads);
  std::vector<double> boxes;
  uint64_t decided = 0;
  arena.execute([&] { boxes = build_boxes(shape, root_half, halo, &decided); });
  return boxes;
}

std::shared_ptr<const CellShell> cell_shell(const ShapeParams& shape, double root_half, double halo,
                                            double reach, bool* built) {
  const std::vector<double> key = key_of(shape, root_half, halo, reach);
  ShellCache& c = cache();
  std::lock_guard lock(c.mutex);  // one build at a time; another frame's thread waits for it
  if (built) *built = false;
  const auto found = c.shells.find(key);
  if (found != c.shells.end()) {
    found->second.first = ++c.clock;
    return found->second.second;
  }
  const auto start = std::chrono::steady_clock::now();
  auto shell = std::make_shared<CellShell>();
  shell->boxes_d = build_boxes(shape, root_half, halo, &shell->de_evaluations);
  shell->count = shell->boxes_d.size() / 6;
  shell->root_half = root_half;
  shell->halo = halo;
  shell->boxes_f.resize(shell->boxes_d.size());
  // Embree's boxes: grown past the float error of its traversal and of the kernel's float test, a few
  // ulps of the largest coordinate a ray that can still reach the cube has (the cube plus the reach).
  const double grow = std::ldexp(root_half + reach, -16);
  std::vector<float> grown(shell->boxes_d.size());
  for (size_t i = 0; i < shell->boxes_d.size(); ++i) {
    const bool lower = i % 6 < 3;
    shell->boxes_f[i] = lower ? down(shell->boxes_d[i]) : up(shell->boxes_d[i]);
    grown[i] = lower ? down(shell->boxes_d[i] - grow) : up(shell->boxes_d[i] + grow);
  }
  const size_t embree_before = embree_bytes_in_use();
  if (shell->count > 0) shell->bvh = std::make_unique<BoxBvh>(std::move(grown));
  const size_t embree_after = embree_bytes_in_use();
  shell->bytes = shell->boxes_d.size() * sizeof(double) + shell->boxes_f.size() * sizeof(float) +
                 (embree_after > embree_before ? embree_after - embree_before : 0);
  shell->build_seconds = seconds_since(start);
  ++g_builds;
  if (built) *built = true;
  while (!c.shells.empty() && (c.shells.size() >= kCacheEntries || c.bytes + shell->bytes > kCacheBytes)) {
    auto oldest = c.shells.begin();
    for (auto it = c.shells.begin(); it != c.shells.end(); ++it)
      if (it->second.first < oldest->second.first) oldest = it;
    c.bytes -= oldest->second.second->bytes;
    c.shells.erase(oldest);
  }
  c.bytes += shell->bytes;
  c.shells.emplace(key, std::make_pair(++c.clock, shell));
  return shell;
}

void clear_cell_shell_cache() {
  ShellCache& c = cache();
  std::lock_guard lock(c.mutex);
  c.shells.clear();
  c.bytes = 0;
}

uint64_t cell_shell_builds() { return g_builds.load(); }

}  // namespace bulbfarm
