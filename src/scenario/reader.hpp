// adrcsm scenario files: a reader of one TOML table that knows where each value came from.
//
// Every error it raises is one line, FILE:LINE: KEY: what is wrong; allowed: ..., and a
// key nobody read is rejected with the nearest valid name suggested. With a Diagnostics, a
// reader records its errors there and reading goes on (Reader::attempt), so that one
// ScenarioError lists every error of a file, one a line. read_fields() reads a parameter
// struct through its descriptor (adrcsm/describe.hpp), read_one_of() a { type = KEY, ... }
// table of any type of a TypeList.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "adrcsm/describe.hpp"
#include "error.hpp"
#include "sim/parameters.hpp"

namespace adrcsm::scenario {

/// The shortest text that reads back as v: 0.9000000000000001 is not shown as 0.9.
std::string number_text(double v);
std::size_t edit_distance(const std::string& a, const std::string& b);
std::string join(const std::vector<std::string>& items, const char* sep = ", ");
/// Why the decimal `text` (as strtod reads it, '_' removed) is out of the range of doubles:
/// " is out of range; allowed: ..." when it overflows (1e400) or underflows to 0 (1e-400,
/// which strtod and toml++ read as 0 without a word), "" otherwise: a subnormal is left to
/// the value's domain, and text that is no number too.
std::string range_problem(const std::string& text);
/// Where a node came from: "FILE:LINE", or the --set argument that made it.
std::string where(const toml::source_region& src, const std::string& file);

/// The errors of one file, one line each, in the order they were found (but see
/// Reader::done()). raise() throws them as one ScenarioError, the first kMaxShown of them.
class Diagnostics {
 public:
  static constexpr std::size_t kMaxShown = 20;
  std::size_t size() const { return lines_.size(); }
  void add(const std::string& line) { lines_.push_back(one_line(line)); }
  /// Records e's lines and its unknown keys.
  void add(const ScenarioError& e) {
    add(e.what());
    unknown_.insert(unknown_.end(), e.unknown_keys.begin(), e.unknown_keys.end());
  }
  void add_unknown(const std::string& key) { unknown_.push_back(key); }
  void insert(std::size_t at, const std::string& line) {
    lines_.insert(lines_.begin() + static_cast<std::ptrdiff_t>(std::min(at, lines_.size())),
                  one_line(line));
  }
  /// Throws a ScenarioError of every error, one a line, if there is any; past kMaxShown, a
  /// last line "FILE: N more errors not shown".
  void raise(const std::string& file) const;

 private:
  std::vector<std::string> lines_;
  std::vector<std::string> unknown_;
};

/// Thrown by a Reader that has recorded an error in its Diagnostics, so that the caller gives
/// up on the value being read; Reader::attempt() catches it.
struct Recorded {};

// Reads one table, remembering which keys were used, so that done() can reject the rest.
class Reader {
 public:
  /// Without `diag`, the first error throws a ScenarioError; with it, errors are recorded
  /// there by attempt() and done().
  Reader(const toml::table& table, std::string prefix, const std::string& file,
         Diagnostics* diag = nullptr)
      : t_(table), prefix_(std::move(prefix)), file_(file), diag_(diag) {}

  /// A reader of the table `table` at `key` of this one, recording into the same place
  /// (and reading expressions in the same parameters).
  Reader sub(const toml::table& table, const std::string& key) const {
    Reader out(table, full(key), file_, diag_);
    out.parameters_ = parameters_;
    out.used_parameters_ = used_parameters_;
    return out;
  }

  /// From now on (and in its sub-readers) a number may also be written as a string, an
  /// expression in `parameters` and pi (sim::evaluate_constant); the parameters such
  /// expressions use are added to *used. Both must outlive the reader.
  void accept_expressions(const sim::Parameters& parameters, std::set<std::string>& used) {
    parameters_ = &parameters;
    used_parameters_ = &used;
  }

  /// Calls fn(); a ScenarioError it throws is recorded and reading goes on (when there is no
  /// Diagnostics, it propagates). Returns whether fn() finished without an error.
  template <class F>
  bool attempt(F&& fn) {
    if (!diag_) {
      fn();
      return true;
    }
    try {
      fn();
      return true;
    } catch (const ScenarioError& e) {
      diag_->add(e);
    } catch (const Recorded&) {
    }
    return false;
  }
  /// How many errors have been recorded so far (0 without a Diagnostics).
  std::size_t errors() const { return diag_ ? diag_->size() : 0; }
  /// Throws Recorded if errors were recorded since errors() was `before`.
  void give_up_if_failed(std::size_t before) const {
    if (errors() != before) throw Recorded{};
  }

