#include "scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace adrcsm::scenario {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The shortest text that reads back as v: 0.9000000000000001 is not shown as 0.9.
std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

enum class Domain { kAny, kFinite, kPositive, kNonNegative, kOpenUnit, kPositiveOrInf, kNonZero };

const char* domain_text(Domain d) {
  switch (d) {
    case Domain::kAny:
      return "any number";
    case Domain::kFinite:
      return "(-inf, inf), finite";
    case Domain::kPositive:
      return "(0, inf)";
    case Domain::kNonNegative:
      return "[0, inf)";
    case Domain::kOpenUnit:
      return "(0, 1)";
    case Domain::kPositiveOrInf:
      return "(0, inf]";
    case Domain::kNonZero:
      return "finite and nonzero";
  }
  return "";
}

bool in_domain(double v, Domain d) {
  switch (d) {
    case Domain::kAny:
      return !std::isnan(v);
    case Domain::kFinite:
      return std::isfinite(v);
    case Domain::kPositive:
      return std::isfinite(v) && v > 0;
    case Domain::kNonNegative:
      return std::isfinite(v) && v >= 0;
    case Domain::kOpenUnit:
      return std::isfinite(v) && v > 0 && v < 1;
    case Domain::kPositiveOrInf:
      return !std::isnan(v) && v > 0;
    case Domain::kNonZero:
      return std::isfinite(v) && v != 0;
  }
  return false;
}

// Where a node came from: "FILE:LINE" or the --set argument that made it.
std::string where(const toml::source_region& src, const std::string& file) {
  const std::string path = src.path ? *src.path : file;
  if (path.rfind("--set", 0) == 0) return path;
  return path + ":" + std::to_string(src.begin.line);
}

