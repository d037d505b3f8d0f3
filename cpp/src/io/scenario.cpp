#include "postcapture/io/scenario.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "postcapture/solver/integrate.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "io/scenario_overrides.hpp"
#include "spatial/spatial.hpp"

namespace postcapture {

namespace {

constexpr double kEarthMu = 3.986004418e14;      // m^3/s^2
constexpr double kEarthRadius = 6378137.0;       // m, equatorial
constexpr double kDeg = M_PI / 180.0;
constexpr double kRpm = 2.0 * M_PI / 60.0;

// Bounds every scenario value must meet, so that no product or norm of them
// overflows and no count or allocation runs away.
constexpr double kLargest = 1e15;        // magnitude of any number
constexpr double kMaxTurnsDeg = 360.0 * kMaxJointTurns;  // angles
constexpr size_t kMaxText = 1 << 20;     // bytes of a scenario file
constexpr size_t kMaxLine = 4096;        // characters of a line
constexpr int kMaxDepth = 16;            // nesting of [ and { in a value
constexpr int kMaxKeyParts = 32;         // dotted parts of a key

// A number node's value as a double: NaN if there is none (toml++ declines to
// convert an integer that a double cannot hold exactly, e.g. 2^63 - 1), which the
// finiteness checks below then reject.
double as_double(const toml::node& n) { return n.value<double>().value_or(std::nan("")); }

// Levenshtein distance: single-character insertions, deletions and substitutions.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// A value as quoted in a message, shortened if long.
// Numbers as typed: the shortest text that reads back to the same double (0.15,
// not toml++'s 0.14999999999999999).
void show_into(std::ostream& os, const toml::node& n) {
  if (const auto* x = n.as_floating_point()) {
    char text[32];
    const std::string_view shortest(text, static_cast<size_t>(std::to_chars(text, text + sizeof text, x->get()).ptr - text));
    os << shortest << (shortest.find_first_of(".eni") == std::string_view::npos ? ".0" : "");  // 2.0 stays a float
  } else if (const toml::array* a = n.as_array()) {
    os << "[";
    for (size_t i = 0; i < a->size(); ++i) show_into(os << (i ? ", " : ""), *a->get(i));
    os << "]";
  } else {
    n.visit([&](auto&& v) { os << v; });
  }
}

// Whether x, with at least four significant digits as typed (its shortest
// text), becomes a number of two significant digits when multiplied by `factor`,
// to within the resolution of those digits: a value converted into the other
// unit of a key (1.0472 = 60 deg in radians).
bool typed_in_other_unit(double x, double factor) {
  if (!(std::isfinite(x) && x != 0.0)) return false;
  char text[32];
  const std::string digits(text, static_cast<size_t>(std::to_chars(text, text + sizeof text, std::abs(x),
                                                                   std::chars_format::scientific).ptr - text));
  const size_t mantissa = digits.find('e');
  const int significant = static_cast<int>(mantissa) - (mantissa > 1 ? 1 : 0);  // "1.0472e+00": 5
  if (significant < 4) return false;  // with fewer, round products are common by chance
  const double resolution = 0.5 * std::pow(10.0, 1 - significant) / std::stod(digits.substr(0, mantissa));
  const double y = std::abs(x * factor);
  const double two = y / std::pow(10.0, std::floor(std::log10(y)) - 1.0);  // in [10, 100)
  return std::abs(two - std::round(two)) <= resolution * two;
}

std::string show(const toml::node& n) {
  std::ostringstream os;
  show_into(os, n);
  std::string out = os.str();
  if (out.size() > 60) out = out.substr(0, 57) + "...";
  return out;
}

// Bounds the size, line length, nesting depth and key length of a scenario text
// before toml++ parses it (its recursive parser would exhaust the stack on deep
// nesting or keys of thousands of parts). Strings and comments are skipped; a
// quote left open is toml++'s to report.
void prescan(const std::string& text, const std::string& source) {
  auto fail = [&](size_t line, const std::string& what) {
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
  };
  if (text.size() > kMaxText)
    fail(1, "the file has " + std::to_string(text.size()) + " bytes: expected at most " + std::to_string(kMaxText));
  std::string open;  // the open [ and { (a table header's [ included)
  size_t line = 1, column = 0;
  int dots = 0;
  char quote = 0;
  bool comment = false, key = true;  // key: where a key (not a value) is being read
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
      if (open.empty()) key = true, dots = 0;
      continue;
    }
    if (++column > kMaxLine) fail(line, "a line longer than " + std::to_string(kMaxLine) + " characters");
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    switch (c) {
      case '#': comment = true; break;
      case '"': case '\'': quote = c; break;
      case '[': case '{':
        open.push_back(c);
        if (static_cast<int>(open.size()) > kMaxDepth)
          fail(line, "arrays or tables nested deeper than " + std::to_string(kMaxDepth));
        key = c == '{' || (open.size() <= 2 && open.find('{') == std::string::npos && key);  // [header] or {k = v}
        dots = 0;
        break;
      case ']': case '}':
        if (!open.empty()) open.pop_back();
        key = false;
        break;
      case ',': key = !open.empty() && open.back() == '{'; dots = 0; break;
      case '=': key = false; dots = 0; break;
      case '.':
        if (key && ++dots >= kMaxKeyParts) fail(line, "a key of more than " + std::to_string(kMaxKeyParts) + " dotted parts");
        break;
      default: break;
    }
  }
}

