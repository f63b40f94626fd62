// adrcsm Python module (adrcsm._core): the reaching laws, the observers, the controller and
// the simulator, from the same core and simulator as the command. Every class is made from
// the descriptor lists (AllLaws, AllObservers), so a new law or observer appears here
// without an edit. docs/python.md.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "adrcsm/adrcsm.hpp"
#include "bindings.hpp"
#include "params.hpp"
#include "run/run.hpp"
#include "scenario/reader.hpp"
#include "sim/any_controller.hpp"

namespace adrcsm::python {
namespace {

// --- Laws ------------------------------------------------------------------------------

/// law(s) on a number (a float back) or on an array-like: a numpy array of any shape and
/// dtype, a list, a tuple, anything numpy turns into an array of numbers (an array of the
/// same shape back, computed in C++ without the GIL). A 0-d array is a number.
template <class L>
py::object call_law(const L& law, const py::object& s) {
  const bool number = (py::isinstance<py::float_>(s) || py::isinstance<py::int_>(s)) &&
                      !py::isinstance<py::bool_>(s);
  if (number) {
    try {
      return py::float_(law(s.cast<double>()));
    } catch (const py::cast_error&) {
      throw py::type_error("s: " + std::string(py::repr(s)) + " does not fit a double");
    }
  }
  if (py::isinstance<py::str>(s) || py::isinstance<py::bytes>(s) || s.is_none() ||
      py::isinstance<py::bool_>(s))
    throw py::type_error("s must be a number or an array of numbers, not " +
                         std::string(py::str(s.get_type().attr("__name__"))));
  py::array_t<double, py::array::c_style | py::array::forcecast> in;
  try {
    in = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(s);
  } catch (const py::error_already_set&) {
    in = {};
  }
  if (!in || py::array(in).dtype().kind() == 'O')
    throw py::type_error("s must be a number or an array of numbers, not " +
                         std::string(py::str(s.get_type().attr("__name__"))));
  if (in.ndim() == 0) return py::float_(law(*in.data()));
  py::array_t<double> out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
  const double* x = in.data();
  double* y = out.mutable_data();
  const py::ssize_t n = in.size();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) y[i] = law(x[i]);
  }
  return out;
}

template <class L>
void bind_law(py::module_& m, py::list& all) {
  using P = typename L::Params;
  const std::string name = class_name_of(Describe<P>::kOwner);
  py::class_<L> cls(m, name.c_str(), params_doc<P>(name).c_str());
  cls.def(py::init(
              [name](const py::kwargs& kw) { return L(params_from_kwargs<P>(kw, name.c_str())); }))
      .def("__call__", &call_law<L>, py::arg("s"),
           "s' = law(s): a float for a float, an array of the same shape for an array")
      .def(
          "reaching_time",
          [](const L& law, double s0) -> py::object {
            if (!std::isfinite(s0)) throw py::value_error("s0 must be finite");
            const ReachingTime<double> r = law.reaching_time(s0);
            if (r.kind == ReachKind::kAsymptotic) return py::none();
            return py::float_(r.seconds);  // NaN: finite, no closed form
          },
          py::arg("s0"),
          "Closed-form time for s' = law(s) to reach 0 from s0 [s]; None for an asymptotic "
          "law, nan where the law has no closed form for these parameters")
      .def(
          "reaching_kind",
          [](const L& law, double s0) {
            if (!std::isfinite(s0)) throw py::value_error("s0 must be finite");
            return reach_kind_key(law.reaching_time(s0).kind);
          },
          py::arg("s0"), "'finite', 'asymptotic' or 'no-closed-form'")
      .def_property_readonly("params", [](const L& law) { return params_dict(law.params()); })
      .def("__repr__", [name](const L& law) { return params_repr(name, law.params()); })
      .def_property_readonly_static("key", [](const py::object&) { return Describe<P>::kKey; });
  add_field_properties<P>(cls, [](const L& law) -> const P& { return law.params(); });
  all.append(cls);
}

template <class... L>
void bind_laws(py::module_& m, TypeList<L...>) {
  py::list all;
  (bind_law<L>(m, all), ...);
  m.attr("LAWS") = py::tuple(all);
}

// --- Observers: parameter holders the controller is built from ------------------------------

