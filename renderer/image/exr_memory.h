// OpenEXR streams over a byte vector: the encoder's output and the decoder's input, so a frame's EXR can be
// encoded, proven by decoding and hashed before one checked write publishes it (image_io.cpp), and the
// output benchmark times the same calls (bench/output/output_floor.cpp).
#pragma once

#include <ImfHeader.h>
#include <ImfIO.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

#include "renderer/scene/scene.h"

namespace bulbfarm {

// The header's compression method and level as `settings` ask (defined in image_io.cpp).
void set_exr_compression(Imf::Header& header, const ExrSettings& settings);

// The EXR is encoded into memory, then written with one checked write: a full disk is reported (OpenEXR's
// ~OutputFile writes the line offset table and swallows errors, so its own file stream could publish a
// truncated file), the bytes can be hashed without reading the file back, and the pixels can be decoded from
// exactly those bytes before they are published.
class MemoryOStream : public Imf::OStream {
 public:
  // `expected_bytes`: reserved up front, so that growing the buffer copies nothing in the common case.
  explicit MemoryOStream(size_t expected_bytes) : Imf::OStream("memory") { bytes_.reserve(expected_bytes); }
  void write(const char c[], int n) override {
    if (position_ + n > bytes_.size()) bytes_.resize(position_ + n);
    std::memcpy(bytes_.data() + position_, c, static_cast<size_t>(n));
    position_ += static_cast<size_t>(n);
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t pos) override { position_ = static_cast<size_t>(pos); }
  const std::vector<char>& bytes() const { return bytes_; }
  std::vector<char> take_bytes() && { return std::move(bytes_); }

 private:
  std::vector<char> bytes_;
  size_t position_ = 0;
};

// Reads an EXR held in memory (the bytes about to be published), without copying it.
class MemoryIStream : public Imf::IStream {
 public:
  explicit MemoryIStream(const std::vector<char>& bytes) : Imf::IStream("memory"), bytes_(bytes) {}
  bool isMemoryMapped() const override { return true; }
  bool read(char c[], int n) override {
    if (n < 0 || position_ + static_cast<size_t>(n) > bytes_.size())
      throw std::runtime_error("unexpected end of the EXR");
    std::memcpy(c, bytes_.data() + position_, static_cast<size_t>(n));
    position_ += static_cast<size_t>(n);
    return position_ < bytes_.size();
  }
  char* readMemoryMapped(int n) override {
    if (n < 0 || position_ + static_cast<size_t>(n) > bytes_.size())
      throw std::runtime_error("unexpected end of the EXR");
    char* at = const_cast<char*>(bytes_.data()) + position_;  // OpenEXR only reads through it
    position_ += static_cast<size_t>(n);
    return at;
  }
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t pos) override { position_ = static_cast<size_t>(pos); }

 private:
  const std::vector<char>& bytes_;
  size_t position_ = 0;
};

}  // namespace bulbfarm