// While scenario_keys_read runs on this thread: the key paths the reader asks for.
thread_local std::set<std::string>* keys_read = nullptr;

// A key path with its array indices as [*] (chaser.bodies[2].mass -> chaser.bodies[*].mass).
std::string key_pattern(const std::string& path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      out += '*';
      i = path.find(']', i) - 1;
    }
  }
  return out;
}

// One TOML table at a key path. Every accessor marks its key as used, so that
// finish() can reject misspelt keys instead of silently ignoring them.
class Reader {
 public:
  // `warnings` collects what reads as plausible but likely mistyped (may be null).
  Reader(const toml::table& table, std::string path, const std::string& source,
         std::vector<std::string>* warnings = nullptr)
      : table_(&table), path_(std::move(path)), source_(&source), warnings_(warnings) {}

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // "file:line: key = value: expected ..."; a missing key is placed at its table's
  // line, or at the line of a key of the table spelt like it (a likely misspelling).
  [[noreturn]] void fail(const std::string& key, const toml::node* node, const std::string& expected) const {
    std::ostringstream os;
    const std::string near = node ? "" : similar_key(key);
    const toml::node* at = node ? node : near.empty() ? nullptr : table_->get(near);
    // A value brought in by an override has the override's label for its source.
    if (at && at->source().path && *at->source().path != *source_) os << *at->source().path;
    else os << *source_ << ":" << (at ? at->source().begin.line : line());
    os << ": " << key_path(key);
    if (node) os << " = " << show(*node) << ":";
    else os << " is missing" << (near.empty() ? "" : " (is '" + near + "' here misspelt?)") << ":";
    os << " expected " << expected;
    throw std::invalid_argument(os.str());
  }

  bool has(const std::string& key) const { return table_->get(key) != nullptr; }

  const toml::node* find(const std::string& key) {
    mark(key);
    return table_->get(key);
  }

  const toml::node& need(const std::string& key, const std::string& expected) {
    const toml::node* n = find(key);
    if (!n) fail(key, nullptr, expected);
    return *n;
  }

