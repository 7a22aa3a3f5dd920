#include "meniscus/case/case_reader.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "meniscus/case/case_schema.hpp"
#include "meniscus/case/default_case.hpp"
#include "meniscus/setup/fill.hpp"

namespace meniscus {
namespace {

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

// "body[2].center" for body keys, the schema path otherwise.
std::string display_key(const KeySpec& spec, std::size_t body) {
  if (!spec.is_body_key()) return spec.path;
  return fmt::format("body[{}].{}", body, spec.name());
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean fluid.density?)" for a near miss: the same name in another table, or a key
// of the same table within two edits. `table` is "" for top level, "body" for bodies.
std::string suggestion(std::string_view table, std::string_view name, std::size_t body) {
  const KeySpec* best = nullptr;
  std::size_t best_distance = 3;
  for (const auto& spec : case_schema()) {
    const std::size_t d =
        spec.table() == table ? edit_distance(name, spec.name()) : (spec.name() == name ? 1 : 99);
    if (d < best_distance) {
      best = &spec;
      best_distance = d;
    }
  }
  if (best != nullptr) return fmt::format(" (did you mean {}?)", display_key(*best, body));
  if (table.empty()) {
    for (const auto& t : case_tables()) {
      if (edit_distance(name, t) <= 2) return fmt::format(" (did you mean [{}]?)", t);
    }
  }
  return "";
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    // A bad value that came from the command line is easier to find when the message says so.
    throw CaseError(source_, key,
                    overridden_.contains(key) ? reason + " (value from --set)" : reason);
  }

  void apply_override(toml::table& root, const std::string& text);
  Case build(const toml::table& root) const;

 private:
  void check_unknown_keys(const toml::table& root) const;
  void read_key(Case& c, const KeySpec& spec, std::size_t body, const toml::node* node) const;
  KeyValue read_value(const KeySpec& spec, const toml::node& node, int dimension,
                      const std::string& key) const;
  double read_number(const toml::node& node, const KeySpec& spec, const std::string& key,
                     const std::string& element) const;
  void check_bounds(double value, const KeySpec& spec, const std::string& key,
                    const std::string& element) const;
  void check_choice(const std::string& value, const KeySpec& spec, const std::string& key,
                    const std::string& element) const;

