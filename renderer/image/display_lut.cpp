// DisplayLut: see display_lut.h for the idea. The invariants the code relies on:
// - The tail is per channel, so one OCIO evaluation of a pixel (x_r, x_g, x_b) gives each channel's curve
//   at its own x; the thresholds of all three channels are found together, 255 codes at a time.
// - Codes are monotone in the tail's input (an encoding curve is), so a code is found by counting the
//   thresholds at or below the value. If a tail were not monotone the count is still some code near it;
//   the self-check at the end of bake() measures what the tables give against the exact processor.
#include "renderer/image/display_lut.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "base/sha1.h"

namespace bulbfarm {

namespace OCIO = OCIO_NAMESPACE;

uint8_t to_8bit(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(v * 255.0f));
}

namespace {

// Floats as unsigned integers in the order of their values (-0 just below +0; no NaN is ever keyed).
uint32_t ordered_key(float v) {
  const uint32_t bits = std::bit_cast<uint32_t>(v);
  return (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
}
float from_ordered_key(uint32_t key) {
  return std::bit_cast<float>((key & 0x80000000u) ? key & 0x7fffffffu : ~key);
}

bool is_forward_matrix(const OCIO::ConstTransformRcPtr& t) {
  return t->getTransformType() == OCIO::TRANSFORM_TYPE_MATRIX &&
         t->getDirection() == OCIO::TRANSFORM_DIR_FORWARD;
}

// Operations that act on each channel alone, whatever their parameters.
bool is_per_channel(const OCIO::ConstTransformRcPtr& t) {
  switch (t->getTransformType()) {
    case OCIO::TRANSFORM_TYPE_EXPONENT:
    case OCIO::TRANSFORM_TYPE_EXPONENT_WITH_LINEAR:
    case OCIO::TRANSFORM_TYPE_LOG:
    case OCIO::TRANSFORM_TYPE_LOG_AFFINE:
    case OCIO::TRANSFORM_TYPE_LOG_CAMERA:
    case OCIO::TRANSFORM_TYPE_RANGE:
      return true;
    case OCIO::TRANSFORM_TYPE_MATRIX: {  // a diagonal one scales and offsets channels apart
      double m[16];
      std::dynamic_pointer_cast<const OCIO::MatrixTransform>(t)->getMatrix(m);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          if (r != c && m[r * 4 + c] != 0.0) return false;
      return true;
    }
    default:
      return false;
  }
}

OCIO::ConstCPUProcessorRcPtr cpu_of(const OCIO::GroupTransformRcPtr& group) {
  return OCIO::Config::CreateRaw()->getProcessor(group)->getDefaultCPUProcessor();
}

void apply_rgb(const OCIO::ConstCPUProcessorRcPtr& cpu, std::vector<float>& rgb) {
  OCIO::PackedImageDesc desc(rgb.data(), static_cast<long>(rgb.size() / 3), 1, 3);
  cpu->apply(desc);
}

}  // namespace

uint8_t DisplayLut::Channel::code(float m) const {
  if (!(m >= threshold[1])) return 0;  // also NaN
  if (m >= threshold[255]) return 255;
  const size_t bin = std::min<size_t>((ordered_key(m) - key0) >> shift, bin_code.size() - 1);
  int k = bin_code[bin];
  while (m >= threshold[k + 1]) ++k;
  return static_cast<uint8_t>(k);
}

DisplayLut DisplayLut::bake(const OCIO::ConstProcessorRcPtr& processor, const Shape& shape) {
  DisplayLut lut;
  lut.exact_ = processor->getDefaultCPUProcessor();
  const OCIO::GroupTransformRcPtr chain =
      processor->getOptimizedProcessor(OCIO::OPTIMIZATION_DEFAULT)->createGroupTransform();
  const int ops = chain->getNumTransforms();
  int lead_end = 0;
  while (lead_end < ops && is_forward_matrix(chain->getTransform(lead_end))) ++lead_end;
  int tail_begin = ops;
  while (tail_begin > lead_end && is_per_channel(chain->getTransform(tail_begin - 1))) --tail_begin;

  // Lead: the product of the leading matrices, in double (OCIO composes them in double too).
  double lead[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  for (int t = 0; t < lead_end; ++t) {
    const auto m = std::dynamic_pointer_cast<const OCIO::MatrixTransform>(chain->getTransform(t));
    double m44[16], off[4], next[12];
    m->getMatrix(m44);
    m->getOffset(off);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        double v = c == 3 ? off[r] : 0.0;
        for (int k = 0; k < 3; ++k) v += m44[r * 4 + k] * lead[k * 4 + c];
        next[r * 4 + c] = v;
      }
    }
    std::copy(next, next + 12, lead);
  }
  for (int i = 0; i < 12; ++i) lut.lead_[i] = static_cast<float>(lead[i]);