// Reads one table, remembering which keys were used, so that done() can reject the rest.
class Reader {
 public:
  Reader(const toml::table& table, std::string prefix, const std::string& file)
      : t_(table), prefix_(std::move(prefix)), file_(file) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key,
                         const std::string& message) const {
    const auto& src = node ? node->source() : t_.source();
    throw ScenarioError(where(src, file_) + ": " + full(key) + ": " + message);
  }
  std::string full(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  const toml::node* find(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }
  bool has(const std::string& key) const { return t_.contains(key); }

  double number(const std::string& key, std::optional<double> def, Domain d) {
    const toml::node* n = find(key);
    if (!n) {
      if (def) return *def;
      fail(nullptr, key, "missing; required, a number in " + std::string(domain_text(d)));
    }
    const auto v = n->value<double>();
    if (!n->is_number() || !v)
      fail(n, key,
           "expected a number in " + std::string(domain_text(d)) + ", got " + type_name(*n));
    if (!in_domain(*v, d))
      fail(n, key, number_text(*v) + " is outside the allowed range " + domain_text(d));
    return *v;
  }
  int integer(const std::string& key, int def, int lo, int hi) {
    const toml::node* n = find(key);
    if (!n) return def;
    const auto v = n->value_exact<int64_t>();
    const std::string allowed =
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v) fail(n, key, "expected " + allowed + ", got " + type_name(*n));
    if (*v < lo || *v > hi) fail(n, key, std::to_string(*v) + " is outside " + allowed);
    return static_cast<int>(*v);
  }
  std::string string(const std::string& key, std::optional<std::string> def,
                     const std::vector<std::string>& allowed = {}) {
    const toml::node* n = find(key);
    const std::string allowed_text =
        allowed.empty() ? "a string" : "one of \"" + join(allowed, "\", \"") + "\"";
    if (!n) {
      if (def) return *def;
      fail(nullptr, key, "missing; required, " + allowed_text);
    }
    const auto v = n->value_exact<std::string>();
    if (!v) fail(n, key, "expected " + allowed_text + ", got " + type_name(*n));
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
      std::string msg = "\"" + *v + "\" is not " + allowed_text;
      if (const auto s = suggest(*v, allowed); !s.empty()) msg += " (did you mean \"" + s + "\"?)";
      fail(n, key, msg);
    }
    return *v;
  }
  std::vector<double> numbers(const std::string& key, std::size_t size, Domain d) {
    const toml::node* n = find(key);
    const std::string allowed =
        "an array of " + std::to_string(size) + " numbers in " + domain_text(d);
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != size) fail(n, key, "expected " + allowed);
    std::vector<double> out;
    for (const auto& e : *a) {
      const auto v = e.value<double>();
      if (!e.is_number() || !v) fail(&e, key, "expected " + allowed + ", got " + type_name(e));
      if (!in_domain(*v, d))
        fail(&e, key, number_text(*v) + " is outside the allowed range " + domain_text(d));
      out.push_back(*v);
    }
    return out;
  }
  const toml::table* table(const std::string& key, bool required) {
    const toml::node* n = find(key);
    if (!n) {
      if (required) fail(nullptr, key, "missing; required, a table");
      return nullptr;
    }
    if (!n->is_table()) fail(n, key, "expected a table, got " + type_name(*n));
    return n->as_table();
  }

  /// Rejects every key that was not read, suggesting the nearest allowed one.
  void done(const std::vector<std::string>& also_allowed = {}) const {
    std::vector<std::string> allowed(used_.begin(), used_.end());
    allowed.insert(allowed.end(), also_allowed.begin(), also_allowed.end());
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (used_.count(key) || std::count(also_allowed.begin(), also_allowed.end(), key)) continue;
      std::string msg = "unknown key";
      if (const auto s = suggest(key, allowed); !s.empty()) msg += " (did you mean \"" + s + "\"?)";
      std::vector<std::string> sorted = allowed;
      std::sort(sorted.begin(), sorted.end());
      msg += "; allowed here: " + join(sorted);
      throw ScenarioError(where(k.source(), file_) + ": " + full(key) + ": " + msg);
    }
  }

  static std::string suggest(const std::string& word, const std::vector<std::string>& options) {
    std::string best;
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    for (const auto& o : options) {
      const std::size_t d = edit_distance(word, o);
      if (d < best_d) best_d = d, best = o;
    }
    return best_d <= std::max<std::size_t>(2, word.size() / 3) ? best : "";
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a float";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::table:
        return "a table";
      default:
        return "a date or time";
    }
  }
  const toml::table& raw() const { return t_; }
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

 private:
  const toml::table& t_;
  std::string prefix_;
  const std::string& file_;
  std::set<std::string> used_;
};

// --- Laws and observers --------------------------------------------------------------------

const std::vector<std::string> kLawTypes{"crl", "prl", "erl", "sprl", "dhrl", "brl"};
const std::vector<std::string> kObserverTypes{"none", "model", "reso", "usde", "leso"};

sim::LawConfig read_law(Reader& r) {
  const std::string type = r.string("type", std::nullopt, kLawTypes);
  sim::LawConfig out;
  if (type == "crl") {
    CrlParams<double> p;
    p.epsilon = r.number("epsilon", p.epsilon, Domain::kPositive);
    out = p;
  } else if (type == "prl") {
    PrlParams<double> p;
    p.epsilon = r.number("epsilon", p.epsilon, Domain::kPositive);
    p.alpha = r.number("alpha", p.alpha, Domain::kOpenUnit);
    out = p;
  } else if (type == "erl") {
    ErlParams<double> p;
    p.epsilon = r.number("epsilon", p.epsilon, Domain::kPositive);
    p.alpha = r.number("alpha", p.alpha, Domain::kOpenUnit);
    p.beta = r.number("beta", p.beta, Domain::kPositive);
    p.p = r.number("p", p.p, Domain::kPositive);
    out = p;
  } else if (type == "sprl") {
    SprlParams<double> p;
    p.epsilon = r.number("epsilon", p.epsilon, Domain::kPositive);
    p.alpha = r.number("alpha", p.alpha, Domain::kOpenUnit);
    p.delta = r.number("delta", p.delta, Domain::kPositive);
    out = p;
  } else if (type == "dhrl") {
    DhrlParams<double> p;
    p.k1 = r.number("k1", p.k1, Domain::kPositive);
    p.k2 = r.number("k2", p.k2, Domain::kPositive);
    p.a = r.number("a", p.a, Domain::kPositive);
    p.b = r.number("b", p.b, Domain::kPositive);
    p.form =
        r.string("form", "sinh", {"sinh", "s-cosh"}) == "sinh" ? DhrlForm::kSinh : DhrlForm::kSCosh;
    out = p;
  } else {
    BrlParams<double> p;
    p.epsilon = r.number("epsilon", p.epsilon, Domain::kPositive);
    p.a = r.number("a", p.a, Domain::kPositive);
    out = p;
  }
  r.done();
  return out;
}