  std::string source_;
  std::set<std::string> overridden_;  // display keys whose value came from --set
};

void Reader::check_unknown_keys(const toml::table& root) const {
  for (auto&& [k, node] : root) {
    const std::string name(k.str());
    const auto& tables = case_tables();
    if (std::find(tables.begin(), tables.end(), name) != tables.end()) {
      if (name == "body") {
        const auto* bodies = node.as_array();
        if (bodies == nullptr) {
          fail("body",
               fmt::format("expected an array of tables ([[body]]), got {}{}", type_name(node),
                           node.is_table() ? " ([body] where [[body]] is meant)" : ""));
        }
        for (std::size_t i = 0; i < bodies->size(); ++i) {
          const auto* body = (*bodies)[i].as_table();
          if (body == nullptr) {
            fail(fmt::format("body[{}]", i),
                 fmt::format("expected a table ([[body]]), got {}", type_name((*bodies)[i])));
          }
          for (auto&& [bk, bnode] : *body) {
            const std::string path = "body." + std::string(bk.str());
            if (find_key_spec(path) == nullptr) {
              fail(fmt::format("body[{}].{}", i, bk.str()),
                   "unknown key" + suggestion("body", bk.str(), i));
            }
          }
        }
        continue;
      }
      const auto* table = node.as_table();
      if (table == nullptr) {
        fail(name, fmt::format("expected a table ([{}]), got {}", name, type_name(node)));
      }
      for (auto&& [tk, tnode] : *table) {
        const std::string path = name + "." + std::string(tk.str());
        if (find_key_spec(path) == nullptr)
          fail(path, "unknown key" + suggestion(name, tk.str(), 0));
      }
      continue;
    }
    const KeySpec* spec = find_key_spec(name);
    if (spec == nullptr || !spec->table().empty())
      fail(name, "unknown key" + suggestion("", name, 0));
  }
}

void Reader::check_bounds(double value, const KeySpec& spec, const std::string& key,
                          const std::string& element) const {
  const bool low_ok = !spec.lower || (spec.lower->inclusive ? value >= spec.lower->value
                                                            : value > spec.lower->value);
  const bool high_ok = !spec.upper || (spec.upper->inclusive ? value <= spec.upper->value
                                                             : value < spec.upper->value);
  if (!low_ok || !high_ok) {
    fail(key, fmt::format("{}must be {} (got {})", element, describe_bounds(spec), value));
  }
}

void Reader::check_choice(const std::string& value, const KeySpec& spec, const std::string& key,
                          const std::string& element) const {
  if (spec.choices.empty()) return;
  if (std::find(spec.choices.begin(), spec.choices.end(), value) == spec.choices.end()) {
    fail(key, fmt::format("{}must be {} (got {})", element, describe_choices(spec),
                          spec.type == KeyType::kInteger ? value : toml_string_text(value)));
  }
}

// A float key's value: TOML integers are accepted (users write `1` for 1.0).
double Reader::read_number(const toml::node& node, const KeySpec& spec, const std::string& key,
                           const std::string& element) const {
  double value = 0.0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else {
    fail(key, fmt::format("{}expected a number, got {}", element, type_name(node)));
  }
  if (!std::isfinite(value)) fail(key, fmt::format("{}must be finite (got {})", element, value));
  check_bounds(value, spec, key, element);
  return value;
}

KeyValue Reader::read_value(const KeySpec& spec, const toml::node& node, int dimension,
                            const std::string& key) const {
  switch (spec.type) {
    case KeyType::kFloat:
      return read_number(node, spec, key, "");
    case KeyType::kInteger: {
      const auto* i = node.as_integer();
      if (i == nullptr) {
        if (const auto* f = node.as_floating_point()) {
          fail(key, fmt::format("expected an integer, got a float ({})", f->get()));
        }
        fail(key, fmt::format("expected an integer, got {}", type_name(node)));
      }
      const std::int64_t value = i->get();
      // Integer keys land in int fields.
      if (value > std::numeric_limits<std::int32_t>::max() ||
          value < std::numeric_limits<std::int32_t>::min()) {
        fail(key, fmt::format("is out of range (got {})", value));
      }
      check_choice(std::to_string(value), spec, key, "");
      check_bounds(static_cast<double>(value), spec, key, "");
      return value;
    }
    case KeyType::kString: {
      const auto* s = node.as_string();
      if (s == nullptr) fail(key, fmt::format("expected a string, got {}", type_name(node)));
      check_choice(s->get(), spec, key, "");
      return s->get();
    }
    case KeyType::kFloatVector:
    case KeyType::kRotation: {
      if (spec.type == KeyType::kRotation && dimension == 2) {
        if (node.is_array()) {
          fail(key, "expected a number in 2D (the rotation rate about z), got an array");
        }
        return std::vector<double>{read_number(node, spec, key, "")};
      }
      const std::size_t n =
          spec.type == KeyType::kRotation ? 3 : static_cast<std::size_t>(dimension);
      const auto* array = node.as_array();
      if (array == nullptr) {
        fail(key, fmt::format("expected an array of {} numbers, got {}", n, type_name(node)));
      }
      if (array->size() != n)
        fail(key, fmt::format("expected {} numbers, got {}", n, array->size()));
      std::vector<double> values;
      for (std::size_t k = 0; k < n; ++k) {
        values.push_back(read_number((*array)[k], spec, key, fmt::format("element {}: ", k)));
      }
      return values;
    }
    case KeyType::kStringArray: {
      const auto* array = node.as_array();
      if (array == nullptr) {
        fail(key, fmt::format("expected an array of strings, got {}", type_name(node)));
      }
      std::vector<std::string> values;
      for (std::size_t k = 0; k < array->size(); ++k) {
        const std::string element = fmt::format("element {}: ", k);
        const auto* s = (*array)[k].as_string();
        if (s == nullptr) {
          fail(key, fmt::format("{}expected a string, got {}", element, type_name((*array)[k])));
        }
        check_choice(s->get(), spec, key, element);
        if (std::find(values.begin(), values.end(), s->get()) != values.end()) {
          fail(key, fmt::format("{}{} is listed twice", element, toml_string_text(s->get())));
        }
        values.push_back(s->get());
      }
      return values;
    }
  }
  fail(key, "unsupported key type");
}

// The value an absent key takes: a default-built Case's (whose fields are the schema's
// defaults) with c.method's choices for c's dimension. c.method and c.dimension are read before
// every key they affect.
KeyValue method_default(const Case& c, const KeySpec& spec, std::size_t body) {
  Case preset;
  preset.dimension = c.dimension;
  preset.method = c.method;
  preset.bodies.resize(body + 1);
  apply_method_preset(preset);
  return spec.get(preset, body);
}

void Reader::read_key(Case& c, const KeySpec& spec, std::size_t body,
                      const toml::node* node) const {
  const std::string key = display_key(spec, body);
  const std::string_view shape = spec.is_body_key() ? c.bodies[body].shape : std::string_view{};
  if (spec.presence == Presence::kShapeSpecific && !spec.applies_to(shape)) {
    if (node != nullptr) {
      std::vector<std::string> takes;
      for (const auto& other : case_schema()) {
        if (other.presence == Presence::kShapeSpecific && other.applies_to(shape)) {
          takes.emplace_back(other.name());
        }
      }
      fail(key,
           fmt::format("not allowed for shape {} (it takes {})", shape, fmt::join(takes, ", ")));
    }
    return;
  }
  KeyValue value;
  if (node != nullptr) {
    value = read_value(spec, *node, c.dimension, key);
  } else if (spec.presence == Presence::kDefault) {
    value = method_default(c, spec, body);
    // Vector defaults of "zeros": their length depends on the dimension.
    if (auto* v = std::get_if<std::vector<double>>(&value); v && v->empty()) {
      v->assign(spec.type == KeyType::kRotation ? (c.dimension == 2 ? 1 : 3) : c.dimension, 0.0);
    }
  } else if (spec.presence == Presence::kShapeSpecific) {
    fail(key, fmt::format("required key missing (shape {} needs it)", shape));
  } else {
    fail(key, "required key missing");
  }
  spec.set(c, body, value);
}

Case Reader::build(const toml::table& root) const {
  check_unknown_keys(root);
  Case c;
  c.source = source_;
  // Top-level and table keys, dimension first: vector lengths depend on it.
  for (const auto& spec : case_schema()) {
    if (spec.is_body_key()) continue;
    const toml::node* node =
        spec.table().empty() ? root.get(spec.name()) : root[spec.table()][spec.name()].node();
    read_key(c, spec, 0, node);
  }
  const auto* bodies = root["body"].as_array();
  if (bodies == nullptr || bodies->empty()) fail("body", "at least one [[body]] is required");
  c.bodies.resize(bodies->size());
  for (std::size_t b = 0; b < bodies->size(); ++b) {
    const auto& table = *(*bodies)[b].as_table();
    // Schema order puts shape first, so the shape-specific keys below see it.
    for (const auto& spec : case_schema()) {
      if (!spec.is_body_key()) continue;
      read_key(c, spec, b, table.get(spec.name()));
      if (spec.name() == "shape" && shape_dimension(c.bodies[b].shape) != c.dimension) {
        fail(display_key(spec, b),
             fmt::format(
                 "{} is a {}D shape but the case has dimension {} (use {})", c.bodies[b].shape,
                 shape_dimension(c.bodies[b].shape), c.dimension,
                 c.dimension == 2 ? "circle, ellipse or rectangle" : "sphere, ellipsoid or box"));
      }
    }
  }
  // The diffusion term is added to the continuity equation; a summation density has none. Not
  // given, the method's diffusion goes with the density a case chooses; given, it is refused.
  if (c.discretization.density != "continuity" &&
      root["discretization"]["density_diffusion"].node() == nullptr) {
    c.discretization.density_diffusion = 0.0;
  }
  if (c.discretization.density_diffusion > 0.0 && c.discretization.density != "continuity") {
    fail("discretization.density_diffusion",
         fmt::format("needs discretization.density = \"continuity\" (got \"{}\")",
                     c.discretization.density));
  }
  // The corrected form is a form of the diffusion term: without the term it would do nothing.
  if (c.discretization.density_diffusion_form == "corrected" &&
      !(c.discretization.density_diffusion > 0.0)) {
    fail("discretization.density_diffusion_form",
         "\"corrected\" needs discretization.density_diffusion > 0 (got 0: no diffusion to "
         "correct)");
  }
  // The guard box: both corners or neither, the lower below the upper on every axis.
  if (c.domain.has_box()) {
    for (int d = 0; d < c.dimension; ++d) {
      if (!(c.domain.box_min[d] < c.domain.box_max[d])) {
        fail("domain.box_max",
             fmt::format("must be above domain.box_min on every axis (axis {}: {} is not above {}; "
                         "both corners zero means no box)",
                         d, c.domain.box_max[d], c.domain.box_min[d]));
      }
    }
  }
  return c;
}

// "body[0].velocity" and "body.0.velocity" -> {"body", "0", "velocity"}; empty on bad syntax.
std::vector<std::string> split_key(std::string_view key) {
  std::string dotted;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (key[i] != '[') {
      dotted += key[i];
      continue;
    }
    const auto close = key.find(']', i);
    if (close == std::string_view::npos) return {};
    dotted += '.';
    dotted += key.substr(i + 1, close - i - 1);
    i = close;
    if (i + 1 < key.size() && key[i + 1] != '.') return {};  // "[N]" is followed by '.' or ends
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = dotted.find('.', start);
    std::string part =
        dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const bool valid = !part.empty() && std::all_of(part.begin(), part.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
    });
    if (!valid) return {};
    parts.push_back(std::move(part));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

bool is_bare_word(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  });
}