  double number(const std::string& key, const std::string& expected = "a number") {
    return to_number(key, need(key, expected), expected);
  }
  double number(const std::string& key, double fallback, const std::string& expected = "a number") {
    const toml::node* n = find(key);
    return n ? to_number(key, *n, expected) : fallback;
  }
  double positive(const std::string& key, const std::string& unit) {
    const toml::node& n = need(key, "a positive number (" + unit + ")");
    const double x = to_number(key, n, "a positive number (" + unit + ")");
    if (!(x > 0.0)) fail(key, &n, "a positive number (" + unit + ")");
    return x;
  }
  double nonnegative(const std::string& key, double fallback, const std::string& unit) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    const double x = to_number(key, *n, "a number >= 0 (" + unit + ")");
    if (!(x >= 0.0)) fail(key, n, "a number >= 0 (" + unit + ")");
    return x;
  }
  int count(const std::string& key, int fallback, int low, int high, const std::string& what) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    if (!n->is_integer() || *n->value<int64_t>() < low || *n->value<int64_t>() > high)
      fail(key, n, "an integer from " + std::to_string(low) + " to " + std::to_string(high) + " (" + what + ")");
    return static_cast<int>(*n->value<int64_t>());
  }
  // A number in [low, high] (both finite).
  double within(const std::string& key, double fallback, double low, double high, const std::string& what) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    std::ostringstream expected;
    expected << "a number from " << low << " to " << high << " (" << what << ")";
    const double x = to_number(key, *n, expected.str());
    if (!(x >= low && x <= high)) fail(key, n, expected.str());
    return x;
  }
  // An angle given in degrees, returned in radians.
  double angle(const std::string& key, double fallback_deg) {
    const double deg = within(key, fallback_deg, -kMaxTurnsDeg, kMaxTurnsDeg, "deg, within ten turns");
    if (const toml::node* n = find(key); n && std::abs(deg) <= 360.0 * kDeg) warn_unit(key, *n, deg, 1.0 / kDeg, "rad", "deg");
    return deg * kDeg;
  }
  // Warns when `value` (of `key`, typed in `unit`) reads as a round number of
  // `unit` once multiplied by `factor`, as if it were in `other`: radians typed
  // into a _deg key (1.0472 for 60 deg), rad/s into an _rpm key (0.05236 for
  // 0.5 rpm). Round: see typed_in_other_unit.
  void warn_unit(const std::string& key, const toml::node& n, double value, double factor, const std::string& other,
                 const std::string& unit) {
    if (!warnings_ || !typed_in_other_unit(value, factor)) return;
    std::ostringstream os;
    os.precision(2);
    os << where_of(n) << ": " << key_path(key) << " = " << show(n) << " " << unit << ": if " << other
       << " were meant, that is " << value * factor << " " << unit << "; type " << value * factor;
    warnings_->push_back(os.str());
  }
  double angle(const std::string& key) {
    if (!has(key)) fail(key, nullptr, "a number (deg)");
    return angle(key, 0.0);
  }
  // A nonzero direction, returned as a unit vector (scaled before its norm is taken,
  // so that no component overflows or underflows).
  Vec3 direction(const std::string& key, const Vec3& fallback) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    const Vec3 d = to_vec3(key, *n);
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) fail(key, n, "a nonzero direction");
    return (d / scale).normalized();
  }
  Vec3 direction(const std::string& key) {
    if (!has(key)) fail(key, nullptr, "a nonzero direction (3 numbers)");
    return direction(key, Vec3::Zero());
  }
  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(key, n, "true or false");
    return *n->value<bool>();
  }
  std::string string(const std::string& key) {
    const toml::node& n = need(key, "a string");
    if (!n.is_string()) fail(key, &n, "a string");
    return *n.value<std::string>();
  }
  std::string string(const std::string& key, const std::string& fallback) {
    return has(key) ? string(key) : (mark(key), fallback);
  }
  // One of `options`; `fallback` empty means the key is required.
  std::string choice(const std::string& key, const std::vector<std::string>& options, const std::string& fallback = "") {
    std::string expected = "one of";
    for (const auto& o : options) expected += " \"" + o + "\"";
    const toml::node* n = find(key);
    if (!n) {
      if (fallback.empty()) fail(key, nullptr, expected);
      return fallback;
    }
    if (n->is_string())
      for (const auto& o : options)
        if (*n->value<std::string>() == o) return o;
    fail(key, n, expected);
  }
  Vec3 vec3(const std::string& key) { return to_vec3(key, need(key, "an array of 3 numbers")); }
  Vec3 vec3(const std::string& key, const Vec3& fallback) {
    const toml::node* n = find(key);
    return n ? to_vec3(key, *n) : fallback;
  }
  // A number or an array of numbers.
  std::vector<double> numbers(const std::string& key) {
    const toml::node* n = find(key);
    if (!n) return {};
    if (n->is_number()) return {to_number(key, *n, "a number or an array of numbers")};
    const toml::array* a = n->as_array();
    if (!a) fail(key, n, "a number or an array of numbers");
    std::vector<double> out;
    if (a->size() > 64) fail(key, n, "at most 64 numbers");
    for (const toml::node& e : *a) {
      if (!e.is_number()) fail(key, n, "a number or an array of numbers");
      out.push_back(to_number(key, e, "a number or an array of numbers"));
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& key) {
    const toml::node* n = find(key);
    if (!n) return {};
    const toml::array* a = n->as_array();
    if (!a) fail(key, n, "an array of strings");
    std::vector<std::string> out;
    if (a->size() > 64) fail(key, n, "at most 64 strings");
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail(key, n, "an array of strings");
      out.push_back(*e.value<std::string>());
    }
    return out;
  }
  Mat3 inertia(const std::string& key) {
    const std::string expected = "[Ixx, Iyy, Izz] or a 3 x 3 array of numbers (kg m^2)";
    const toml::node& n = need(key, expected);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) fail(key, &n, expected);
    Mat3 m = Mat3::Zero();
    for (int i = 0; i < 3; ++i) {
      const toml::node& row = *a->get(i);
      if (row.is_number()) {
        m(i, i) = as_double(row);
      } else if (const toml::array* r = row.as_array(); r && r->size() == 3) {
        for (int j = 0; j < 3; ++j) {
          if (!r->get(j)->is_number()) fail(key, &n, expected);
          m(i, j) = as_double(*r->get(j));
        }
      } else {
        fail(key, &n, expected);
      }
    }
    if (!m.allFinite() || m.cwiseAbs().maxCoeff() > kLargest) fail(key, &n, "finite numbers of magnitude at most 1e15");
    return m;
  }
  Reader table(const std::string& key) {
    const toml::node& n = need(key, "a table");
    if (!n.is_table()) fail(key, &n, "a table");
    return Reader(*n.as_table(), key_path(key), *source_, warnings_);
  }
  // A table that is absent: its keys' defaults apply.
  Reader empty(const std::string& key) const {
    static const toml::table kEmpty;
    return Reader(kEmpty, key_path(key), *source_, warnings_);
  }
  std::vector<Reader> tables(const std::string& key) {
    const toml::node& n = need(key, "an array of tables ([[" + key_path(key) + "]])");
    const toml::array* a = n.as_array();
    if (!a || a->empty() || !a->is_array_of_tables())
      fail(key, &n, "a non-empty array of tables ([[" + key_path(key) + "]])");
    std::vector<Reader> out;
    for (size_t i = 0; i < a->size(); ++i)
      out.emplace_back(*a->get(i)->as_table(), key_path(key) + "[" + std::to_string(i) + "]", *source_, warnings_);
    return out;
  }
  // Rejects the keys nothing read, naming the nearest key this table has (one
  // the reader asked for) as the likely intent.
  void finish() const {
    for (auto&& [k, v] : *table_) {
      const std::string key(k.str());
      if (used_.count(key)) continue;
      std::string nearest;
      size_t best = std::max<size_t>(2, key.size() / 3) + 1;
      for (const std::string& known : used_)
        if (const size_t d = edit_distance(key, known); d < best) best = d, nearest = known;
      fail(key, &v, nearest.empty() ? "no such key here (misspelt or misplaced?)"
                                    : "no such key here (did you mean '" + nearest + "'?)");
    }
  }
  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }
  // The line of the table's header (1 for the file's top level).
  unsigned line() const { return std::max(1u, static_cast<unsigned>(table_->source().begin.line)); }
  std::string where() const { return *source_ + ":" + std::to_string(line()); }
  // Where a value was typed: its file and line, or an override's label.
  std::string where_of(const toml::node& n) const {
    if (n.source().path && *n.source().path != *source_) return *n.source().path;
    return *source_ + ":" + std::to_string(n.source().begin.line);
  }

 private:
  void mark(const std::string& key) {
    used_.insert(key);
    if (keys_read) keys_read->insert(key_pattern(key_path(key)));
  }
  double to_number(const std::string& key, const toml::node& n, const std::string& expected) const {
    if (!n.is_number()) fail(key, &n, expected);
    const double x = as_double(n);
    if (!std::isfinite(x) || std::abs(x) > kLargest) fail(key, &n, "a finite number of magnitude at most 1e15");
    return x;
  }
  Vec3 to_vec3(const std::string& key, const toml::node& n) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) fail(key, &n, "an array of 3 numbers");
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
      if (!a->get(i)->is_number()) fail(key, &n, "an array of 3 numbers");
      out[i] = as_double(*a->get(i));
    }
    if (!out.allFinite() || out.cwiseAbs().maxCoeff() > kLargest)
      fail(key, &n, "an array of 3 finite numbers of magnitude at most 1e15");
    return out;
  }

  // A key of this table that `key` begins, or that begins `key`, within three
  // characters ("" if none): a likely misspelling of it. (Nearer matches in
  // general would name real keys, e.g. ei_z for a missing ei_y.)
  std::string similar_key(const std::string& key) const {
    for (auto&& [k, v] : *table_) {
      const std::string name(k.str());
      const std::string& shorter = name.size() < key.size() ? name : key;
      const std::string& longer = name.size() < key.size() ? key : name;
      if (name != key && !shorter.empty() && longer.size() - shorter.size() <= 3 && longer.rfind(shorter, 0) == 0)
        return name;
    }
    return "";
  }

  const toml::table* table_;
  std::string path_;
  const std::string* source_;
  std::vector<std::string>* warnings_;
  std::set<std::string> used_;
};

