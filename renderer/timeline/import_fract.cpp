// The .fract importer (import_fract.h). Three steps: read the file into sections of settings that remember
// their line (FractReader), translate them with the formula catalogue (FractTranslator), then check the
// result with the timeline parser and report anything it refuses at the .fract line the value came from.
//
// The Mandelbulber2 facts used here (file format, defaults, the camera and light conventions, which settings
// change the shape) are those of its 2.20 source, restated in the import's own terms.
#include "renderer/timeline/import_fract.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "base/error.h"
#include "renderer/shapes/fractal.h"
#include "renderer/timeline/timeline.h"

namespace bulbfarm {
namespace {

constexpr int kSlots = 9;                // Mandelbulber2's formula slots, [fractal_1] .. [fractal_9]
constexpr double kNewestVersion = 2.20;  // the newest file version this importer knows
constexpr double kDegrees = 180 / 3.14159265358979323846;

// -----------------------------------------------------------------------------------------------------------
// The file: sections of `key value;` lines, and the animation tables.

struct Setting {
  std::string key;
  std::string value;
  int line = 0;
  int column = 1;        // of the key
  int value_column = 1;  // of the value
};

using Section = std::map<std::string, Setting>;

// [keyframes] or [frames]: a header of column names, one row per key, and (keyframes) the interpolation
// of each parameter.
struct AnimationTable {
  std::string section;
  int header_line = 0;
  std::vector<std::string> columns;  // after "frame"
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;
  std::vector<std::string> interpolation;  // one morph type per parameter (not per column)
  int interpolation_line = 0;
};

struct FractFile {
  std::string name;
  double version = 0;
  bool all_parameters = false;  // a full dump: every setting written, also those at their default
  Section main;
  std::array<Section, kSlots> fractal;
  std::array<int, kSlots> fractal_line{};  // the section's header line (0: not in the file)
  std::optional<AnimationTable> keyframes, frames;
};

Error error_at(const std::string& file, int line, int column, const std::string& message,
               const std::string& hint = {}) {
  return Error::at({file, line, column}, "", message, hint);
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!s.empty() && s.back() == separator) parts.emplace_back();
  return parts;
}

// Lines split on \n, \r\n or \r, as Mandelbulber2 does.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(line);
      line.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      line += c;
    }
  }
  lines.push_back(line);
  return lines;
}

// A number as Mandelbulber2 writes it: %.16g with the locale's decimal separator, '.' or ','.
std::optional<double> parse_number(std::string text) {
  text = trim(text);
  std::replace(text.begin(), text.end(), ',', '.');
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& text) {
  const std::optional<double> v = parse_number(text);
  if (!v || *v != std::round(*v) || std::fabs(*v) > 2e9) return std::nullopt;
  return static_cast<int>(*v);
}

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

class FractReader {
 public:
  FractReader(const std::string& text, std::string file_name) : lines_(lines_of(text)) {
    file_.name = std::move(file_name);
  }

  FractFile read() {
    read_header();
    for (; next_ < lines_.size(); ++next_) read_line();
    return std::move(file_);
  }

 private:
  int line_number() const { return static_cast<int>(next_) + 1; }

  Error not_a_fract(const std::string& why, const std::string& hint) const {
    return Error::at({file_.name, 0, 0}, "",
                     "not a Mandelbulber2 settings file (the first line must contain 'Mandelbulber settings "
                     "file')" +
                         why,
                     hint);
  }

  // Mandelbulber2's own three checks of the header, plus its refusal of newer files.
  void read_header() {
    while (next_ < lines_.size() && trim(lines_[next_]).empty()) ++next_;
    if (next_ + 3 > lines_.size() || lines_[next_].find("Mandelbulber settings file") == std::string::npos) {
      const std::string first = next_ < lines_.size() ? trim(lines_[next_]) : "";
      const std::string save =
          "save it from Mandelbulber2 (File > Save settings) and import the .fract it writes";
      if (!first.empty() && first[0] == '{')
        throw not_a_fract(": this looks like JSON",
                          "a bulbfarm scene or timeline needs no import: 'bulbfarm check' it");
      throw not_a_fract(first.empty()                            ? ": the file is empty"
                        : first.find("PNG") != std::string::npos ? ": this looks like an image"
                                                                 : "",
                        save);
    }
    const std::string& version_line = lines_[next_ + 1];
    const size_t v = version_line.rfind("version");
    const std::optional<double> version =
        v == std::string::npos ? std::nullopt : parse_number(version_line.substr(v + 7));
    if (!version)
      throw error_at(file_.name, line_number() + 1, 1,
                     "the second line must give the file's version, as in '# version 2.20'",
                     "save the file again from Mandelbulber2");
    if (*version > kNewestVersion + 1e-9)
      throw error_at(file_.name, line_number() + 1, static_cast<int>(v) + 1,
                     "the file was written by Mandelbulber2 " + trim(version_line.substr(v + 7)) +
                         "; this importer reads files of version 2.20 and earlier",
                     "save it from Mandelbulber2 2.20, or check the newer version's changes to its formulas");
    file_.version = *version;
    const std::string& kind = lines_[next_ + 2];
    if (kind.find("application settings") != std::string::npos)
      throw error_at(file_.name, line_number() + 2, 1,
                     "this is a Mandelbulber2 application settings file, not the settings of a picture",
                     "import a .fract saved with File > Save settings");
    if (kind.find("all parameters") == std::string::npos &&
        kind.find("only modified parameters") == std::string::npos)
      throw error_at(file_.name, line_number() + 2, 1,
                     "the third line must say 'only modified parameters' or 'all parameters'",
                     "save the file again from Mandelbulber2");
    file_.all_parameters = kind.find("all parameters") != std::string::npos;
    next_ += 3;
  }

  void read_line() {
    const std::string& raw = lines_[next_];
    const std::string line = trim(raw);
    if (line.empty()) return;
    if (line.front() == '[' && line.back() == ']') return start_section(line.substr(1, line.size() - 2));
    if (section_ == "description") return;
    if (section_ == "keyframes" || section_ == "frames") return read_table_line(line);
    if (section_.empty())
      throw error_at(file_.name, line_number(), 1, "a setting outside any section",
                     "settings follow a [main_parameters] or [fractal_N] line");
    const size_t space = line.find(' ');
    if (space == std::string::npos || space == 0)
      throw error_at(file_.name, line_number(), 1, "expected 'key value;', got '" + line + "'");
    Setting s;
    s.key = line.substr(0, space);
    const size_t semicolon = line.find(';', space + 1);
    s.value = trim(
        line.substr(space + 1, semicolon == std::string::npos ? std::string::npos : semicolon - space - 1));
    s.line = line_number();
    s.column = static_cast<int>(raw.find_first_not_of(" \t")) + 1;
    s.value_column = s.column + static_cast<int>(space) + 1;
    (*section_settings_)[s.key] = s;  // a repeated key: the last one counts, as in Mandelbulber2
  }

  void start_section(const std::string& name) {
    section_ = name;
    section_settings_ = nullptr;
    if (name == "description") return;
    if (name == "main_parameters") {
      section_settings_ = &file_.main;
      return;
    }
    // Mandelbulber2 takes the slot from the name's last character: [fractal_1] .. [fractal_9].
    if (name.rfind("fractal_", 0) == 0 && name.size() == 9 && name[8] >= '1' && name[8] <= '9') {
      const int slot = name[8] - '1';
      section_settings_ = &file_.fractal[static_cast<size_t>(slot)];
      file_.fractal_line[static_cast<size_t>(slot)] = line_number();
      section_ = "fractal";
      return;
    }
    if (name == "keyframes" || name == "frames") {
      auto& table = name == "keyframes" ? file_.keyframes : file_.frames;
      table.emplace();
      table->section = name;
      table_ = &*table;
      return;
    }
    throw error_at(file_.name, line_number(), 1, "unknown section [" + name + "]",
                   "a .fract has [main_parameters], [fractal_1] .. [fractal_9], [frames] and [keyframes]");
  }

