#include "writers.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace adrcsm::report {

TraceWriter::TraceWriter(const std::filesystem::path& path, long decimate)
    : file_(path), decimate_(decimate < 1 ? 1 : decimate) {
  file_.stream() << trace_header() << '\n';
}

void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";  // fmt writes a NaN with its sign bit set as -nan
    return;
  }
  fmt::format_to(std::back_inserter(out), "{}", v);
}

std::string trace_header() {
  std::string out;
  for (const auto& c : sim::kTraceColumns) out += (out.empty() ? "" : ",") + std::string(c.name);
  return out;
}

void TraceWriter::write(const sim::TraceRow& r) {
  if (count_++ % decimate_ != 0) return;
  line_.clear();
  for (const auto& c : sim::kTraceColumns) {
    if (!line_.empty()) line_ += ',';
    append_number(line_, r.*(c.member));
  }
  line_ += '\n';
  file_.stream() << line_;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& c : sim::kMetricColumns) out.emplace_back(c.name);
    return out;
  }();
  return names;
}

double metric_value(const sim::Metrics& m, const std::string& name) {
  for (const auto& c : sim::kMetricColumns)
    if (name == c.name) return m.*(c.member);
  throw std::invalid_argument("unknown metric " + name);
}

std::string number_text(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

std::string metric_heading(const std::string& metric, double band, double reaching_tolerance) {
  std::string out = metric;
  auto with = [&](const char* what, double v) {
    if (!std::isfinite(v)) return;
    out += std::string(" (\\|") + what + "\\| <= ";
    append_number(out, v);
    out += ')';
  };
  if (metric == "settling_time" || metric == "first_entry_time") with("e1", band);
  if (metric == "reaching_time" && std::isfinite(reaching_tolerance)) {
    out += " (\\|s\\| <= max(";
    append_number(out, reaching_tolerance);
    out += ", 2 x steady max \\|s\\|))";
  }
  return out;
}

std::string sampled_words(const SampledParams<double>& sampled) {
  if (sampled.discretization == LawDiscretization::kImplicit) return "implicit";
  if (!sampled.safe) return "";
  if (!std::isfinite(sampled.kappa) || sampled.layer == 0.0) return "sampled-safe";
  std::string out = "sampled-safe, kappa = ";
  append_number(out, sampled.kappa);
  if (std::isfinite(sampled.layer)) {
    out += ", layer = ";
    append_number(out, sampled.layer);
  }
  return out;
}

namespace {

nlohmann::json metrics_json(const sim::Metrics& m) {
  nlohmann::json j;
  for (const auto& name : metric_names()) {
    const double v = metric_value(m, name);
    j[name] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  }
  j["samples"] = m.samples;
  return j;
}

}  // namespace

void write_metrics_json(const std::filesystem::path& path, const std::string& scenario,
                        const std::vector<ControllerResult>& results) {
  nlohmann::json root;
  root["scenario"] = scenario;
  const double band = results.empty() ? std::numeric_limits<double>::quiet_NaN() : results[0].band;
  root["band"] = std::isfinite(band) ? nlohmann::json(band) : nlohmann::json(nullptr);
  root["controllers"] = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json c;
    c["name"] = r.name;
    c["law"] = r.law;
    if (r.sampled.safe) c["sampled_safe"] = true;
    if (r.sampled.safe && std::isfinite(r.sampled.kappa)) c["kappa"] = r.sampled.kappa;
    if (r.sampled.safe && std::isfinite(r.sampled.layer)) c["layer"] = r.sampled.layer;
    if (r.sampled.discretization == LawDiscretization::kImplicit) c["discretization"] = "implicit";
    c["observer"] = r.observer;
    c["completed"] = r.status.ok();
    if (!r.status.ok()) c["stopped"] = r.status.message;
    if (!r.channels.empty()) c["metrics"] = metrics_json(r.channels.front().metrics);
    if (r.channels.size() > 1) {
      c["channels"] = nlohmann::json::array();
      for (const auto& ch : r.channels)
        c["channels"].push_back({{"name", ch.channel}, {"metrics", metrics_json(ch.metrics)}});
    }
    root["controllers"].push_back(std::move(c));
  }
  OutputFile f(path);
  f.stream() << root.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  f.commit();
}

void write_summary(const std::filesystem::path& path, const std::string& scenario,
                   const std::string& description, const std::vector<ControllerResult>& results) {
  OutputFile f(path);
  auto& o = f.stream();
  o << "# " << scenario << "\n\n";
  if (!description.empty()) o << description << "\n\n";
  o << "| controller | law | observer |";
  const double band = results.empty() ? std::nan("") : results.front().band;
  const double tol = results.empty() ? std::nan("") : results.front().reaching_tolerance;
  for (const auto& n : metric_names()) o << ' ' << metric_heading(n, band, tol) << " |";
  o << "\n|---|---|---|";
  for (std::size_t i = 0; i < metric_names().size(); ++i) o << "---|";
  o << '\n';
  for (const auto& r : results) {
    for (const auto& ch : r.channels) {
      o << "| " << r.name << (ch.channel.empty() ? "" : " (" + ch.channel + ")") << " | " << r.law
        << (r.sampled.active() ? ", " + sampled_words(r.sampled) : std::string()) << " | "
        << r.observer << " |";
      for (const auto& n : metric_names()) {
        const double v = metric_value(ch.metrics, n);
        o << ' ' << (std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-")) << " |";
      }
      o << '\n';
    }
  }
  for (const auto& r : results)
    if (!r.status.ok()) o << "\n**" << r.name << "** " << r.status.message << '\n';
  f.commit();
}

}  // namespace adrcsm::report