Discretization read_method(Reader& r) {
  return r.string("method", "euler", {"euler", "zoh"}) == "zoh" ? Discretization::kZeroOrderHold
                                                                : Discretization::kForwardEuler;
}

sim::ObserverConfig read_observer(Reader& r) {
  const std::string type = r.string("type", std::nullopt, kObserverTypes);
  sim::ObserverConfig out;
  if (type == "none") {
    out = sim::NoObserverConfig{};
  } else if (type == "model") {
    out = sim::ModelObserverConfig{};
  } else if (type == "reso") {
    ResoParams<double> p;
    p.omega0 = r.number("omega0", std::nullopt, Domain::kPositive);
    p.e3_hat0 = r.number("e3_hat0", p.e3_hat0, Domain::kFinite);
    p.method = read_method(r);
    out = p;
  } else if (type == "usde") {
    UsdeParams<double> p;
    p.k = r.number("k", std::nullopt, Domain::kPositive);
    p.method = read_method(r);
    out = p;
  } else {
    LesoParams<double> p;
    p.omega0 = r.number("omega0", std::nullopt, Domain::kPositive);
    p.method = read_method(r);
    out = p;
  }
  r.done();
  return out;
}

// A name used in file names: starts with a letter or digit; then letters, digits, '_',
// '-' and, unless it names a controller (whose name is a segment of --set keys), '.'.
bool valid_name(const std::string& s, bool allow_dot = true) {
  return !s.empty() && std::isalnum(static_cast<unsigned char>(s[0])) &&
         std::all_of(s.begin(), s.end(), [&](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                  (allow_dot && c == '.');
         });
}

// --- Sections ------------------------------------------------------------------------------

void read_plant(Reader& r, Scenario& sc) {
  PlantSpec& p = sc.plant;
  p.model =
      r.string("model", std::nullopt,
               {"paper-nominal", "paper-matched", "paper-unmatched", "expression", "joint-pair"});
  if (p.model == "joint-pair") {
    for (const auto& f : sim::joint_pair_fields()) {
      if (!r.has(f.key)) continue;
      const toml::node* n = r.find(f.key);
      const auto v = n->value<double>();
      if (!n->is_number() || !v)
        r.fail(n, f.key,
               std::string("expected a number in ") + f.allowed + " [" + f.unit + "], got " +
                   Reader::type_name(*n));
      p.joint_pair.*(f.member) = *v;
    }
    if (const ParamError e = p.joint_pair.validate()) {
      const toml::node* n = r.raw().get(e.name);
      r.fail(n, e.name, number_text(e.value) + " is outside the allowed range " + e.allowed);
    }
  } else {
    p.b = r.number("b", 1.0, Domain::kNonZero);
    if (r.has("x0")) {
      const auto x0 = r.numbers("x0", 2, Domain::kFinite);
      p.x0 = {x0[0], x0[1]};
    }
    if (p.model == "expression") {
      p.expression.g = r.string("g", "0");
      p.expression.h = r.string("h", std::nullopt);
      p.expression.g_dot = r.string("g_dot", "");
      if (const toml::table* params = r.table("parameters", false)) {
        Reader pr(*params, r.full("parameters"), r.file());
        for (auto&& [k, v] : *params) {
          const std::string name(k.str());
          static const std::set<std::string> reserved{"x1", "x2", "u", "t", "_pi", "_e"};
          if (reserved.count(name) || !std::isalpha(static_cast<unsigned char>(name[0])))
            pr.fail(&v, name,
                    "not a usable parameter name (x1, x2, u and t are taken; names start with a "
                    "letter)");
          p.expression.parameters[name] = pr.number(name, std::nullopt, Domain::kFinite);
        }
      }
      try {
        sim::ExpressionPlant check(p.expression, p.b, p.x0);
      } catch (const sim::ExpressionError& e) {
        r.fail(r.raw().get(e.which), e.which, e.what());
      }
    }
  }
  r.done();
}

