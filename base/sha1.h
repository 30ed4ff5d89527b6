// SHA-1 as 40 hex digits, over OpenSSL's libcrypto (EVP), which uses the CPU's SHA instructions where it
// has them. Pixel hashes cover tens of megabytes per frame, so the speed of this is a share of a frame's
// time.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX, kept out of this header

namespace bulbfarm {

// Digests are compared as strings across files and records, so each caller keeps the case its records
// have always used.
enum class HexCase { kLower, kUpper };

// Incremental: update() any number of times, then finish() once. Throws Error(kFailure) if libcrypto
// refuses (e.g. a FIPS-only OpenSSL configuration without SHA-1).
class Sha1 {
 public:
  Sha1();
  ~Sha1();
  Sha1(const Sha1&) = delete;
  Sha1& operator=(const Sha1&) = delete;

  void update(const void* data, size_t size);
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
  // The digest of everything given to update(); the object takes no more data afterwards.
  std::string finish(HexCase hex_case);

 private:
  evp_md_ctx_st* ctx_;
  bool finished_ = false;
};

std::string sha1_digest(std::string_view bytes, HexCase hex_case);

}  // namespace bulbfarm