  void read_table_line(const std::string& line) {
    std::vector<std::string> cells = split(line, ';');
    if (!cells.empty() && trim(cells.back()).empty()) cells.pop_back();  // a trailing ';'
    for (std::string& c : cells) c = trim(c);
    if (table_->header_line == 0) {
      if (cells.empty() || cells[0] != "frame")
        throw error_at(file_.name, line_number(), 1,
                       "the first line of [" + table_->section + "] must be 'frame;' and the column names");
      table_->header_line = line_number();
      table_->columns.assign(cells.begin() + 1, cells.end());
      return;
    }
    if (cells[0] == "interpolation") {
      table_->interpolation.assign(cells.begin() + 1, cells.end());
      table_->interpolation_line = line_number();
      return;
    }
    const std::optional<int> index = parse_int(cells[0]);
    if (!index || *index != static_cast<int>(table_->rows.size()))
      throw error_at(file_.name, line_number(), 1,
                     "row " + cells[0] + " of [" + table_->section + "] should be row " +
                         std::to_string(table_->rows.size()),
                     "the rows are numbered 0, 1, 2, ... in order");
    if (cells.size() != table_->columns.size() + 1)
      throw error_at(file_.name, line_number(), 1,
                     "row " + cells[0] + " has " + std::to_string(cells.size() - 1) + " values for " +
                         std::to_string(table_->columns.size()) + " columns");
    table_->rows.emplace_back(cells.begin() + 1, cells.end());
    table_->row_lines.push_back(line_number());
  }

  std::vector<std::string> lines_;
  size_t next_ = 0;
  FractFile file_;
  std::string section_;
  Section* section_settings_ = nullptr;
  AnimationTable* table_ = nullptr;
};

// -----------------------------------------------------------------------------------------------------------
// The formula catalogue (formula_catalog()), as the import reads it: Mandelbulber2 ids and keys.

struct CatalogParam {
  std::string name;
  std::string type;  // number, integer, boolean, vec3, choice
  std::string mb2_key;
  std::vector<std::string> choices;
  bool degrees = false;
};

struct CatalogFormula {
  std::string name;
  int mb2_id = -1;
  bool adds_c = false;
  std::vector<CatalogParam> params;

  const CatalogParam* by_key(const std::string& key) const {
    for (const CatalogParam& p : params)
      if (!p.mb2_key.empty() && p.mb2_key == key) return &p;
    return nullptr;
  }
};

const std::vector<CatalogFormula>& catalog() {
  static const std::vector<CatalogFormula> formulas = [] {
    std::vector<CatalogFormula> out;
    for (const Json& f : formula_catalog()) {
      CatalogFormula c;
      c.name = f.at("name").get<std::string>();
      c.mb2_id = f.value("mandelbulber2_id", -1);
      c.adds_c = f.value("julia", false);
      for (const Json& p : f.at("parameters")) {
        CatalogParam q;
        q.name = p.at("name").get<std::string>();
        q.type = p.at("type").get<std::string>();
        q.mb2_key = p.value("mandelbulber2_key", "");
        if (p.contains("choices")) q.choices = p.at("choices").get<std::vector<std::string>>();
        q.degrees = p.value("unit", "") == "degrees";
        c.params.push_back(std::move(q));
      }
      out.push_back(std::move(c));
    }
    return out;
  }();
  return formulas;
}

const CatalogFormula* formula_with_mb2_id(int id) {
  for (const CatalogFormula& f : catalog())
    if (f.mb2_id == id) return &f;
  return nullptr;
}

std::string mb2_formula_list() {
  std::vector<std::pair<int, std::string>> ids;
  for (const CatalogFormula& f : catalog())
    if (f.mb2_id >= 0) ids.emplace_back(f.mb2_id, f.name);
  std::sort(ids.begin(), ids.end());
  std::string out;
  for (const auto& [id, name] : ids) out += (out.empty() ? "" : ", ") + std::to_string(id) + " " + name;
  return out;
}

// -----------------------------------------------------------------------------------------------------------
// Mandelbulber2 facts the catalogue cannot say (each small, and named after what it stands for).

// Some Mandelbulber2 formulas read values only while a switch of the same section is on: while it is off
// they are left out (whether the catalogue maps them or not); while it is on they are translated, or refused
// if the catalogue does not map them. `on_up_to_version`: files up to that version have the switch turned on
// when Mandelbulber2 loads them.
struct Mb2Switch {
  int formula_id;
  const char* value_key;
  bool prefix;  // value_key is the start of the keys it switches
  const char* switch_key;
  double on_up_to_version;
};
constexpr Mb2Switch kMb2Switches[] = {
    {8, "mandelbox_rotation_main", false, "mandelbox_main_rotation_enabled", 0},
    {8, "mandelbox_rotation_neg_", true, "mandelbox_rotations_enabled", 0},
    {8, "mandelbox_rotation_pos_", true, "mandelbox_rotations_enabled", 0},
    {10, "IFS_rotation", false, "IFS_rotation_enabled", 2.06},
    {72, "transf_rotation", false, "transf_rotation_enabled", 0},
};

// Keys (or key prefixes) that one Mandelbulber2 formula alone reads (so its 2.20 source says): in another
// formula's slot they are leftovers without effect. Many files carry them in every slot: Mandelbulber2's
// converter of version-1 files wrote the generalized fold type, its 2.06 rule the IFS rotation switch.
struct Mb2SingleReader {
  const char* key;
  bool prefix;
  int formula_id;
};
constexpr Mb2SingleReader kMb2SingleReaders[] = {
    {"IFS_", true, 10},
    {"mandelbox_generalized_fold_type", false, 37},
};

// Where the catalogue's default stands for another value than Mandelbulber2's default: Mandelbulber2's
// folding value is 2, bulbfarm's default 0 means twice the fold limit, the same value while the limit is 1.
struct Mb2DefaultUnlikeCatalogue {
  const char* key;
  const char* mb2_default;
  const char* same_while_key;
  double same_while_value;
};
constexpr Mb2DefaultUnlikeCatalogue kMb2DefaultsUnlikeCatalogue[] = {
    {"mandelbox_folding_value", "2", "mandelbox_folding_limit", 1},
};

// Main settings that change the shape or the view and have no bulbfarm counterpart: refused unless at their
// Mandelbulber2 default.
enum class Kind { kBool, kNumber, kVec3 };
struct ShapeSetting {
  const char* key;
  Kind kind;
  const char* mb2_default;
  const char* what;  // what it does, for the message
};
constexpr ShapeSetting kShapeSettings[] = {
    {"fractal_constant_factor", Kind::kVec3, "1 1 1", "scales the constant added each iteration"},
    {"initial_waxis", Kind::kNumber, "0", "starts each orbit with a fourth coordinate"},
    {"fractal_position", Kind::kVec3, "0 0 0", "moves the fractal"},
    {"fractal_rotation", Kind::kVec3, "0 0 0", "rotates the fractal"},
    {"repeat", Kind::kVec3, "0 0 0", "repeats the fractal in a grid"},
    {"box_folding", Kind::kBool, "false", "folds every iteration in a box"},
    {"spherical_folding", Kind::kBool, "false", "folds every iteration in a sphere"},
    {"boolean_operators", Kind::kBool, "false", "combines the formula slots as boolean shapes"},
    {"iteration_threshold_mode", Kind::kBool, "false", "draws the points that reach the iteration limit"},
    {"interior_mode", Kind::kBool, "false", "renders the inside of the fractal"},
    {"limits_enabled", Kind::kBool, "false", "cuts the fractal to a box"},
    {"delta_DE_method", Kind::kNumber, "0", "forces another distance estimate"},
    {"constant_DE_threshold", Kind::kBool, "false", "uses one surface threshold at every distance"},
    {"sweet_spot_horizontal_angle", Kind::kNumber, "0", "turns the view off the camera's axis"},
    {"sweet_spot_vertical_angle", Kind::kNumber, "0", "turns the view off the camera's axis"},
};