void Reader::apply_override(toml::table& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw CaseError(source_, "--set " + text, "expected KEY=VALUE");
  }
  const std::string key = trim(std::string_view(text).substr(0, eq));
  const std::string value_text = trim(std::string_view(text).substr(eq + 1));
  const std::string where = "--set " + key;
  auto refuse = [&](const std::string& reason) { throw CaseError(source_, where, reason); };

  const auto parts = split_key(key);
  if (parts.empty())
    refuse("malformed key (expected a dotted path such as fluid.density or body[0].center)");
  const KeySpec* spec = nullptr;
  std::size_t body = 0;
  if (parts[0] == "body") {
    if (parts.size() != 3 || parts[1].size() > 6 ||
        !std::all_of(parts[1].begin(), parts[1].end(),
                     [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); })) {
      refuse("body keys need an index: body[0].NAME or body.0.NAME");
    }
    spec = find_key_spec("body." + parts[2]);
    if (spec == nullptr) refuse("unknown key" + suggestion("body", parts[2], 0));
    body = std::stoul(parts[1]);
  } else {
    std::string path = parts[0];
    for (std::size_t i = 1; i < parts.size(); ++i) path += "." + parts[i];
    spec = find_key_spec(path);
    if (spec == nullptr || parts.size() > 2) {
      const std::string table = parts.size() > 1 ? parts[0] : "";
      refuse("unknown key" + suggestion(table, parts.back(), 0));
    }
  }

  if (value_text.empty()) refuse("empty value");
  if (value_text.find_first_of("\n\r") != std::string::npos) refuse("value spans several lines");
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value_text, std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    if (!is_bare_word(value_text)) {
      refuse(fmt::format("cannot parse value `{}` as TOML: {}", value_text, e.description()));
    }
    // A bare word (box, lattice) is meant as a string.
    parsed = toml::table{};
    parsed.insert("value", value_text);
  }
  if (parsed.size() != 1 || !parsed.contains("value")) {
    refuse(fmt::format("value `{}` is not a single TOML value", value_text));
  }

  toml::table* target = &root;
  if (spec->is_body_key()) {
    auto* bodies = root["body"].as_array();
    const std::size_t count = bodies == nullptr ? 0 : bodies->size();
    if (body >= count) {
      refuse(
          fmt::format("no body[{}]: the case has {} bod{}", body, count, count == 1 ? "y" : "ies"));
    }
    target = (*bodies)[body].as_table();
    if (target == nullptr) refuse(fmt::format("body[{}] in the case is not a table", body));
  } else if (!spec->table().empty()) {
    const std::string table(spec->table());
    if (!root.contains(table)) root.insert(table, toml::table{});
    target = root[table].as_table();
    if (target == nullptr) refuse(fmt::format("[{}] in the case is not a table", table));
  }
  const std::string name(spec->name());
  parsed["value"].node()->visit([&](auto&& node) { target->insert_or_assign(name, node); });
  overridden_.insert(display_key(*spec, body));
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw CaseError(source, "(syntax)",
                    fmt::format("line {}, column {}: {}", e.source().begin.line,
                                e.source().begin.column, e.description()));
  }
}