// Runs a builder call and prefixes its message with the key path of the body.
template <class F>
auto with_path(const Reader& r, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(r.where() + ": " + r.path() + ": " + e.what());
  }
}

Mat3 read_rotation(Reader r) {
  const Vec3 axis = r.direction("axis");
  const double angle = r.angle("angle_deg");
  r.finish();
  return detail::axis_rotation(axis, angle);
}

// A frame on a named body of `model`: body, station (beams), offset, rotation.
FrameRef read_frame(Reader& r, const Model& model, const std::string& body_key, bool need_body, int body = -1) {
  FrameRef f;
  f.body = body;
  if (need_body) {
    const std::string name = r.string(body_key);
    f.body = -1;
    for (size_t i = 0; i < model.bodies.size(); ++i)
      if (model.bodies[i].name == name) f.body = static_cast<int>(i);
    if (f.body < 0) {
      std::string known;
      for (const Body& b : model.bodies) known += (known.empty() ? "" : ", ") + b.name;
      r.fail(body_key, r.find(body_key), "the name of an earlier body (one of: " + known + ")");
    }
  }
  f.station = r.nonnegative("station", 0.0, "m");
  // On a beam parent, a station within its length (checked here, so that the message names this key).
  if (f.body >= 0 && model.bodies[static_cast<size_t>(f.body)].flexible) {
    const Body& parent = model.bodies[static_cast<size_t>(f.body)];
    if (f.station > parent.beam.length) {
      std::ostringstream expected;
      expected << "a station on the beam of '" << parent.name << "', from 0 to its beam.length = " << parent.beam.length
               << " m";
      r.fail("station", r.find("station"), expected.str());
    }
  }
  f.offset = r.vec3("offset", Vec3::Zero());
  if (r.has("rotation")) f.rotation = read_rotation(r.table("rotation"));
  return f;
}