constexpr const char* kNoCounterpartHint =
    "bulbfarm has no counterpart: set it back to its default in Mandelbulber2 (or delete the line) and "
    "import "
    "again, knowing that the picture changes";

// Main settings that do not change the picture (derived from others, or the file's own bookkeeping).
constexpr const char* kNoEffectSettings[] = {
    "camera_rotation", "camera_distance_to_target", "analityc_DE_mode", "description", "linear_DE_mode",
};

// What a setting that is not translated is about, by a fragment of its name (the first that matches).
struct Topic {
  const char* fragment;
  const char* topic;
};
constexpr Topic kTopics[] = {
    {"keyframe", "animation"},
    {"flight", "animation"},
    {"primitive", "primitive object"},
    {"fog", "fog"},
    {"glow", "glow"},
    {"ambient_occlusion", "ambient occlusion"},
    {"volumetric", "effect"},
    {"monte_carlo", "effect"},
    {"env_mapping", "effect"},
    {"background", "background"},
    {"DOF", "depth of field"},
    {"texture", "texture"},
    {"reflect", "reflection"},
    {"transparen", "transparency"},
    {"shadow", "shadow"},
    {"aux_light", "lighting"},
    {"light", "lighting"},
    {"brightness", "image adjustment"},
    {"contrast", "image adjustment"},
    {"gamma", "image adjustment"},
    {"saturation", "image adjustment"},
    {"hdr", "image adjustment"},
    {"antialiasing", "antialiasing"},
    {"stereo", "stereo"},
    {"opencl", "OpenCL"},
    {"color", "colour"},
    {"colour", "colour"},
    {"palette", "colour"},
};

std::string topic_of(const std::string& key) {
  if (key.size() > 3 && key.rfind("mat", 0) == 0 && std::isdigit(static_cast<unsigned char>(key[3])))
    return "material";
  for (const Topic& t : kTopics)
    if (key.find(t.fragment) != std::string::npos) return t.topic;
  return "";
}

bool is_colour_key(const std::string& key) {
  return key.find("color") != std::string::npos || key.find("colour") != std::string::npos;
}

// -----------------------------------------------------------------------------------------------------------
// Values.

double tidy(double v) {  // derived values to 12 significant digits: what a person would type
  if (v == 0) return 0;
  const double scale = std::pow(10.0, 11 - std::floor(std::log10(std::fabs(v))));
  const double r = std::round(v * scale) / scale;
  return r == 0 ? 0 : r;
}

Json vec_json(const std::array<double, 3>& v) { return Json::array({v[0], v[1], v[2]}); }

double vertical_fov_degrees(double mb2_fov) { return tidy(2 * std::atan(mb2_fov / 2) * kDegrees); }

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// Reads setting values in Mandelbulber2's forms; errors name the value's place in the file.
class ValueReader {
 public:
  explicit ValueReader(const FractFile& file) : file_(file) {}

  Error bad(const Setting& s, const std::string& expected) const {
    return Error::at({file_.name, s.line, s.value_column}, "",
                     s.key + ": expected " + expected + ", got '" + s.value + "'");
  }
  double number(const Setting& s) const {
    const std::optional<double> v = parse_number(s.value);
    if (!v) throw bad(s, "a number");
    return *v;
  }
  int integer(const Setting& s) const {
    const std::optional<int> v = parse_int(s.value);
    if (!v) throw bad(s, "an integer");
    return *v;
  }
  bool boolean(const Setting& s) const {  // the tables write 1 and 0
    if (s.value == "true" || s.value == "1") return true;
    if (s.value == "false" || s.value == "0") return false;
    throw bad(s, "true or false");
  }
  std::array<double, 3> vec3(const Setting& s) const {
    const std::vector<std::string> w = words(s.value);
    // Files of version 2.04 and earlier stored the constant factor as one number for all three axes.
    if (w.size() == 1 && s.key == "fractal_constant_factor" && file_.version <= 2.04 + 1e-9) {
      const double v = number(s);
      return {v, v, v};
    }
    std::array<double, 3> v{};
    if (w.size() != 3) throw bad(s, "three numbers 'x y z'");
    for (size_t i = 0; i < 3; ++i) {
      const std::optional<double> c = parse_number(w[i]);
      if (!c) throw bad(s, "three numbers 'x y z'");
      v[i] = *c;
    }
    return v;
  }
  // "RRRR GGGG BBBB": 16-bit sRGB in hex, as linear RGB.
  std::array<double, 3> colour(const Setting& s) const {
    const std::vector<std::string> w = words(s.value);
    std::array<double, 3> v{};
    if (w.size() != 3) throw bad(s, "a colour 'RRRR GGGG BBBB' (16-bit hex)");
    for (size_t i = 0; i < 3; ++i) {
      unsigned value = 0;
      const auto [end, ec] = std::from_chars(w[i].data(), w[i].data() + w[i].size(), value, 16);
      if (ec != std::errc() || end != w[i].data() + w[i].size() || value > 0xffff)
        throw bad(s, "a colour 'RRRR GGGG BBBB' (16-bit hex)");
      v[i] = tidy(srgb_to_linear(value / 65535.0));
    }
    return v;
  }
  // An enumeration by name, or by its index (older files, and the tables).
  std::string choice(const Setting& s, const std::vector<std::string>& names) const {
    for (const std::string& n : names)
      if (s.value == n) return n;
    const std::optional<int> i = parse_int(s.value);
    if (i && *i >= 0 && *i < static_cast<int>(names.size())) return names[static_cast<size_t>(*i)];
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw bad(s, "one of " + list);
  }
  // Whether s holds another value than `mb2_default` (written in the same form).
  bool differs(const Setting& s, Kind kind, const std::string& mb2_default) const {
    Setting d = s;
    d.value = mb2_default;
    switch (kind) {
      case Kind::kBool:
        return boolean(s) != boolean(d);
      case Kind::kNumber:
        return number(s) != number(d);
      case Kind::kVec3:
        return vec3(s) != vec3(d);
    }
    return false;
  }

 private:
  const FractFile& file_;
};

// Where a column's values go in the scene.
struct TrackTarget {
  std::string path;      // JSON pointer in the scene; empty: not translated
  Json* base = nullptr;  // the object holding the value (for the first key's value)
  std::string member;
  enum class Convert { kNone, kFov } convert = Convert::kNone;
  bool vector = false;         // three columns
  bool camera_vector = false;  // position, target, up
  bool degrees = false;
  bool integer = false;
};

// A slot that takes part in the picture.
struct ActiveSlot {
  int slot = 0;  // 0-based Mandelbulber2 slot
  const CatalogFormula* formula = nullptr;
  Json params = Json::object();
  std::string pointer;  // of its parameters: /objects/0 or /objects/0/sequence/J
};

class FractTranslator {
 public:
  explicit FractTranslator(const FractFile& file) : file_(file), values_(file) {}

  FractImport translate();
  const std::map<std::string, SourceLocation>& origins() const { return origin_; }

 private:
  // --- reading settings
  const Setting* main(const std::string& key) {
    used_main_.insert(key);
    const auto it = file_.main.find(key);
    return it == file_.main.end() ? nullptr : &it->second;
  }
  SourceLocation at(const Setting& s) const { return {file_.name, s.line, s.column}; }
  SourceLocation value_at(const Setting& s) const { return {file_.name, s.line, s.value_column}; }
  Error refuse(const Setting& s, const std::string& message, const std::string& hint) const {
    return Error::at(at(s), "", message, hint);
  }
  double main_number(const std::string& key, double fallback) {
    const Setting* s = main(key);
    return s ? values_.number(*s) : fallback;
  }
  int main_integer(const std::string& key, int fallback) {
    const Setting* s = main(key);
    return s ? values_.integer(*s) : fallback;
  }
  bool main_bool(const std::string& key, bool fallback) {
    const Setting* s = main(key);
    return s ? values_.boolean(*s) : fallback;
  }
  std::array<double, 3> main_vec3(const std::string& key, std::array<double, 3> fallback) {
    const Setting* s = main(key);
    return s ? values_.vec3(*s) : fallback;
  }
  // A translated value at `pointer` came from `s`: validation errors about it point at the .fract line.
  void from(const std::string& pointer, const Setting* s) {
    if (s) origin_[pointer] = value_at(*s);
  }
  void warn(int line, const std::string& text) { warnings_.emplace_back(line, text); }