template <class O>
void bind_observer(py::module_& m, py::list& all) {
  using P = typename O::Params;
  const std::string name = class_name_of(Describe<P>::kOwner);
  py::class_<P> cls(m, name.c_str(), params_doc<P>(name).c_str());
  cls.def(
         py::init([name](const py::kwargs& kw) { return params_from_kwargs<P>(kw, name.c_str()); }))
      .def_property_readonly("params", [](const P& p) { return params_dict(p); })
      .def("__repr__", [name](const P& p) { return params_repr(name, p); })
      .def_property_readonly_static("key", [](const py::object&) { return Describe<P>::kKey; })
      .def_property_readonly_static("states", [](const py::object&) { return O::kStates; })
      .def_property_readonly_static("estimates_rate",
                                    [](const py::object&) { return O::kEstimatesRate; })
      .def(
          "max_stable_step",
          [](const P& p) { return sim::observer_max_stable_step(sim::ObserverConfig(p)); },
          "Largest sample time its discrete step is stable at [s] (inf: any)");
  add_field_properties<P>(cls, [](const P& p) -> const P& { return p; });
  all.append(cls);
}

template <class... O>
void bind_observers(py::module_& m, TypeList<O...>) {
  py::list all;
  (bind_observer<O>(m, all), ...);
  m.attr("OBSERVERS") = py::tuple(all);
}

// --- The controller ------------------------------------------------------------------

template <class... L>
sim::LawConfig law_config(const py::handle& h, TypeList<L...>) {
  std::optional<sim::LawConfig> out;
  with_first_type(
      TypeList<L...>{}, [&]<class T>(std::type_identity<T>) { return py::isinstance<T>(h); },
      [&]<class T>(std::type_identity<T>) { out = h.cast<const T&>().params(); });
  if (!out)
    throw py::type_error("law must be one of adrcsm.LAWS (e.g. adrcsm.Brl(epsilon=30, a=0.5))");
  return *out;
}

template <class... O>
sim::ObserverConfig observer_config(const py::handle& h, TypeList<O...>) {
  std::optional<sim::ObserverConfig> out;
  with_first_type(
      TypeList<O...>{},
      [&]<class T>(std::type_identity<T>) { return py::isinstance<typename T::Params>(h); },
      [&]<class T>(std::type_identity<T>) { out = h.cast<const typename T::Params&>(); });
  if (!out) throw py::type_error("observer must be one of adrcsm.OBSERVERS (e.g. adrcsm.Reso())");
  return *out;
}