  const auto group_of = [&](int begin, int end) {
    OCIO::GroupTransformRcPtr g = OCIO::GroupTransform::Create();
    for (int t = begin; t < end; ++t) g->appendTransform(chain->getTransform(t)->createEditableCopy());
    return g;
  };
  const OCIO::ConstCPUProcessorRcPtr middle = cpu_of(group_of(lead_end, tail_begin));
  const OCIO::ConstCPUProcessorRcPtr tail = cpu_of(group_of(tail_begin, ops));

  // Middle: the grid's nodes are evenly spaced in the shaper's integer domain, node 0 at value 0.
  if (!lut.set_shape(shape))
    throw std::invalid_argument(
        "DisplayLut::Shape: per_octave a power of two up to 64, octaves 1-40, "
        "eps_exponent -40 to 0");
  const int n = lut.size_;
  const uint32_t step = (1u << 23) / static_cast<uint32_t>(shape.per_octave);
  std::vector<float> axis(n);
  for (int i = 0; i < n; ++i)
    axis[i] = static_cast<float>(static_cast<double>(std::bit_cast<float>(lut.base_bits_ + i * step)) -
                                 static_cast<double>(lut.eps_));
  lut.grid_.resize(static_cast<size_t>(n) * n * n * 3);
  for (int b = 0, at = 0; b < n; ++b)
    for (int g = 0; g < n; ++g)
      for (int r = 0; r < n; ++r, at += 3) {
        lut.grid_[at] = axis[r];
        lut.grid_[at + 1] = axis[g];
        lut.grid_[at + 2] = axis[b];
      }
  // One OCIO call per blue slice, the slices in parallel (a const CPU processor is thread-safe).
  const size_t slice = static_cast<size_t>(n) * n * 3;
  tbb::parallel_for(0, n, [&](int b) {
    OCIO::PackedImageDesc desc(lut.grid_.data() + b * slice, static_cast<long>(n) * n, 1, 3);
    middle->apply(desc);
  });

  // Tail: bisect, for every channel and code k, the least value whose code is at least k, over the values'
  // ordered keys in [-1, 2^20] (the middle's outputs are display-linear, about [0, 1]).
  const uint32_t lo_key = ordered_key(-1.0f), hi_key = ordered_key(0x1p20f);
  std::vector<uint32_t> lo(255 * 3, lo_key), hi(255 * 3, hi_key);
  std::vector<float> probe(255 * 3);
  const auto codes_at = [&](const std::vector<uint32_t>& keys, std::vector<uint8_t>& codes) {
    for (size_t i = 0; i < keys.size(); ++i) probe[i] = from_ordered_key(keys[i]);
    apply_rgb(tail, probe);
    codes.resize(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) codes[i] = to_8bit(probe[i]);
  };
  std::vector<uint8_t> lo_codes, hi_codes, mid_codes;
  codes_at(lo, lo_codes);
  codes_at(hi, hi_codes);
  std::vector<uint32_t> mid(255 * 3);
  for (int round = 0; round < 33; ++round) {
    for (size_t i = 0; i < mid.size(); ++i) mid[i] = lo[i] + (hi[i] - lo[i]) / 2;
    codes_at(mid, mid_codes);
    for (size_t i = 0; i < mid.size(); ++i) {
      const int k = static_cast<int>(i / 3) + 1;
      (mid_codes[i] >= k ? hi[i] : lo[i]) = mid[i];
    }
  }
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int c = 0; c < 3; ++c) {
    Channel& ch = lut.tail_[c];
    ch.threshold[0] = -kInf;
    ch.threshold[256] = kInf;
    for (int k = 1; k <= 255; ++k) {
      const size_t i = static_cast<size_t>(k - 1) * 3 + c;
      ch.threshold[k] = lo_codes[i] >= k ? -kInf : hi_codes[i] < k ? kInf : from_ordered_key(hi[i]);
    }
    // Codes step up with the value, so thresholds must not step down (a non-monotone tail's would).
    for (int k = 2; k <= 255; ++k) ch.threshold[k] = std::max(ch.threshold[k], ch.threshold[k - 1]);
    ch.index();
  }
  lut.self_check();

  std::ostringstream d;
  d << "lead " << lead_end << " matrices | middle " << (tail_begin - lead_end) << " ops in a " << n
    << "^3 grid"
    << " (" << shape.per_octave << " cells an octave from " << lut.eps_ << " to " << lut.top_ << ") | tail "
    << (ops - tail_begin) << " per-channel ops, exact; self-check: at most " << lut.checked_error_
    << " code values off";
  lut.description_ = d.str();
  return lut;
}