// The value equals the default the case's method gives it in the case's dimension (for the
// "(default)" mark of describe_case).
bool is_default(const Case& c, const KeySpec& spec, std::size_t body, const KeyValue& value) {
  if (spec.presence != Presence::kDefault) return false;
  if (const auto* v = std::get_if<std::vector<double>>(&spec.default_value); v && v->empty()) {
    const auto& given = std::get<std::vector<double>>(value);
    return std::all_of(given.begin(), given.end(), [](double x) { return x == 0.0; });
  }
  return value == method_default(c, spec, body);
}

std::string comment(const KeySpec& spec) {
  return spec.unit.empty() ? spec.description : spec.unit + ", " + spec.description;
}

std::string one_line(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](char ch) { return ch == '\n' || ch == '\r'; }, ' ');
  return s;
}

}  // namespace

Case read_case_text(std::string_view toml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(toml_text, source_name);
  Reader reader(source_name);
  for (const auto& text : overrides) reader.apply_override(root, text);
  Case c = reader.build(root);
  validate_geometry(c);
  return c;
}

Case read_case_file(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw CaseError(name, "(file)", "is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CaseError(name, "(file)", fmt::format("cannot open: {}", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CaseError(name, "(file)", "read error");
  return read_case_text(text.str(), name, overrides);
}

std::string_view default_case_text() { return kDefaultCaseToml; }

Case default_case(const std::vector<std::string>& overrides) {
  return read_case_text(kDefaultCaseToml, kDefaultCaseSource, overrides);
}

std::string resolved_case_toml(const Case& c) {
  std::string out;
  out += "# Resolved case: every key with its value, defaults included (read back exactly).\n";
  out += fmt::format("# Source: {}\n", one_line(c.source));
  std::string_view current_table;
  auto emit = [&](const KeySpec& spec, std::size_t body) {
    out += fmt::format("{} = {}  # {}\n", spec.name(),
                       toml_value_text(spec, spec.get(c, body), c.dimension), comment(spec));
  };
  for (const auto& spec : case_schema()) {
    if (spec.is_body_key()) continue;
    if (spec.table() != current_table) {
      current_table = spec.table();
      out += fmt::format("\n[{}]\n", current_table);
    }
    emit(spec, 0);
  }
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    out += "\n[[body]]\n";
    for (const auto& spec : case_schema()) {
      if (spec.is_body_key() && spec.applies_to(c.bodies[b].shape)) emit(spec, b);
    }
  }
  return out;
}

std::string describe_case(const Case& c) {
  struct Line {
    std::string assignment;
    std::string note;
  };
  std::vector<Line> lines;
  auto add = [&](const KeySpec& spec, std::size_t body) {
    const KeyValue value = spec.get(c, body);
    lines.push_back(
        {fmt::format("{} = {}", display_key(spec, body), toml_value_text(spec, value, c.dimension)),
         comment(spec) + (is_default(c, spec, body, value) ? " (default)" : "")});
  };
  for (const auto& spec : case_schema()) {
    if (!spec.is_body_key()) add(spec, 0);
  }
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    for (const auto& spec : case_schema()) {
      if (spec.is_body_key() && spec.applies_to(c.bodies[b].shape)) add(spec, b);
    }
  }
  std::size_t width = 0;
  for (const auto& line : lines) width = std::max(width, line.assignment.size());
  std::string out = fmt::format("Case {} from {}\n", toml_string_text(c.name), one_line(c.source));
  for (const auto& line : lines) {
    out += fmt::format("{:<{}}  # {}\n", line.assignment, width, line.note);
  }
  return out;
}

}  // namespace meniscus
