// The JSON Schema in timelines/schema/ and the parser describe one format: every example timeline is valid
// under the schema (checked by a real 2020-12 validator, python3-jsonschema) and loads; every file in
// tests/data/timelines/bad/ is rejected by both; files in bad-semantic/ break rules a schema cannot express
// (key frames against output.frames, paths that must exist in the scene, ...): the schema accepts them and
// the parser rejects them, which documents exactly where the schema stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "renderer/shapes/fractal.h"
#include "renderer/timeline/timeline.h"
#include "tests/support/test_support.h"

namespace bulbfarm {
namespace {

namespace fs = std::filesystem;

const std::string kSource = BULBFARM_SOURCE_DIR;
const std::string kData = std::string(BULBFARM_TEST_DATA) + "/timelines";

std::vector<std::string> json_files(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// file -> "OK", "INVALID" or "UNREADABLE" (plus the validator's reason, for messages).
std::map<std::string, std::pair<std::string, std::string>> schema_verdicts(
    const std::vector<std::string>& files) {
  std::string command =
      "/usr/bin/python3 ";  // appended piecewise: GCC 12 warns falsely on "literal" + string
  command += test::quote(kData + "/check_schema.py") + " " +
             test::quote(kSource + "/timelines/schema/timeline.schema.json");
  for (const auto& f : files) {
    command += ' ';
    command += test::quote(f);
  }
  const test::CommandResult r = test::run(command);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  std::map<std::string, std::pair<std::string, std::string>> verdicts;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const size_t tab1 = line.find('\t');
    const size_t tab2 = line.find('\t', tab1 + 1);
    const std::string verdict = line.substr(0, tab1);
    const std::string file =
        line.substr(tab1 + 1, tab2 == std::string::npos ? std::string::npos : tab2 - tab1 - 1);
    verdicts[file] = {verdict, tab2 == std::string::npos ? "" : line.substr(tab2 + 1)};
  }
  EXPECT_EQ(verdicts.size(), files.size()) << r.out << r.err;
  return verdicts;
}

// "" if the parser accepts the file, else its message.
std::string parser_error(const std::string& file) {
  try {
    Timeline::load(file);
    return "";
  } catch (const Error& e) {
    return e.format();
  }
}

TEST(TimelineSchema, ExamplesAreValidAndLoad) {
  std::vector<std::string> files = json_files(kSource + "/timelines");
  for (const auto& f : json_files(kData + "/good")) files.push_back(f);
  ASSERT_GE(files.size(), 6u);
  const auto verdicts = schema_verdicts(files);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(verdicts.count(f));
    EXPECT_EQ(verdicts.at(f).first, "OK") << verdicts.at(f).second;
    EXPECT_EQ(parser_error(f), "");
  }
}

// The schema's fractal objects are generated from the formula library (fractal_schema()): a formula added
// or changed without running scripts/update-schema.py fails here.
TEST(TimelineSchema, FractalDefsAreTheRegistrys) {
  const JsonDoc doc = JsonDoc::parse_file(kSource + "/timelines/schema/timeline.schema.json");
  const nlohmann::json generated = nlohmann::json::parse(fractal_schema().dump());
  const nlohmann::json defs = nlohmann::json::parse(doc.root()["$defs"].dump());
  for (const char* name : {"fractal_types", "fractal"})
    EXPECT_EQ(defs[name], generated[name]) << "$defs/" << name << " is stale: run scripts/update-schema.py";
}

TEST(TimelineSchema, BadFilesAreRejectedByBoth) {
  const std::vector<std::string> files = json_files(kData + "/bad");
  ASSERT_GE(files.size(), 15u);
  const auto verdicts = schema_verdicts(files);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(verdicts.count(f));
    EXPECT_NE(verdicts.at(f).first, "OK") << "the schema accepts it";
    EXPECT_NE(parser_error(f), "") << "the parser accepts it";
  }
}

TEST(TimelineSchema, SemanticRulesAreTheParsersAlone) {
  const std::vector<std::string> files = json_files(kData + "/bad-semantic");
  ASSERT_GE(files.size(), 10u);
  const auto verdicts = schema_verdicts(files);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(verdicts.count(f));
    EXPECT_EQ(verdicts.at(f).first, "OK") << verdicts.at(f).second;
    EXPECT_NE(parser_error(f), "") << "the parser accepts it";
  }
}

}  // namespace
}  // namespace bulbfarm
