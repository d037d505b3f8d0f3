#include "io/scenario_overrides.hpp"

#include "io/scenario_key_names.hpp"

#include <cctype>
#include <cmath>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace postcapture {

namespace {

// One dotted part of a key path: a key and the array indices after it (-1: [*]).
struct KeyPart {
  std::string key;
  std::vector<long> index;
};

constexpr size_t kMaxOverride = 4096;  // characters of a key or a value

[[noreturn]] void reject(const std::string& source, const Override& o, const std::string& why) {
  throw std::invalid_argument(override_label(source) + ": " + o.key + " = " + o.value + ": " + why);
}

std::vector<KeyPart> split_key(const std::string& source, const Override& o) {
  std::vector<KeyPart> parts;
  const std::string& k = o.key;
  const char* syntax = "expected a key path like approach.hard.speed or payload.bodies[0].mass ([*]: every element)";
  size_t i = 0;
  while (true) {
    KeyPart p;
    while (i < k.size() && (std::isalnum(static_cast<unsigned char>(k[i])) || k[i] == '_' || k[i] == '-'))
      p.key += k[i++];
    if (p.key.empty()) reject(source, o, syntax);
    while (i < k.size() && k[i] == '[') {
      const size_t close = k.find(']', i);
      if (close == std::string::npos) reject(source, o, syntax);
      const std::string inside = k.substr(i + 1, close - i - 1);
      if (inside == "*") {
        p.index.push_back(-1);
      } else {
        if (inside.empty() || inside.size() > 6 || inside.find_first_not_of("0123456789") != std::string::npos)
          reject(source, o, syntax);
        p.index.push_back(std::stol(inside));
      }
      i = close + 1;
    }
    parts.push_back(std::move(p));
    if (i == k.size()) return parts;
    if (k[i] != '.') reject(source, o, syntax);
    ++i;
  }
}

// The override's value as a node whose source is the override label. Text that
// is not a TOML value but reads as a bare word (soft, cvode-bdf) is that string.
toml::table parse_value(const std::string& source, const Override& o) {
  if (o.value.size() > kMaxOverride || o.key.size() > kMaxOverride)
    reject(source, o, "expected a key and a value of at most 4096 characters");
  if (o.value.find_first_of("\n\r") != std::string::npos) reject(source, o, "expected a value on one line");
  toml::table t;
  try {
    t = toml::parse("value = " + o.value, override_label(source));
  } catch (const toml::parse_error& e) {
    const bool word = !o.value.empty() && o.value.find_first_not_of(
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+. ") == std::string::npos;
    if (!word) reject(source, o, std::string("expected a TOML value (") + std::string(e.description()) + ")");
    t = toml::parse("value = \"" + o.value + "\"", override_label(source));
  }
  if (t.size() != 1) reject(source, o, "expected one TOML value");
  return t;
}

// Every table the parts before the last lead to. Below a [*], elements without
// the rest of the path are skipped (chaser.bodies[*].beam.modes_z: the beams).
std::vector<toml::table*> parents(toml::table& root, const std::vector<KeyPart>& parts, const std::string& source,
                                  const Override& o) {
  struct Table {
    toml::table* table;
    bool wild;  // reached through a [*]
  };
  std::vector<Table> at{{&root, false}};
  std::string path;
  for (size_t p = 0; p + 1 < parts.size(); ++p) {
    std::vector<Table> next;
    const std::string here = path.empty() ? "the top level" : path;
    path += (path.empty() ? "" : ".") + parts[p].key;
    std::string indexed = path;  // with the indices
    for (long index : parts[p].index) indexed += index < 0 ? "[*]" : "[" + std::to_string(index) + "]";
    for (const Table& t : at) {
      toml::node* n = t.table->get(parts[p].key);
      if (!n) {
        if (t.wild) continue;
        reject(source, o, "no key '" + parts[p].key + "' in " + here);
      }
      std::vector<toml::node*> nodes{n};
      bool wild = t.wild;
      for (long index : parts[p].index) {
        std::vector<toml::node*> elements;
        for (toml::node* e : nodes) {
          toml::array* a = e->as_array();
          if (!a) reject(source, o, path + " is not an array");
          if (index >= static_cast<long>(a->size()))
            reject(source, o, path + " has " + std::to_string(a->size()) + " elements (indices from 0)");
          for (size_t j = 0; j < a->size(); ++j)
            if (index < 0 || static_cast<long>(j) == index) elements.push_back(a->get(j));
        }
        nodes = std::move(elements);
        wild = wild || index < 0;
      }
      for (toml::node* e : nodes) {
        if (toml::table* sub = e->as_table()) next.push_back({sub, wild});
        else if (!wild) reject(source, o, indexed + " is not a table");
      }
    }
    path = indexed;
    at = std::move(next);
  }
  if (at.empty()) reject(source, o, "no element of the arrays marked [*] has this key path");
  std::vector<toml::table*> out;
  for (const Table& t : at) out.push_back(t.table);
  return out;
}

}  // namespace

std::string override_label(const std::string& source) { return source + " (override)"; }

void apply_overrides(toml::table& root, const std::vector<Override>& overrides, const std::string& source) {
  for (const Override& o : overrides) {
    const std::vector<KeyPart> parts = split_key(source, o);
    const KeyPart& last = parts.back();
    if (!last.index.empty()) reject(source, o, "expected the path to end in a key, not an array element");
    for (toml::table* t : parents(root, parts, source, o)) {
      toml::table value = parse_value(source, o);  // parsed anew for each match: its nodes keep their source
      t->insert_or_assign(last.key, std::move(*value.get("value")));
    }
  }
}

namespace {
// side.bodies[i].leaf, with the side and the index (a number or *) as groups 1 and 2.
std::regex body_key(const char* leaf) {
  return std::regex(std::string("^(") + key::chaser + "|" + key::payload + ")\\." + key::bodies + R"(\[(\d+|\*)\]\.)" +
                    leaf + "$");
}
}  // namespace

std::vector<std::string> mass_override_warnings(const toml::table& file, const std::vector<Override>& overrides) {
  static const std::regex mass = body_key(key::mass), inertia = body_key(key::inertia);
  std::vector<std::string> warnings;
  for (const Override& o : overrides) {
    std::smatch m;
    if (!std::regex_match(o.key, m, mass)) continue;
    const std::string side = m[1], index = m[2];
    bool inertia_set = false;
    for (const Override& other : overrides) {
      std::smatch n;
      inertia_set |= std::regex_match(other.key, n, inertia) && n[1] == side && (n[2] == index || n[2] == "*" || index == "*");
    }
    double value = NAN;
    try {
      value = toml::parse("v = " + o.value)["v"].value<double>().value_or(NAN);
    } catch (const toml::parse_error&) {
      continue;  // apply_overrides names the bad value
    }
    const toml::array* bodies = file[side][key::bodies].as_array();
    if (inertia_set || !bodies || !(value > 0.0)) continue;
    for (size_t i = 0; i < bodies->size(); ++i) {
      if (index != "*" && std::to_string(i) != index) continue;
      const toml::table* body = bodies->get(i)->as_table();
      const double before = body ? (*body)[key::mass].value<double>().value_or(NAN) : NAN;
      if (!(before > 0.0) || !body->contains(key::inertia) || std::abs(value / before - 1.0) <= 0.1) continue;
      std::ostringstream os, ratio, gyration;
      ratio.precision(3);
      gyration.precision(3);
      ratio << value / before;
      gyration << std::sqrt(before / value);
      const std::string body_path = side + "." + key::bodies + "[" + std::to_string(i) + "].";
      os << body_path << key::mass << " = " << o.value << " kg is " << ratio.str() << " times the file's " << before
         << " kg while its inertia is the file's: its radii of gyration change by " << gyration.str()
         << ", as if the body were another size; scale " << body_path << key::inertia
         << " with the mass for the same body, or set it";
      warnings.push_back(os.str());
    }
  }
  return warnings;
}

}  // namespace postcapture