BeamProperties read_beam(Reader r) {
  BeamProperties b;
  b.length = r.positive("length", "m");
  b.mass = r.positive("mass", "kg");
  b.modes_y = r.count("modes_y", 0, 0, BeamProperties::kMaxModes, "modes");
  b.modes_z = r.count("modes_z", 0, 0, BeamProperties::kMaxModes, "modes");
  b.modes_torsion = r.count("modes_torsion", 0, 0, BeamProperties::kMaxModes, "modes");
  if (b.modes_y + b.modes_z + b.modes_torsion == 0)
    r.fail("modes_z", r.find("modes_z"), "at least one mode in modes_y, modes_z or modes_torsion (else make the body rigid)");
  // Stiffnesses are required where a mode uses them, optional (documentary) elsewhere.
  b.ei_y = b.modes_y > 0 ? r.positive("ei_y", "N m^2") : r.nonnegative("ei_y", 0.0, "N m^2");
  b.ei_z = b.modes_z > 0 ? r.positive("ei_z", "N m^2") : r.nonnegative("ei_z", 0.0, "N m^2");
  b.gj = b.modes_torsion > 0 ? r.positive("gj", "N m^2") : r.nonnegative("gj", 0.0, "N m^2");
  b.polar_inertia = b.modes_torsion > 0 ? r.positive("polar_inertia", "kg m") : r.nonnegative("polar_inertia", 0.0, "kg m");
  b.damping_ratio = r.nonnegative("damping_ratio", 0.0, "fraction of critical");
  b.tip_mass = r.nonnegative("tip_mass", 0.0, "kg");
  if (r.has("tip_inertia")) b.tip_inertia = r.inertia("tip_inertia");
  b.geometric_stiffening = r.boolean("geometric_stiffening", true);
  if (r.choice("bending_shapes", {"cantilever", "tip-load"}, "cantilever") == "tip-load")
    b.bending_shapes = BendingShapes::TipLoad;
  r.finish();
  return b;
}

RigidProperties read_rigid(Reader& r) {
  RigidProperties p;
  p.mass = r.positive("mass", "kg");
  p.com = r.vec3("com", Vec3::Zero());
  p.inertia = r.inertia("inertia");
  return p;
}

// One system (chaser or payload): its bodies in order, parents before children,
// and its initial configuration. The root pose is read only if `root_pose`.
struct System {
  Model model;
  VecX q0;
};

System read_system(Reader& sys, const Orbit& orbit, bool root_pose) {
  System s;
  std::vector<Reader> bodies = sys.tables("bodies");
  std::vector<double> angles;
  Vec3 position = Vec3::Zero(), attitude = Vec3::Zero();
  for (size_t i = 0; i < bodies.size(); ++i) {
    Reader& r = bodies[i];
    const std::string name = r.string("name");
    for (const Body& b : s.model.bodies)
      if (b.name == name) r.fail("name", r.find("name"), "a name not used by an earlier body");
    if (i == 0) {
      if (r.has("parent")) r.fail("parent", r.find("parent"), "no parent: the first body is the root");
      const std::string joint = r.choice("joint", {"free", "fixed"}, "free");
      if (r.has("beam")) r.fail("beam", r.find("beam"), "a rigid root (no beam table)");
      const RigidProperties p = read_rigid(r);
      with_path(r, [&] { return add_root(s.model, name, joint == "free" ? JointType::Free : JointType::Fixed, p); });
      if (root_pose) {
        position = r.vec3("position", Vec3::Zero());
        attitude = r.vec3("attitude_deg", Vec3::Zero());
        if (attitude.cwiseAbs().maxCoeff() > kMaxTurnsDeg)
          r.fail("attitude_deg", r.find("attitude_deg"), "3 angles within ten turns (deg)");
        if (const toml::node* n = r.find("attitude_deg"); n && attitude.cwiseAbs().maxCoeff() <= 360.0 * kDeg)
          for (int i = 0; i < 3; ++i) r.warn_unit("attitude_deg[" + std::to_string(i) + "]", *n->as_array()->get(i),
                                                  attitude[i], 1.0 / kDeg, "rad", "deg");
        attitude *= kDeg;
      }
    } else {
      static const toml::table kEmpty;
      Reader mount = r.has("mount") ? r.table("mount") : r.empty("mount");
      // The parent is named in the body itself; the mount holds where on it.
      FrameRef frame;
      {
        const std::string parent = r.string("parent");
        int idx = -1;
        for (size_t k = 0; k < s.model.bodies.size(); ++k)
          if (s.model.bodies[k].name == parent) idx = static_cast<int>(k);
        if (idx < 0) {
          std::string known;
          for (const Body& b : s.model.bodies) known += (known.empty() ? "" : ", ") + b.name;
          r.fail("parent", r.find("parent"), "the name of an earlier body (one of: " + known + ")");
        }
        frame = read_frame(mount, s.model, "", false, idx);
        mount.finish();
      }
      const std::string joint = r.choice("joint", {"revolute", "fixed"});
      const Vec3 axis = joint == "revolute" ? r.direction("axis") : Vec3::UnitZ();
      const JointType jt = joint == "revolute" ? JointType::Revolute : JointType::Fixed;
      if (r.has("beam")) {
        const BeamProperties beam = read_beam(r.table("beam"));
        with_path(r, [&] { return add_beam(s.model, name, frame, jt, axis, beam); });
      } else {
        const RigidProperties p = read_rigid(r);
        with_path(r, [&] { return add_rigid_body(s.model, name, frame, jt, axis, p); });
      }
      angles.push_back(jt == JointType::Revolute ? r.angle("angle_deg", 0.0) : 0.0);
    }
    r.finish();
  }
  s.model.orbit = orbit;
  finalize(s.model);
  s.q0 = neutral_configuration(s.model);
  for (size_t i = 1; i < s.model.bodies.size(); ++i)
    if (s.model.bodies[i].joint == JointType::Revolute) s.q0[s.model.bodies[i].idx_q] = angles[i - 1];
  if (s.model.bodies[0].joint == JointType::Free) {
    s.q0.head<3>() = position;
    const Mat3 r = detail::axis_rotation(Vec3::UnitY(), attitude[0]) *
                     detail::axis_rotation(Vec3::UnitX(), attitude[1]) *
                     detail::axis_rotation(Vec3::UnitZ(), attitude[2]);
    const Eigen::Quaterniond quat(r);
    s.q0.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
  }
  return s;
}

