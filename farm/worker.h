// The `bulbfarm worker` process. Two modes, both around render_and_publish_frame:
//  - loop: long-lived, spawned by the scheduler; commands on stdin, replies on stdout (protocol.h), a
//    heartbeat every second from its own thread, the attempt's log as its stdout/stderr during a frame.
//  - one-shot (--frame N): renders one attempt of one frame and exits; what a Slurm array task calls.
#pragma once

#include <string>

#include "farm/record.h"

namespace bulbfarm::farm {

// Returns the process exit status (0 when told to quit or when stdin closes).
int run_worker_loop(const std::string& job_dir, int threads);

// attempt 0: the next free attempt number. A frame that is already done is not rendered again (its record is
// returned and *rendered is false). Appends frame_started/frame_done/attempt_failed to the journal.
FrameRecord run_worker_once(const std::string& job_dir, int frame, int threads, int attempt, bool* rendered);

}  // namespace bulbfarm::farm