void read_reference(Reader& r, ReferenceSpec& ref) {
  ref.signal = r.string("signal", std::nullopt, {"step", "sine", "expression"});
  if (ref.signal == "step") {
    ref.value = r.number("value", 1.0, Domain::kFinite);
    ref.time = r.number("time", 0.0, Domain::kNonNegative);
  } else if (ref.signal == "sine") {
    ref.amplitude = r.number("amplitude", 1.0, Domain::kFinite);
    ref.omega = r.number("omega", 1.0, Domain::kFinite);
    ref.phase = r.number("phase", 0.0, Domain::kFinite);
    ref.offset = r.number("offset", 0.0, Domain::kFinite);
  } else {
    ref.xd = r.string("xd", std::nullopt);
    ref.xd_dot = r.string("xd_dot", "");
    ref.xd_ddot = r.string("xd_ddot", "");
    try {
      sim::ExpressionReference check(ref.xd, ref.xd_dot, ref.xd_ddot);
    } catch (const sim::ExpressionError& e) {
      r.fail(r.raw().get(e.which), e.which, e.what());
    }
  }
  r.done();
}

ControllerSpec read_controller(Reader& r, int channels) {
  ControllerSpec c;
  c.name = r.string("name", std::nullopt);
  if (!valid_name(c.name, false))
    r.fail(r.raw().get("name"), "name",
           "\"" + c.name +
               "\" is not allowed; start with a letter or digit, then use letters, "
               "digits, '_' or '-'");
  c.params.c1 = r.number("c1", std::nullopt, Domain::kPositive);
  if (const toml::node* n = r.raw().get("b0"); n && n->is_array()) {
    if (channels == 1) r.fail(n, "b0", "expected a number (the plant has one channel)");
    c.b0_per_channel = r.numbers("b0", static_cast<std::size_t>(channels), Domain::kNonZero);
    c.params.b0 = c.b0_per_channel[0];
  } else {
    c.b0_from_plant = channels > 1 && !r.has("b0");
    c.params.b0 = r.number("b0", 1.0, Domain::kNonZero);
  }
  c.params.u_max = r.number("u_max", kInf, Domain::kPositiveOrInf);
  {
    const toml::table* law = r.table("law", true);
    Reader lr(*law, r.full("law"), r.file());
    c.law = read_law(lr);
  }
  if (const toml::table* obs = r.table("observer", false)) {
    Reader orr(*obs, r.full("observer"), r.file());
    c.observer = read_observer(orr);
  } else {
    c.observer = sim::NoObserverConfig{};
  }
  r.done();
  return c;
}

