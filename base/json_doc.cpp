// A strict RFC 8259 parser that builds an ordered_json, and in its locate mode finds the line:column of one
// value and key (JsonDoc::find_in_text), plus JsonReader, the field-by-field validator that every scene and
// timeline reader goes through.
#include "base/json_doc.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "base/format.h"

namespace bulbfarm {

namespace {

// Deep enough for any real scene (CSG trees included), shallow enough that recursion cannot exhaust the
// stack.
constexpr int kMaxDepth = 256;

std::string printable_char(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  char buf[16];
  std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// The parser. Positions: line and column are 1-based; the column counts characters (code points), not bytes.

class JsonParser {
 public:
  // With `wanted`, the parser only looks for that pointer (JsonDoc::find_in_text): it notes the deepest of it
  // and its ancestors that it passes, and stops (throws Stop) once it has the value itself.
  JsonParser(const std::string& text, JsonDoc& doc, const std::string* wanted = nullptr)
      : text_(text), doc_(doc), wanted_(wanted) {}
  struct Stop {};
  const std::optional<JsonDoc::Found>& found() const { return found_; }

  void run() {
    check_utf8();
    // A UTF-8 byte order mark is not JSON, but editors write it; RFC 8259 allows a parser to ignore it.
    if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      advance(3);
      column_ = 1;
    }
    skip_space();
    if (at_end()) fail_here("", "the file is empty", "a scene is a JSON object: { \"objects\": [ ... ] }");
    doc_.root_ = parse_value("", 0);
    skip_space();
    if (!at_end())
      fail_here("", "unexpected " + describe_here() + " after the end of the JSON value",
                "a JSON file holds exactly one value; remove what follows it");
  }

 private:
  struct Mark {
    size_t pos;
    int line, column;
  };

  // Invalid UTF-8 is reported once, up front, with the position of the first bad byte.
  void check_utf8() {
    size_t i = text_.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    int line = 1, column = 1;
    const size_t n = text_.size();
    while (i < n) {
      const auto b = static_cast<unsigned char>(text_[i]);
      size_t len = 0;
      uint32_t cp = 0, min_cp = 0;
      if (b < 0x80) {
        len = 1;
        cp = b;
      } else if ((b & 0xE0) == 0xC0) {
        len = 2, cp = b & 0x1F, min_cp = 0x80;
      } else if ((b & 0xF0) == 0xE0) {
        len = 3, cp = b & 0x0F, min_cp = 0x800;
      } else if ((b & 0xF8) == 0xF0) {
        len = 4, cp = b & 0x07, min_cp = 0x10000;
      } else {
        bad_utf8(line, column, b, "is not a valid UTF-8 lead byte");
      }
      if (i + len > n) bad_utf8(line, column, b, "starts a sequence that the end of the file cuts short");
      for (size_t k = 1; k < len; ++k) {
        const auto c = static_cast<unsigned char>(text_[i + k]);
        if ((c & 0xC0) != 0x80)
          bad_utf8(line, column, b, "starts a sequence with a missing continuation byte");
        cp = (cp << 6) | (c & 0x3F);
      }
      if (cp < min_cp) bad_utf8(line, column, b, "starts an overlong encoding");
      if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        bad_utf8(line, column, b, "encodes a code point that is not a Unicode scalar value");
      if (b == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
      i += len;
    }
  }

  [[noreturn]] void bad_utf8(int line, int column, unsigned char b, const char* what) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%02X", b);
    throw Error::at({doc_.file_, line, column}, "", std::string("invalid UTF-8: byte ") + buf + " " + what,
                    "save the file as UTF-8");
  }

  bool at_end() const { return pos_ >= text_.size(); }
  unsigned char peek() const { return static_cast<unsigned char>(text_[pos_]); }
  Mark mark() const { return {pos_, line_, column_}; }
  SourceLocation here() const { return {doc_.file_, line_, column_}; }
  SourceLocation location_of(const Mark& m) const { return {doc_.file_, m.line, m.column}; }

  void advance(size_t count = 1) {
    for (size_t k = 0; k < count && !at_end(); ++k) {
      const unsigned char c = peek();
      ++pos_;
      if (c == '\n') {
        ++line_;
        column_ = 1;
      } else if ((c & 0xC0) != 0x80) {  // continuation bytes belong to the character already counted
        ++column_;
      }
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') last_token_end_ = {pos_, line_, column_};
    }
  }

  void skip_space() {
    while (!at_end()) {
      const unsigned char c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else if (c == '/' && pos_ + 1 < text_.size() && (text_[pos_ + 1] == '/' || text_[pos_ + 1] == '*')) {
        fail_here(pointer_, "comments are not allowed in JSON", "remove the comment");
      } else {
        break;
      }
    }
  }

  std::string describe_here() const {
    if (at_end()) return "end of file";
    const unsigned char c = peek();
    if (c >= 0x80) {
      // Name the whole character so the message is readable.
      size_t len = (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : 4;
      return "character '" + text_.substr(pos_, len) + "'";
    }
    return printable_char(c);
  }

  [[noreturn]] void fail_here(const std::string& pointer, const std::string& message,
                              const std::string& hint = {}) {
    throw Error::at(here(), pointer, message, hint);
  }
  // Truncated input: report just after the last thing that was there, where the missing text belongs.
  [[noreturn]] void fail_eof(const std::string& pointer, const std::string& expected) {
    throw Error::at(location_of(last_token_end_), pointer, "unexpected end of file; expected " + expected,
                    "the file looks truncated");
  }
  [[noreturn]] void fail_unexpected(const std::string& pointer, const std::string& expected,
                                    const std::string& hint = {}) {
    if (at_end()) fail_eof(pointer, expected);
    fail_here(pointer, "unexpected " + describe_here() + "; expected " + expected, hint);
  }

  Json parse_value(const std::string& pointer, int depth) {
    pointer_ = pointer;
    skip_space();
    if (depth > kMaxDepth)
      fail_here(pointer, "values are nested deeper than " + std::to_string(kMaxDepth) + " levels");
    if (at_end()) fail_eof(pointer, "a value");
    if (wanted_) note_value(pointer);
    const unsigned char c = peek();
    switch (c) {
      case '{':
        return parse_object(pointer, depth);
      case '[':
        return parse_array(pointer, depth);
      case '"':
        return Json(parse_string(pointer));
      case 't':
        return parse_literal(pointer, "true", Json(true));
      case 'f':
        return parse_literal(pointer, "false", Json(false));
      case 'n':
        return parse_literal(pointer, "null", Json(nullptr));
      case 'N':
      case 'I':
        fail_here(pointer, "NaN and Infinity are not JSON numbers", "use a finite number");
      case '\'':
        fail_here(pointer, "strings must be in double quotes, not single quotes");
      default:
        if (c == '-' || c == '+' || c == '.' || (c >= '0' && c <= '9')) return parse_number(pointer);
        if (std::isalpha(c)) {
          size_t end = pos_;
          while (end < text_.size() && std::isalnum(static_cast<unsigned char>(text_[end]))) ++end;
          fail_here(pointer, "unexpected '" + text_.substr(pos_, end - pos_) + "'; expected a value",
                    pointer.empty() && depth == 0
                        ? "this does not look like JSON; a scene is a JSON object { ... }"
                        : "strings need double quotes; the literals are true, false and null");
        }
        fail_unexpected(pointer, "a value (object, array, string, number, true, false or null)");
    }
  }

  Json parse_literal(const std::string& pointer, const char* word, Json value) {
    const size_t len = std::strlen(word);
    if (text_.compare(pos_, len, word) != 0) {
      // Report the whole bare word so "nul" or "True" read clearly.
      size_t end = pos_;
      while (end < text_.size() && std::isalnum(static_cast<unsigned char>(text_[end]))) ++end;
      fail_here(pointer, "unexpected '" + text_.substr(pos_, end - pos_) + "'; expected a value",
                "strings need double quotes; the literals are true, false and null");
    }
    advance(len);
    if (!at_end() && std::isalnum(peek()))
      fail_here(pointer, "unexpected " + describe_here() + " after '" + word + "'");
    return value;
  }

  Json parse_number(const std::string& pointer) {
    const Mark start = mark();
    auto digit = [&] { return !at_end() && peek() >= '0' && peek() <= '9'; };
    if (peek() == '+') fail_here(pointer, "a number cannot start with '+'", "remove the '+'");
    if (peek() == '.') fail_here(pointer, "a number needs a digit before the '.'", "write 0.5, not .5");
    bool negative = false;
    if (peek() == '-') {
      negative = true;
      advance();
      if (!at_end() && (peek() == 'I' || peek() == 'N'))
        fail_here(pointer, "NaN and Infinity are not JSON numbers", "use a finite number");
      if (!digit()) fail_unexpected(pointer, "a digit after '-'");
    }
    size_t int_digits = 0;  // significant digits before the point, for the overflow check below
    if (peek() == '0') {
      advance();
      if (digit()) {
        throw Error::at(location_of(start), pointer, "numbers must not have leading zeros",
                        "write 7, not 07 (JSON has no octal)");
      }
    } else {
      while (digit()) {
        advance();
        ++int_digits;
      }
    }
    bool is_float = false;
    size_t fraction_zeros = 0;
    bool fraction_nonzero = false;
    if (!at_end() && peek() == '.') {
      is_float = true;
      advance();
      if (!digit()) fail_unexpected(pointer, "a digit after the decimal point", "write 1.0, not 1.");
      while (digit()) {
        if (peek() != '0') fraction_nonzero = true;
        if (!fraction_nonzero) ++fraction_zeros;
        advance();
      }
    }
    if (!at_end() && (peek() == 'e' || peek() == 'E')) {
      is_float = true;
      advance();
      if (!at_end() && (peek() == '+' || peek() == '-')) advance();
      if (!digit()) fail_unexpected(pointer, "a digit in the exponent");
      while (digit()) advance();
    }
    if (!at_end() && (std::isalpha(peek()) || peek() == '.'))
      fail_here(pointer, "unexpected " + describe_here() + " in a number");

    const char* first = text_.data() + start.pos;
    const char* last = text_.data() + pos_;
    if (!is_float) {
      int64_t i = 0;
      if (auto r = std::from_chars(first, last, i); r.ec == std::errc() && r.ptr == last) return Json(i);
      uint64_t u = 0;
      if (!negative) {
        if (auto r = std::from_chars(first, last, u); r.ec == std::errc() && r.ptr == last) return Json(u);
      }
      // Too long for 64 bits: keep it as a double, like any other JSON reader would.
    }
    double d = 0;
    const auto r = std::from_chars(first, last, d);
    if (r.ec == std::errc::result_out_of_range) {
      // from_chars reports both overflow and underflow; tell them apart by the decimal magnitude.
      long exponent = 0;
      if (const char* e = std::find_if(first, last, [](char ch) { return ch == 'e' || ch == 'E'; });
          e != last) {
        const char* digits = e + 1 + (e[1] == '+');
        std::from_chars(digits, last, exponent);  // saturating is fine: only the sign of the total matters
      }
      const long magnitude = exponent + (int_digits > 0 ? static_cast<long>(int_digits) - 1
                                                        : -static_cast<long>(fraction_zeros) - 1);
      if (magnitude > 0)
        throw Error::at(location_of(start), pointer,
                        "number " + std::string(first, last) + " is too large for a double");
      return Json(negative ? -0.0 : 0.0);
    }
    if (r.ec != std::errc() || r.ptr != last)
      throw Error::at(location_of(start), pointer, "malformed number " + std::string(first, last));
    return Json(d);
  }

  uint32_t parse_hex4(const std::string& pointer) {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      if (at_end()) fail_eof(pointer, "four hex digits after \\u");
      const unsigned char c = peek();
      uint32_t d;
      if (c >= '0' && c <= '9')
        d = c - '0';
      else if (c >= 'a' && c <= 'f')
        d = c - 'a' + 10;
      else if (c >= 'A' && c <= 'F')
        d = c - 'A' + 10;
      else
        fail_unexpected(pointer, "a hex digit in a \\u escape");
      v = v * 16 + d;
      advance();
    }
    return v;
  }

  static void append_utf8(std::string& out, uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  // At the opening quote; returns the decoded string.
  std::string parse_string(const std::string& pointer) {
    advance();  // "
    std::string out;
    while (true) {
      if (at_end()) fail_eof(pointer, "a closing '\"'");
      const unsigned char c = peek();
      if (c == '"') {
        advance();
        return out;
      }
      if (c < 0x20) {
        fail_here(pointer,
                  c == '\n' ? "a string must end on the line it starts (missing '\"'?)"
                            : "control character " + printable_char(c) + " inside a string",
                  c == '\n' ? "" : "escape it, e.g. \\t or \\u0009");
      }
      if (c != '\\') {
        out += static_cast<char>(c);
        advance();
        continue;
      }
      const Mark escape = mark();
      advance();
      if (at_end()) fail_eof(pointer, "an escape character after '\\'");
      const unsigned char e = peek();
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          advance();
          uint32_t cp = parse_hex4(pointer);
          if (cp >= 0xDC00 && cp <= 0xDFFF)
            throw Error::at(location_of(escape), pointer, "unpaired low surrogate in a \\u escape");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (text_.compare(pos_, 2, "\\u") != 0)
              throw Error::at(location_of(escape), pointer, "unpaired high surrogate in a \\u escape",
                              "a character above U+FFFF is written as two escapes, e.g. \\uD83D\\uDE00");
            advance(2);
            const uint32_t low = parse_hex4(pointer);
            if (low < 0xDC00 || low > 0xDFFF)
              throw Error::at(location_of(escape), pointer, "unpaired high surrogate in a \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          continue;  // parse_hex4 already advanced
        }
        default:
          throw Error::at(location_of(escape), pointer,
                          "invalid escape '\\" + std::string(1, static_cast<char>(e)) + "'",
                          "valid escapes: \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX");
      }
      advance();
    }
  }

  Json parse_object(const std::string& pointer, int depth) {
    advance();  // {
    Json object = Json::object();
    skip_space();
    if (!at_end() && peek() == '}') {
      advance();
      return object;
    }
    while (true) {
      pointer_ = pointer;
      skip_space();
      if (at_end()) fail_eof(pointer, "a key in double quotes");
      if (peek() == '}') fail_here(pointer, "trailing comma before '}'", "remove the last ','");
      if (peek() != '"')
        fail_unexpected(
            pointer, "a key in double quotes",
            peek() == '\'' ? "JSON strings use double quotes" : "object keys must be quoted strings");
      const SourceLocation key_where = here();
      std::string key = parse_string(pointer);
      const std::string member = pointer + "/" + pointer_token(key);
      if (object.contains(key)) {
        const SourceLocation first = doc_.key_location(member);
        throw Error::at(key_where, member, "duplicate key '" + key + "'",
                        "first given at line " + std::to_string(first.line) + ", column " +
                            std::to_string(first.column) + "; keep only one");
      }
      if (wanted_ && member == *wanted_) key_of_wanted_ = key_where;
      skip_space();
      if (at_end() || peek() != ':') fail_unexpected(member, "':' after the key");
      advance();
      object[key] = parse_value(member, depth + 1);
      skip_space();
      if (at_end()) fail_eof(pointer, "',' or '}'");
      if (peek() == ',') {
        advance();
        continue;
      }
      if (peek() == '}') {
        advance();
        return object;
      }
      fail_unexpected(pointer, "',' or '}'", peek() == '"' ? "a ',' is missing between members" : "");
    }
  }

  Json parse_array(const std::string& pointer, int depth) {
    advance();  // [
    Json array = Json::array();
    skip_space();
    if (!at_end() && peek() == ']') {
      advance();
      return array;
    }
    while (true) {
      skip_space();
      if (!at_end() && peek() == ']') fail_here(pointer, "trailing comma before ']'", "remove the last ','");
      if (at_end()) fail_eof(pointer, "a value");
      array.push_back(parse_value(pointer + "/" + std::to_string(array.size()), depth + 1));
      pointer_ = pointer;
      skip_space();
      if (at_end()) fail_eof(pointer, "',' or ']'");
      if (peek() == ',') {
        advance();
        continue;
      }
      if (peek() == ']') {
        advance();
        return array;
      }
      fail_unexpected(pointer, "',' or ']'");
    }
  }

  // Locate mode: the value at `pointer` is about to be parsed.
  void note_value(const std::string& pointer) {
    const std::string& w = *wanted_;
    const bool exact = pointer == w;
    const bool ancestor =
        pointer.size() < w.size() && w.compare(0, pointer.size(), pointer) == 0 && w[pointer.size()] == '/';
    if (!exact && !ancestor) return;
    if (!found_ || pointer.size() >= found_->pointer.size())
      found_ = JsonDoc::Found{pointer, here(), {}, false};
    if (exact) {
      if (key_of_wanted_) {
        found_->key = *key_of_wanted_;
        found_->has_key = true;
      }
      throw Stop{};
    }
  }

  const std::string& text_;
  JsonDoc& doc_;
  const std::string* wanted_ = nullptr;
  std::optional<JsonDoc::Found> found_;
  std::optional<SourceLocation> key_of_wanted_;
  size_t pos_ = 0;
  int line_ = 1, column_ = 1;
  Mark last_token_end_{0, 1, 1};
  std::string pointer_;  // of the value being parsed, for errors found between tokens
};

// ---------------------------------------------------------------------------------------------------------

JsonDoc JsonDoc::parse_text(const std::string& text, const std::string& file_name) {
  JsonDoc doc;
  doc.file_ = file_name;
  doc.text_ = std::make_shared<const std::string>(text);
  JsonParser(*doc.text_, doc).run();
  return doc;
}

size_t JsonDoc::size_limit() {
  if (const char* env = std::getenv("BULBFARM_MAX_JSON_MB"); env && *env) {
    char* end = nullptr;
    const unsigned long long mb = std::strtoull(env, &end, 10);
    if (*end != '\0' || mb == 0 || mb > (1ULL << 20))
      throw bad_input(std::string("BULBFARM_MAX_JSON_MB='") + env + "' is not a size in MB",
                      "set it to a whole number of megabytes, 1 to 1048576, or unset it for " +
                          std::to_string(kDefaultSizeLimitMb));
    return static_cast<size_t>(mb) << 20;
  }
  return kDefaultSizeLimitMb << 20;
}

JsonDoc JsonDoc::parse_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw bad_input("cannot open " + path + ": it is a directory", "give the path of a .json file");
  // Refused before it is read: a 50 MB array took 5 s and 943 MB to be refused after parsing (issue 27).
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > size_limit()) {
    char size[32];
    std::snprintf(size, sizeof size, "%.1f MB", static_cast<double>(bytes) / (1 << 20));
    throw bad_input(path + " is " + size + ", past the " + std::to_string(size_limit() >> 20) +
                        " MB a scene or timeline may be",
                    "check that it is the file you meant; a larger one is read with BULBFARM_MAX_JSON_MB=N "
                    "(N megabytes; checking one takes up to about 30 times its size in memory)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw bad_input("cannot open " + path + ": " + std::strerror(err),
                    err == ENOENT ? "check the path (relative paths start at the current directory)"
                                  : "check the file's permissions");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw bad_input("cannot read " + path + ": " + std::strerror(errno));
  return parse_text(buffer.str(), path);
}

std::optional<JsonDoc::Found> JsonDoc::find_in_text(const std::string& pointer) const {
  if (!text_) return std::nullopt;
  JsonDoc scratch;
  scratch.file_ = file_;
  scratch.text_ = text_;
  JsonParser parser(*text_, scratch, &pointer);
  try {
    parser.run();
  } catch (const JsonParser::Stop&) {
  } catch (const Error&) {
    // Only a text that did not parse fails here; what was found before the error stands.
  }
  return parser.found();
}

SourceLocation JsonDoc::location(const std::string& pointer) const {
  // The deepest of pointer and its ancestors given a location (set_location, set_source), against the
  // deepest the text has: the deeper wins, a given one on a tie (it replaced the text's value).
  std::string p = pointer;
  std::optional<SourceLocation> given;
  while (true) {
    if (auto it = located_.find(p); it != located_.end()) {
      given = it->second;
      break;
    }
    if (auto it = source_of_.find(p); it != source_of_.end()) {
      const auto source = find_in_text(it->second);
      given = source ? source->value : SourceLocation{file_, 0, 0};
      break;
    }
    if (p.empty()) break;
    p.erase(p.rfind('/') == std::string::npos ? 0 : p.rfind('/'));
  }
  const auto found = find_in_text(pointer);
  if (found && (!given || found->pointer.size() > p.size())) return found->value;
  return given ? *given : SourceLocation{file_, 0, 0};
}

SourceLocation JsonDoc::key_location(const std::string& pointer) const {
  if (!located_.count(pointer) && !source_of_.count(pointer))
    if (const auto found = find_in_text(pointer); found && found->has_key && found->pointer == pointer)
      return found->key;
  return location(pointer);
}

void JsonDoc::set_location(const std::string& pointer, SourceLocation where) {
  located_[pointer] = std::move(where);
}

void JsonDoc::set_source(const std::string& pointer, const std::string& source_pointer) {
  source_of_[pointer] = source_pointer;
}

Error JsonDoc::error_at(const std::string& pointer, const std::string& message,
                        const std::string& hint) const {
  return Error::at(location(pointer), pointer, message, hint);
}

std::string pointer_token(const std::string& key) {
  std::string out;
  out.reserve(key.size());
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// JsonReader

namespace {

std::string type_name(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

std::string with_article(const std::string& what) {
  if (what.rfind("a ", 0) == 0 || what.rfind("an ", 0) == 0 || what.rfind("the ", 0) == 0) return what;
  const bool vowel = !what.empty() && std::strchr("aeiouAEIOU", what[0]) != nullptr;
  return (vowel ? "an " : "a ") + what;
}

// Optimal string alignment distance (Damerau-Levenshtein with adjacent transpositions), case-insensitive.
size_t edit_distance(const std::string& a_in, const std::string& b_in) {
  std::string a = a_in, b = b_in;
  for (auto* s : {&a, &b})
    std::transform(s->begin(), s->end(), s->begin(), [](unsigned char c) { return std::tolower(c); });
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string join(const std::vector<std::string>& items, const char* quote) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += ", ";
    out += quote + items[i] + quote;
  }
  return out;
}

std::string range_text(double min, double max) {
  if (min <= -1e300) return "<= " + shortest(max);
  if (max >= 1e300) return ">= " + shortest(min);
  return "between " + shortest(min) + " and " + shortest(max);
}

}  // namespace

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = SIZE_MAX;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  // Close both absolutely and relative to the word's length ("x" is not a typo of "y"); a case-only
  // difference (distance 0) always counts.
  const size_t longest = std::max(word.size(), best.size());
  if (best.empty() || best_distance > 2 || 2 * best_distance > longest) return {};
  return best;
}

std::string suggestion_hint(const std::string& word, const std::vector<std::string>& candidates,
                            const char* noun) {
  const std::string best = closest_match(word, candidates);
  if (!best.empty()) return "did you mean '" + best + "'?";
  return std::string(noun) + ": " + join(candidates, "");
}

JsonReader::JsonReader(const JsonDoc& doc, std::string pointer, const char* what)
    : doc_(&doc), pointer_(std::move(pointer)) {
  const Json* node = nullptr;
  try {
    node = &doc.root().at(Json::json_pointer(pointer_));
  } catch (const nlohmann::json::exception&) {
    throw doc.error_at(pointer_, "no value at this JSON pointer");
  }
  if (!node->is_object()) {
    const std::string name = what;
    const bool plain = name == "object" || name == "an object";
    throw doc.error_at(
        pointer_, "expected " + (plain ? std::string("an object") : with_article(name) + " (a JSON object)") +
                      ", got " + type_name(*node));
  }
  node_ = node;
}

bool JsonReader::has(const std::string& key) const { return node_->contains(key); }

const Json& JsonReader::value(const std::string& key) const { return node_->at(key); }

namespace {

void pretty(const Json& v, size_t width, const std::string& indent, std::string* out) {
  const std::string flat = v.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (!v.is_structured() || v.empty() || indent.size() + flat.size() <= width) {
    // One line, with a space after each ',' and ':' outside strings, as people write it.
    bool in_string = false, escaped = false;
    for (const char c : flat) {
      *out += c;
      if (in_string) {
        if (escaped)
          escaped = false;
        else if (c == '\\')
          escaped = true;
        else if (c == '"')
          in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == ',' || c == ':') {
        *out += ' ';
      }
    }
    return;
  }
  const std::string inner = indent + "  ";
  *out += v.is_object() ? "{\n" : "[\n";
  size_t i = 0;
  for (auto it = v.begin(); it != v.end(); ++it, ++i) {
    *out += inner;
    if (v.is_object()) *out += Json(it.key()).dump() + ": ";
    pretty(*it, width, inner, out);
    *out += i + 1 < v.size() ? ",\n" : "\n";
  }
  *out += indent + (v.is_object() ? "}" : "]");
}

}  // namespace

std::string pretty_json(const Json& value, size_t width) {
  std::string out;
  pretty(value, width, "", &out);
  return out + "\n";
}

bool JsonReader::is_object(const std::string& key) const { return has(key) && value(key).is_object(); }

void JsonReader::accept(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
}

Error JsonReader::error(const std::string& key, const std::string& message, const std::string& hint) const {
  return doc_->error_at(child(key), message, hint);
}

namespace {

// A finite number at `pointer`, or an error there.
double finite_number(const JsonDoc& doc, const std::string& pointer, const Json& v) {
  if (!v.is_number()) throw doc.error_at(pointer, "expected a number, got " + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw doc.error_at(pointer, "expected a finite number, got " + shortest(d));
  return d;
}

int64_t whole_number(const JsonDoc& doc, const std::string& pointer, const Json& v, int64_t min,
                     int64_t max) {
  const std::string range = "between " + std::to_string(min) + " and " + std::to_string(max);
  if (v.is_number_integer() && !v.is_number_unsigned()) {
    const int64_t i = v.get<int64_t>();
    if (i < min || i > max) throw doc.error_at(pointer, "must be " + range + ", got " + std::to_string(i));
    return i;
  }
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(max))
      throw doc.error_at(pointer, "must be " + range + ", got " + std::to_string(u));
    return static_cast<int64_t>(u);
  }
  if (!v.is_number()) throw doc.error_at(pointer, "expected an integer, got " + type_name(v));
  const double d = finite_number(doc, pointer, v);
  // 3.0 is an integer (a timeline may produce it); 2.5 is not.
  if (d != std::floor(d)) throw doc.error_at(pointer, "expected an integer, got " + shortest(d));
  if (d < static_cast<double>(min) || d > static_cast<double>(max))
    throw doc.error_at(pointer, "must be " + range + ", got " + shortest(d));
  return static_cast<int64_t>(d);
}

}  // namespace

