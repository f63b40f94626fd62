// adrcsm C API (include/adrcsm/adrcsm.h): the core's controller behind C functions.
//
// A controller is one alternative of a variant over every law (in its sampled form)
// and every observer of AllLaws x AllObservers, built in place in the caller's storage.
// Parameters are read through the descriptors (Describe<P>::kFields), so a new law or
// observer is reachable from C without an edit here. Nothing allocates, nothing throws:
// every parameter is validated before a core constructor sees it, and messages are
// formatted into the caller's buffer. Only the adrcsm_* functions are exported from the
// shared library (hidden visibility), so its copies of the core's templates, compiled
// without exceptions, never stand in for a C++ program's own.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>
#include <variant>

#include "adrcsm/adrcsm.h"
#include "adrcsm/adrcsm.hpp"
#include "message.hpp"

namespace {

using namespace adrcsm;
using adrcsm::c_api::Message;

template <class L, class O>
using Ctl = SlidingModeController<SampledSafe<L>, O>;

// Every law (in its sampled form) with every observer.
using AnyCtl = VariantOf<ProductT<Ctl, AllLaws<double>, AllObservers<double>>>::type;

const adrcsm_param* find(const char* name, const adrcsm_param* given, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (given[i].name && std::strcmp(given[i].name, name) == 0) return &given[i];
  return nullptr;
}

/// Whether `name` is a field of P.
template <class P>
bool has_field(const char* name) {
  bool known = false;
  for_each_field<P>(
      [&](const auto& f) { known = known || (name && std::strcmp(name, f.name) == 0); });
  return known;
}

/// P from the given parameters, the rest at their defaults; false with the message set.
/// Parameters of Beside (a law's sampled form beside the law, or the law beside it) are
/// left to their own read.
template <class P, class Beside = void>
bool read_params(P& p, const adrcsm_param* given, std::size_t n, Message& msg) {
  constexpr bool kBeside = !std::is_void_v<Beside>;
  const char* owner = Describe<P>::kOwner;
  if (n > 0 && !given) {
    msg.set("%s: %zu parameters given but the array is NULL", owner, n);
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    bool beside = false;
    if constexpr (kBeside) beside = has_field<Beside>(given[i].name);
    if (!has_field<P>(given[i].name) && !beside) {
      if (kBeside && given[i].name && std::strcmp(given[i].name, "sampled_safe") == 0) {
        msg.set(
            "%s: sampled_safe is the config's (adrcsm_config.sampled_safe), not a law "
            "parameter",
            owner);
        return false;
      }
      msg.set("%s: no parameter '%s'; its parameters are: ", owner,
              given[i].name ? given[i].name : "(null)");
      msg.append_fields<P>();
      if constexpr (kBeside) {
        msg.append("; its sampled form's: ");
        msg.append_fields<Beside>();
      }
      return false;
    }
    if (find(given[i].name, given, i)) {
      msg.set("%s: %s is given twice", owner, given[i].name);
      return false;
    }
  }
  bool ok = true;
  for_each_field<P>([&](const auto& f) {
    if (!ok) return;
    using Field = std::decay_t<decltype(f)>;
    const adrcsm_param* g = find(f.name, given, n);
    if constexpr (kIsNumberField<Field>) {
      if (!g) {
        if (f.required) {
          msg.set("%s: %s is required", owner, f.name);
          ok = false;
        }
        return;
      }
      if (g->text) {
        msg.set("%s: %s is a number: give it as value, with text NULL", owner, f.name);
        ok = false;
        return;
      }
      p.*(f.member) = static_cast<typename Field::Value>(g->value);
    } else {
      if (!g) return;
      const auto* c = g->text ? f.find(g->text) : nullptr;
      if (!c) {
        msg.set("%s: %s = '%s' is not one of", owner, f.name, g->text ? g->text : "(null)");
        bool first = true;
        for (const auto& choice : f.choices) {
          msg.append("%s '%s'", first ? "" : ",", choice.text);
          first = false;
        }
        ok = false;
        return;
      }
      p.*(f.member) = c->value;
    }
  });
  if (!ok) return false;
  if (const ParamError e = p.validate()) {
    // The core's to_string(e), formatted without allocating.
    msg.set("%s: %s = %.17g is outside the allowed range %s", e.owner, e.name, e.value, e.allowed);
    return false;
  }
  return true;
}

/// The law's sampled form: sampled_safe from the config, kappa, layer and discretization
/// from the law's parameters, and the rule of a scenario where the cap is on and kappa or
/// the layer is not given (with_recommended_cap: kappa = 5 c1; the layer inf beside a
/// given kappa, else 0, the deadbeat cap: the C API knows no sensor). False with the
/// message set for kappa or layer without the cap, and for the cap with the implicit step.
template <class LawParams>
bool read_sampled(SampledParams<double>& sampled, const LawParams&, const adrcsm_config* config,
                  Message& msg) {
  const char* law = Describe<LawParams>::kOwner;
  sampled.safe = false;  // the cap and the implicit step are refused together below
  if (!read_params<SampledParams<double>, LawParams>(sampled, config->law_params,
                                                     config->law_param_count, msg))
    return false;
  sampled.safe = config->sampled_safe != 0;
  if (sampled.safe && sampled.discretization == LawDiscretization::kImplicit) {
    msg.set(
        "%s: choose one: sampled_safe (the cap) or discretization = implicit, which never "
        "crosses the surface by itself",
        law);
    return false;
  }
  const bool kappa = find("kappa", config->law_params, config->law_param_count) != nullptr;
  const bool layer = find("layer", config->law_params, config->law_param_count) != nullptr;
  if ((kappa || layer) && !sampled.safe) {
    msg.set("%s: %s belongs to the sampled-safe cap: set sampled_safe with it", law,
            kappa ? "kappa" : "layer");
    return false;
  }
  sampled = with_recommended_cap(sampled, kappa, layer, config->c1, SensorNoise<double>{});
  return true;
}

/// The key of type i of List, or NULL past its end.
template <class... Ts>
const char* key_at(std::size_t i, TypeList<Ts...>) {
  static constexpr const char* kKeys[] = {Describe<typename Ts::Params>::kKey...};
  return i < sizeof...(Ts) ? kKeys[i] : nullptr;
}

/// Appends the keys of the types of a TypeList, comma-separated.
template <class List>
void append_keys(Message& msg, List list) {
  for (std::size_t i = 0; const char* key = key_at(i, list); ++i)
    msg.append(i ? ", %s" : "%s", key);
}

}  // namespace