void read_reaching(Reader& r, Scenario& sc) {
  ReachingSpec spec;
  spec.s0 = r.number("s0", std::nullopt, Domain::kFinite);
  spec.duration = r.number("duration", std::nullopt, Domain::kPositive);
  spec.sample_time = r.number("sample_time", 1e-3, Domain::kPositive);
  if (const double samples = spec.duration / spec.sample_time; samples > kMaxReachingSamples)
    r.fail(r.raw().get("sample_time"), "sample_time",
           "duration / sample_time = " + number_text(samples) + " samples exceeds the limit " +
               number_text(kMaxReachingSamples) + " of a [reaching] scenario");
  const toml::node* laws = r.find("laws");
  const toml::array* arr = laws ? laws->as_array() : nullptr;
  if (!arr || arr->empty())
    r.fail(laws, "laws", "expected a non-empty array of tables {name = ..., type = ..., ...}");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::table* t = (*arr)[i].as_table();
    const std::string key = "laws[" + std::to_string(i) + "]";
    if (!t) r.fail(&(*arr)[i], key, "expected a table {name = ..., type = ..., ...}");
    Reader lr(*t, r.full(key), r.file());
    NamedLaw nl;
    nl.name = lr.string("name", std::nullopt);
    if (!valid_name(nl.name))
      lr.fail(t->get("name"), "name",
              "start with a letter or digit, then use letters, digits, '_', '-' or '.'");
    // read_law calls done(); "name" is then among the used keys.
    nl.law = read_law(lr);
    spec.laws.push_back(std::move(nl));
  }
  r.done();
  sc.reaching = std::move(spec);
}

void read_paper(Reader& r, Scenario& sc) {
  for (auto&& [k, v] : r.raw()) {
    const std::string key(k.str());
    if (key == "source") {
      sc.paper_source = r.string("source", "");
      continue;
    }
    if (key == "error_unit") {
      sc.paper_error_unit = r.string("error_unit", "rad", {"rad", "deg"});
      continue;
    }
    r.find(key);
    const toml::table* t = v.as_table();
    if (!t) r.fail(&v, key, "expected a table of the paper's metric values for controller " + key);
    for (auto&& [mk, mv] : *t) {
      const auto num = mv.value<double>();
      if (!mv.is_number() || !num)
        r.fail(&mv, key + "." + std::string(mk.str()), "expected a number");
      sc.paper_values[key][std::string(mk.str())] = *num;
    }
  }
}

// --- --set overrides -----------------------------------------------------------------------

void apply_override(toml::table& root, const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + arg + ": expected KEY=VALUE, e.g. simulation.duration=5");
  const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // Every node and key the override creates carries the --set argument as its source, so
  // that an error in it names the argument (a copied toml node loses its source; a moved
  // one keeps it).
  const std::string source = "--set " + arg;
  const toml::table source_holder = toml::parse("v = {}", source);
  const toml::source_region src = source_holder.get("v")->source();
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i] == "controller") {
      toml::array* arr = t->get_as<toml::array>("controller");
      if (!arr || i + 2 >= parts.size())
        throw ScenarioError("--set " + arg + ": expected controller.NAME.KEY=VALUE");
      toml::table* found = nullptr;
      std::vector<std::string> names;
      for (auto& e : *arr) {
        toml::table* ct = e.as_table();
        if (!ct) continue;
        const auto n = ct->get_as<std::string>("name");
        if (n) names.push_back(n->get());
        if (n && n->get() == parts[i + 1]) found = ct;
      }
      if (!found)
        throw ScenarioError("--set " + arg + ": no controller named \"" + parts[i + 1] +
                            "\"; the scenario has: " + join(names));
      t = found;
      ++i;
      continue;
    }
    toml::node* n = t->get(parts[i]);
    if (!n) {
      toml::table created = toml::parse("v = {}", source);
      t->insert(toml::key(parts[i], src), std::move(*created.get("v")));
      n = t->get(parts[i]);
    }
    if (!n->is_table()) throw ScenarioError("--set " + arg + ": " + parts[i] + " is not a table");
    t = n->as_table();
  }
  // The value as TOML (numbers, inf, arrays, quoted strings), else as a bare string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, source);
  } catch (const toml::parse_error&) {
    // Any text is a bare string, quotes and backslashes included.
    parsed = toml::parse("v = \"\"", source);
    parsed.get_as<std::string>("v")->get() = value;
  }
  t->insert_or_assign(toml::key(parts.back(), src), std::move(*parsed.get("v")));
}

toml::table parse(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    // A file that cannot be opened is reported by toml++ as a parse error at line 0.
    if (e.source().begin.line == 0)
      throw ScenarioError(path + ": cannot read: " + std::string(e.description()));
    throw ScenarioError(path + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  } catch (const std::exception& e) {
    throw ScenarioError(path + ": cannot read: " + e.what());
  }
}

