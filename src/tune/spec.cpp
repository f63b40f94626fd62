#include "tune/spec.hpp"

#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <string_view>

#include "scenario/error.hpp"
#include "scenario/reader.hpp"
#include "sim/metrics.hpp"

namespace adrcsm::tune {

double FreeKey::value_at(double u) const {
  if (!(u > 0)) return lo;
  if (u >= 1) return hi;
  // In logarithms on a log scale: HI / LO itself can overflow (1e-300 to 1e300).
  const double v =
      log ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
  return std::clamp(v, lo, hi);
}

double FreeKey::unit_of(double value) const {
  const double u = log ? (std::log(value) - std::log(lo)) / (std::log(hi) - std::log(lo))
                       : (value - lo) / (hi - lo);
  return std::isnan(u) ? 0.0 : std::clamp(u, 0.0, 1.0);
}

FreeKey parse_free(const std::string& spec) {
  const std::string where = "--free " + scenario::one_line(spec);
  static const std::regex form(R"(^([A-Za-z0-9_.\-\[\]]+)=([^:]+):([^:]+)(:(log|linear))?$)");
  std::smatch m;
  if (!std::regex_match(spec, m, form))
    throw sweep::BadSpec(where +
                         ": expected KEY=LO:HI, KEY=LO:HI:log or KEY=LO:HI:linear, e.g. "
                         "controller.BRL.c1=3:300");
  FreeKey k{m[1], sweep::parse_number(m[2], "LO", where), sweep::parse_number(m[3], "HI", where),
            false};
  if (!(k.lo < k.hi)) throw sweep::BadSpec(where + ": needs LO < HI");
  if (m[5] == "log") {
    if (!(k.lo > 0)) throw sweep::BadSpec(where + ": a log scale needs LO > 0");
    k.log = true;
  } else if (m[5] != "linear") {
    k.log = k.lo > 0 && k.hi >= 100 * k.lo;
  }
  // A span that overflows (LO = -1e308, HI = 1e308) would give inf between the ends.
  if (!k.log && !std::isfinite(k.hi - k.lo))
    throw sweep::BadSpec(where + ": HI - LO overflows; give a narrower box");
  return k;
}

Statistic parse_statistic(const std::string& text) {
  if (text == "mean") return Statistic::kMean;
  if (text == "p95") return Statistic::kP95;
  if (text == "max") return Statistic::kMax;
  throw sweep::BadSpec("--statistic " + scenario::one_line(text) + ": expected mean, p95 or max");
}

const char* statistic_key(Statistic s) {
  switch (s) {
    case Statistic::kMean:
      return "mean";
    case Statistic::kP95:
      return "p95";
    case Statistic::kMax:
      return "max";
  }
  return "?";
}

double reduce(std::vector<double> values, Statistic s) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (double& v : values)
    if (std::isnan(v)) v = kInf;
  std::sort(values.begin(), values.end());
  switch (s) {
    case Statistic::kMax:
      return values.back();
    case Statistic::kMean: {
      if (values.back() == kInf) return kInf;
      double sum = 0;
      for (double v : values) sum += v;
      return sum / static_cast<double>(values.size());
    }
    case Statistic::kP95: {
      const double h = 0.95 * static_cast<double>(values.size() - 1);
      const auto lo = static_cast<std::size_t>(std::floor(h));
      const double frac = h - static_cast<double>(lo);
      if (values[lo] == kInf || (frac > 0 && values[lo + 1] == kInf)) return kInf;
      return frac > 0 ? values[lo] + frac * (values[lo + 1] - values[lo]) : values[lo];
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<std::string> formula_names(const std::vector<std::string>& channels) {
  std::vector<std::string> names;
  for (const auto& c : sim::kMetricColumns) {
    if (channels.size() <= 1) {
      names.emplace_back(c.name);
    } else {
      for (const auto& ch : channels) names.push_back(std::string(c.name) + "_" + ch);
    }
  }
  return names;
}

struct Formula::Impl {
  mu::Parser parser;
  std::vector<double> values;
};

Formula::Formula(const std::string& text, const std::vector<std::string>& names,
                 const std::string& flag)
    : impl_(std::make_shared<Impl>()), text_(text) {
  const std::string where = flag + " \"" + scenario::one_line(text) + "\"";
  // muParser reads "a = 1" as an assignment and "a, b" as two results: neither is the one
  // value a formula here is.
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '=' &&
        (i == 0 || std::string_view("<>!=").find(text[i - 1]) == std::string::npos) &&
        (i + 1 == text.size() || text[i + 1] != '='))
      throw sweep::BadSpec(
          where + ": has =, which muParser reads as an assignment; a formula is one value");
  impl_->values.assign(names.size(), 1.0);
  try {
    for (std::size_t i = 0; i < names.size(); ++i)
      impl_->parser.DefineVar(names[i], &impl_->values[i]);
    impl_->parser.SetExpr(text);
    impl_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && !e.GetToken().empty()) {
      std::string why = where + ": unknown name \"" + e.GetToken() + "\"";
      std::vector<std::string> per_channel;
      for (const auto& n : names)
        if (n.starts_with(e.GetToken() + "_")) per_channel.push_back(n);
      if (!per_channel.empty())
        why += " (a plant of several channels has one per channel: " + scenario::join(per_channel) +
               ")";
      else if (const auto s = scenario::Reader::suggest(e.GetToken(), names); !s.empty())
        why += " (did you mean \"" + s + "\"?)";
      throw sweep::BadSpec(why + "; the names are " + scenario::join(names));
    }
    throw sweep::BadSpec(where + ": " + e.GetMsg());
  }
  if (impl_->parser.GetNumResults() != 1)
    throw sweep::BadSpec(where + ": has " + std::to_string(impl_->parser.GetNumResults()) +
                         " comma-separated results; a formula is one value");
  const auto& used = impl_->parser.GetUsedVar();
  for (const auto& n : names)
    if (used.count(n)) used_.push_back(n);
}

double Formula::operator()(const std::vector<double>& values) const {
  std::copy(values.begin(), values.end(), impl_->values.begin());
  return impl_->parser.Eval();
}

namespace {
constexpr const char* kComparisons[] = {"<=", ">=", "==", "!=", "<", ">"};
}

Formula parse_objective(const std::string& text, const std::vector<std::string>& names) {
  for (const char* op : kComparisons)
    if (text.find(op) != std::string::npos)
      throw sweep::BadSpec("--objective \"" + scenario::one_line(text) + "\": has the comparison " +
                           op +
                           "; the objective is a number to minimise, a comparison belongs in "
                           "--constraint");
  Formula f(text, names, "--objective");
  if (f.used().empty())
    throw sweep::BadSpec("--objective \"" + scenario::one_line(text) +
                         "\": uses no metric, so every point is as good as any; the names are " +
                         scenario::join(names));
  return f;
}

Constraint parse_constraint(const std::string& text, const std::vector<std::string>& names) {
  const std::string where = "--constraint \"" + scenario::one_line(text) + "\"";
  const std::string form = ": expected LHS <= RHS or LHS >= RHS, e.g. \"u_max_abs <= 50\"";
  std::size_t at = std::string::npos, len = 0, count = 0;
  bool at_most = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '<' && c != '>' && c != '=' && c != '!') continue;
    const bool two = i + 1 < text.size() && text[i + 1] == '=';
    if (c == '=' || c == '!') {
      if (two) throw sweep::BadSpec(where + ": has " + text.substr(i, 2) + form);
      continue;  // muParser's own error says what a lone = or ! is
    }
    ++count;
    at = i;
    len = two ? 2 : 1;
    at_most = c == '<';
    i += len - 1;
  }
  if (count != 1)
    throw sweep::BadSpec(where + (count ? ": has more than one comparison" : "") + form);
  const std::string lhs = text.substr(0, at), rhs = text.substr(at + len);
  Constraint c{text, Formula(lhs, names, where + ": the left side"),
               Formula(rhs, names, where + ": the right side"), at_most};
  if (c.lhs.used().empty() && c.rhs.used().empty())
    throw sweep::BadSpec(where +
                         ": uses no metric, so it holds everywhere or nowhere; the names are " +
                         scenario::join(names));
  return c;
}

}  // namespace adrcsm::tune
