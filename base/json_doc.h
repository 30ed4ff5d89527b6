// A JSON document that can say where every value came from, so that any message about a value can name
// file:line:column and the value's JSON pointer. nlohmann::json does not track positions, so json_doc.cpp has
// its own small strict parser (UTF-8 checked, duplicate keys refused) that builds an ordered_json; the
// document keeps its text, and the parser reads it again to find a pointer's position when one is asked.
#pragma once

#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/vec3d.h"

namespace bulbfarm {

using Json = nlohmann::ordered_json;

class JsonDoc {
 public:
  // Throws Error (kBadInput) naming file:line:col for a missing file, bad UTF-8, a syntax error, a duplicate
  // key, or a file larger than size_limit() (refused before it is read).
  static JsonDoc parse_file(const std::string& path);
  // The largest file parse_file reads: kDefaultSizeLimitMb, or $BULBFARM_MAX_JSON_MB megabytes.
  static constexpr size_t kDefaultSizeLimitMb = 16;
  static size_t size_limit();
  static JsonDoc parse_text(const std::string& text, const std::string& file_name);

  const Json& root() const { return root_; }
  Json& root() { return root_; }
  // This document (its text, file and given locations) around another root: a timeline's frame without
  // copying the timeline's whole tree first.
  JsonDoc with_root(Json root) const {
    JsonDoc doc;
    doc.root_ = std::move(root);
    doc.file_ = file_;
    doc.text_ = text_;
    doc.located_ = located_;
    doc.source_of_ = source_of_;
    return doc;
  }
  const std::string& file() const { return file_; }

  // Position of the value at `pointer`; falls back to the nearest ancestor that has one (values that were
  // substituted by a timeline have none of their own). Positions are found when asked, by reading the text
  // again: a table of every value's position cost about 280 bytes a value (checking a 14 MB array of zeros
  // took 2 GB), and they are wanted only for messages.
  SourceLocation location(const std::string& pointer) const;
  // Position of the key (not the value) of an object member; for "unknown field" messages.
  SourceLocation key_location(const std::string& pointer) const;
  // Give a substituted value a location of its own: a position, or (cheaper, resolved only when asked) the
  // pointer of a value in this document's text (e.g. the timeline key it came from).
  void set_location(const std::string& pointer, SourceLocation where);
  void set_source(const std::string& pointer, const std::string& source_pointer);

  Error error_at(const std::string& pointer, const std::string& message, const std::string& hint = {}) const;

 private:
  // The deepest of `pointer` and its ancestors that the text has, with its value's position (and its key's,
  // when that is `pointer` itself and a member); nothing for a document without text.
  struct Found {
    std::string pointer;
    SourceLocation value, key;
    bool has_key = false;
  };
  std::optional<Found> find_in_text(const std::string& pointer) const;

  Json root_;
  std::string file_;
  std::shared_ptr<const std::string> text_;  // shared by copies: an evaluated frame's doc copies no text
  std::map<std::string, SourceLocation> located_;
  std::map<std::string, std::string> source_of_;
  friend class JsonParser;
};

// JSON for people to read and edit: indented by two, but an object or array whose text fits in `width`
// characters stays on one line (a track key, a vector), so a timeline of 300 keys is 300 lines, not 3000.
std::string pretty_json(const Json& value, size_t width = 110);

// Escape one reference token for a JSON pointer ("~" -> "~0", "/" -> "~1").
std::string pointer_token(const std::string& key);

// The candidate closest to `word` (case-insensitive Damerau-Levenshtein, at most 2 edits and at most half
// the length), or "" if none is close enough to suggest.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);
// "did you mean 'X'?" when one candidate is close, else "NOUN: a, b, c".
std::string suggestion_hint(const std::string& word, const std::vector<std::string>& candidates,
                            const char* noun);

// Reads one JSON object strictly: every getter records the key as known, finish() rejects any key nobody
// asked for (with a did-you-mean), and each value is checked for type, range and finiteness, with errors at
// the value's location. This is the one place scene validation is spelled out.
class JsonReader {
 public:
  // Throws if the value at pointer is not an object; `what` names it in messages ("an object", "a light").
  JsonReader(const JsonDoc& doc, std::string pointer, const char* what = "object");

  const std::string& pointer() const { return pointer_; }
  const JsonDoc& doc() const { return *doc_; }
  bool has(const std::string& key) const;
  bool is_object(const std::string& key) const;  // present and a JSON object

  // Each returns `fallback` if the key is absent. Ranges are inclusive unless noted.
  double number(const std::string& key, double fallback, double min = -1e300, double max = 1e300);
  // Like number() but min is exclusive: value must be > min.
  double positive(const std::string& key, double fallback, double min_exclusive = 0);
  int integer(const std::string& key, int fallback, int min, int max);
  bool boolean(const std::string& key, bool fallback);
  Vec3d vec3(const std::string& key, const Vec3d& fallback);
  Vec3d color(const std::string& key, const Vec3d& fallback);  // three finite numbers >= 0
  std::string string(const std::string& key, const std::string& fallback);
  // A string that must be one of `choices`; the message lists them.
  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> choices);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  // [a, b] of two integers.
  std::pair<int, int> int_pair(const std::string& key, std::pair<int, int> fallback);
  std::vector<Vec3d> colors(const std::string& key);  // an array of colours; empty if absent

  // Sub-objects and arrays: mark the key known and return its pointer (throws on wrong type).
  std::optional<JsonReader> object(const std::string& key, const char* what = "object");
  // Pointers of the array's elements; throws if not an array or if shorter than min_size.
  std::vector<std::string> array(const std::string& key, size_t min_size = 0);
  // Mark a key as known without reading it (read elsewhere).
  void accept(const std::string& key);

  // Throws for the first unknown key, at the key's location, with the closest known key as a hint.
  void finish();

  Error error(const std::string& key, const std::string& message, const std::string& hint = {}) const;

 private:
  const Json& value(const std::string& key) const;
  std::string child(const std::string& key) const { return pointer_ + "/" + pointer_token(key); }

  const JsonDoc* doc_;
  std::string pointer_;
  const Json* node_;
  std::vector<std::string> known_;
};

}  // namespace bulbfarm
