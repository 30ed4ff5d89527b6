#include "bench/output/output_floor.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <OpenColorIO/OpenColorIO.h>
#include <half.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "base/error.h"
#include "base/sha1.h"
#include "renderer/image/display_lut.h"
#include "renderer/image/exr_memory.h"
#include "renderer/image/image_io.h"

namespace bulbfarm::bench {

namespace OCIO = OCIO_NAMESPACE;

OutputFloor measure_output_floor(const Film& film, int repetitions) {
  OutputFloor floor;
  const size_t n = static_cast<size_t>(film.width) * film.height;
  const ExrSettings settings;  // the defaults
  const ExrLayout layout = exr_layout(film, settings);

  std::vector<std::vector<Imath::half>> halves(Film::kChannelCount);
  floor.half_conversion = best_of(repetitions, [&] {
    for (int c = 0; c < Film::kChannelCount; ++c) {
      if (layout[c] != ChannelType::kHalf) continue;
      halves[c].resize(n);
      for (size_t i = 0; i < n; ++i) halves[c][i] = Imath::half(film.planes[c][i]);
    }
  });

  Imf::Header header(film.width, film.height);
  set_exr_compression(header, settings);
  Imf::FrameBuffer source;
  const size_t width = static_cast<size_t>(film.width);
  size_t bytes_per_pixel = 0;
  for (int c = 0; c < Film::kChannelCount; ++c) {
    if (layout[c] == ChannelType::kOmitted) continue;
    const bool half = layout[c] == ChannelType::kHalf;
    header.channels().insert(Film::kChannels[c], Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
    const size_t size = half ? sizeof(Imath::half) : sizeof(float);
    char* base = half ? reinterpret_cast<char*>(halves[c].data())
                      : reinterpret_cast<char*>(const_cast<float*>(film.planes[c].data()));
    source.insert(Film::kChannels[c], Imf::Slice(half ? Imf::HALF : Imf::FLOAT, base, size, size * width));
    bytes_per_pixel += size;
  }
  std::vector<char> file;
  floor.exr_encode = best_of(repetitions, [&] {
    MemoryOStream out(bytes_per_pixel * n + 16 * film.height + 65536);
    {
      Imf::OutputFile exr(out, header, 0);
      exr.setFrameBuffer(source);
      exr.writePixels(film.height);
    }
    file = std::move(out).take_bytes();
  });

  // Decoded into buffers of the file's own types: no conversion beyond what the method needs.
  std::vector<std::vector<char>> decoded(Film::kChannelCount);
  floor.exr_decode = best_of(repetitions, [&] {
    MemoryIStream in(file);
    Imf::InputFile exr(in, 0);
    Imf::FrameBuffer target;
    for (int c = 0; c < Film::kChannelCount; ++c) {
      if (layout[c] == ChannelType::kOmitted) continue;
      const bool half = layout[c] == ChannelType::kHalf;
      const size_t size = half ? sizeof(Imath::half) : sizeof(float);
      decoded[c].resize(size * n);
      target.insert(Film::kChannels[c],
                    Imf::Slice(half ? Imf::HALF : Imf::FLOAT, decoded[c].data(), size, size * width));
    }
    exr.setFrameBuffer(target);
    exr.readPixels(0, film.height - 1);
  });

  // The pixel hash streams every stored value as a float, R, G, B, A included.
  size_t stored = 0;
  for (int c = 0; c < Film::kChannelCount; ++c) stored += layout[c] != ChannelType::kOmitted;
  const std::vector<float> canonical(n * stored, 0.5f);
  floor.sha1 = best_of(repetitions, [&] {
    Sha1 pixels, seal;
    pixels.update(canonical.data(), canonical.size() * sizeof(float));
    seal.update(file.data(), file.size());
    (void)pixels.finish(HexCase::kUpper);
    (void)seal.finish(HexCase::kLower);
  });

  const OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(ocio_config_path().c_str());
  auto transform = OCIO::DisplayViewTransform::Create();
  transform->setSrc(OCIO::ROLE_SCENE_LINEAR);
  transform->setDisplay(config->getDefaultDisplay());
  transform->setView(config->getDefaultView(config->getDefaultDisplay()));
  // The default PNG's display transform: the tables baked from the processor (baked once per process, so
  // not part of a frame's cost).
  const DisplayLut lut = DisplayLut::bake(config->getProcessor(transform));
  std::vector<float> rgba(n * 4);
  std::vector<uint8_t> codes(n * 4);
  floor.display = 1e30;
  for (int r = 0; r < repetitions; ++r) {
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 4; ++c) rgba[i * 4 + c] = film.planes[c][i];
    floor.display = std::min(floor.display, best_of(1, [&] { lut.apply(rgba.data(), n, codes.data()); }));
  }
  return floor;
}

}  // namespace bulbfarm::bench