double JsonReader::number(const std::string& key, double fallback, double min, double max) {
  accept(key);
  if (!has(key)) return fallback;
  const double d = finite_number(*doc_, child(key), value(key));
  if (d < min || d > max) throw error(key, "must be " + range_text(min, max) + ", got " + shortest(d));
  return d;
}

double JsonReader::positive(const std::string& key, double fallback, double min_exclusive) {
  accept(key);
  if (!has(key)) return fallback;
  const double d = finite_number(*doc_, child(key), value(key));
  if (!(d > min_exclusive)) throw error(key, "must be > " + shortest(min_exclusive) + ", got " + shortest(d));
  return d;
}

int JsonReader::integer(const std::string& key, int fallback, int min, int max) {
  accept(key);
  if (!has(key)) return fallback;
  return static_cast<int>(whole_number(*doc_, child(key), value(key), min, max));
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  accept(key);
  if (!has(key)) return fallback;
  const Json& v = value(key);
  if (!v.is_boolean()) throw error(key, "expected true or false, got " + type_name(v));
  return v.get<bool>();
}

Vec3d JsonReader::vec3(const std::string& key, const Vec3d& fallback) {
  accept(key);
  if (!has(key)) return fallback;
  const Json& v = value(key);
  if (!v.is_array()) throw error(key, "expected an array of 3 numbers [x, y, z], got " + type_name(v));
  if (v.size() != 3)
    throw error(key, "expected 3 numbers [x, y, z], got an array of " + std::to_string(v.size()));
  double xyz[3];
  for (size_t i = 0; i < 3; ++i) xyz[i] = finite_number(*doc_, child(key) + "/" + std::to_string(i), v[i]);
  return {xyz[0], xyz[1], xyz[2]};
}