// Validates one parsed file with the overrides applied to its (own copy of the) table.
Scenario from_table(toml::table root, const std::filesystem::path& file,
                    const std::vector<std::string>& overrides) {
  const std::string path = file.string();
  for (const auto& o : overrides) apply_override(root, o);

  Scenario sc;
  sc.file = file;
  Reader r(root, "", path);
  sc.name = r.string("name", std::nullopt);
  if (!valid_name(sc.name))
    r.fail(root.get("name"), "name",
           "start with a letter or digit, then use letters, digits, '_', '-' or '.'");
  sc.description = r.string("description", "");
  if (const toml::table* paper = r.table("paper", false)) {
    Reader pr(*paper, "paper", path);
    read_paper(pr, sc);
  }

  if (const toml::table* reaching = r.table("reaching", false)) {
    Reader rr(*reaching, "reaching", path);
    read_reaching(rr, sc);
    r.done();
    return sc;
  }

  {
    Reader sr(*r.table("simulation", true), "simulation", path);
    auto& s = sc.simulation;
    s.duration = sr.number("duration", std::nullopt, Domain::kPositive);
    s.sample_time = sr.number("sample_time", std::nullopt, Domain::kPositive);
    s.substeps = sr.integer("substeps", 1, 1, 10000);
    s.mode = sr.string("mode", "sampled", {"sampled", "continuous"}) == "sampled"
                 ? sim::Mode::kSampled
                 : sim::Mode::kContinuous;
    s.state_bound = sr.number("state_bound", 1e8, Domain::kPositive);
    const double samples = s.duration / s.sample_time;
    if (samples > kMaxSamples)
      sr.fail(sr.raw().get("sample_time"), "sample_time",
              "duration / sample_time = " + number_text(samples) + " samples exceeds the limit " +
                  number_text(kMaxSamples));
    if (std::lround(samples) < 1)
      sr.fail(sr.raw().get("duration"), "duration", "shorter than one sample_time");
    sr.done();
  }
  {
    Reader pr(*r.table("plant", true), "plant", path);
    read_plant(pr, sc);
  }
  const int channels = sc.plant.model == "joint-pair" ? 2 : 1;
  if (sc.plant.model == "joint-pair") {
    // The joint pair's smoothed friction is stiff: its RK4 step has a stability limit.
    const double step = sc.simulation.sample_time / sc.simulation.substeps;
    const double limit = sim::JointPair(sc.plant.joint_pair).rk4_step_limit();
    if (step > limit) {
      const toml::table& sim_table = *root.get_as<toml::table>("simulation");
      const toml::node* n = sim_table.get("substeps");
      Reader(sim_table, "simulation", path)
          .fail(
              n ? n : sim_table.get("sample_time"), n ? "substeps" : "sample_time",
              "the RK4 step sample_time / substeps = " + number_text(step) +
                  " s exceeds the joint pair's stable step " + number_text(limit) +
                  " s (set by friction_smoothing_*); use substeps >= " +
                  std::to_string(static_cast<long>(std::ceil(sc.simulation.sample_time / limit))));
    }
  }
  {
    Reader rr(*r.table("reference", true), "reference", path);
    read_reference(rr, sc.reference);
  }
  {
    const toml::node* n = r.find("controller");
    const toml::array* arr = n ? n->as_array() : nullptr;
    if (!arr || arr->empty()) r.fail(n, "controller", "expected one or more [[controller]] tables");
    std::set<std::string> names;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string key = "controller[" + std::to_string(i) + "]";
      const toml::table* t = (*arr)[i].as_table();
      if (!t) r.fail(&(*arr)[i], key, "expected a table");
      Reader cr(*t, key, path);
      ControllerSpec c = read_controller(cr, channels);
      if (!names.insert(c.name).second)
        cr.fail(t->get("name"), "name", "\"" + c.name + "\" is used by another controller");
      const bool knows_e3 = sc.plant.model != "expression" || !sc.plant.expression.g_dot.empty() ||
                            sc.plant.expression.g == "0";
      if (std::holds_alternative<sim::ModelObserverConfig>(c.observer) && !knows_e3)
        cr.fail(t->get("observer"), "observer",
                "\"model\" needs the plant's g' (set plant.g_dot) when g is not \"0\"");
      sc.controllers.push_back(std::move(c));
    }
  }
  // Default steady window: the last 2 s, or the whole run when it is shorter.
  sc.metrics.steady_window = std::min(2.0, sc.simulation.duration);
  if (const toml::table* m = r.table("metrics", false)) {
    Reader mr(*m, "metrics", path);
    auto& mc = sc.metrics;
    mc.steady_window = mr.number("steady_window", mc.steady_window, Domain::kPositive);
    mc.reaching_tolerance = mr.number("reaching_tolerance", 1e-2, Domain::kPositive);
    if (mr.has("window")) {
      const auto w = mr.numbers("window", 2, Domain::kNonNegative);
      if (!(w[1] > w[0]))
        mr.fail(m->get("window"), "window", "expected [start, end] with end > start");
      mc.window_start = w[0];
      mc.window_end = w[1];
      const double last =
          static_cast<double>(sim::sample_count(sc.simulation) - 1) * sc.simulation.sample_time;
      if (w[0] > last)
        mr.fail(m->get("window"), "window",
                "starts at " + number_text(w[0]) + " s, after the last sample at " +
                    number_text(last) + " s: no sample would be measured");
      if (mc.steady_window > std::min(w[1], sc.simulation.duration) - w[0])
        mr.fail(m->get("steady_window"), "steady_window",
                number_text(mc.steady_window) + " is longer than the metrics window [" +
                    number_text(w[0]) + ", " + number_text(std::min(w[1], sc.simulation.duration)) +
                    "]");
    }
    if (mc.steady_window > sc.simulation.duration)
      mr.fail(m->get("steady_window"), "steady_window",
              number_text(mc.steady_window) +
                  " is longer than simulation.duration = " + number_text(sc.simulation.duration));
    mr.done();
  }
  r.done();
  return sc;
}

}  // namespace