  // --- the steps of translate()
  void refuse_shape_settings();
  void refuse_slot_settings(const ActiveSlot& slot);
  std::vector<ActiveSlot> active_slots();
  const CatalogFormula& formula_of_slot(int slot, const Setting* formula_setting);
  void translate_slot_params(ActiveSlot& slot);
  Json translate_param(const CatalogParam& p, const Setting& s) const;
  bool switched_off(const ActiveSlot& slot, const std::string& value_key) const;
  bool is_switch_or_leftover(const ActiveSlot& slot, const std::string& key) const;
  Json fractal_object(std::vector<ActiveSlot>& slots);
  Json camera();
  Json output();
  Json render();
  Json lights();
  Json tracks(std::vector<ActiveSlot>& slots, Json& scene);
  TrackTarget track_target(const std::string& name, const std::vector<ActiveSlot>& slots, Json& scene) const;
  void skip_settings_without_effect(const std::vector<ActiveSlot>& slots);
  void warn_untranslated_main_settings();

  const FractFile& file_;
  ValueReader values_;
  std::set<std::string> used_main_;
  std::vector<std::pair<int, std::string>> warnings_;
  std::map<std::string, SourceLocation> origin_;
  bool hybrid_ = false;
  int iterations_ = 250;
  bool julia_ = false;
};

// -----------------------------------------------------------------------------------------------------------
// Shape settings that are refused.

void FractTranslator::refuse_shape_settings() {
  const std::string hint = kNoCounterpartHint;
  for (const ShapeSetting& k : kShapeSettings) {
    const Setting* s = main(k.key);
    if (s && values_.differs(*s, k.kind, k.mb2_default))
      throw refuse(
          *s, std::string(k.key) + " " + s->value + " " + k.what + ", which bulbfarm cannot translate", hint);
  }
  // Files before 2.20 had delta_DE_function reset when the method is "preferred" (Mandelbulber2's
  // compatibility rule), so there it only counts with a forced method, which is refused above.
  if (const Setting* s = main("delta_DE_function");
      s && file_.version >= kNewestVersion - 1e-9 && values_.differs(*s, Kind::kNumber, "0"))
    throw refuse(*s,
                 "delta_DE_function " + s->value +
                     " forces another distance estimate function, which bulbfarm cannot translate",
                 hint);
  // Every orbit runs at least one iteration: only a minN above 1 changes anything.
  if (const Setting* s = main("minN"); s && values_.number(*s) > 1)
    throw refuse(*s,
                 "minN " + s->value +
                     " treats points that escape early as empty space, which bulbfarm cannot translate",
                 hint);
  if (const Setting* s = main("linear_DE_offset"); s && hybrid_ && values_.differs(*s, Kind::kNumber, "0"))
    throw refuse(*s,
                 "linear_DE_offset " + s->value +
                     " shifts the hybrid's distance estimate, which bulbfarm cannot translate",
                 hint);
  for (const auto& [key, s] : file_.main) {
    const bool primitive_switch =
        key.rfind("primitive_", 0) == 0 && key.size() > 8 && key.compare(key.size() - 8, 8, "_enabled") == 0;
    if (primitive_switch && values_.boolean(s))
      throw refuse(s, "the primitive object " + key.substr(0, key.size() - 8) + " is not translated",
                   "bulbfarm has sphere and box objects and CSG: disable the primitive in Mandelbulber2, "
                   "import, and add the object to the bulbfarm scene by hand");
  }
}

void FractTranslator::refuse_slot_settings(const ActiveSlot& slot) {
  const std::string n = std::to_string(slot.slot + 1);
  const std::string hint = kNoCounterpartHint;
  if (const Setting* s = main("dont_add_c_constant_" + n); s && values_.boolean(*s))
    throw refuse(*s,
                 s->key + " true changes whether formula slot " + n +
                     " adds the constant c, which bulbfarm cannot translate",
                 hint);
  if (!hybrid_) return;
  if (const Setting* s = main("check_for_bailout_" + n); s && !values_.boolean(*s))
    throw refuse(*s,
                 s->key + " false skips the bailout test after formula slot " + n +
                     ", which bulbfarm cannot translate",
                 hint);
  if (const Setting* s = main("formula_weight_" + n); s && values_.number(*s) != 1)
    throw refuse(*s,
                 s->key + " " + s->value + " blends formula slot " + n +
                     " with its input, which bulbfarm cannot translate",
                 hint);
}

// -----------------------------------------------------------------------------------------------------------
// Formulas.

const CatalogFormula& FractTranslator::formula_of_slot(int slot, const Setting* formula_setting) {
  const int id =
      formula_setting ? values_.integer(*formula_setting) : 2;  // slot 1 defaults to the Mandelbulb
  if (const CatalogFormula* f = formula_with_mb2_id(id)) return *f;
  const std::string where = "formula_" + std::to_string(slot + 1);
  if (!formula_setting)
    throw failure("the formula catalogue has no Mandelbulber2 Mandelbulb (formula 2), the default of slot 1");
  throw refuse(*formula_setting,
               where + " is Mandelbulber2 formula " + std::to_string(id) + ", which bulbfarm does not have",
               "see 'bulbfarm formulas' for what is available; the Mandelbulber2 formulas it has, by id: " +
                   mb2_formula_list());
}

std::vector<ActiveSlot> FractTranslator::active_slots() {
  std::vector<ActiveSlot> slots;
  const int count = hybrid_ ? kSlots : 1;  // outside hybrid mode only slot 1 is iterated
  for (int k = 0; k < count; ++k) {
    const std::string n = std::to_string(k + 1);
    const Setting* formula = main("formula_" + n);
    const int id = formula ? values_.integer(*formula) : (k == 0 ? 2 : 0);
    const Setting* enable = main("fractal_enable_" + n);
    if (id == 0 || (enable && !values_.boolean(*enable))) continue;  // "none", or switched off
    ActiveSlot slot;
    slot.slot = k;
    slot.formula = &formula_of_slot(k, formula);
    slots.push_back(std::move(slot));
  }
  if (slots.empty()) {
    const Setting* s = main("formula_1");
    if (s) throw refuse(*s, "no formula slot is in use: there is nothing to draw", "enable a formula");
    throw error_at(file_.name, 0, 0, "no formula slot is in use: there is nothing to draw",
                   "enable a formula");
  }
  return slots;
}

// Mandelbulber2's kaleidoscopic IFS takes its symmetry from plane keys (IFS_direction_N, IFS_enabled_N,
// IFS_abs_x/y/z, IFS_menger_sponge_mode, ...) that its presets set; bulbfarm's kaleidoscopic_ifs names the
// preset in `planes`, its one parameter without a Mandelbulber2 key. This recognises the presets.
constexpr const char* kPresetFormula = "kaleidoscopic_ifs";
constexpr const char* kPresetParameter = "planes";

bool is_ifs_plane_key(const std::string& key) {
  for (const char* prefix : {"IFS_direction_", "IFS_enabled_", "IFS_rotations_", "IFS_distance_",
                             "IFS_intensity_", "IFS_abs_", "IFS_menger_sponge_mode", "IFS_edge"})
    if (key.rfind(prefix, 0) == 0) return true;
  return false;
}

struct IfsPreset {
  const char* planes;                                             // bulbfarm's choice
  std::vector<std::pair<int, std::array<double, 3>>> directions;  // enabled plane index -> its normal
};

