// The points the primary march evaluated, for the benchmark's replay of them through the DE alone (see
// bench/runner/benchmark.cpp). Filled by Tracer::march_together on one thread; no effect on pixels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bulbfarm {

// The active lanes of every `stride`-th primary-march packet step (one DE call), in march order. When the
// points reach `capacity`, every other kept step is dropped and the stride doubles: a long march (a zoom
// frame's is several times the still's 6.3 million points) is sampled evenly over the whole frame, in
// memory bounded by capacity plus one step.
struct MarchRecord {
  size_t capacity = 0;
  std::vector<double> x, y, z;  // exact for float and double frames
  uint64_t stride = 1;          // 1: every step of the march is here

  // Called once per packet step, before it: whether to record its points (push_back to x, y, z).
  bool wants_step() { return steps_seen_++ % stride == 0; }
  // After a recorded step: the DE iterations its points took.
  void end_step(uint64_t iterations) {
    step_end_.push_back(x.size());
    step_iterations_.push_back(iterations);
    if (x.size() >= capacity && step_end_.size() > 1) drop_every_other_step();
  }
  uint64_t iterations() const {
    uint64_t sum = 0;
    for (const uint64_t i : step_iterations_) sum += i;
    return sum;
  }

 private:
  // Keeps the steps at even positions: steps 0, 2s, 4s, ... of the march, i.e. stride 2s from the start.
  void drop_every_other_step() {
    size_t out = 0, begin = 0, kept = 0;
    for (size_t s = 0; s < step_end_.size(); ++s) {
      const size_t end = step_end_[s];
      if (s % 2 == 0) {
        for (size_t i = begin; i < end; ++i, ++out) {
          x[out] = x[i];
          y[out] = y[i];
          z[out] = z[i];
        }
        step_end_[kept] = out;
        step_iterations_[kept] = step_iterations_[s];
        ++kept;
      }
      begin = end;
    }
    x.resize(out);
    y.resize(out);
    z.resize(out);
    step_end_.resize(kept);
    step_iterations_.resize(kept);
    stride *= 2;
  }

  uint64_t steps_seen_ = 0;
  std::vector<size_t> step_end_;  // per kept step: one past its last point
  std::vector<uint64_t> step_iterations_;
};

}  // namespace bulbfarm