  [[noreturn]] void fail(const toml::node* node, const std::string& key,
                         const std::string& message) const {
    const auto& src = node ? node->source() : t_.source();
    throw ScenarioError(one_line(where(src, file_) + ": " + full(key) + ": " + message));
  }
  std::string full(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  /// The required `key` is absent: an error at the table's line.
  [[noreturn]] void missing(const std::string& key, const std::string& allowed) {
    if (!diag_) fail(nullptr, key, "missing; required, " + allowed);
    missing_at_[key] = diag_->size();
    diag_->add(where(t_.source(), file_) + ": " + full(key) + ": missing; required, " + allowed);
    throw Recorded{};
  }
  const toml::node* find(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }
  bool has(const std::string& key) const { return t_.contains(key); }
  /// An error at each of `keys` the table has, its message `why` (the same for every key):
  /// a key that exists but does not apply here. Each is an error of its own.
  void refuse(std::initializer_list<const char*> keys, const std::string& why) {
    for (const char* key : keys)
      if (has(key)) attempt([&] { fail(find(key), key, why); });
  }

  double number(const std::string& key, std::optional<double> def, Domain d,
                const char* unit = "") {
    const toml::node* n = find(key);
    if (!n) {
      if (def) return *def;
      missing(key, number_kind(d));
    }
    return number_value(*n, key, d, number_kind(d, unit));
  }
  bool boolean(const std::string& key, bool def) {
    const toml::node* n = find(key);
    if (!n) return def;
    const auto v = n->value_exact<bool>();
    if (!v) fail(n, key, "expected true or false, got " + type_name(*n));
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
      missing(key, allowed_text);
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
        "an array of " + std::to_string(size) + " numbers in " + domain_text(d) +
        (parameters_ ? " (or strings: expressions in pi and the [plant.parameters])" : "");
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != size) fail(n, key, "expected " + allowed);
    std::vector<double> out;
    for (const auto& e : *a) out.push_back(number_value(e, key, d, allowed));
    return out;
  }
  /// A list_field's value: an array of 1 to `max` numbers (or expressions, where accepted).
  std::vector<double> list(const std::string& key, std::size_t max);
  /// A list_field's matrix: an array of 1 to `max` rows, each an array of 1 to `max` numbers
  /// (or expressions); the rows are not checked against each other here.
  std::vector<std::vector<double>> matrix(const std::string& key, std::size_t max);
  const toml::table* table(const std::string& key, bool required) {
    const toml::node* n = find(key);
    if (!n) {
      if (required) missing(key, "a table");
      return nullptr;
    }
    if (!n->is_table()) fail(n, key, "expected a table, got " + type_name(*n));
    return n->as_table();
  }

  /// Rejects every key that was not read, suggesting the nearest allowed one. With a
  /// Diagnostics every such key is recorded, and one whose suggestion is a required key
  /// reported missing (a typo of it: sampel_time) goes just before that missing error.
  void done(const std::vector<std::string>& also_allowed = {}) {
    std::vector<std::string> allowed(used_.begin(), used_.end());
    allowed.insert(allowed.end(), also_allowed.begin(), also_allowed.end());
    std::vector<std::string> sorted = allowed;
    std::sort(sorted.begin(), sorted.end());
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (used_.count(key) || std::count(also_allowed.begin(), also_allowed.end(), key)) continue;
      std::string msg = "unknown key";
      const auto s = suggest(key, allowed);
      if (!s.empty()) msg += " (did you mean \"" + s + "\"?)";
      msg += "; allowed here: " + join(sorted);
      const std::string line = where(k.source(), file_) + ": " + full(key) + ": " + msg;
      if (!diag_) throw ScenarioError(one_line(line), {full(key)});
      diag_->add_unknown(full(key));
      const auto m = missing_at_.find(s);
      if (s.empty() || m == missing_at_.end()) {
        diag_->add(line);
        continue;
      }
      const std::size_t at = m->second;
      diag_->insert(at, line);
      for (auto& [name, index] : missing_at_)
        if (index >= at) ++index;
    }
  }

  /// The one key of `options` that `word` begins (an abbreviation), else the nearest in
  /// edits when near enough, else "".
  static std::string suggest(const std::string& word, const std::vector<std::string>& options);
  /// "a string", "an integer", ...: n's type as errors name it.
  static std::string type_name(const toml::node& n);
  const toml::table& raw() const { return t_; }
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

