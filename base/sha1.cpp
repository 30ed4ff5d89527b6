#include "base/sha1.h"

#include <openssl/err.h>
#include <openssl/evp.h>

#include "base/error.h"

namespace bulbfarm {

namespace {

[[noreturn]] void openssl_failed(const char* what) {
  char reason[256] = "no reason given";
  if (const unsigned long code = ERR_get_error()) ERR_error_string_n(code, reason, sizeof reason);
  ERR_clear_error();
  throw failure(std::string("SHA-1 failed in OpenSSL (") + what + "): " + reason,
                "check the OpenSSL configuration ($OPENSSL_CONF): bulbfarm needs its default provider");
}

}  // namespace

Sha1::Sha1() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_) openssl_failed("EVP_MD_CTX_new");
  if (EVP_DigestInit_ex(ctx_, EVP_sha1(), nullptr) != 1) {
    EVP_MD_CTX_free(ctx_);
    openssl_failed("EVP_DigestInit_ex");
  }
}

Sha1::~Sha1() { EVP_MD_CTX_free(ctx_); }

void Sha1::update(const void* data, size_t size) {
  if (finished_) throw failure("SHA-1 updated after finish() (internal error)");
  if (size > 0 && EVP_DigestUpdate(ctx_, data, size) != 1) openssl_failed("EVP_DigestUpdate");
}

std::string Sha1::finish(HexCase hex_case) {
  if (finished_) throw failure("SHA-1 finished twice (internal error)");
  finished_ = true;
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_DigestFinal_ex(ctx_, digest, &size) != 1) openssl_failed("EVP_DigestFinal_ex");
  const char* digits = hex_case == HexCase::kUpper ? "0123456789ABCDEF" : "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * size);
  for (unsigned int i = 0; i < size; ++i) {
    hex += digits[digest[i] >> 4];
    hex += digits[digest[i] & 15];
  }
  return hex;
}

std::string sha1_digest(std::string_view bytes, HexCase hex_case) {
  Sha1 sha;
  sha.update(bytes);
  return sha.finish(hex_case);
}

}  // namespace bulbfarm