Vec3d JsonReader::color(const std::string& key, const Vec3d& fallback) {
  accept(key);
  if (!has(key)) return fallback;
  const Json& v = value(key);
  if (!v.is_array() || v.size() != 3)
    throw error(key, "expected a colour [r, g, b] (3 numbers >= 0), got " +
                         (v.is_array() ? "an array of " + std::to_string(v.size()) : type_name(v)));
  double rgb[3];
  for (size_t i = 0; i < 3; ++i) {
    const std::string p = child(key) + "/" + std::to_string(i);
    rgb[i] = finite_number(*doc_, p, v[i]);
    if (rgb[i] < 0) throw doc_->error_at(p, "colour components must be >= 0, got " + shortest(rgb[i]));
  }
  return {rgb[0], rgb[1], rgb[2]};
}

std::vector<Vec3d> JsonReader::colors(const std::string& key) {
  std::vector<Vec3d> out;
  for (const std::string& p : array(key)) {
    const Json& v = doc_->root().at(Json::json_pointer(p));
    if (!v.is_array() || v.size() != 3)
      throw doc_->error_at(p, "expected a colour [r, g, b] (3 numbers >= 0), got " +
                                  (v.is_array() ? "an array of " + std::to_string(v.size()) : type_name(v)));
    double rgb[3];
    for (size_t i = 0; i < 3; ++i) {
      const std::string pi = p + "/" + std::to_string(i);
      rgb[i] = finite_number(*doc_, pi, v[i]);
      if (rgb[i] < 0) throw doc_->error_at(pi, "colour components must be >= 0, got " + shortest(rgb[i]));
    }
    out.push_back({rgb[0], rgb[1], rgb[2]});
  }
  return out;
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) {
  accept(key);
  if (!has(key)) return fallback;
  const Json& v = value(key);
  if (!v.is_string()) throw error(key, "expected a string, got " + type_name(v));
  return v.get<std::string>();
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               std::initializer_list<const char*> choices) {
  return choice(key, fallback, std::vector<std::string>(choices.begin(), choices.end()));
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& options) {
  const std::string s = string(key, fallback);
  if (std::find(options.begin(), options.end(), s) != options.end()) return s;
  const std::string best = closest_match(s, options);
  throw error(key, "'" + s + "' is not one of " + join(options, ""),
              best.empty() ? "use one of " + join(options, "\"") : "did you mean '" + best + "'?");
}

