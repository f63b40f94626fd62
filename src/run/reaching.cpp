// adrcsm run: the reaching times of the laws, by the closed form and by Odeint's dopri5, and
// their texts.
#include <fmt/format.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <functional>
#include <limits>

#include "run.hpp"

namespace adrcsm::run {

std::string closed_form_text(const ReachingRow& row) {
  switch (row.kind) {
    case ReachKind::kFinite:
      return fmt::format("{:.9f}", row.analytic);
    case ReachKind::kAsymptotic:
      return "asymptotic";
    case ReachKind::kNoClosedForm:
      return "no closed form";
  }
  return "";
}

namespace {
// Every loop of the reaching-time integrations ends. A finite-time law from s0 = 6 takes
// about 2300 steps; the cap is reached only where s runs into the subnormals and no relative
// accuracy is left. Bisecting a double interval down to adjacent doubles takes at most
// log2(DBL_MAX / DBL_TRUE_MIN) < 2100 halvings.
constexpr long kMaxReachingSteps = 1000000;
constexpr int kMaxBisections = 2100;
}  // namespace

namespace {

using ReachStatus = NumericReaching::Status;

NumericReaching refused(std::string reason) {
  return NumericReaching{ReachStatus::kRefused, 0.0, 0, std::move(reason)};
}

// A crossing found past t_max (a last step, or the tail, that overshoots it) is no reach
// within t_max.
NumericReaching reached(double t, long steps, double t_max) {
  if (t > t_max) return NumericReaching{ReachStatus::kNotReached, t_max, steps, {}};
  return NumericReaching{ReachStatus::kReached, t, steps, {}};
}

// In the subnormals s loses a bit a halving, and a law nearly linear near 0 spends most of
// its time further down than doubles go (PRL alpha = 0.99 from s0 = 1e-300: 69 % below
// 1e-316). Below kTailFrom (2^-1050, 24 bits left) the steps stop and the rest, from |s|
// to 0, follows the law's own power near 0: |s'| = r (|s| / ref)^a, r and a read off the
// law at ref, 2 ref and 4 ref (ref = 4 DBL_MIN, or above where the rate is that small),
// exact for CRL and PRL. That rest, (|s| / ref)^(1-a) ref / ((1 - a) r), is taken when it
// is at most kTailShare of the whole time (the rest is the integration's) and the model's
// error, from the difference of the two exponents, at most kTailError of it (a tenth of
// kReachingAgreement); otherwise it is refused with its share. a >= 1 (linear or flatter:
// s never reaches 0) is "not reached", and a rate that is no power of |s| there, refused.
constexpr double kRef = 4 * std::numeric_limits<double>::min(), kTailShare = 0.5, kTailError = 1e-4;
const double kTailFrom = std::ldexp(1.0, -1050);
// A subnormal rate has lost digits too (a tiny gain: PRL eps = 1e-300 at |s| = 1e-22 has
// |s'| = 1e-322), and 0 stops s: the steps stop there as well, and the rest is taken or
// refused by the same model, read where the rate is a normal double.
constexpr double kPrecise = std::numeric_limits<double>::min();

// The rest of the reaching from s at time t after `steps` steps, by the law's power near 0;
// `where`: where the steps stopped, for the refusal.
NumericReaching reaching_tail(const std::function<double(double)>& f, double s, double t,
                              long steps, const std::string& where, double t_max) {
  // ref: the least of 4 DBL_MIN 2^(16 k) where the rate has its digits.
  double ref = std::copysign(kRef, s);
  for (int k = 0; k < 40 && std::abs(f(ref)) < kPrecise; ++k) ref = std::ldexp(ref, 16);
  const double r1 = std::abs(f(ref)), r2 = std::abs(f(2 * ref)), r4 = std::abs(f(4 * ref));
  if (!(r1 >= kPrecise) || !std::isfinite(r4))
    return refused(fmt::format(
        "s' = {:.3g} at s = {:.3g}: the rate near 0 {}, so the last stretch of s to 0 cannot "
        "be taken",
        f(ref), ref, std::isfinite(r4) ? "lies in the subnormals" : "overflows"));
  const double a1 = std::log2(r2 / r1), a2 = std::log2(r4 / r2);
  if (!(std::abs(a1 - a2) <= 1e-3))
    return refused(fmt::format(
        "near |s| = {:.3g} the law's rate is no power of |s| (local exponents {:.6g} and "
        "{:.6g}), so the last stretch of s to 0 cannot be taken",
        std::abs(ref), a1, a2));
  if (a1 >= 1.0 - 1e-9) return NumericReaching{ReachStatus::kNotReached, t_max, steps, {}};
  const double left =
      std::pow(std::abs(s) / std::abs(ref), 1.0 - a1) * std::abs(ref) / ((1.0 - a1) * r1);
  // The model's error, from the exponent's: d ln(left) / da = 1 / (1 - a) - ln(|s| / ref).
  const double da = std::abs(a1 - a2) + 1e-12;
  const double error = left * da * (1.0 / (1.0 - a1) + std::abs(std::log(std::abs(s / ref))));
  const double share = left / (t + left);
  if (share <= kTailShare && error <= kTailError * (t + left))
    return reached(t + left, steps, t_max);
  return refused(fmt::format(
      "the last {:.3g} s of the reaching ({:.3g} % of it, by the law's power |s|^{:.6g} near "
      "0) lie {}: doubles hold too few digits there to follow s",
      left, 100.0 * share, a1, where));
}

// Why the integration from s0 cannot start ("" where it can): a rate that overflows or is
// subnormal there, or a time scale |s0| / |s'| that is infinite or too small to step.
std::string start_problem(const std::function<double(double)>& f, double s0) {
  const double rate0 = std::abs(f(s0)), first_time_left = std::abs(s0) / rate0;
  if (!std::isfinite(rate0))
    return fmt::format("s' = {:.3g} at s0 = {:.3g}: the rate overflows", f(s0), s0);
  if (rate0 < kPrecise)
    return fmt::format(
        "s' = {:.3g} at s0 = {:.3g}: the rate lies in the subnormals, where no relative "
        "precision is left",
        f(s0), s0);
  if (!std::isfinite(first_time_left))
    return fmt::format(
        "s' = {:.3g} at s0 = {:.3g}: the time scale |s0| / |s'| is beyond the largest double",
        f(s0), s0);
  // The steps are fractions of the time scale, which must hold its digits: a time of 1e-400 s
  // cannot be stepped (CRL eps = 1e100 from s0 = 1e-300).
  if (first_time_left < kTailFrom)
    return fmt::format(
        "s' = {:.3g} at s0 = {:.3g}: the time scale |s0| / |s'| = {:.3g} s lies below {:.3g} s, "
        "where doubles hold too few digits to step it",
        f(s0), s0, first_time_left, kTailFrom);
  return "";
}

// The time in [t0, t1] where the dense output crosses 0: down to 1e-15 relative, or to
// adjacent doubles where that is finer than their spacing (a subnormal crossing time).
template <class Stepper, class Crossed>
double crossing_time(Stepper& stepper, double t0, double t1, const Crossed& crossed) {
  double lo = t0, hi = t1;
  std::array<double, 1> mid;
  for (int i = 0; i < kMaxBisections && hi - lo > 1e-15 * hi; ++i) {
    const double tm = 0.5 * (lo + hi);
    if (!(lo < tm && tm < hi)) break;
    stepper.calc_state(tm, mid);
    (crossed(mid[0]) ? hi : lo) = tm;
  }
  return hi;
}

}  // namespace

// Dormand-Prince with relative error control only: near a finite-time law's zero the
// steps shrink with the remaining time instead of stepping over it. s has reached 0 when
// it changes sign or is 0 (bisected on the dense output), or when the time left at the
// current rate, |s| / |s'|, drops below 1e-13 s; an asymptotic law (|s'| / |s| bounded near
// 0) never meets that and runs to t_max. Where doubles end, near 0, the steps stop at
// |s| <= kFloor and the rest is the law's own power there (below). A steep enough slope
// passes the time-left test; reaching_row() takes the closed form's word over such a
// crossing of an asymptotic law. The absolute tolerance scales with |s0| below 1: a fixed
// 1e-300 was as large as s0 = 1e-299 and the steps stalled. After kMaxReachingSteps steps
// it gives up, and says so: that is no finding about the law.
NumericReaching numeric_reaching(const sim::LawConfig& law, double s0, double t_max) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 1>;
  if (s0 == 0.0) return reached(0.0, 0, t_max);
  if (!std::isfinite(s0)) return refused("s0 is not finite");
  if (std::abs(s0) < std::numeric_limits<double>::min())
    return refused("s0 is subnormal: no relative precision to integrate from");
  const std::function<double(double)> f = sim::law_function(law);
  if (std::string problem = start_problem(f, s0); !problem.empty())
    return refused(std::move(problem));
  auto tail = [&](double s, double t, long steps, const std::string& where) {
    return reaching_tail(f, s, t, steps, where, t_max);
  };
  auto system = [&](const State& x, State& dx, double) { dx[0] = f(x[0]); };
  const double abs_tol = std::numeric_limits<double>::denorm_min();
  auto stepper = odeint::make_dense_output(abs_tol, 1e-12, odeint::runge_kutta_dopri5<State>());
  const bool positive = s0 > 0;
  auto crossed = [&](double v) { return v == 0.0 || (v > 0) != positive; };
  const double first_time_left = std::abs(s0) / std::abs(f(s0));
  // The first step a thousandth of that time scale (or all of it where a thousandth is no
  // normal double), whatever the gains: a fixed 1e-6 s took s past the largest double at once
  // for eps = 1e100.
  State x{s0};
  const double first_step = 1e-3 * first_time_left;
  stepper.initialize(
      x, 0.0, first_step >= std::numeric_limits<double>::min() ? first_step : first_time_left);
  long step = 0;
  for (; step < kMaxReachingSteps && stepper.current_time() < t_max; ++step) {
    const auto [t0, t1] = stepper.do_step(system);
    if (!(t1 > t0))  // the step is below t's last digit: no later step moves on
      return NumericReaching{
          ReachStatus::kGaveUp, t1, step + 1,
          fmt::format("integration gave up after {} steps (the step no longer advances t = "
                      "{:.9g} s)",
                      step + 1, t1)};
    const double s = stepper.current_state()[0];
    if (!std::isfinite(s))
      return NumericReaching{
          ReachStatus::kGaveUp, t1, step + 1,
          fmt::format("integration gave up after {} steps (s went non-finite at t = {:.9g} s)",
                      step + 1, t1)};
    if (crossed(s)) return reached(crossing_time(stepper, t0, t1, crossed), step + 1, t_max);
    if (std::abs(s) <= kTailFrom)
      return tail(s, t1, step + 1, fmt::format("below |s| = {:.3g}", kTailFrom));
    // Finite-time laws: |s| / |s'| -> 0 as s -> 0. Asymptotic ones keep it near 1/slope,
    // so it must also have shrunk far below its value at s0.
    const double rate = std::abs(f(s));
    if (rate < kPrecise)
      return tail(s, t1, step + 1,
                  fmt::format("below |s| = {:.3g} (where the rate |s'| = {:.3g} is subnormal)",
                              std::abs(s), rate));
    const double time_left = std::abs(s) / rate;
    const bool far_below_start = time_left < 1e-6 * first_time_left;
    if (time_left < 1e-12 * t1 && far_below_start) return reached(t1 + time_left, step + 1, t_max);
    // A subnormal s at a normal rate that one step would have carried past 0, still on its
    // side: the steps can no longer move s (no relative precision is left; BRL from s0 =
    // 1e-300 stalled 3 subnormals above 0 at t = 2e-151 s, 4e-163 s short). What is left of
    // the time is |s| / |s'| < DBL_MIN / |s'|.
    if (std::abs(s) < std::numeric_limits<double>::min() &&
        rate >= std::numeric_limits<double>::min() && rate * (t1 - t0) >= std::abs(s) &&
        far_below_start)
      return reached(t1 + time_left, step + 1, t_max);
  }
  if (stepper.current_time() >= t_max)
    return NumericReaching{ReachStatus::kNotReached, t_max, step, {}};
  return NumericReaching{ReachStatus::kGaveUp, stepper.current_time(), step,
                         fmt::format("integration gave up after {} steps (at t = {:.9g} s)", step,
                                     stepper.current_time())};
}