void DisplayLut::Channel::index() {
  // The bins span the finite thresholds (a curve that never reaches 255 has infinite ones at the top).
  const float first = threshold[1];
  float last = first;
  for (int k = 1; k <= 255; ++k)
    if (std::isfinite(threshold[k])) last = threshold[k];
  key0 = std::isfinite(first) ? ordered_key(first) : 0;
  const uint32_t span = std::isfinite(first) && std::isfinite(last) ? ordered_key(last) - key0 : 0;
  constexpr uint32_t kBins = 4096;
  shift = 0;
  while ((span >> shift) >= kBins) ++shift;
  bin_code.assign((span >> shift) + 1, 0);
  int k = 1;
  for (size_t bin = 0; bin < bin_code.size(); ++bin) {
    const float start = from_ordered_key(key0 + static_cast<uint32_t>(bin << shift));
    while (k < 255 && start >= threshold[k + 1]) ++k;
    bin_code[bin] = static_cast<uint8_t>(k);
  }
}

// The tables against the exact processor on points spread evenly over the shaper's domain (every channel
// on its own, so most are saturated colours: the hardest case for the table).
void DisplayLut::self_check() {
  constexpr int kProbes = 32768;
  std::vector<float> probe_rgba(kProbes * 4), exact_rgb(kProbes * 3);
  const double cells = static_cast<double>(size_ - 1);
  uint64_t state = 0x9E3779B97F4A7C15ull;  // a fixed seed: the check is part of the deterministic bake
  for (int p = 0; p < kProbes; ++p)
    for (int c = 0; c < 3; ++c) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double u = static_cast<double>(state >> 11) * 0x1p-53 * cells;
      const uint32_t bits = base_bits_ + static_cast<uint32_t>(u / static_cast<double>(inv_step_));
      const float x = static_cast<float>(static_cast<double>(std::bit_cast<float>(bits)) - eps_);
      probe_rgba[p * 4 + c] = exact_rgb[p * 3 + c] = x;
      probe_rgba[p * 4 + 3] = 1.0f;
    }
  apply_rgb(exact_, exact_rgb);
  std::vector<uint8_t> codes(kProbes * 4);
  apply(probe_rgba.data(), kProbes, codes.data());
  checked_error_ = 0;
  for (int p = 0; p < kProbes; ++p)
    for (int c = 0; c < 3; ++c)
      checked_error_ =
          std::max(checked_error_, std::abs(int{codes[p * 4 + c]} - int{to_8bit(exact_rgb[p * 3 + c])}));
}

namespace {

constexpr std::string_view kMagic = "bulbfarm display tables 1\n";

template <class T>
void put(std::string& out, const T* values, size_t count) {
  out.append(reinterpret_cast<const char*>(values), count * sizeof(T));
}
template <class T>
bool take(std::string_view in, size_t& at, T* values, size_t count) {
  if (in.size() - at < count * sizeof(T)) return false;
  std::memcpy(values, in.data() + at, count * sizeof(T));
  at += count * sizeof(T);
  return true;
}

}  // namespace

std::string DisplayLut::serialize() const {
  std::string out(kMagic);
  const int32_t header[5] = {shape_.eps_exponent, shape_.octaves, shape_.per_octave, checked_error_,
                             static_cast<int32_t>(description_.size())};
  put(out, header, 5);
  put(out, lead_, 12);
  put(out, grid_.data(), grid_.size());
  for (const Channel& ch : tail_) put(out, ch.threshold.data(), ch.threshold.size());
  out += description_;
  out += sha1_digest(out, HexCase::kLower);
  return out;
}