std::pair<int, int> JsonReader::int_pair(const std::string& key, std::pair<int, int> fallback) {
  accept(key);
  if (!has(key)) return fallback;
  const Json& v = value(key);
  if (!v.is_array() || v.size() != 2)
    throw error(key, "expected [first, last] (2 integers), got " +
                         (v.is_array() ? "an array of " + std::to_string(v.size()) : type_name(v)));
  const int64_t lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  const int a = static_cast<int>(whole_number(*doc_, child(key) + "/0", v[0], lo, hi));
  const int b = static_cast<int>(whole_number(*doc_, child(key) + "/1", v[1], lo, hi));
  return {a, b};
}

std::optional<JsonReader> JsonReader::object(const std::string& key, const char* what) {
  accept(key);
  if (!has(key)) return std::nullopt;
  return JsonReader(*doc_, child(key), what);
}

std::vector<std::string> JsonReader::array(const std::string& key, size_t min_size) {
  accept(key);
  std::vector<std::string> out;
  if (!has(key)) {
    if (min_size > 0) throw doc_->error_at(pointer_, "missing field '" + key + "'");
    return out;
  }
  const Json& v = value(key);
  if (!v.is_array()) throw error(key, "expected an array, got " + type_name(v));
  if (v.size() < min_size) {
    throw error(key, min_size == 1 ? std::string("must not be empty")
                                   : "needs at least " + std::to_string(min_size) + " elements, got " +
                                         std::to_string(v.size()));
  }
  for (size_t i = 0; i < v.size(); ++i) out.push_back(child(key) + "/" + std::to_string(i));
  return out;
}

void JsonReader::finish() {
  for (const auto& item : node_->items()) {
    const std::string& key = item.key();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    const std::string p = child(key);
    throw Error::at(
        doc_->key_location(p), p, "unknown field '" + key + "'",
        known_.empty() ? "this object takes no fields" : suggestion_hint(key, known_, "known fields"));
  }
}

}  // namespace bulbfarm