std::vector<IfsPreset> ifs_presets() {
  const double phi = (1 + std::sqrt(5.0)) / 2, phi2 = phi * phi;
  const std::vector<std::pair<int, std::array<double, 3>>> octahedron = {
      {5, {1, -1, 0}}, {6, {1, 0, -1}}, {7, {0, 1, -1}}};
  return {{"octahedral", octahedron},
          {"icosahedral", {{3, {-phi2, 1, phi}}, {4, {phi, -phi2, 1}}}},
          {"dodecahedral", {{0, {phi2, 1, -phi}}, {1, {-phi, phi2, 1}}, {2, {1, -phi, phi2}}}}};
}

std::array<double, 3> unit(std::array<double, 3> v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return n > 0 ? std::array<double, 3>{v[0] / n, v[1] / n, v[2] / n} : v;
}

// The preset that the plane keys of `section` (slot `slot`) set, as bulbfarm's choice name; an Error naming
// the key that departs from every preset.
std::string ifs_planes_preset(const FractFile& file, const Section& section, int slot) {
  const ValueReader read(file);
  const std::string hint =
      "bulbfarm's kaleidoscopic_ifs carries Mandelbulber2's octahedron, Menger sponge, icosahedron and "
      "dodecahedron presets: choose one in Mandelbulber2 before saving (or write the scene by hand with "
      "'planes')";
  auto find = [&](const std::string& key) -> const Setting* {
    const auto it = section.find(key);
    return it == section.end() ? nullptr : &it->second;
  };
  auto refuse = [&](const Setting* s, const std::string& message) {
    if (s) return Error::at({file.name, s->line, s->column}, "", message, hint);
    return Error::at({file.name, file.fractal_line[static_cast<size_t>(slot)], 1}, "",
                     "[fractal_" + std::to_string(slot + 1) + "]: " + message, hint);
  };
  std::vector<std::pair<int, std::array<double, 3>>> enabled;
  const Setting* first_enabled = nullptr;
  for (int i = 0; i < 9; ++i) {
    const std::string n = std::to_string(i);
    const Setting* on = find("IFS_enabled_" + n);
    if (!on || !read.boolean(*on)) continue;  // a plane that is off does nothing, whatever its values
    if (!first_enabled) first_enabled = on;
    if (const Setting* s = find("IFS_rotations_" + n); s && read.differs(*s, Kind::kVec3, "0 0 0"))
      throw refuse(s, s->key + " " + s->value + " departs from the presets");
    if (const Setting* s = find("IFS_distance_" + n); s && read.differs(*s, Kind::kNumber, "0"))
      throw refuse(s, s->key + " " + s->value + " departs from the presets");
    if (const Setting* s = find("IFS_intensity_" + n); s && read.differs(*s, Kind::kNumber, "1"))
      throw refuse(s, s->key + " " + s->value + " departs from the presets");
    const Setting* d = find("IFS_direction_" + n);
    enabled.emplace_back(i, unit(d ? read.vec3(*d) : std::array<double, 3>{1, 0, 0}));
  }
  if (enabled.empty())
    throw refuse(nullptr, "no IFS plane is enabled (IFS_enabled_N): Mandelbulber2 draws a single point");
  for (const char* axis : {"IFS_abs_x", "IFS_abs_y", "IFS_abs_z"}) {
    const Setting* s = find(axis);
    if (!s || !read.boolean(*s))
      throw refuse(s, std::string(axis) + " is off, and every preset folds with the absolute values");
  }
  if (const Setting* s = find("IFS_edge")) {
    const auto e = read.vec3(*s);
    if (e[0] > 0 || e[1] > 0 || e[2] > 0) throw refuse(s, "IFS_edge " + s->value + " is not translated");
  }
  const Setting* menger = find("IFS_menger_sponge_mode");
  const bool menger_mode = menger && read.boolean(*menger);
  for (const IfsPreset& p : ifs_presets()) {
    bool same = p.directions.size() == enabled.size();
    for (size_t i = 0; i < enabled.size() && same; ++i) {
      const auto want = unit(p.directions[i].second);
      same = enabled[i].first == p.directions[i].first;
      for (size_t c = 0; c < 3 && same; ++c) same = std::fabs(enabled[i].second[c] - want[c]) < 1e-9;
    }
    if (!same) continue;
    if (!menger_mode) return p.planes;
    if (std::string(p.planes) == "octahedral") return "menger";  // the Menger preset: octahedron's planes
    throw refuse(menger,
                 "IFS_menger_sponge_mode with the " + std::string(p.planes) + " planes is not translated");
  }
  throw refuse(first_enabled, "the enabled IFS planes are not one of Mandelbulber2's presets");
}

bool FractTranslator::switched_off(const ActiveSlot& slot, const std::string& value_key) const {
  const Section& section = file_.fractal[static_cast<size_t>(slot.slot)];
  for (const Mb2Switch& sw : kMb2Switches) {
    const bool switches = sw.prefix ? value_key.rfind(sw.value_key, 0) == 0 : value_key == sw.value_key;
    if (sw.formula_id != slot.formula->mb2_id || !switches) continue;
    if (file_.version <= sw.on_up_to_version + 1e-9) return false;
    const auto it = section.find(sw.switch_key);
    return it == section.end() || !values_.boolean(it->second);
  }
  return false;
}

// A switch of the slot's own formula (read with its value), or a key that only another formula reads.
bool FractTranslator::is_switch_or_leftover(const ActiveSlot& slot, const std::string& key) const {
  for (const Mb2Switch& sw : kMb2Switches)
    if (key == sw.switch_key && sw.formula_id == slot.formula->mb2_id) return true;
  for (const Mb2SingleReader& r : kMb2SingleReaders)
    if (r.prefix ? key.rfind(r.key, 0) == 0 : key == r.key) return r.formula_id != slot.formula->mb2_id;
  return false;
}

Json FractTranslator::translate_param(const CatalogParam& p, const Setting& s) const {
  if (p.type == "number") return values_.number(s);
  if (p.type == "integer") return values_.integer(s);
  if (p.type == "boolean") return values_.boolean(s);
  if (p.type == "vec3") return vec_json(values_.vec3(s));
  if (p.type == "choice") return values_.choice(s, p.choices);
  throw failure("the formula catalogue has a parameter type '" + p.type + "' that import-fract does not know",
                "please report this");
}

void FractTranslator::translate_slot_params(ActiveSlot& slot) {
  const Section& section = file_.fractal[static_cast<size_t>(slot.slot)];
  const std::string name = "[fractal_" + std::to_string(slot.slot + 1) + "]";
  bool preset_done = false;
  for (const auto& [key, s] : section) {
    if (slot.formula->name == kPresetFormula && is_ifs_plane_key(key)) {
      if (preset_done) continue;
      const std::string planes = ifs_planes_preset(file_, section, slot.slot);
      slot.params[kPresetParameter] = planes;
      origin_[slot.pointer + "/" + kPresetParameter] = {file_.name, s.line, s.column};
      preset_done = true;
      continue;
    }
    if (is_switch_or_leftover(slot, key)) continue;
    if (switched_off(slot, key)) {
      warn(s.line,
           name + " " + key + " has no effect in Mandelbulber2 while its switch is off: not translated");
      continue;
    }
    if (const CatalogParam* p = slot.formula->by_key(key)) {
      slot.params[p->name] = translate_param(*p, s);
      origin_[slot.pointer + "/" + p->name] = value_at(s);
      continue;
    }
    if (is_colour_key(key)) {
      warn(s.line, name + " key " + key + " (colour setting) is not translated");
      continue;
    }
    throw refuse(
        s,
        name + " " + key + " is not a Mandelbulber2 parameter that bulbfarm's " + slot.formula->name +
            " translates, and it may change the shape",
        std::string("Mandelbulber2 keeps settings of other formulas in a slot: if this one is left over, "
                    "delete the line and import again; 'bulbfarm formulas' lists what each formula maps") +
            (file_.all_parameters ? "; this file lists all parameters: save it with only modified ones"
                                  : ""));
  }
  if (slot.formula->name == kPresetFormula && !preset_done)
    (void)ifs_planes_preset(file_, section, slot.slot);  // no plane key at all: it throws, naming the section
  for (const Mb2DefaultUnlikeCatalogue& d : kMb2DefaultsUnlikeCatalogue) {
    const CatalogParam* p = slot.formula->by_key(d.key);
    const auto companion = section.find(d.same_while_key);
    if (!p || section.count(d.key) || companion == section.end() ||
        values_.number(companion->second) == d.same_while_value)
      continue;
    Setting fallback = companion->second;
    fallback.key = d.key;
    fallback.value = d.mb2_default;
    slot.params[p->name] = translate_param(*p, fallback);
  }
}

