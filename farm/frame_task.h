// One frame attempt, start to finish: evaluate the timeline, render, publish EXR, PNG and record. This is the
// one interface every backend calls: the local worker process, `bulbfarm worker --job DIR --frame N`, and a
// future Slurm array task. It writes only under final names by rename, record last, so whatever kills it
// leaves either a done frame or a frame that check_frame() says is not done.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

#include "farm/job.h"
#include "farm/record.h"
#include "renderer/render/film.h"

namespace bulbfarm::farm {

struct FrameTaskOptions {
  int threads = 1;                       // render threads (0: all cores)
  std::FILE* log = stderr;               // the attempt's log
  std::function<void(double)> progress;  // fraction of the attempt done, coarse (phases)
  std::function<void()> stop_heartbeat;  // used only by the test-only "hang" fault
};

// Throws Error on failure: OutputError when the job directory cannot take the files (the farm stops),
// anything else is a failed attempt (the farm retries).
FrameRecord render_and_publish_frame(const Job& job, int frame, int attempt, const FrameTaskOptions& options);

// The two halves of render_and_publish_frame, for a worker that publishes one frame while it renders the
// next (worker.cpp). Nothing is published by the first half; the second writes EXR, PNG, record.
struct RenderedFrame {
  Film film;
  FrameRecord record;  // everything but the files' hashes and the publication's times
  FrameMetadata meta;
  bool crash_before_record = false;  // the test-only "crash" fault
  std::chrono::steady_clock::time_point start;
  std::string timings;  // "render S, exr S, ..." for the attempt's log
};
RenderedFrame render_frame_attempt(const Job& job, int frame, int attempt, const FrameTaskOptions& options);
FrameRecord publish_rendered_frame(const Job& job, RenderedFrame& rendered, const FrameTaskOptions& options);

// Test-only fault switch, read from $BULBFARM_FAULT: comma-separated "KIND-frame=N[:attempt=K][:seconds=S]".
//   fail-frame   the attempt throws before rendering
//   crash-frame  the worker SIGKILLs itself after publishing the EXR and before the record
//   slow-frame   sleeps S seconds (default 30) before rendering, heartbeats continue
//   hang-frame   stops the heartbeat and sleeps forever
//   stall-frame  sleeps forever, heartbeats continue (a render that never returns)
// Without ":attempt=K" the fault hits every attempt of the frame. The scheduler's side of it,
// $BULBFARM_FAULT_CLOCK, runs the clock its limits are measured on ahead (scheduler.cpp).
struct Fault {
  enum Kind { kNone, kFail, kCrash, kSlow, kHang, kStall } kind = kNone;
  double seconds = 30;
};
Fault fault_for(const std::string& spec, int frame, int attempt);  // throws Error(kBadInput) on a bad spec

}  // namespace bulbfarm::farm