Orbit read_orbit(Reader r) {
  Orbit o;
  if (r.boolean("free_space", false)) {
    o.rate = 0.0;
    if (r.has("altitude_km")) r.fail("altitude_km", r.find("altitude_km"), "no altitude in free space");
  } else {
    if (!r.has("altitude_km")) r.fail("altitude_km", nullptr, "a positive number (km), or free_space = true");
    o.radius = kEarthRadius + r.within("altitude_km", 0.0, 1e-3, 1e6, "km above the equatorial radius") * 1e3;
    o.rate = std::sqrt(kEarthMu / (o.radius * o.radius * o.radius));
  }
  r.finish();
  return o;
}

Approach read_approach(Reader r) {
  Approach a;
  const std::string kind = r.choice("kind", {"matched", "absolute", "relative"});
  a.kind = kind == "matched" ? ApproachKind::Matched : kind == "absolute" ? ApproachKind::Absolute : ApproachKind::Relative;
  if (a.kind != ApproachKind::Matched) {
    if (!r.has("speed")) r.fail("speed", nullptr, "a number >= 0 (m/s)");
    a.speed = r.within("speed", 0.0, 0.0, 1e4, "m/s");
    a.angle = r.angle("angle_deg");
  }
  r.finish();
  return a;
}

// Places the payload so that its contact frame coincides with the chaser's.
void place_payload(Scenario& s) {
  if (s.payload.bodies[0].joint != JointType::Free)
    throw std::invalid_argument(s.source + ": payload.bodies[0].joint must be \"free\" (the payload floats until captured)");
  Data cd(s.chaser), pd(s.payload);
  const VecX cv = VecX::Zero(s.chaser.nv), pv = VecX::Zero(s.payload.nv);
  FrameState c, p;
  c.resize(s.chaser.nv);
  p.resize(s.payload.nv);
  forward_kinematics(s.chaser, cd, s.chaser_q0, cv);
  frame_kinematics(s.chaser, cd, s.chaser_contact, s.chaser_q0, cv, c);
  forward_kinematics(s.payload, pd, s.payload_q0, pv);  // base at the origin, identity attitude
  frame_kinematics(s.payload, pd, s.payload_contact, s.payload_q0, pv, p);
  const Mat3 r_base = c.rotation * p.rotation.transpose();
  const Eigen::Quaterniond quat(r_base);
  s.payload_q0.head<3>() = c.position - r_base * p.position;
  s.payload_q0.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
}

ControlSpec read_control(Reader r, const Scenario& s) {
  ControlSpec c;
  c.enabled = r.boolean("enabled", false);
  c.attitude = r.boolean("attitude", true);
  c.joints = r.strings("joints");
  for (size_t i = 0; i < c.joints.size(); ++i) {
    for (size_t k = 0; k < i; ++k)
      if (c.joints[k] == c.joints[i])
        r.fail("joints", r.find("joints"), "each joint once; \"" + c.joints[i] + "\" is listed twice");
    const Model* m = nullptr;
    for (const Model* cand : {&s.chaser, &s.payload})
      for (const Body& b : cand->bodies)
        if (b.name == c.joints[i]) m = cand;
    const std::string where = "joints";
    if (!m) r.fail(where, r.find(where), "names of revolute joints' bodies; \"" + c.joints[i] + "\" is not a body");
    if (m->bodies[m->body_index(c.joints[i])].joint != JointType::Revolute)
      r.fail(where, r.find(where), "names of revolute joints' bodies; \"" + c.joints[i] + "\" is not revolute");
  }
  const size_t n = (c.attitude ? 3 : 0) + c.joints.size();
  auto per_theta = [&](const std::string& key, std::vector<double> v, double fallback, bool required) {
    if (v.empty()) {
      if (required && c.enabled) r.fail(key, nullptr, "a number or " + std::to_string(n) + " numbers (one per controlled coordinate)");
      v = {fallback};
    }
    if (v.size() == 1) v.assign(n, v[0]);
    if (v.size() != n) r.fail(key, r.find(key), "1 or " + std::to_string(n) + " numbers (attitude x, y, z, then joints)");
    for (double x : v)
      if (!(x >= 0.0) || !std::isfinite(x)) r.fail(key, r.find(key), "numbers >= 0");
    return v;
  };
  c.frequency = per_theta("frequency", r.numbers("frequency"), 0.0, true);
  c.damping = per_theta("damping", r.numbers("damping"), 0.0, true);
  if (r.has("torque_limit")) {
    c.torque_limit = per_theta("torque_limit", r.numbers("torque_limit"), 0.0, false);
    for (double x : c.torque_limit)
      if (!(x > 0.0)) r.fail("torque_limit", r.find("torque_limit"), "numbers > 0 (N m; omit the key for no limit)");
  }
  r.finish();
  return c;
}