class Controller {
 public:
  Controller(const py::kwargs& kwargs) {
    py::kwargs rest, sampled_kwargs;
    py::object law = py::none(), observer = py::none();
    for (const auto& item : kwargs) {
      const std::string key = py::str(item.first);
      if (key == "law")
        law = py::reinterpret_borrow<py::object>(item.second);
      else if (key == "observer")
        observer = py::reinterpret_borrow<py::object>(item.second);
      else if (key == "sampled_safe") {
        if (!py::isinstance<py::bool_>(item.second))
          throw py::type_error("SlidingModeController: sampled_safe must be True or False");
        sampled_.safe = item.second.cast<bool>();
      } else if (key == "kappa" || key == "layer" || key == "discretization") {
        if (!item.second.is_none()) sampled_kwargs[item.first] = item.second;  // None: not given
      } else
        rest[item.first] = item.second;
    }
    if (law.is_none())
      throw py::type_error("SlidingModeController() missing required keyword argument 'law'");
    if (observer.is_none())
      throw py::type_error("SlidingModeController() missing required keyword argument 'observer'");
    params_ = params_from_kwargs<ControllerParams<double>>(rest, "SlidingModeController");
    // The law's sampled form as a scenario's law table gives it: kappa and layer belong to
    // the cap, and where the cap is on, the rule fills what is not given (kappa = 5 c1; the
    // layer inf beside kappa, else 0: no sensor is known here, give the layer for yours).
    const bool safe = sampled_.safe;
    sampled_ = params_from_kwargs<SampledParams<double>>(sampled_kwargs, "SlidingModeController");
    sampled_.safe = safe;
    const bool kappa = sampled_kwargs.contains("kappa"), layer = sampled_kwargs.contains("layer");
    if ((kappa || layer) && !safe)
      throw py::value_error(std::string("SlidingModeController: ") + (kappa ? "kappa" : "layer") +
                            " belongs to the sampled-safe cap: pass sampled_safe=True with it");
    if (safe && sampled_.discretization == LawDiscretization::kImplicit)
      throw py::value_error(
          "SlidingModeController: choose one: sampled_safe=True (the cap) or "
          "discretization='implicit', which never crosses the surface by itself");
    sampled_ = with_recommended_cap(sampled_, kappa, layer, params_.c1, SensorNoise<double>{});
    law_ = law_config(law, AllLaws<double>{});
    observer_ = observer_config(observer, AllObservers<double>{});
    law_object_ = law;
    observer_object_ = observer;
    try {
      ctl_ = sim::make_controller(params_, law_, observer_, sampled_);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }

  double update(double xd, double xd_dot, double xd_ddot, double y, double y_dot, double dt,
                double e3_model) {
    return ctl_->update({xd, xd_dot, xd_ddot}, {y, y_dot, e3_model}, dt);
  }
  unsigned faults() const { return ctl_->faults(); }
  void reset() { ctl_->reset(); }
  py::dict state() const {
    const ControllerState<double>& s = ctl_->state();
    py::dict d;
    d["e1"] = s.e1;
    d["e2"] = s.e2;
    d["s"] = s.s;
    d["e3_hat"] = s.e3_hat;
    d["u_unsaturated"] = s.u_unsaturated;
    d["u"] = s.u;
    return d;
  }
  const ControllerParams<double>& params() const { return params_; }
  const py::object& law() const { return law_object_; }
  const py::object& observer() const { return observer_object_; }
  bool sampled_safe() const { return sampled_.safe; }
  const SampledParams<double>& sampled() const { return sampled_; }
  bool needs_rate() const { return ctl_->needs_rate(); }

 private:
  ControllerParams<double> params_;
  sim::LawConfig law_;
  sim::ObserverConfig observer_;
  py::object law_object_, observer_object_;
  SampledParams<double> sampled_;
  std::unique_ptr<sim::AnyController> ctl_;
};

// ", kappa=50.0, layer=0.01" where the cap has a slope limit, ", discretization='implicit'".
std::string sampled_repr(const SampledParams<double>& s) {
  std::string out;
  if (s.discretization == LawDiscretization::kImplicit) out += ", discretization='implicit'";
  if (s.safe && std::isfinite(s.kappa) && s.layer > 0.0) {
    out += ", kappa=" + std::string(py::repr(py::float_(s.kappa)));
    out += ", layer=" + std::string(py::repr(py::float_(s.layer)));
  }
  return out;
}

void bind_controller(py::module_& m) {
  using P = ControllerParams<double>;
  py::class_<Controller> cls(
      m, "SlidingModeController",
      ("SlidingModeController(c1, b0=1.0, u_max=inf, law=..., observer=..., sampled_safe=False, "
       "kappa=None, layer=None, discretization='explicit'): the modified ADRC-SM controller, " +
       std::string(Describe<P>::kDoc) +
       ".\n\nlaw: one of adrcsm.LAWS; observer: one of adrcsm.OBSERVERS; sampled_safe: cap the "
       "law so that one sample cannot carry s across the surface; kappa [1/s]: the cap's slope "
       "limit within the layer (default 5 c1 where layer is given); layer [unit of s]: its "
       "half-width (default inf where kappa is given, else 0, the deadbeat cap; no sensor is "
       "known here: give the layer of yours, docs/maths.md); discretization: 'explicit' or "
       "'implicit' (the backward-Euler step, without sampled_safe).\n\n" +
       params_doc<P>("SlidingModeController"))
          .c_str());
  cls.def(py::init<const py::kwargs&>())
      .def("update", &Controller::update, py::arg("xd"), py::arg("xd_dot"), py::arg("xd_ddot"),
           py::arg("y"), py::arg("y_dot") = std::numeric_limits<double>::quiet_NaN(), py::arg("dt"),
           py::arg("e3_model") = std::numeric_limits<double>::quiet_NaN(),
           "One sample: the command u for the reference (xd, xd', xd'') and the measurement "
           "(y, y' = x2 + g; y' is ignored by LESO, e3_model read by ModelObserver only), "
           "then the observer steps over dt [s], the period u is held. A bad input holds the "
           "last command and sets a fault bit (faults).")
      .def_property_readonly("faults", &Controller::faults,
                             "Fault bits (FAULT_*), sticky until reset()")
      .def("reset", &Controller::reset, "Every state back to its initial value; faults cleared")
      .def_property_readonly("state", &Controller::state,
                             "The last good sample's e1, e2, s, e3_hat, u_unsaturated, u")
      .def_property_readonly("law", &Controller::law)
      .def_property_readonly("observer", &Controller::observer)
      .def_property_readonly("sampled_safe", &Controller::sampled_safe)
      .def_property_readonly(
          "kappa", [](const Controller& c) { return c.sampled().kappa; },
          "The cap's slope limit [1/s] (inf: deadbeat)")
      .def_property_readonly(
          "layer", [](const Controller& c) { return c.sampled().layer; },
          "The half-width of the layer the slope limit acts in (0: deadbeat, inf: everywhere)")
      .def_property_readonly(
          "discretization",
          [](const Controller& c) {
            return std::string(c.sampled().discretization == LawDiscretization::kImplicit
                                   ? "implicit"
                                   : "explicit");
          },
          "'explicit' (law(s[k])) or 'implicit' (the backward-Euler step)")
      .def_property_readonly("needs_rate", &Controller::needs_rate,
                             "Whether update() reads y_dot (False for output-only observers)")
      .def("__repr__", [](const Controller& c) {
        return "SlidingModeController(c1=" + std::string(py::repr(py::float_(c.params().c1))) +
               ", b0=" + std::string(py::repr(py::float_(c.params().b0))) +
               ", u_max=" + std::string(py::repr(py::float_(c.params().u_max))) +
               ", law=" + std::string(py::repr(c.law())) +
               ", observer=" + std::string(py::repr(c.observer())) +
               (c.sampled_safe() ? ", sampled_safe=True" : "") + sampled_repr(c.sampled()) + ")";
      });
  add_field_properties<P>(cls, [](const Controller& c) -> const P& { return c.params(); });
  m.attr("FAULT_MEASUREMENT") = static_cast<unsigned>(kFaultMeasurement);
  m.attr("FAULT_REFERENCE") = static_cast<unsigned>(kFaultReference);
  m.attr("FAULT_SAMPLE_TIME") = static_cast<unsigned>(kFaultSampleTime);
  m.attr("FAULT_ESTIMATE") = static_cast<unsigned>(kFaultEstimate);
  m.attr("FAULT_OBSERVER_RESTART") = static_cast<unsigned>(kFaultObserverRestart);
}

}  // namespace

