#pragma once
// The one table of case keys: type, presence, default, range or choices, unit and description,
// with accessors into Case. The reader validates against it, the resolved-case writer and
// `meniscus check` print from it, so a key added here is parsed, checked and documented at once.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "meniscus/case/case.hpp"

namespace meniscus {

enum class KeyType {
  kFloat,    // a number (a TOML integer is accepted too)
  kInteger,  // a TOML integer (a float is an error)
  kString,
  kFloatVector,  // `dimension` numbers
  kRotation,     // angular velocity: one number in 2D (about z), three numbers in 3D
  kStringArray,  // any length, each element one of `choices`
};

enum class Presence {
  kRequired,
  kDefault,        // absent: takes `default_value`
  kShapeSpecific,  // required for the shapes in `shapes`, forbidden for the others
};

// One side of an allowed interval.
struct Bound {
  double value;
  bool inclusive;
};

// A key's value once read. Vectors hold `dimension` components (rotation: 1 in 2D, 3 in 3D).
using KeyValue =
    std::variant<double, std::int64_t, std::string, std::vector<double>, std::vector<std::string>>;

struct KeySpec {
  std::string path;  // dotted: "fluid.density"; "body.shape" for every [[body]] element
  KeyType type = KeyType::kFloat;
  Presence presence = Presence::kRequired;
  // kDefault only. An empty vector for kFloatVector / kRotation means "zeros of the right length".
  KeyValue default_value = {};
  std::optional<Bound> lower = {};  // applies to every component of a vector
  std::optional<Bound> upper = {};
  std::vector<std::string> choices = {};  // strings, string-array elements, or integers as text
  std::vector<std::string> shapes = {};   // kShapeSpecific only
  std::string unit = {};                  // SI; empty when dimensionless
  std::string description = {};
  // `body` is the [[body]] index for body keys and ignored otherwise.
  void (*set)(Case& c, std::size_t body, const KeyValue& value) = nullptr;
  KeyValue (*get)(const Case& c, std::size_t body) = nullptr;

  // "fluid" for "fluid.density", "body" for body keys, "" for top-level keys.
  std::string_view table() const;
  // "density" for "fluid.density".
  std::string_view name() const;
  bool is_body_key() const { return table() == "body"; }
  // Whether the key applies to a body of this shape (always true for non-shape-specific keys).
  bool applies_to(std::string_view shape) const;
};

// The table, in the order keys are read and printed (top level, tables, then body keys with
// `body.shape` first, since it decides which other body keys apply).
const std::vector<KeySpec>& case_schema();

// The spec of a dotted path ("fluid.density", "body.shape"), or nullptr.
const KeySpec* find_key_spec(std::string_view path);

// Tables the case may contain, "body" being the [[body]] array of tables.
const std::vector<std::string>& case_tables();

// 2 for circle/ellipse/rectangle, 3 for sphere/ellipsoid/box, 0 for an unknown shape.
int shape_dimension(std::string_view shape);

// "a float", "2 numbers", ... for messages and listings.
std::string describe_type(const KeySpec& spec, int dimension);
// "> 0", "in (0, 1]", "each one of vtu, png, csv", or "" when anything goes.
std::string describe_constraint(const KeySpec& spec);
// The interval alone: "> 0", "in (0, 1]" ("" without bounds).
std::string describe_bounds(const KeySpec& spec);
// The choices alone: "2 or 3", "one of circle, ellipse, ..." ("" without choices).
std::string describe_choices(const KeySpec& spec);
// "required", "default 1e-3", "required for circle, sphere".
std::string describe_presence(const KeySpec& spec);

// A value as TOML text: floats printed shortest round-trip exact (always with a '.' or an
// exponent, so they read back as floats), strings quoted and escaped, rotation in 2D a scalar.
std::string toml_value_text(const KeySpec& spec, const KeyValue& value, int dimension);
std::string toml_float_text(double value);
std::string toml_string_text(std::string_view value);

// Every key with type, presence, constraint, unit and description (reference documentation).
std::string describe_schema();

}  // namespace meniscus