void read_simulation(Reader r, Scenario& s) {
  s.t_end = r.positive("t_end", "s");
  if (s.t_end > IntegratorLimits::t_end_max)
    r.fail("t_end", r.find("t_end"), "a positive number of seconds, at most 1e7 (116 days)");
  s.output_rate = r.positive("output_rate", "Hz");
  if (const std::string why = sampling_problem(s.t_end, s.output_rate, 0.0, true); !why.empty())
    r.fail("output_rate", r.find("output_rate"), why);
  s.integrator_options.integrator =
      parse_integrator(r.choice("integrator", integrator_names(), integrator_name(s.integrator_options.integrator)));
  s.integrator_options.newton_jacobian =
      parse_newton_jacobian(r.choice("newton_jacobian", newton_jacobian_names(), newton_jacobian_name(s.integrator_options.newton_jacobian)));
  using lim = IntegratorLimits;
  s.integrator_options.rtol = r.within("rtol", s.integrator_options.rtol, lim::rtol_min, lim::tol_max, "relative tolerance");
  s.integrator_options.atol = r.within("atol", s.integrator_options.atol, lim::atol_min, lim::tol_max, "absolute tolerance");
  s.integrator_options.step = r.within("step", s.integrator_options.step, lim::step_min, lim::step_max, "RK4 step, s");
  if (s.integrator_options.integrator == Integrator::RK4)
    if (const std::string why = sampling_problem(s.t_end, s.output_rate, s.integrator_options.step, true); !why.empty())
      r.fail("step", r.find("step"), why);
  s.integrator_options.max_step = r.within("max_step", 0.0, 0.0, 1e6, "s; 0 for no limit");
  s.integrator_options.max_steps = r.count("max_steps", static_cast<int>(s.integrator_options.max_steps), 1, 100000000,
                                   "CVODE steps between two outputs");
  r.finish();
}

}  // namespace

namespace {
const std::pair<Integrator, const char*> kIntegrators[] = {
    {Integrator::CvodeAdams, "cvode-adams"}, {Integrator::CvodeBdf, "cvode-bdf"}, {Integrator::RK4, "rk4"}};
const std::pair<NewtonJacobian, const char*> kJacobians[] = {{NewtonJacobian::Elastic, "elastic"},
                                                             {NewtonJacobian::DifferenceQuotient, "difference-quotient"},
                                                             {NewtonJacobian::Structured, "structured"}};

template <class E, std::size_t N>
std::vector<std::string> names(const std::pair<E, const char*> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& [value, name] : table) out.emplace_back(name);
  return out;
}

// The value named `name` in table; else an error naming `key` and the names.
template <class E, std::size_t N>
E by_name(const std::pair<E, const char*> (&table)[N], const std::string& key, const std::string& name) {
  std::string expected;
  for (const auto& [value, known] : table) {
    if (name == known) return value;
    expected += std::string(expected.empty() ? "" : " ") + "\"" + known + "\"";
  }
  throw std::invalid_argument(key + " = \"" + name + "\": expected one of " + expected);
}

template <class E, std::size_t N>
std::string name_of(const std::pair<E, const char*> (&table)[N], E value) {
  for (const auto& [known, name] : table)
    if (known == value) return name;
  return "?";
}
}  // namespace

std::vector<std::string> integrator_names() { return names(kIntegrators); }
Integrator parse_integrator(const std::string& name) { return by_name(kIntegrators, "integrator", name); }
std::string integrator_name(Integrator integrator) { return name_of(kIntegrators, integrator); }

std::vector<std::string> newton_jacobian_names() { return names(kJacobians); }
NewtonJacobian parse_newton_jacobian(const std::string& name) { return by_name(kJacobians, "newton_jacobian", name); }
std::string newton_jacobian_name(NewtonJacobian jacobian) { return name_of(kJacobians, jacobian); }

