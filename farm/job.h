// A job directory: the truth about one render of one timeline.
//
//   DIR/job.json                 frozen timeline JSON + its content hash + bulbfarm version + settings
//                                + deliverables (what a run makes besides the frames) + the passes
//                                written where the timeline names none (default_passes; a job without
//                                it keeps bulbfarm 0.3's output defaults: every pass but interior, RLE)
//   DIR/frames/NAME.####.exr     scene-linear EXR with passes;  NAME.####.png  display-referred (OCIO)
//   DIR/records/NAME.####.json   the frame record (record.h); a frame is done iff it matches the files
//   DIR/logs/NAME.####.attempt-K.log   one log per frame attempt
//   DIR/journal.jsonl            append-only event log (journal.h)
//   DIR/video/NAME.mp4 (.mov)    the assembled video
//   DIR/cache/display-*.lut      the PNG display tables (derived: checked on load, rebuilt if bad)
//   DIR/job.lock                 flock()ed by the farm that runs the job
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/json_doc.h"
#include "farm/frame_range.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm::farm {

// What decides the contents of the job's files (as opposed to how they are computed: workers, threads).
struct JobSettings {
  FrameSelection frames;
  std::string display;  // PNG display/view through OCIO; empty: the config's defaults
  std::string view;
};

// What a run makes besides the frames. The job remembers it: `resume` makes what the run it continues asked
// for, until --video/--no-video (and the others) say otherwise (issue 27: an interrupted `run --no-video
// --no-report` resumed into a video and a report).
struct JobDeliverables {
  bool video = true;    // video/NAME.mp4
  bool prores = false;  // video/NAME.mov as well
  bool report = true;   // report/index.html, kept current while the job renders (local backend)
  friend bool operator==(const JobDeliverables&, const JobDeliverables&) = default;
};

class Job {
 public:
  // Creates DIR (and its subdirectories) for `timeline`, or reopens it if it already holds a job of the same
  // timeline. A job made from a different timeline, or with a different display/view, is refused with
  // Error(kBadInput) saying what differs. A different frame selection is accepted and stored (frames are
  // keyed by number, so the records of other frames stay valid). `resumed` tells which case it was.
  static Job create_or_open(const std::string& dir, const Timeline& timeline,
                            const std::string& timeline_path, const JobSettings& settings, bool* resumed);
  // Opens an existing job (resume, status, verify, worker) and creates nothing: the read-only commands must
  // not, and a writer calls make_directories(). Throws Error(kBadInput) if DIR holds no job.
  static Job open(const std::string& dir);
  // frames/, records/, logs/, video/: what a run writes into (a deleted one comes back).
  void make_directories() const;

  const std::string& dir() const { return dir_; }
  const Timeline& timeline() const { return *timeline_; }
  const JobSettings& settings() const { return settings_; }
  const JobDeliverables& deliverables() const { return deliverables_; }
  // Remembers `d` for the runs to come (rewrites job.json if it changes); call under the job's lock.
  void set_deliverables(const JobDeliverables& d);
  const std::string& source() const { return source_; }  // path of the timeline the job was made from
  const std::string& name() const { return name_; }      // output.name: the frame file stem
  int width() const { return width_; }
  int height() const { return height_; }
  // The frozen timeline's output settings (output is the same for every frame): EXR options, PNG on/off.
  const OutputSettings& output() const { return output_; }
  double fps() const { return timeline_->fps(); }
  std::vector<int> frames() const { return settings_.frames.frames(); }

  std::string frames_dir() const { return dir_ + "/frames"; }
  std::string records_dir() const { return dir_ + "/records"; }
  std::string logs_dir() const { return dir_ + "/logs"; }
  std::string video_dir() const { return dir_ + "/video"; }
  // Derived data, rebuilt when absent or altered (the PNG's display tables).
  std::string cache_dir() const { return dir_ + "/cache"; }
  std::string journal_path() const { return dir_ + "/journal.jsonl"; }
  std::string lock_path() const { return dir_ + "/job.lock"; }

  std::string frame_stem(int frame) const;  // "NAME.0012"
  std::string exr_name(int frame) const { return frame_stem(frame) + ".exr"; }
  std::string png_name(int frame) const { return frame_stem(frame) + ".png"; }
  std::string exr_path(int frame) const { return frames_dir() + "/" + exr_name(frame); }
  std::string png_path(int frame) const { return frames_dir() + "/" + png_name(frame); }
  std::string record_path(int frame) const { return records_dir() + "/" + frame_stem(frame) + ".json"; }
  std::string log_path(int frame, int attempt) const;
  // 1 + the highest attempt number that has a log for `frame` (attempt numbers grow over resumes).
  int next_attempt(int frame) const;
  std::vector<std::string> attempt_logs(int frame) const;  // existing logs of `frame`, oldest first

  // Rough upper bound of the bytes one frame's files take (free-space checks).
  uint64_t frame_bytes_estimate() const;

 private:
  Job() = default;
  static Job from_json(const std::string& dir, const Json& job_json);
  Json to_json() const;

  std::string dir_;
  std::shared_ptr<const Timeline> timeline_;
  Json frozen_timeline_;
  std::string timeline_hash_;
  std::string source_;
  std::string created_;
  std::string created_by_version_;
  JobSettings settings_;
  JobDeliverables deliverables_;
  std::string name_;
  int width_ = 0, height_ = 0;
  OutputSettings output_;  // the frozen timeline's, with default_passes_ where it names no passes
  PassSet default_passes_ = {};
};

// What differs between two timeline documents, one line per change ("/output/width: 48 -> 64",
// "track /camera/position: /keys/1/value: [..] -> [..]"), at most `limit` lines plus "... and N more".
std::vector<std::string> describe_timeline_changes(const Json& before, const Json& after, size_t limit = 8);

}  // namespace bulbfarm::farm