Json FractTranslator::fractal_object(std::vector<ActiveSlot>& slots) {
  Json object;
  for (size_t j = 0; j < slots.size(); ++j) {
    slots[j].pointer = hybrid_ ? "/objects/0/sequence/" + std::to_string(j) : "/objects/0";
    refuse_slot_settings(slots[j]);
    translate_slot_params(slots[j]);
  }
  if (!hybrid_) {
    object["type"] = slots[0].formula->name;
    for (const auto& [k, v] : slots[0].params.items()) object[k] = v;
  } else {
    object["type"] = "hybrid";
    Json sequence = Json::array();
    for (ActiveSlot& slot : slots) {
      const std::string n = std::to_string(slot.slot + 1);
      Json entry;
      entry["formula"] = slot.formula->name;
      // Only what differs from Mandelbulber2's defaults (1, 0, 250); the stop also where it ends the slot
      // before bulbfarm's default would (more than 250 iterations).
      const Setting* iterations = main("formula_iterations_" + n);
      const Setting* start = main("formula_start_iteration_" + n);
      const Setting* stop = main("formula_stop_iteration_" + n);
      if (iterations && values_.integer(*iterations) != 1) entry["iterations"] = values_.integer(*iterations);
      if (start && values_.integer(*start) != 0) entry["start"] = values_.integer(*start);
      const int stop_at = stop ? values_.integer(*stop) : 250;
      if (stop_at != 250 || iterations_ > 251) entry["stop"] = stop_at;
      from(slot.pointer + "/iterations", iterations);
      from(slot.pointer + "/start", start);
      from(slot.pointer + "/stop", stop);
      for (const auto& [k, v] : slot.params.items()) entry[k] = v;
      sequence.push_back(entry);
    }
    object["sequence"] = sequence;
    // Mandelbulber2 counts repeat_from from 1 over all nine slots; bulbfarm from 0 over the slots in use.
    const Setting* repeat = main("repeat_from");
    const int repeat_from = repeat ? values_.integer(*repeat) : 1;
    size_t index = 0;
    while (index < slots.size() && slots[index].slot + 1 < repeat_from) ++index;
    if (index == slots.size())
      throw refuse(*repeat,
                   "repeat_from " + repeat->value + " is after the last formula slot in use (slot " +
                       std::to_string(slots.back().slot + 1) + "): Mandelbulber2 then iterates an empty slot",
                   "set repeat_from to a slot with a formula");
    if (index != 0) object["repeat_from"] = static_cast<int>(index);
    from("/objects/0/repeat_from", repeat);
  }
  object["iterations"] = iterations_;
  from("/objects/0/iterations", main("N"));
  // With use_default_bailout the formulas' own bailouts apply, which are bulbfarm's defaults too.
  if (!main_bool("use_default_bailout", true)) {
    object["bailout"] = main_number("bailout", 100);
    from("/objects/0/bailout", main("bailout"));
  }
  const Setting* julia_mode = main("julia_mode");
  if (julia_mode && values_.boolean(*julia_mode)) {
    const bool adds_c =
        std::any_of(slots.begin(), slots.end(), [](const ActiveSlot& s) { return s.formula->adds_c; });
    if (adds_c) {
      julia_ = true;
      object["julia"] = true;
      object["c"] = vec_json(main_vec3("julia_c", {0, 0, 0}));
      from("/objects/0/julia", julia_mode);
      from("/objects/0/c", main("julia_c"));
    } else {
      warn(julia_mode->line, "julia_mode has no effect: no formula in use adds the constant c");
      main("julia_c");
    }
  }
  return object;
}

// -----------------------------------------------------------------------------------------------------------
// Camera, output, render settings, light.

Json FractTranslator::camera() {
  // Mandelbulber2's legacy coordinate system (files from its version 1) maps the rows of the image the other
  // way: its picture is bulbfarm's upside down, mirrored, not turned (no camera can do that).
  if (const Setting* s = main("legacy_coordinate_system"); s && values_.boolean(*s))
    warn(s->line,
         "legacy_coordinate_system true: Mandelbulber2 shows this view mirrored top to bottom; "
         "bulbfarm renders it unmirrored (flip its frames vertically to compare)");
  if (const Setting* s = main("perspective_type")) {
    const std::string type =
        values_.choice(*s, {"three_point", "fish_eye", "equirectangular", "fish_eye_cut"});
    if (type != "three_point")
      throw refuse(*s, "perspective_type " + type + " is not translated: bulbfarm's camera is a pinhole",
                   "choose the three-point perspective in Mandelbulber2 and import again");
  }
  Json camera;
  camera["position"] = vec_json(main_vec3("camera", {3, -6, 2}));
  camera["target"] = vec_json(main_vec3("target", {0, 0, 0}));
  camera["up"] = vec_json(main_vec3("camera_top", {-0.1277753, 0.2555506, 0.958314}));
  // Mandelbulber2's fov is the image's height at unit distance: the vertical angle is 2 atan(fov / 2).
  camera["fov"] = vertical_fov_degrees(main_number("fov", 1));
  from("/camera/position", main("camera"));
  from("/camera/target", main("target"));
  from("/camera/up", main("camera_top"));
  from("/camera/fov", main("fov"));
  return camera;
}

Json FractTranslator::output() {
  Json out;
  out["width"] = main_integer("image_width", 800);
  out["height"] = main_integer("image_height", 600);
  from("/output/width", main("image_width"));
  from("/output/height", main("image_height"));
  return out;
}

Json FractTranslator::render() {
  Json r;
  // Mandelbulber2's surface threshold is distance x fov / (height x detail_level); bulbfarm's is detail x
  // distance x 2 tan(vfov / 2) / height, and 2 tan(vfov / 2) is the fov: the same with detail 1/detail_level.
  const double detail_level = main_number("detail_level", 1);
  if (detail_level <= 0) throw values_.bad(*main("detail_level"), "a positive number");
  r["detail"] = tidy(1 / detail_level);
  from("/render/detail", main("detail_level"));
  const double de_factor = main_number("DE_factor", 1);
  if (de_factor != 1) r["relaxation"] = de_factor;
  from("/render/relaxation", main("DE_factor"));
  r["max_distance"] = main_number("view_distance_max", 50);
  from("/render/max_distance", main("view_distance_max"));
  return r;
}

