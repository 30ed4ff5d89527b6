// PNG sequence -> video through ffmpeg (found on PATH), checked with ffprobe, published atomically.
//
// H.264 MP4 (video/NAME.mp4): libx264, yuv420p, BT.709 matrix from swscale (out_color_matrix=bt709, limited
// range), padded to even dimensions, tagged colour_primaries=bt709, colorspace=bt709 and
// color_trc=iec61966-2-1: the PNGs are sRGB-encoded (OCIO sRGB display), so the sRGB transfer is what the
// samples really are. ProRes 422 HQ master (video/NAME.mov, on request): prores_ks profile 3, yuv422p10le,
// tagged by the prores_metadata bitstream filter, which can only say bt709 for the transfer (ProRes has no
// sRGB code), so the master carries bt709/bt709/bt709.
#pragma once

#include <string>
#include <vector>

#include "farm/job.h"
#include "farm/journal.h"

namespace bulbfarm::farm {

struct VideoResult {
  std::string path;
  int frames = 0;
};

// Every frame of the job must have its PNG; otherwise Error(kFailure) listing the missing frames (no video).
// ffmpeg or ffprobe missing from PATH: Error(kFailure) naming the tool; the frames are untouched.
std::vector<VideoResult> make_videos(const Job& job, bool prores, const Journal& journal);

// Absolute path of `tool` on $PATH, or empty.
std::string find_on_path(const std::string& tool);

// The ffmpeg argument lists (without the program name), exposed for tests and documentation.
std::vector<std::string> h264_arguments(const std::string& pattern, int start_number, double fps, int frames,
                                        const std::string& output);
std::vector<std::string> prores_arguments(const std::string& pattern, int start_number, double fps,
                                          int frames, const std::string& output);

}  // namespace bulbfarm::farm