 private:
  // "a number in D [unit]", and with expressions accepted "... or a string: an expression
  // in pi and the [plant.parameters]".
  std::string number_kind(Domain d, const char* unit = "") const {
    return "a number in " + std::string(domain_text(d)) +
           (*unit ? std::string(" [") + unit + "]" : "") +
           (parameters_ ? " or a string: an expression in pi and the [plant.parameters]" : "");
  }
  std::string list_kind(std::size_t max) const;       // "an array of 1 to 6 numbers (or ...)"
  static std::string size_text(const toml::node& n);  // "3 entries", or n's type
  // The finite numbers of the array n (1 to max of them); `what` ("row 2: ") starts errors.
  std::vector<double> list_value(const toml::node& n, const std::string& key, std::size_t max,
                                 const std::string& allowed, const std::string& what);
  // The value of n: a number, or (with expressions accepted) a string evaluated; in domain d.
  double number_value(const toml::node& n, const std::string& key, Domain d,
                      const std::string& allowed) {
    if (const auto text = n.value_exact<std::string>(); text && parameters_) {
      double v = 0.0;
      try {
        v = sim::evaluate_constant(*text, *parameters_, used_parameters_);
      } catch (const sim::ExpressionError& e) {
        fail(&n, key, e.what());
      }
      if (!in_domain(v, d))
        fail(&n, key,
             "\"" + *text + "\" = " + number_text(v) + " is outside the allowed range " +
                 domain_text(d));
      return v;
    }
    const auto v = n.value<double>();
    if (!n.is_number() || !v) fail(&n, key, "expected " + allowed + ", got " + type_name(n));
    if (!in_domain(*v, d))
      fail(&n, key, number_text(*v) + " is outside the allowed range " + domain_text(d));
    return *v;
  }

  const toml::table& t_;
  std::string prefix_;
  const std::string& file_;
  Diagnostics* diag_;
  const sim::Parameters* parameters_ = nullptr;
  std::set<std::string>* used_parameters_ = nullptr;
  std::set<std::string> used_;
  std::map<std::string, std::size_t> missing_at_;  ///< missing key -> index of its error
};

/// Reads one field f of P's descriptor from r into p.
template <class P, class F>
void read_field(Reader& r, P& p, const F& f) {
  if constexpr (kIsNumberField<std::decay_t<decltype(f)>>) {
    std::optional<double> def;
    if (!f.required) def = static_cast<double>(p.*(f.member));
    p.*(f.member) = static_cast<typename std::decay_t<decltype(f)>::Value>(
        r.number(f.name, def, f.domain, f.unit));
  } else if constexpr (kIsArrayField<std::decay_t<decltype(f)>>) {
    if (!r.find(f.name)) return;  // find(): a key of P even where absent; the default stays
    const auto v = r.numbers(f.name, F::kSize, f.domain);
    for (std::size_t i = 0; i < F::kSize; ++i)
      (p.*(f.member))[i] = static_cast<typename F::Value>(v[i]);
  } else if constexpr (kIsListField<std::decay_t<decltype(f)>>) {
    using S = std::decay_t<decltype(p.*(f.member))>;
    if (!f.required && !r.has(f.name)) {
      r.find(f.name);  // a key of P even where absent; the default stays
      return;
    }
    if constexpr (requires { typename S::value_type::value_type; })
      p.*(f.member) = r.matrix(f.name, f.max_size);
    else
      p.*(f.member) = r.list(f.name, f.max_size);
  } else if constexpr (kIsTextField<std::decay_t<decltype(f)>>) {
    std::optional<std::string> def;
    if (!f.required) def = p.*(f.member);
    p.*(f.member) = r.string(f.name, def);
  } else {
    std::vector<std::string> texts;
    for (const auto& c : f.choices) texts.emplace_back(c.text);
    p.*(f.member) = f.find(r.string(f.name, std::string(f.text_of(p.*(f.member))), texts))->value;
  }
}

/// Reads every field of P's descriptor from r into p; a field that is absent keeps p's
/// value (its default) unless the descriptor marks it required. Each bad field is an error
/// of its own (Reader::attempt).
template <Described P>
void read_fields(Reader& r, P& p) {
  for_each_field<P>([&](const auto& f) { r.attempt([&] { read_field(r, p, f); }); });
}

/// The keys of the Params of every type of a TypeList, in order.
template <class... Ts>
std::vector<std::string> keys_of(TypeList<Ts...>) {
  return {Describe<typename Ts::Params>::kKey...};
}

/// Reads { TYPE_KEY = KEY, fields... } into the variant alternative of the type whose key
/// it is, then calls extra(r, params) for what the descriptor cannot hold (strings). The
/// allowed keys are exactly those of the list, so no type falls through to another.
template <class Variant, class... Ts, class Extra>
Variant read_one_of(Reader& r, TypeList<Ts...> list, const char* type_key, Extra&& extra) {
  const std::string type = r.string(type_key, std::nullopt, keys_of(list));
  const std::size_t before = r.errors();
  std::optional<Variant> out;
  with_key(type, list, [&]<class T>(std::type_identity<T>) {
    typename T::Params p{};
    read_fields(r, p);
    if (r.errors() == before) r.attempt([&] { extra(r, p); });
    out = std::move(p);
  });
  r.done();
  r.give_up_if_failed(before);
  return std::move(*out);  // r.string() admitted only the keys of the list
}

template <class Variant, class... Ts>
Variant read_one_of(Reader& r, TypeList<Ts...> list) {
  return read_one_of<Variant>(r, list, "type", [](Reader&, auto&) {});
}

}  // namespace adrcsm::scenario
