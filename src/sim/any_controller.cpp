#include "any_controller.hpp"

namespace adrcsm::sim {
namespace {

template <class Law, class Obs>
class Model final : public AnyController {
 public:
  Model(const ControllerParams<double>& p, const Law& law, const Obs& obs) : ctl_(p, law, obs) {}
  double update(const Reference<double>& r, const Measurement<double>& m, double dt) override {
    return ctl_.update(r, m, dt);
  }
  Update update_sample(const Reference<double>& r, const Measurement<double>& m,
                       double dt) override {
    const double u = ctl_.update(r, m, dt);
    return {u, ctl_.state().e3_hat, ctl_.faults()};
  }
  const ControllerState<double>& state() const override { return ctl_.state(); }
  const ControllerParams<double>& params() const override { return ctl_.params(); }
  unsigned faults() const override { return ctl_.faults(); }
  void reset() override { ctl_.reset(); }
  double law(double s) const override { return ctl_.law()(s); }
  bool needs_rate() const override { return !Obs::kEstimatesRate; }
  bool reads_model_e3() const override { return std::is_same_v<Obs, ModelObserver<double>>; }

  std::size_t observer_states() const override { return Obs::kStates; }
  void get_observer_state(std::span<double> out) const override {
    const auto x = ctl_.observer().state();
    for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i];
  }
  void set_observer_state(std::span<const double> in) override {
    typename Obs::State x{};
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = in[i];
    ctl_.observer().set_state(x);
  }
  void start_observer(const ObserverSignals<double>& sig) override { ctl_.observer().start(sig); }
  void observer_rates(const ObserverSignals<double>& sig, double u,
                      std::span<double> out) const override {
    const auto d = ctl_.observer().rates(sig, u);
    for (std::size_t i = 0; i < d.size(); ++i) out[i] = d[i];
  }
  Evaluation evaluate(const Reference<double>& r, const Measurement<double>& m) override {
    const auto ev = ctl_.evaluate(r, m);
    return {ev.signals, ev.state, ev.fault};
  }

 private:
  SlidingModeController<Law, Obs> ctl_;
};

template <class P>
struct LawOf;
template <>
struct LawOf<CrlParams<double>> {
  using type = Crl<double>;
};
template <>
struct LawOf<PrlParams<double>> {
  using type = Prl<double>;
};
template <>
struct LawOf<ErlParams<double>> {
  using type = Erl<double>;
};
template <>
struct LawOf<SprlParams<double>> {
  using type = Sprl<double>;
};
template <>
struct LawOf<DhrlParams<double>> {
  using type = Dhrl<double>;
};
template <>
struct LawOf<BrlParams<double>> {
  using type = Brl<double>;
};

template <class C>
auto make_observer(const C& c) {
  if constexpr (std::is_same_v<C, NoObserverConfig>) return NoObserver<double>{};
  if constexpr (std::is_same_v<C, ModelObserverConfig>) return ModelObserver<double>{};
  if constexpr (std::is_same_v<C, ResoParams<double>>) return Reso<double>(c);
  if constexpr (std::is_same_v<C, UsdeParams<double>>) return Usde<double>(c);
  if constexpr (std::is_same_v<C, LesoParams<double>>) return Leso<double>(c);
}

}  // namespace

std::function<double(double)> law_function(const LawConfig& law) {
  return std::visit(
      [](const auto& p) -> std::function<double(double)> {
        using Law = typename LawOf<std::decay_t<decltype(p)>>::type;
        return [l = Law(p)](double s) { return l(s); };
      },
      law);
}

ReachingTime<double> reaching_time(const LawConfig& law, double s0) {
  return std::visit(
      [s0](const auto& p) {
        using Law = typename LawOf<std::decay_t<decltype(p)>>::type;
        return Law(p).reaching_time(s0);
      },
      law);
}

std::string law_type(const LawConfig& law) {
  static const char* names[] = {"crl", "prl", "erl", "sprl", "dhrl", "brl"};
  return names[law.index()];
}

std::string observer_type(const ObserverConfig& observer) {
  static const char* names[] = {"none", "model", "reso", "usde", "leso"};
  return names[observer.index()];
}

std::unique_ptr<AnyController> make_controller(const ControllerParams<double>& params,
                                               const LawConfig& law,
                                               const ObserverConfig& observer) {
  return std::visit(
      [&](const auto& lp, const auto& oc) -> std::unique_ptr<AnyController> {
        using Law = typename LawOf<std::decay_t<decltype(lp)>>::type;
        auto obs = make_observer(oc);
        return std::make_unique<Model<Law, decltype(obs)>>(params, Law(lp), obs);
      },
      law, observer);
}

}  // namespace adrcsm::sim