Json FractTranslator::lights() {
  const Setting* enabled = main("main_light_enable");
  if (enabled && !values_.boolean(*enabled)) {
    warn(enabled->line, "main_light_enable false: the scene gets bulbfarm's default lights instead");
    for (const char* key : {"main_light_alpha", "main_light_beta", "main_light_intensity",
                            "main_light_colour", "main_light_position_relative", "shadows_enabled"})
      main(key);
    return nullptr;
  }
  // Toward the light in Mandelbulber2's axes (in camera space x right, y forward, z up); the light travels
  // the other way. bulbfarm's camera space is x right, y up, z forward.
  const double alpha = main_number("main_light_alpha", -45) / kDegrees;
  const double beta = main_number("main_light_beta", 45) / kDegrees;
  const std::array<double, 3> toward{std::sin(alpha) * std::cos(beta), -std::cos(alpha) * std::cos(beta),
                                     std::sin(beta)};
  const bool camera_space = main_bool("main_light_position_relative", true);
  const std::array<double, 3> travel = camera_space
                                           ? std::array<double, 3>{-toward[0], -toward[2], -toward[1]}
                                           : std::array<double, 3>{-toward[0], -toward[1], -toward[2]};
  Json light;
  light["type"] = "directional";
  light["space"] = camera_space ? "camera" : "world";
  light["direction"] = vec_json({tidy(travel[0]), tidy(travel[1]), tidy(travel[2])});
  const Setting* colour = main("main_light_colour");
  light["color"] = vec_json(colour ? values_.colour(*colour) : std::array<double, 3>{1, 1, 1});
  light["intensity"] = main_number("main_light_intensity", 1);
  light["shadows"] = main_bool("shadows_enabled", true);
  from("/lights/0/direction", main("main_light_alpha") ? main("main_light_alpha") : main("main_light_beta"));
  from("/lights/0/space", main("main_light_position_relative"));
  from("/lights/0/color", colour);
  from("/lights/0/intensity", main("main_light_intensity"));
  from("/lights/0/shadows", main("shadows_enabled"));
  return Json::array({light});
}

// Settings of slots and modes that take no part leave the picture as it is: the slot settings of slots not in
// use, all of them outside hybrid mode (slot 1's formula and c switch are read before), and the per-slot
// boolean-mode settings (boolean mode is refused).
void FractTranslator::skip_settings_without_effect(const std::vector<ActiveSlot>& slots) {
  constexpr const char* kSlotSettings[] = {
      "formula_",           "fractal_enable_",          "formula_iterations_",
      "formula_weight_",    "formula_start_iteration_", "formula_stop_iteration_",
      "check_for_bailout_", "dont_add_c_constant_"};
  constexpr const char* kBooleanModeSettings[] = {
      "julia_mode_",          "julia_c_",          "fractal_constant_factor_", "initial_waxis_",
      "formula_position_",    "formula_rotation_", "formula_repeat_",          "formula_scale_",
      "formula_material_id_", "boolean_operator_"};
  auto slot_of = [](const std::string& key, const char* prefix) {
    const std::string p = prefix;
    if (key.size() <= p.size() || key.compare(0, p.size(), p) != 0) return 0;
    const std::string n = key.substr(p.size());
    return n.find_first_not_of("0123456789") == std::string::npos && n.size() == 1 ? n[0] - '0' : 0;
  };
  for (const auto& [key, s] : file_.main) {
    for (const char* prefix : kBooleanModeSettings)
      if (slot_of(key, prefix)) used_main_.insert(key);
    for (const char* prefix : kSlotSettings) {
      const int n = slot_of(key, prefix);
      if (n && (!hybrid_ || std::none_of(slots.begin(), slots.end(),
                                         [&](const ActiveSlot& a) { return a.slot + 1 == n; })))
        used_main_.insert(key);
    }
  }
  if (!hybrid_) used_main_.insert("repeat_from");
}

void FractTranslator::warn_untranslated_main_settings() {
  for (const auto& [key, s] : file_.main) {
    if (used_main_.count(key)) continue;
    if (std::find(std::begin(kNoEffectSettings), std::end(kNoEffectSettings), key) !=
        std::end(kNoEffectSettings))
      continue;
    const std::string topic = topic_of(key);
    warn(s.line, "key " + key + (topic.empty() ? "" : " (" + topic + " setting)") + " is not translated");
  }
}

// -----------------------------------------------------------------------------------------------------------
// Animation: the [keyframes] (or [frames]) columns that map to camera and formula values become tracks.

// One animated parameter: its columns (a vector's x, y, z are merged, as Mandelbulber2 does).
struct TableParam {
  std::string name;  // "main_camera", "fractal0_power"
  std::vector<size_t> columns;
};

std::vector<TableParam> table_params(const std::vector<std::string>& columns) {
  std::vector<TableParam> params;
  for (size_t i = 0; i < columns.size();) {
    const std::string& c = columns[i];
    const std::string stem = c.size() > 2 ? c.substr(0, c.size() - 2) : "";
    size_t width = 1;
    for (const std::vector<const char*>& suffixes :
         {std::vector<const char*>{"_x", "_y", "_z", "_w"}, std::vector<const char*>{"_R", "_G", "_B"}}) {
      if (c.size() <= 2 || c.compare(c.size() - 2, 2, suffixes[0]) != 0) continue;
      size_t w = 1;
      while (w < suffixes.size() && i + w < columns.size() && columns[i + w] == stem + suffixes[w]) ++w;
      if (w >= 3) width = w;
    }
    TableParam p;
    p.name = width > 1 ? stem : c;
    for (size_t k = 0; k < width; ++k) p.columns.push_back(i + k);
    params.push_back(std::move(p));
    i += width;
  }
  return params;
}

// Mandelbulber2's morph types as bulbfarm interpolations: Akima and Catmull-Rom curves become bulbfarm's
// smooth curve (centripetal Catmull-Rom), which passes through the same keys.
std::optional<std::string> interp_of(const std::string& morph) {
  if (morph == "morphNone") return "step";
  if (morph == "morphLinear" || morph == "morphLinearAngle") return "linear";
  if (morph == "morphCatMullRom" || morph == "morphCatMullRomAngle" || morph == "morphAkima" ||
      morph == "morphAkimaAngle")
    return "smooth";
  return std::nullopt;
}

// The target of the table's parameter `name` ("main_camera", "fractal0_power"): the camera's vectors and
// fov, the Julia constant, and the number and vector parameters the slot's formula maps.
TrackTarget FractTranslator::track_target(const std::string& name, const std::vector<ActiveSlot>& slots,
                                          Json& scene) const {
  const size_t underscore = name.find('_');
  const std::string container = name.substr(0, underscore);
  const std::string key = underscore == std::string::npos ? "" : name.substr(underscore + 1);
  Json& object = scene["objects"][0];
  TrackTarget t;
  if (container == "main") {
    for (const auto& [mb2, member] :
         {std::pair{"camera", "position"}, std::pair{"target", "target"}, std::pair{"camera_top", "up"}})
      if (key == mb2) t = {std::string("/camera/") + member, &scene["camera"], member, {}, true, true};
    if (key == "fov") t = {"/camera/fov", &scene["camera"], "fov", TrackTarget::Convert::kFov};
    if (key == "julia_c" && julia_) t = {"/objects/0/c", &object, "c", {}, true};
    return t;
  }
  // fractal0 .. fractal8: the slots counted from 0.
  if (container.rfind("fractal", 0) != 0 || container.size() != 8 ||
      !std::isdigit(static_cast<unsigned char>(container[7])))
    return t;
  for (size_t j = 0; j < slots.size(); ++j) {
    if (slots[j].slot != container[7] - '0') continue;
    const CatalogParam* p = slots[j].formula->by_key(key);
    if (!p || (p->type != "number" && p->type != "integer" && p->type != "vec3") ||
        switched_off(slots[j], key))
      return t;
    Json& holder = hybrid_ ? object["sequence"][j] : object;
    t = {slots[j].pointer + "/" + p->name, &holder, p->name, {}, p->type == "vec3"};
    t.degrees = p->degrees;
    t.integer = p->type == "integer";
  }
  return t;
}