void init_module(py::module_& m) {
  m.doc() = "adrcsm: ADRC with sliding modes and the brachistochrone reaching law";
  bind_laws(m, AllLaws<double>{});
  bind_observers(m, AllObservers<double>{});
  bind_controller(m);
  m.def("brl_constant", &brl_constant, "Theorem 1's C = int_0^pi sin(u) / (sin(u) - u + pi) du");
  m.def(
      "numeric_reaching_time",
      [](const py::object& law, double s0, double t_max) -> py::object {
        const sim::LawConfig config = law_config(law, AllLaws<double>{});
        // The domain of `adrcsm reaching-time --s0`, and its message.
        if (!in_domain(s0, Domain::kZeroOrNormal))
          throw py::value_error("numeric_reaching_time: s0 = " + scenario::number_text(s0) +
                                " is outside the allowed range " +
                                domain_text(Domain::kZeroOrNormal));
        if (!in_domain(t_max, Domain::kPositiveOrInf))
          throw py::value_error("numeric_reaching_time: t_max = " + scenario::number_text(t_max) +
                                " is outside the allowed range " +
                                domain_text(Domain::kPositiveOrInf));
        run::NumericReaching r;
        {
          py::gil_scoped_release release;
          r = run::numeric_reaching(config, s0, t_max);
        }
        using Status = run::NumericReaching::Status;
        switch (r.status) {
          case Status::kReached:
            return py::float_(r.seconds);
          case Status::kNotReached:
            return py::none();
          case Status::kGaveUp:  // no finding about the law
            throw std::runtime_error("numeric_reaching_time: " + r.reason);
          case Status::kRefused:
            break;
        }
        throw py::value_error("numeric_reaching_time: refused: " + r.reason);
      },
      py::arg("law"), py::arg("s0"), py::arg("t_max") = 100.0,
      "First time s' = law(s) from s0 reaches 0, integrated numerically (adaptive "
      "Dormand-Prince, the crossing bisected); None if s does not reach 0 before t_max.\n\n"
      "s0: 0 or a finite normal number (adrcsm reaching-time --s0's range); t_max: (0, inf]. "
      "ValueError for an s0 or t_max outside those and, with the reason, where the "
      "integration is refused (\"refused: ...\", e.g. s0 / s' overflows); RuntimeError where it "
      "gives up (\"integration gave up after N steps ...\"). Neither is a finding about the "
      "law.");
  bind_simulator(m);
}

}  // namespace adrcsm::python

PYBIND11_MODULE(_core, m) { adrcsm::python::init_module(m); }