std::optional<DisplayLut> DisplayLut::deserialize(std::string_view bytes,
                                                  const OCIO::ConstProcessorRcPtr& processor) {
  constexpr size_t kDigest = 40;
  if (bytes.size() < kMagic.size() + kDigest || bytes.compare(0, kMagic.size(), kMagic) != 0) return {};
  const size_t body = bytes.size() - kDigest;
  if (sha1_digest(bytes.substr(0, body), HexCase::kLower) != bytes.substr(body)) return {};
  DisplayLut lut;
  size_t at = kMagic.size();
  int32_t header[5];
  if (!take(bytes, at, header, 5)) return {};
  if (!lut.set_shape(Shape{header[0], header[1], header[2]})) return {};
  lut.checked_error_ = header[3];
  lut.grid_.resize(static_cast<size_t>(lut.size_) * lut.size_ * lut.size_ * 3);
  if (!take(bytes, at, lut.lead_, 12) || !take(bytes, at, lut.grid_.data(), lut.grid_.size())) return {};
  for (Channel& ch : lut.tail_) {
    if (!take(bytes, at, ch.threshold.data(), ch.threshold.size())) return {};
    ch.index();
  }
  if (header[4] < 0 || body - at != static_cast<size_t>(header[4])) return {};
  lut.description_ = std::string(bytes.substr(at, body - at));
  lut.exact_ = processor->getDefaultCPUProcessor();
  return lut;
}

bool DisplayLut::set_shape(const Shape& shape) {
  if (shape.per_octave < 1 || shape.per_octave > 64 || !std::has_single_bit(unsigned(shape.per_octave)) ||
      shape.octaves < 1 || shape.octaves > 40 || shape.eps_exponent < -40 || shape.eps_exponent > 0)
    return false;
  shape_ = shape;
  size_ = shape.size();
  eps_ = std::ldexp(1.0f, shape.eps_exponent);
  top_ = std::ldexp(1.0f, shape.eps_exponent + shape.octaves) - eps_;
  base_bits_ = std::bit_cast<uint32_t>(eps_);
  inv_step_ = static_cast<float>(shape.per_octave) * 0x1p-23f;  // a float's octave is 2^23 steps of its bits
  return true;
}

void DisplayLut::apply(const float* rgba, size_t count, uint8_t* out) const {
  const int n = size_;
  const size_t sx = 3, sy = static_cast<size_t>(n) * 3, sz = static_cast<size_t>(n) * n * 3;
  const float last = static_cast<float>(n - 1);
  std::vector<size_t> outside;
  for (size_t p = 0; p < count; ++p) {
    const float* in = rgba + p * 4;
    float v[3], u[3];
    bool inside = true;
    for (int c = 0; c < 3; ++c) {
      const float* m = lead_ + c * 4;
      v[c] = m[0] * in[0] + m[1] * in[1] + m[2] * in[2] + m[3];
      inside = inside && v[c] >= 0.0f && v[c] <= top_;  // false for NaN
    }
    if (!inside) {
      outside.push_back(p);
      continue;
    }
    int cell[3];
    float f[3];
    for (int c = 0; c < 3; ++c) {
      u[c] = static_cast<float>(std::bit_cast<uint32_t>(v[c] + eps_) - base_bits_) * inv_step_;
      u[c] = std::min(u[c], last);
      cell[c] = std::min(static_cast<int>(u[c]), n - 2);
      f[c] = u[c] - static_cast<float>(cell[c]);
    }
    // Tetrahedral interpolation: the cube's tetrahedron that holds the point is chosen by the order of the
    // fractions; its four corners are walked from the cell's origin one axis at a time, largest first.
    size_t order[3] = {sx, sy, sz};
    float w[3] = {f[0], f[1], f[2]};
    if (w[0] < w[1]) std::swap(w[0], w[1]), std::swap(order[0], order[1]);
    if (w[1] < w[2]) std::swap(w[1], w[2]), std::swap(order[1], order[2]);
    if (w[0] < w[1]) std::swap(w[0], w[1]), std::swap(order[0], order[1]);
    const float* c0 = grid_.data() + cell[0] * sx + cell[1] * sy + cell[2] * sz;
    const float* c1 = c0 + order[0];
    const float* c2 = c1 + order[1];
    const float* c3 = c2 + order[2];
    uint8_t* o = out + p * 4;
    for (int c = 0; c < 3; ++c) {
      const float m = (1.0f - w[0]) * c0[c] + (w[0] - w[1]) * c1[c] + (w[1] - w[2]) * c2[c] + w[2] * c3[c];
      o[c] = tail_[c].code(m);
    }
  }
  if (outside.empty()) return;
  std::vector<float> rgb(outside.size() * 3);
  for (size_t i = 0; i < outside.size(); ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = rgba[outside[i] * 4 + c];
  apply_rgb(exact_, rgb);
  for (size_t i = 0; i < outside.size(); ++i)
    for (int c = 0; c < 3; ++c) out[outside[i] * 4 + c] = to_8bit(rgb[i * 3 + c]);
}

}  // namespace bulbfarm