// The storage: a tag word, then the controller. Init writes kLive into the tag with the
// controller it builds in `body`, destroy (and a failed init) clears it, and every other
// function refuses storage without it, so zeroed or garbage storage never runs as whatever
// its bytes decode to. The tag is a constant, not the address: a controller copied byte for
// byte (a Simulink DWork restored) stays one. The variant lives in a byte array so that the
// struct is standard layout and the tag its first word.
struct adrcsm_controller {
  std::uint64_t tag;
  alignas(AnyCtl) unsigned char body[sizeof(AnyCtl)];
};

namespace {

constexpr std::uint64_t kLive = 0x61647263736d4c56;  // "adrcsmLV"

/// True when ctl is storage a successful init filled and destroy has not ended. The tag is
/// read as bytes: storage init never filled holds no object to read a member of.
bool live(const adrcsm_controller* ctl) {
  if (!ctl || reinterpret_cast<std::uintptr_t>(ctl) % alignof(adrcsm_controller) != 0) return false;
  std::uint64_t tag;
  std::memcpy(&tag, ctl, sizeof tag);
  return tag == kLive;
}

/// Makes storage (at least a controller's size, aligned) not a controller.
void clear_tag(void* storage) {
  const std::uint64_t none = 0;
  std::memcpy(storage, &none, sizeof none);
}

AnyCtl& any(adrcsm_controller* ctl) { return *std::launder(reinterpret_cast<AnyCtl*>(ctl->body)); }
const AnyCtl& any(const adrcsm_controller* ctl) {
  return *std::launder(reinterpret_cast<const AnyCtl*>(ctl->body));
}

}  // namespace

static_assert(sizeof(adrcsm_controller) <= ADRCSM_CONTROLLER_STORAGE,
              "ADRCSM_CONTROLLER_STORAGE in adrcsm.h is smaller than the largest controller");
static_assert(alignof(adrcsm_controller) <= alignof(double),
              "adrcsm.h promises double alignment is enough");
static_assert(offsetof(adrcsm_controller, tag) == 0, "the tag is the storage's first word");
static_assert(std::is_standard_layout_v<adrcsm_controller> && std::is_trivially_copyable_v<AnyCtl>,
              "adrcsm.h promises a copy of the storage's bytes is the same controller");
static_assert((ADRCSM_FAULT_NOT_INITIALIZED &
               (kFaultMeasurement | kFaultReference | kFaultSampleTime | kFaultEstimate |
                kFaultObserverRestart)) == 0,
              "ADRCSM_FAULT_NOT_INITIALIZED is none of the core's fault bits");
static_assert(unsigned{ADRCSM_FAULT_MEASUREMENT} == unsigned{kFaultMeasurement} &&
                  unsigned{ADRCSM_FAULT_REFERENCE} == unsigned{kFaultReference} &&
                  unsigned{ADRCSM_FAULT_SAMPLE_TIME} == unsigned{kFaultSampleTime} &&
                  unsigned{ADRCSM_FAULT_ESTIMATE} == unsigned{kFaultEstimate} &&
                  unsigned{ADRCSM_FAULT_OBSERVER_RESTART} == unsigned{kFaultObserverRestart},
              "adrcsm.h's fault bits are the core's");

