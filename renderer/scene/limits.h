// Limits of what bulbfarm renders, in one place: parse_scene refuses scenes beyond them (so `check` and
// `render` agree), and the kernel sizes its fixed arrays by them.
#pragma once

namespace bulbfarm {

// Each light has its own visibility buffer per ray (GBuffer::visibility is a fixed array).
inline constexpr int kMaxLights = 8;

// Levels of the object tree, the top level counted. The CSG evaluation keeps its values in a fixed array
// sized by this, because the DE is inlined into the march: no allocation per call.
inline constexpr int kMaxCsgNesting = 16;

// output.width and height, in pixels, and output.samples per pixel: also the range of every command's
// --width, --height and --samples.
inline constexpr int kMaxImageSide = 16384;
inline constexpr int kMaxSamples = 1024;

// output.frames and --frames stop here (10 million frames, 3.8 days at 30 fps), so that frame arithmetic
// (last - first + 1, frame + step) never leaves int.
inline constexpr int kMaxFrameNumber = 9'999'999;

}  // namespace bulbfarm