Override parse_override(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set " + assignment + ": expected key=value, e.g. approach.hard.speed=0.15");
  auto trim = [](std::string t) {
    const size_t b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  return {trim(assignment.substr(0, eq)), trim(assignment.substr(eq + 1))};
}

Scenario parse_scenario(const std::string& text, const std::string& source, const std::vector<Override>& overrides) {
  // The parsed document of the latest text read on this thread, copied (a
  // twentieth of parsing it): a campaign reads one text with other overrides per case.
  struct Parsed {
    std::string text, source;
    toml::table root;
  };
  thread_local Parsed last;
  toml::table root;
  if (last.text == text && last.source == source && !text.empty()) {
    root = last.root;
  } else {
    prescan(text, source);
    try {
      root = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
      std::ostringstream os;
      os << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": TOML syntax error: "
         << e.description();
      throw std::invalid_argument(os.str());
    }
    last = Parsed{text, source, root};
  }
  std::vector<std::string> warnings = mass_override_warnings(root, overrides);
  apply_overrides(root, overrides, source);
  Scenario s;
  s.warnings = std::move(warnings);
  s.source = source;
  s.text = text;
  s.overrides = overrides;
  Reader top(root, "", source, &s.warnings);
  s.name = top.string("name");
  s.description = top.string("description", "");
  const Orbit orbit = read_orbit(top.table("orbit"));

  // One side of the capture: its system and the frame where it is touched.
  auto read_side = [&](Reader& side, bool root_pose, Model& model, VecX& q0, FrameRef& contact_frame) {
    System sys = read_system(side, orbit, root_pose);
    model = std::move(sys.model);
    q0 = std::move(sys.q0);
    Reader contact = side.table("contact");
    contact_frame = read_frame(contact, model, "body", true);
    contact.finish();
  };

  Reader chaser = top.table("chaser");
  read_side(chaser, true, s.chaser, s.chaser_q0, s.chaser_contact);
  chaser.finish();

  Reader payload = top.table("payload");
  read_side(payload, false, s.payload, s.payload_q0, s.payload_contact);
  unsigned spin_line = 0;
  {
    Reader init = payload.table("initial");
    s.payload_velocity = init.vec3("velocity", Vec3::Zero());
    if (s.payload_velocity.cwiseAbs().maxCoeff() > 1e4)
      init.fail("velocity", init.find("velocity"), "3 numbers of magnitude at most 1e4 (m/s)");
    if (!init.has("spin_rate_rpm")) init.fail("spin_rate_rpm", nullptr, "a number (rpm)");
    spin_line = init.find("spin_rate_rpm")->source().begin.line;
    const double rpm = init.within("spin_rate_rpm", 0.0, -1e4, 1e4, "rpm");
    init.warn_unit("spin_rate_rpm", *init.find("spin_rate_rpm"), rpm, 1.0 / kRpm, "rad/s", "rpm");
    const double spin = rpm * kRpm;
    s.payload_spin = spin * init.direction("spin_axis", Vec3::UnitY());
    init.finish();
  }
  payload.finish();
  place_payload(s);

  {
    Reader a = top.table("approach");
    const std::string base = a.choice("chaser_base", {"zero-momentum", "at-rest", "inertially-fixed"}, "zero-momentum");
    s.chaser_base = base == "zero-momentum" ? ChaserBase::ZeroMomentum
                    : base == "at-rest"     ? ChaserBase::AtRest
                                            : ChaserBase::InertiallyFixed;
    s.soft = read_approach(a.table("soft"));
    s.hard = read_approach(a.table("hard"));
    for (const Approach* ap : {&s.soft, &s.hard})
      if (ap->kind != ApproachKind::Matched && s.payload_spin.norm() == 0.0)
        a.fail(ap == &s.soft ? "soft.kind" : "hard.kind", nullptr,
               "\"matched\" when the payload does not spin (payload.initial.spin_rate_rpm = 0 at line " +
                   std::to_string(spin_line) + "; the angle is measured from the grapple point's tangential velocity)");
    a.finish();
  }
  {
    Reader r = top.table("impact");
    s.impact = r.choice("default", {"soft", "hard"}, "hard");
    s.impact_model = r.choice("model", {"flexible", "rigid"}, "flexible");
    // A scenario ends in a capture, which welds the payload to the end effector: a
    // point contact or a bounce can be solved with solve_impact, not captured.
    const char* capture = "a scenario ends in a capture, a plastic weld of the payload to the end effector";
    s.impact_options.contact = ContactModel::Weld;
    if (r.choice("contact", {"weld", "point"}, "weld") == "point")
      r.fail("contact", r.find("contact"), std::string("\"weld\": ") + capture);
    if (r.has("restitution"))
      r.fail("restitution", r.find("restitution"), std::string("no restitution: ") + capture);
    if (r.has("normal")) r.fail("normal", r.find("normal"), std::string("no normal (it is a point contact's): ") + capture);
    s.impact_options.rank_tolerance =
        r.within("rank_tolerance", s.impact_options.rank_tolerance, 1e-15, 0.1, "relative to the largest singular value");
    r.finish();
  }
  s.control = top.has("control") ? read_control(top.table("control"), s) : ControlSpec{};
  read_simulation(top.table("simulation"), s);
  top.finish();
  return s;
}

std::vector<std::string> scenario_keys_read(const std::string& text) {
  std::set<std::string> keys;
  struct Recording {  // stops recording however parse_scenario ends
    explicit Recording(std::set<std::string>* k) { keys_read = k; }
    ~Recording() { keys_read = nullptr; }
  } recording(&keys);
  parse_scenario(text);
  return {keys.begin(), keys.end()};
}

Scenario load_scenario(const std::string& path_or_name, const std::vector<Override>& overrides) {
  std::ifstream in(path_or_name);
  if (!in) {
    const std::vector<std::string> names = shipped_scenarios();
    if (std::find(names.begin(), names.end(), path_or_name) != names.end())
      return parse_scenario(shipped_scenario_text(path_or_name), path_or_name + ".toml", overrides);
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("cannot open scenario file '" + path_or_name + "' (nor is it a shipped scenario: " +
                                known + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path_or_name, overrides);
}

void set_geometric_stiffening(Scenario& scenario, bool on) {
  for (Model* m : {&scenario.chaser, &scenario.payload}) {
    for (Body& b : m->bodies) b.beam.geometric_stiffening = on;
    m->finalized = false;
    finalize(*m);
  }
}

}  // namespace postcapture