extern "C" {

adrcsm_config adrcsm_config_default(void) {
  adrcsm_config c;
  std::memset(&c, 0, sizeof c);
  c.c1 = std::numeric_limits<double>::quiet_NaN();
  c.b0 = 1.0;
  c.u_max = std::numeric_limits<double>::infinity();
  return c;
}

const char* adrcsm_law_key(size_t i) { return key_at(i, AllLaws<double>{}); }
const char* adrcsm_observer_key(size_t i) { return key_at(i, AllObservers<double>{}); }

size_t adrcsm_controller_size(void) { return sizeof(adrcsm_controller); }

adrcsm_controller* adrcsm_controller_init(void* storage, size_t storage_len,
                                          const adrcsm_config* config, char* err, size_t err_len) {
  Message msg(err, err_len);
  if (!storage || !config) {
    msg.set("adrcsm_controller_init: %s is NULL", storage ? "config" : "storage");
    return nullptr;
  }
  if (storage_len < sizeof(adrcsm_controller)) {
    msg.set(
        "adrcsm_controller_init: storage of %zu bytes, a controller needs %zu "
        "(adrcsm_controller_size())",
        storage_len, sizeof(adrcsm_controller));
    return nullptr;
  }
  if (reinterpret_cast<std::uintptr_t>(storage) % alignof(adrcsm_controller) != 0) {
    msg.set("adrcsm_controller_init: storage is not aligned to %zu bytes",
            alignof(adrcsm_controller));
    return nullptr;
  }
  // Until it succeeds the storage is no controller (a failed init leaves none behind).
  clear_tag(storage);
  ControllerParams<double> cp;
  cp.c1 = config->c1;
  cp.b0 = config->b0;
  cp.u_max = config->u_max;
  if (const ParamError e = cp.validate()) {
    msg.set("%s: %s = %.17g is outside the allowed range %s", e.owner, e.name, e.value, e.allowed);
    return nullptr;
  }
  adrcsm_controller* out = nullptr;
  bool failed = false;
  const bool law_known =
      with_key(config->law ? config->law : "", AllLaws<double>{}, [&](auto law_type) {
        using L = typename decltype(law_type)::type;
        typename L::Params lp{};
        SampledParams<double> sampled{.safe = config->sampled_safe != 0};
        if (!read_params<typename L::Params, SampledParams<double>>(lp, config->law_params,
                                                                    config->law_param_count, msg) ||
            !read_sampled(sampled, lp, config, msg)) {
          failed = true;
          return;
        }
        const bool obs_known = with_key(
            config->observer ? config->observer : "", AllObservers<double>{}, [&](auto obs_type) {
              using O = typename decltype(obs_type)::type;
              typename O::Params op{};
              if (!read_params(op, config->observer_params, config->observer_param_count, msg)) {
                failed = true;
                return;
              }
              auto* c = new (storage) adrcsm_controller;
              new (c->body)
                  AnyCtl(std::in_place_type<Ctl<L, O>>, cp, SampledSafe<L>(L(lp), sampled), O(op));
              c->tag = kLive;
              out = c;
            });
        if (!obs_known && !failed) {
          msg.set("no observer '%s'; the observers are: ",
                  config->observer ? config->observer : "(null)");
          append_keys(msg, AllObservers<double>{});
          failed = true;
        }
      });
  if (!law_known) {
    msg.set("no law '%s'; the laws are: ", config->law ? config->law : "(null)");
    append_keys(msg, AllLaws<double>{});
    return nullptr;
  }
  return failed ? nullptr : out;
}

double adrcsm_controller_update(adrcsm_controller* ctl, double xd, double xd_dot, double xd_ddot,
                                double y, double y_dot, double e3_model, double dt) {
  if (!live(ctl)) return std::numeric_limits<double>::quiet_NaN();
  return std::visit(
      [&](auto& c) {
        return c.update({xd, xd_dot, xd_ddot}, {y, y_dot, e3_model}, dt);
      },
      any(ctl));
}

unsigned adrcsm_controller_faults(const adrcsm_controller* ctl) {
  if (!live(ctl)) return ADRCSM_FAULT_NOT_INITIALIZED;
  return std::visit([](const auto& c) { return c.faults(); }, any(ctl));
}

void adrcsm_controller_clear_faults(adrcsm_controller* ctl) {
  if (!live(ctl)) return;
  std::visit([](auto& c) { c.clear_faults(); }, any(ctl));
}

void adrcsm_controller_reset(adrcsm_controller* ctl) {
  if (!live(ctl)) return;
  std::visit([](auto& c) { c.reset(); }, any(ctl));
}

adrcsm_state adrcsm_controller_state(const adrcsm_controller* ctl) {
  if (!live(ctl)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return adrcsm_state{nan, nan, nan, nan, nan, nan};
  }
  return std::visit(
      [](const auto& c) {
        const ControllerState<double>& s = c.state();
        return adrcsm_state{s.e1, s.e2, s.s, s.e3_hat, s.u_unsaturated, s.u};
      },
      any(ctl));
}

void adrcsm_controller_destroy(adrcsm_controller* ctl) {
  if (!live(ctl)) return;
  any(ctl).~AnyCtl();
  clear_tag(ctl);
}

}  // extern "C"
