// The strict JSON layer: positions of values and keys, RFC 8259 strictness, UTF-8, and JsonReader's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "base/json_doc.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

// Parses `text` expecting a bad-input error; returns it for the caller's checks.
Error parse_error(const std::string& text) {
  try {
    JsonDoc::parse_text(text, "t.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(e.where().file, "t.json");
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return Error(ExitCode::kOk, "");
}

void expect_at(const Error& e, int line, int column) {
  EXPECT_EQ(e.where().line, line) << e.format();
  EXPECT_EQ(e.where().column, column) << e.format();
}

std::string message(const Error& e) { return e.what(); }

TEST(JsonDoc, ParsesValuesInOrderWithTheirTypes) {
  const JsonDoc doc = JsonDoc::parse_text(
      R"({"b": 1, "a": [true, null, "x"], "f": 2.5, "n": -0, "big": 18446744073709551615})", "t.json");
  const Json& root = doc.root();
  ASSERT_TRUE(root.is_object());
  EXPECT_EQ(root.begin().key(), "b");  // insertion order kept
  EXPECT_TRUE(root["b"].is_number_integer());
  EXPECT_EQ(root["b"].get<int>(), 1);
  EXPECT_TRUE(root["f"].is_number_float());
  EXPECT_EQ(root["f"].get<double>(), 2.5);
  EXPECT_EQ(root["a"][0], true);
  EXPECT_TRUE(root["a"][1].is_null());
  EXPECT_EQ(root["a"][2], "x");
  EXPECT_TRUE(root["big"].is_number_unsigned());
  EXPECT_EQ(root["big"].get<uint64_t>(), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(doc.file(), "t.json");
}

TEST(JsonDoc, FloatsParseExactly) {
  const JsonDoc doc = JsonDoc::parse_text(
      "[0.1, 1e-7, 2.2250738585072014e-308, 1.7976931348623157e308, -3.5E+2, 1e-400]", "t.json");
  EXPECT_EQ(doc.root()[0].get<double>(), 0.1);
  EXPECT_EQ(doc.root()[1].get<double>(), 1e-7);
  EXPECT_EQ(doc.root()[2].get<double>(), 2.2250738585072014e-308);
  EXPECT_EQ(doc.root()[3].get<double>(), std::numeric_limits<double>::max());
  EXPECT_EQ(doc.root()[4].get<double>(), -350.0);
  EXPECT_EQ(doc.root()[5].get<double>(), 0.0);  // underflow rounds to zero, as IEEE does
}

TEST(JsonDoc, RecordsPositionsOfValuesAndKeys) {
  const std::string text =
      "{\n"
      "  \"camera\": {\"fov\": 40},\n"
      "  \"objects\": [\n"
      "    {\"type\": \"sphere\", \"a/b~c\": 1}\n"
      "  ]\n"
      "}\n";
  const JsonDoc doc = JsonDoc::parse_text(text, "t.json");
  auto at = [](const SourceLocation& l) { return std::to_string(l.line) + ":" + std::to_string(l.column); };
  EXPECT_EQ(at(doc.location("")), "1:1");
  EXPECT_EQ(at(doc.location("/camera")), "2:13");
  EXPECT_EQ(at(doc.key_location("/camera")), "2:3");
  EXPECT_EQ(at(doc.location("/camera/fov")), "2:21");
  EXPECT_EQ(at(doc.key_location("/camera/fov")), "2:14");
  EXPECT_EQ(at(doc.location("/objects/0")), "4:5");
  EXPECT_EQ(at(doc.location("/objects/0/type")), "4:14");
  EXPECT_EQ(at(doc.key_location("/objects/0/a~1b~0c")), "4:24");
  EXPECT_EQ(at(doc.location("/objects/0/a~1b~0c")), "4:33");
  EXPECT_EQ(doc.location("/objects/0/type").file, "t.json");
}

TEST(JsonDoc, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes, "😀" four; both are one column.
  const JsonDoc doc = JsonDoc::parse_text("{\"é😀\": \"😀\", \"x\": 1}", "t.json");
  EXPECT_EQ(doc.key_location("/x").column, 13);
  EXPECT_EQ(doc.location("/x").column, 18);
  EXPECT_EQ(doc.root()["é😀"], "😀");
}

TEST(JsonDoc, LocationFallsBackToTheNearestAncestor) {
  JsonDoc doc = JsonDoc::parse_text("{\n \"a\": {\"b\": [1, 2]}}", "t.json");
  EXPECT_EQ(doc.location("/a/b/7/c").line, 2);
  EXPECT_EQ(doc.location("/a/b/7/c").column, 13);  // the array
  EXPECT_EQ(doc.location("/zz").column, 1);        // the root
  EXPECT_EQ(doc.key_location("/a/q").column, 7);   // no key: the nearest value
  doc.set_location("/a/b/7", {"keys.json", 9, 3});
  EXPECT_EQ(doc.location("/a/b/7/c").file, "keys.json");
  EXPECT_EQ(doc.location("/a/b/7/c").line, 9);
  const Error e = doc.error_at("/a/b/7", "bad", "try again");
  EXPECT_EQ(e.code(), ExitCode::kBadInput);
  EXPECT_EQ(e.pointer(), "/a/b/7");
  EXPECT_EQ(e.where().line, 9);
  EXPECT_EQ(e.format(), "keys.json:9:3: error: at /a/b/7: bad\n  hint: try again");
}

TEST(JsonDoc, DecodesEscapes) {
  const JsonDoc doc =
      JsonDoc::parse_text(R"(["a\"b\\c\/d\b\f\n\r\t", "\u00e9\uD83D\uDE00", "\u0000"])", "t.json");
  EXPECT_EQ(doc.root()[0], "a\"b\\c/d\b\f\n\r\t");
  EXPECT_EQ(doc.root()[1], "é😀");
  EXPECT_EQ(doc.root()[2].get<std::string>(), std::string(1, '\0'));
}

TEST(JsonDoc, PointerTokensAreEscaped) {
  EXPECT_EQ(pointer_token("a/b~c"), "a~1b~0c");
  EXPECT_EQ(pointer_token("~1"), "~01");
  EXPECT_EQ(pointer_token("plain"), "plain");
}

TEST(JsonDoc, RejectsDuplicateKeysAtTheSecondKey) {
  const Error e = parse_error("{\"power\": 8,\n \"power\": 9}");
  expect_at(e, 2, 2);
  EXPECT_EQ(e.pointer(), "/power");
  EXPECT_EQ(message(e), "duplicate key 'power'");
  EXPECT_NE(e.hint().find("line 1, column 2"), std::string::npos) << e.hint();
}

TEST(JsonDoc, RejectsInvalidUtf8WithItsPosition) {
  // A lone continuation byte, a truncated sequence, an overlong '/', an encoded surrogate.
  struct Case {
    std::string text;
    int line, column;
    const char* what;
  } cases[] = {
      {"{\"a\": \"ok\",\n \"b\": \"x\x80\"}", 2, 9, "0x80"},
      {"[\"é\", \"\xC3\"]", 1, 8, "0xC3"},
      {"[\"\xC0\xAF\"]", 1, 3, "overlong"},
      {"[\"\xED\xA0\x80\"]", 1, 3, "not a Unicode scalar value"},
      {"[\"\xFF\"]", 1, 3, "lead byte"},
  };
  for (const Case& c : cases) {
    const Error e = parse_error(c.text);
    expect_at(e, c.line, c.column);
    EXPECT_NE(message(e).find("invalid UTF-8"), std::string::npos) << message(e);
    EXPECT_NE(message(e).find(c.what), std::string::npos) << message(e);
  }
}

TEST(JsonDoc, TruncatedInputIsAnEndOfFileAfterTheLastToken) {
  const Error e = parse_error("{\n  \"objects\": [\n    {\"type\": \"sphere\"},\n");
  expect_at(e, 3, 24);
  EXPECT_EQ(e.pointer(), "/objects");
  EXPECT_NE(message(e).find("unexpected end of file"), std::string::npos) << message(e);
  EXPECT_EQ(e.hint(), "the file looks truncated");

  const Error in_string = parse_error("{\"a\": \"abc");
  expect_at(in_string, 1, 11);
  EXPECT_EQ(in_string.pointer(), "/a");
  EXPECT_NE(message(in_string).find("unexpected end of file"), std::string::npos);

  const Error after_key = parse_error("{\"a\"");
  expect_at(after_key, 1, 5);
  EXPECT_NE(message(after_key).find("unexpected end of file; expected ':'"), std::string::npos)
      << message(after_key);
}

TEST(JsonDoc, RejectsWhatRfc8259Forbids) {
  struct Case {
    const char* text;
    int line, column;
    const char* message;
  } cases[] = {
      {"", 1, 1, "the file is empty"},
      {"  \n ", 2, 2, "the file is empty"},
      {"{\"a\": 1} x", 1, 10, "unexpected 'x' after the end of the JSON value"},
      {"{} {}", 1, 4, "after the end of the JSON value"},
      {"{\"a\": 1, // c\n}", 1, 10, "comments are not allowed in JSON"},
      {"[1, /* c */ 2]", 1, 5, "comments are not allowed in JSON"},
      {"[NaN]", 1, 2, "NaN and Infinity are not JSON numbers"},
      {"[-Infinity]", 1, 3, "NaN and Infinity are not JSON numbers"},
      {"[Infinity]", 1, 2, "NaN and Infinity are not JSON numbers"},
      {"[012]", 1, 2, "leading zeros"},
      {"[-01]", 1, 2, "leading zeros"},
      {"[+1]", 1, 2, "cannot start with '+'"},
      {"[.5]", 1, 2, "digit before the '.'"},
      {"[1.]", 1, 4, "expected a digit after the decimal point"},
      {"[1e]", 1, 4, "expected a digit in the exponent"},
      {"[1e400]", 1, 2, "too large for a double"},
      {"[1, 2,]", 1, 7, "trailing comma before ']'"},
      {"{\"a\": 1,}", 1, 9, "trailing comma before '}'"},
      {"{a: 1}", 1, 2, "expected a key in double quotes"},
      {"{'a': 1}", 1, 2, "expected a key in double quotes"},
      {"['a']", 1, 2, "double quotes, not single quotes"},
      {"[True]", 1, 2, "unexpected 'True'"},
      {"[nul]", 1, 2, "unexpected 'nul'"},
      {"[hello]", 1, 2, "unexpected 'hello'"},
      {"[\"a\tb\"]", 1, 4, "control character"},
      {"[\"a\nb\"]", 1, 4, "must end on the line"},
      {"[\"\\x\"]", 1, 3, "invalid escape '\\x'"},
      {"[\"\\uD83D\"]", 1, 3, "unpaired high surrogate"},
      {"[\"\\uDE00\"]", 1, 3, "unpaired low surrogate"},
      {"[\"\\u12G4\"]", 1, 7, "hex digit"},
      {"{\"a\" 1}", 1, 6, "expected ':' after the key"},
      {"{\"a\": 1 \"b\": 2}", 1, 9, "expected ',' or '}'"},
      {"[1 2]", 1, 4, "expected ',' or ']'"},
      {"[1, 2", 1, 6, "unexpected end of file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Error e = parse_error(c.text);
    expect_at(e, c.line, c.column);
    EXPECT_NE(message(e).find(c.message), std::string::npos) << message(e);
  }
}

TEST(JsonDoc, LimitsNestingDepth) {
  const Error e = parse_error(std::string(300, '[') + std::string(300, ']'));
  EXPECT_NE(message(e).find("nested deeper than 256"), std::string::npos) << message(e);
  expect_at(e, 1, 258);
  // 256 levels are fine.
  EXPECT_NO_THROW(JsonDoc::parse_text(std::string(256, '[') + std::string(256, ']'), "t.json"));
}

TEST(JsonDoc, ALongPointerIsShortenedInTheMessage) {
  // 100,000 nested '[' gave a 604-character line naming all 256 "/0" levels (issue 27, defect 8).
  const Error e = parse_error(std::string(100000, '['));
  EXPECT_EQ(e.pointer().size(), 514u);  // the error itself keeps the whole pointer
  const std::string line = e.format().substr(0, e.format().find('\n'));
  EXPECT_LE(line.size(), 160u) << line;
  EXPECT_NE(line.find(" at /0/0/0/0/0/0/0/0/0/0/...(237 more).../0/0/0/0/0/0/0/0/0/0: "), std::string::npos)
      << line;
  // A key of any length is valid JSON: a long one keeps its start.
  const Error key = parse_error("{\"" + std::string(5000, 'k') + "\": [1, }");
  EXPECT_NE(key.format().find(" at /" + std::string(36, 'k') + ".../1: "), std::string::npos) << key.format();
  // The cut never splits a character: "/a" then three-byte characters, cut back to a character's start.
  std::string euros;
  for (int i = 0; i < 30; ++i) euros += "\u20AC";
  std::string eleven;
  for (int i = 0; i < 11; ++i) eleven += "\xE2\x82\xAC";
  const Error wide = parse_error("{\"a" + euros + "\": [1, }");
  EXPECT_NE(wide.format().find(" at /a" + eleven + ".../1: "), std::string::npos) << wide.format();
  // A short one is left alone.
  const Error shallow = parse_error("{\"a\": [1, }");
  EXPECT_NE(shallow.format().find("at /a/1: "), std::string::npos) << shallow.format();
}

TEST(JsonDoc, AcceptsAByteOrderMark) {
  const JsonDoc doc = JsonDoc::parse_text("\xEF\xBB\xBF{\"a\": 1}", "t.json");
  EXPECT_EQ(doc.root()["a"], 1);
  EXPECT_EQ(doc.location("/a").column, 7);  // the BOM is not a column
}

TEST(JsonDoc, MissingFileIsBadInputNamingTheFile) {
  try {
    JsonDoc::parse_file("/nonexistent/dir/scene.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(message(e), "cannot open /nonexistent/dir/scene.json: No such file or directory");
    EXPECT_FALSE(e.hint().empty());
  }
  test::TempDir dir;
  try {
    JsonDoc::parse_file(dir.path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(message(e).find("is a directory"), std::string::npos);
  }
}

TEST(JsonDoc, ParseFileNamesTheFileInPositions) {
  test::TempDir dir;
  const std::string path = dir.file("x.json");
  test::write_file(path, "{\n  \"a\": [1,\n");
  try {
    JsonDoc::parse_file(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 11);
  }
  test::write_file(path, "{\"a\": 2}");
  EXPECT_EQ(JsonDoc::parse_file(path).root()["a"], 2);
}

// ---- JsonReader

struct ReaderError {
  std::string pointer, message, hint;
  int line = 0, column = 0;
};

template <class F>
ReaderError reader_error(const std::string& text, F&& read) {
  const JsonDoc doc = JsonDoc::parse_text(text, "r.json");
  try {
    JsonReader r(doc, "");
    read(r);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_EQ(e.where().file, "r.json");
    return {e.pointer(), e.what(), e.hint(), e.where().line, e.where().column};
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

TEST(JsonReader, ReadsValuesAndFallbacks) {
  const JsonDoc doc = JsonDoc::parse_text(
      R"({"n": 2.5, "i": 3, "i3": 3.0, "b": false, "v": [1, -2, 3.5], "c": [0.1, 0, 2], "s": "hi",
          "ch": "trig", "p": [2, 9], "pal": [[1, 0, 0], [0, 1, 0]], "o": {"x": 1}, "a": [1, 2], "skip": {}})",
      "r.json");
  JsonReader r(doc, "");
  EXPECT_EQ(r.number("n", 0), 2.5);
  EXPECT_EQ(r.number("absent", 7), 7);
  EXPECT_EQ(r.positive("n", 1), 2.5);
  EXPECT_EQ(r.integer("i", 0, 0, 10), 3);
  EXPECT_EQ(r.integer("i3", 0, 0, 10), 3);
  EXPECT_EQ(r.integer("absent_i", 5, 0, 10), 5);
  EXPECT_EQ(r.boolean("b", true), false);
  EXPECT_EQ(r.vec3("v", {}), (Vec3d{1, -2, 3.5}));
  EXPECT_EQ(r.vec3("absent_v", {4, 5, 6}), (Vec3d{4, 5, 6}));
  EXPECT_EQ(r.color("c", {}), (Vec3d{0.1, 0, 2}));
  EXPECT_EQ(r.string("s", ""), "hi");
  EXPECT_EQ(r.choice("ch", "auto", {"auto", "trig"}), "trig");
  EXPECT_EQ(r.choice("absent_ch", "auto", {"auto", "trig"}), "auto");
  EXPECT_EQ(r.int_pair("p", {0, 0}), (std::pair<int, int>{2, 9}));
  const auto palette = r.colors("pal");
  ASSERT_EQ(palette.size(), 2u);
  EXPECT_EQ(palette[1], (Vec3d{0, 1, 0}));
  EXPECT_TRUE(r.colors("absent_pal").empty());
  auto o = r.object("o");
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->pointer(), "/o");
  EXPECT_EQ(o->number("x", 0), 1);
  o->finish();
  EXPECT_FALSE(r.object("absent_o").has_value());
  EXPECT_EQ(r.array("a"), (std::vector<std::string>{"/a/0", "/a/1"}));
  EXPECT_TRUE(r.has("skip"));
  EXPECT_FALSE(r.has("absent"));
  r.accept("skip");
  EXPECT_NO_THROW(r.finish());
}

TEST(JsonReader, TypeErrorsSayWhatWasExpectedAndFound) {
  const std::string text =
      "{\"power\": \"8\",\n \"b\": 1, \"v\": [1, 2], \"w\": [1, \"x\", 3], \"s\": 5, \"o\": [], \"a\": {}}";
  auto e = reader_error(text, [](JsonReader& r) { r.number("power", 8); });
  EXPECT_EQ(e.message, "expected a number, got a string");
  EXPECT_EQ(e.pointer, "/power");
  EXPECT_EQ(e.line, 1);
  EXPECT_EQ(e.column, 11);
  e = reader_error(text, [](JsonReader& r) { r.boolean("b", true); });
  EXPECT_EQ(e.message, "expected true or false, got a number");
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.column, 7);
  e = reader_error(text, [](JsonReader& r) { r.vec3("v", {}); });
  EXPECT_EQ(e.message, "expected 3 numbers [x, y, z], got an array of 2");
  e = reader_error(text, [](JsonReader& r) { r.vec3("w", {}); });
  EXPECT_EQ(e.message, "expected a number, got a string");
  EXPECT_EQ(e.pointer, "/w/1");
  e = reader_error(text, [](JsonReader& r) { r.string("s", ""); });
  EXPECT_EQ(e.message, "expected a string, got a number");
  e = reader_error(text, [](JsonReader& r) { r.object("o", "a light"); });
  EXPECT_EQ(e.message, "expected a light (a JSON object), got an array");
  EXPECT_EQ(e.pointer, "/o");
  e = reader_error(text, [](JsonReader& r) { r.array("a"); });
  EXPECT_EQ(e.message, "expected an array, got an object");
  e = reader_error(text, [](JsonReader& r) { r.integer("power", 1, 1, 10); });
  EXPECT_EQ(e.message, "expected an integer, got a string");
}

TEST(JsonReader, RangeAndIntegerErrors) {
  const std::string text =
      R"({"i": 2.5, "big": 5000000000, "neg": -3, "c": [1, -0.5, 0], "z": 0, "p": [1], "e": []})";
  auto e = reader_error(text, [](JsonReader& r) { r.integer("i", 1, 0, 10); });
  EXPECT_EQ(e.message, "expected an integer, got 2.5");
  EXPECT_EQ(e.pointer, "/i");
  e = reader_error(text, [](JsonReader& r) { r.integer("big", 1, 0, 100); });
  EXPECT_EQ(e.message, "must be between 0 and 100, got 5000000000");
  e = reader_error(text, [](JsonReader& r) { r.number("neg", 1, 0); });
  EXPECT_EQ(e.message, "must be >= 0, got -3");
  e = reader_error(text, [](JsonReader& r) { r.number("neg", 1, -1, 1); });
  EXPECT_EQ(e.message, "must be between -1 and 1, got -3");
  e = reader_error(text, [](JsonReader& r) { r.positive("z", 1); });
  EXPECT_EQ(e.message, "must be > 0, got 0");
  e = reader_error(text, [](JsonReader& r) { r.color("c", {}); });
  EXPECT_EQ(e.message, "colour components must be >= 0, got -0.5");
  EXPECT_EQ(e.pointer, "/c/1");
  e = reader_error(text, [](JsonReader& r) { r.int_pair("p", {}); });
  EXPECT_EQ(e.message, "expected [first, last] (2 integers), got an array of 1");
  e = reader_error(text, [](JsonReader& r) { r.array("e", 1); });
  EXPECT_EQ(e.message, "must not be empty");
  EXPECT_EQ(e.pointer, "/e");
  e = reader_error(text, [](JsonReader& r) { r.array("absent", 1); });
  EXPECT_EQ(e.message, "missing field 'absent'");
  EXPECT_EQ(e.pointer, "");
}

TEST(JsonReader, NonFiniteSubstitutedValuesAreRejected) {
  JsonDoc doc = JsonDoc::parse_text("{\"x\": 1,\n \"v\": [1, 2, 3]}", "r.json");
  doc.root()["x"] = std::numeric_limits<double>::quiet_NaN();
  doc.root()["v"][2] = std::numeric_limits<double>::infinity();
  JsonReader r(doc, "");
  try {
    r.number("x", 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "expected a finite number, got NaN");
    EXPECT_EQ(e.pointer(), "/x");
    EXPECT_EQ(e.where().column, 7);
  }
  try {
    r.vec3("v", {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "expected a finite number, got Infinity");
    EXPECT_EQ(e.pointer(), "/v/2");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 14);
  }
  doc.root()["x"] = -std::numeric_limits<double>::infinity();
  try {
    JsonReader(doc, "").integer("x", 0, 0, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "expected a finite number, got -Infinity");
  }
}

TEST(JsonReader, UnknownFieldsAreReportedAtTheKeyWithASuggestion) {
  const std::string text = "{\"power\": 8,\n  \"itrations\": 3}";
  auto e = reader_error(text, [](JsonReader& r) {
    r.number("power", 8);
    r.integer("iterations", 1, 1, 9);
    r.finish();
  });
  EXPECT_EQ(e.message, "unknown field 'itrations'");
  EXPECT_EQ(e.hint, "did you mean 'iterations'?");
  EXPECT_EQ(e.pointer, "/itrations");
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.column, 3);

  e = reader_error("{\"powr\": 8}", [](JsonReader& r) {
    r.number("power", 8);
    r.finish();
  });
  EXPECT_EQ(e.hint, "did you mean 'power'?");
  e = reader_error("{\"Power\": 8}", [](JsonReader& r) {
    r.number("power", 8);
    r.finish();
  });
  EXPECT_EQ(e.hint, "did you mean 'power'?");
  e = reader_error("{\"pwoer\": 8}", [](JsonReader& r) {  // transposition counts as one edit
    r.number("power", 8);
    r.finish();
  });
  EXPECT_EQ(e.hint, "did you mean 'power'?");
  // Nothing close: list the known fields.
  e = reader_error("{\"zzz\": 8}", [](JsonReader& r) {
    r.number("power", 8);
    r.integer("iterations", 1, 1, 9);
    r.finish();
  });
  EXPECT_EQ(e.hint, "known fields: power, iterations");
}

TEST(JsonReader, ChoiceListsTheOptions) {
  auto e = reader_error("{\"form\": \"trg\"}", [](JsonReader& r) {
    r.choice("form", "auto", {"auto", "trig"});
  });
  EXPECT_EQ(e.message, "'trg' is not one of auto, trig");
  EXPECT_EQ(e.hint, "did you mean 'trig'?");
  EXPECT_EQ(e.pointer, "/form");
}

TEST(JsonReader, RequiresAnObject) {
  const JsonDoc doc = JsonDoc::parse_text("[1]", "r.json");
  try {
    JsonReader r(doc, "");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "expected an object, got an array");
    EXPECT_EQ(e.where().column, 1);
  }
}

TEST(EditDistance, SuggestsOnlyCloseMatches) {
  const std::vector<std::string> fields{"position", "target", "up", "fov"};
  EXPECT_EQ(closest_match("postion", fields), "position");
  EXPECT_EQ(closest_match("fow", fields), "fov");
  EXPECT_EQ(closest_match("x", fields), "");
  EXPECT_EQ(closest_match("camera", fields), "");
  EXPECT_EQ(suggestion_hint("qqqq", fields, "fields"), "fields: position, target, up, fov");
}

TEST(PrettyJson, ShortValuesStayOnOneLineAndTheTextParsesBack) {
  const Json v =
      Json::parse(R"({"a": [1, 2, 3], "b": {"s": "x, \"y\": z"}, "long": [)" + std::string(40, '1') + ", " +
                  std::string(40, '2') + ", " + std::string(40, '3') + "]}");
  const std::string text = pretty_json(v, 60);
  EXPECT_EQ(Json::parse(text), v);
  EXPECT_NE(text.find("\"a\": [1, 2, 3],\n"), std::string::npos) << text;
  EXPECT_NE(text.find("{\"s\": \"x, \\\"y\\\": z\"}"), std::string::npos) << text;  // strings untouched
  EXPECT_NE(text.find("\"long\": [\n    "), std::string::npos) << text;             // too long: one per line
}

}  // namespace
}  // namespace bulbfarm