Json FractTranslator::tracks(std::vector<ActiveSlot>& slots, Json& scene) {
  const AnimationTable* table = file_.keyframes ? &*file_.keyframes : file_.frames ? &*file_.frames : nullptr;
  if (file_.keyframes && file_.frames && !file_.frames->rows.empty())
    warn(file_.frames->header_line, "[frames] (a flight) is not translated: the [keyframes] are");
  if (!table || table->rows.empty()) return nullptr;
  const bool keyframes = table->section == "keyframes";
  const int per_key = keyframes ? main_integer("frames_per_keyframe", 100) : 1;
  if (per_key < 1) throw values_.bad(*main("frames_per_keyframe"), "a positive integer");
  const std::vector<TableParam> params = table_params(table->columns);
  const bool interpolation_fits = table->interpolation.size() == params.size();
  if (keyframes && !interpolation_fits)
    warn(table->interpolation_line ? table->interpolation_line : table->header_line,
         "[keyframes]: the interpolation line does not match the columns: camera values are smooth, others "
         "linear");
  Json out = Json::array();
  bool approximated = false;
  for (size_t pi = 0; pi < params.size(); ++pi) {
    const TableParam& p = params[pi];
    const size_t underscore = p.name.find('_');
    const std::string container = p.name.substr(0, underscore);
    const std::string key = underscore == std::string::npos ? "" : p.name.substr(underscore + 1);
    const TrackTarget target = track_target(p.name, slots, scene);
    if (target.path.empty()) {
      warn(table->header_line, "[" + table->section + "] column " + p.name + " is not translated");
      continue;
    }
    const size_t width = target.vector ? 3 : 1;
    if (p.columns.size() != width) {
      warn(table->header_line, "[" + table->section + "] column " + p.name + " has " +
                                   std::to_string(p.columns.size()) + " values per key: not translated");
      continue;
    }
    std::string interp = "linear";
    if (keyframes) {
      if (interpolation_fits) {
        const std::optional<std::string> i = interp_of(table->interpolation[pi]);
        interp = i ? *i : "step";  // Mandelbulber2 takes an unknown morph type as none
      } else if (target.camera_vector) {
        interp = "smooth";  // Mandelbulber2's default for the camera's vectors: Akima
      }
    }
    const bool angle = target.degrees && interpolation_fits && keyframes &&
                       table->interpolation[pi].find("Angle") != std::string::npos;
    Json keys = Json::array();
    std::vector<double> previous;
    bool constant = true;
    Json first;
    for (size_t r = 0; r < table->rows.size(); ++r) {
      std::vector<double> v;
      for (size_t c : p.columns) {
        Setting cell{table->columns[c], table->rows[r][c], table->row_lines[r], 1, 1};
        v.push_back(values_.number(cell));
      }
      // Mandelbulber2's angle curves go the short way round: unwrap to within 180 degrees of the last key.
      if (angle && !previous.empty())
        for (size_t c = 0; c < v.size(); ++c) v[c] += 360 * std::round((previous[c] - v[c]) / 360);
      previous = v;
      Json value;
      if (target.convert == TrackTarget::Convert::kFov)
        value = vertical_fov_degrees(v[0]);
      else if (width == 3)
        value = vec_json({v[0], v[1], v[2]});
      else if (target.integer)
        value = static_cast<int>(std::lround(v[0]));
      else
        value = v[0];
      if (r == 0) first = value;
      constant = constant && value == first;
      keys.push_back({{"frame", static_cast<int>(r) * per_key}, {"value", value}});
      origin_["/tracks/" + std::to_string(out.size()) + "/keys/" + std::to_string(r)] = {
          file_.name, table->row_lines[r], 1};
    }
    // The scene holds the first key's value: a track needs its value in the scene, and a column that never
    // changes needs no track.
    (*target.base)[target.member] = first;
    if (constant) {
      for (size_t r = 0; r < table->rows.size(); ++r)
        origin_.erase("/tracks/" + std::to_string(out.size()) + "/keys/" + std::to_string(r));
      origin_[target.path] = {file_.name, table->row_lines[0], 1};
      continue;
    }
    origin_["/tracks/" + std::to_string(out.size())] = {file_.name, table->header_line, 1};
    Json track;
    track["path"] = target.path;
    track["interp"] = interp;
    track["keys"] = keys;
    out.push_back(track);
    approximated = approximated || interp == "smooth";
  }
  if (approximated && !out.empty())
    warn(table->header_line,
         "[keyframes]: Akima and Catmull-Rom curves become bulbfarm's smooth curves: the keys are the same, "
         "the frames between them close");
  if (out.empty()) return nullptr;
  const int last = static_cast<int>(table->rows.size() - 1) * per_key;
  scene["output"]["fps"] = keyframes ? main_number("keyframe_frames_per_second", 30) : 30.0;
  scene["output"]["frames"] = Json::array({0, last});
  from("/output/fps", main("keyframe_frames_per_second"));
  origin_["/output/frames"] = {file_.name, table->row_lines.back(), 1};
  return out;
}

FractImport FractTranslator::translate() {
  hybrid_ = main_bool("hybrid_fractal_enable", false);
  std::vector<ActiveSlot> slots = active_slots();  // a formula bulbfarm lacks is the first thing to say
  refuse_shape_settings();
  iterations_ = main_integer("N", 250);

  Json scene;
  scene["output"] = output();
  scene["camera"] = camera();
  scene["objects"] = Json::array({fractal_object(slots)});
  const Json light = lights();
  if (!light.is_null()) scene["lights"] = light;
  scene["render"] = render();
  const Json animation = tracks(slots, scene);
  skip_settings_without_effect(slots);
  warn_untranslated_main_settings();

  FractImport result;
  if (!animation.is_null()) {
    result.timeline["version"] = 1;
    for (const auto& [k, v] : scene.items()) result.timeline[k] = v;
    result.timeline["tracks"] = animation;
  } else {
    result.timeline = scene;
  }
  std::stable_sort(warnings_.begin(), warnings_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [line, text] : warnings_)
    result.warnings.push_back(file_.name + ":" + std::to_string(line) + ": warning: " + text);

  std::string formulas;
  for (const ActiveSlot& s : slots) formulas += (formulas.empty() ? "" : " + ") + s.formula->name;
  std::ostringstream summary;
  summary << (hybrid_ ? "hybrid " : "") << formulas << (julia_ ? " (julia)" : "") << ", "
          << scene["output"]["width"].get<int>() << "x" << scene["output"]["height"].get<int>();
  if (!animation.is_null())
    summary << ", frames 0-" << scene["output"]["frames"][1].get<int>() << ", " << animation.size()
            << (animation.size() == 1 ? " track" : " tracks");
  summary << ", " << result.warnings.size() << (result.warnings.size() == 1 ? " warning" : " warnings");
  result.summary = summary.str();
  return result;
}

// The location of the value at `pointer`, or of its nearest ancestor that came from a .fract line.
std::optional<SourceLocation> origin_of(const std::map<std::string, SourceLocation>& origins,
                                        std::string pointer) {
  while (true) {
    const auto it = origins.find(pointer);
    if (it != origins.end()) return it->second;
    const size_t slash = pointer.rfind('/');
    if (slash == std::string::npos || pointer.empty()) return std::nullopt;
    pointer.resize(slash);
  }
}

}  // namespace

FractImport import_fract_text(const std::string& text, const std::string& file_name) {
  const FractFile file = FractReader(text, file_name).read();
  FractTranslator translator(file);
  FractImport result = translator.translate();
  // What `bulbfarm check` will say: a translated value bulbfarm refuses is reported at its .fract line.
  try {
    (void)Timeline::from_text(pretty_json(result.timeline), file_name + " (translated)");
  } catch (const Error& e) {
    // A value with no line of its own (a default) is the file's as a whole: Mandelbulber2's camera_top
    // default along the view, say.
    const SourceLocation where =
        origin_of(translator.origins(), e.pointer()).value_or(SourceLocation{file_name, 0, 0});
    throw Error::at(
        where, "", "bulbfarm refuses the translated value (at " + e.pointer() + " of the scene): " + e.what(),
        e.hint().empty() ? "change the value in Mandelbulber2 and import again" : e.hint());
  }
  return result;
}

FractImport import_fract_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error::at({path, 0, 0}, "", "cannot read the file", "check the path and its permissions");
  std::ostringstream text;
  text << in.rdbuf();
  return import_fract_text(text.str(), path);
}

}  // namespace bulbfarm