std::optional<double> numeric_reaching_time(const sim::LawConfig& law, double s0, double t_max) {
  const NumericReaching r = numeric_reaching(law, s0, t_max);
  if (r.status == NumericReaching::Status::kReached) return r.seconds;
  return std::nullopt;
}

ReachingRow reaching_row(const std::string& name, const sim::LawConfig& law, double s0,
                         double t_max) {
  const auto analytic = sim::reaching_time(law, s0);
  ReachingRow row{name, sim::config_key(law), analytic.kind, analytic.seconds, std::nullopt};
  row.horizon = analytic.kind == ReachKind::kFinite ? 10.0 * analytic.seconds + 1.0 : t_max;
  const NumericReaching numeric = numeric_reaching(law, s0, row.horizon);
  switch (numeric.status) {
    case NumericReaching::Status::kReached:
      row.numeric = numeric.seconds;
      break;
    case NumericReaching::Status::kNotReached:
      break;
    case NumericReaching::Status::kGaveUp:
      row.gave_up_after = numeric.steps;
      row.refused = numeric.reason;
      break;
    case NumericReaching::Status::kRefused:
      row.refused = numeric.reason;
      break;
  }
  if (analytic.kind == ReachKind::kAsymptotic && row.numeric && s0 != 0.0) {
    row.rounded_to_zero = row.numeric;
    row.numeric.reset();
  }
  // Two independent computations of one number: a difference beyond kReachingAgreement, or
  // a finite closed form the integration did not reach (without giving up or refusing), is
  // said, not left for the reader to spot.
  if (analytic.kind == ReachKind::kFinite && row.refused.empty()) {
    if (analytic.seconds < std::numeric_limits<double>::min()) {
      // The closed form itself underflowed (|s0| / eps below DBL_MIN): nothing to compare.
    } else if (row.numeric) {
      const double rel = std::abs(*row.numeric - analytic.seconds) / analytic.seconds;
      if (!(rel <= kReachingAgreement)) row.disagreement = rel;
    } else {
      row.disagreement = 1.0;
    }
  }
  return row;
}

std::string numeric_text(const ReachingRow& row) {
  std::string text;
  if (row.numeric)
    text = fmt::format("{:.9f}", *row.numeric);
  else if (!row.refused.empty())
    text = row.gave_up_after ? row.refused : "refused: " + row.refused;
  else if (row.rounded_to_zero)
    text = fmt::format("not reached (s rounded to 0 at {:.9g} s; the law is asymptotic)",
                       *row.rounded_to_zero);
  else
    text = fmt::format("not reached within {:.9g} s", row.horizon);
  if (row.disagreement)
    text += fmt::format(", disagrees with the closed form by {:.3g} %", 100.0 * *row.disagreement);
  return text;
}

}  // namespace adrcsm::run