Scenario load(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return from_table(parse(file.string()), file, overrides);
}

std::vector<Scenario> load_variants(const std::filesystem::path& file,
                                    const std::vector<std::vector<std::string>>& override_sets,
                                    std::size_t* failed) {
  const toml::table root = parse(file.string());
  std::vector<Scenario> out;
  out.reserve(override_sets.size());
  for (const auto& overrides : override_sets) {
    if (failed) *failed = out.size();
    out.push_back(from_table(root, file, overrides));
  }
  return out;
}

std::unique_ptr<sim::Plant> make_plant(const PlantSpec& spec) {
  if (spec.model == "paper-nominal")
    return std::make_unique<sim::PaperPlant>(sim::PaperPlantKind::kNominal, spec.b, spec.x0);
  if (spec.model == "paper-matched")
    return std::make_unique<sim::PaperPlant>(sim::PaperPlantKind::kMatched, spec.b, spec.x0);
  if (spec.model == "paper-unmatched")
    return std::make_unique<sim::PaperPlant>(sim::PaperPlantKind::kUnmatched, spec.b, spec.x0);
  if (spec.model == "expression")
    return std::make_unique<sim::ExpressionPlant>(spec.expression, spec.b, spec.x0);
  return std::make_unique<sim::JointPair>(spec.joint_pair);
}

std::unique_ptr<sim::ReferenceSignal> make_reference(const ReferenceSpec& spec) {
  if (spec.signal == "step") return std::make_unique<sim::StepReference>(spec.value, spec.time);
  if (spec.signal == "sine")
    return std::make_unique<sim::SineReference>(spec.amplitude, spec.omega, spec.phase,
                                                spec.offset);
  return std::make_unique<sim::ExpressionReference>(spec.xd, spec.xd_dot, spec.xd_ddot);
}

}  // namespace adrcsm::scenario
