// adrcsm Python module: parameter structs from keyword arguments, through their descriptors.
//
// Every law, observer and the controller takes its parameters as keyword arguments named
// as the fields of Describe<Params> (adrcsm/describe.hpp), with the C++ defaults; a bad
// value raises ValueError with the core's own message (to_string(validate())).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <type_traits>

#include "adrcsm/adrcsm.hpp"

namespace adrcsm::python {

namespace py = pybind11;

/// "epsilon, a": the keyword arguments P accepts.
template <class P>
std::string field_list() {
  std::string out;
  for_each_field<P>([&](const auto& f) {
    if (!out.empty()) out += ", ";
    out += f.name;
  });
  return out.empty() ? "none" : out;
}

/// A field's value as Python sees it: a float, or a choice field's text.
template <class P, class F>
py::object field_value(const P& p, const F& f) {
  if constexpr (kIsNumberField<std::decay_t<F>>)
    return py::float_(static_cast<double>(p.*(f.member)));
  else
    return py::str(f.text_of(p.*(f.member)));
}

/// P from keyword arguments. Raises TypeError for an unknown or a missing required name (the
/// message lists the accepted ones) or a value of the wrong type, ValueError for a value
/// outside its domain or a choice that does not exist.
template <class P>
P params_from_kwargs(const py::kwargs& kwargs, const char* what) {
  P p{};
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    bool known = false;
    for_each_field<P>([&](const auto& f) { known = known || key == f.name; });
    if (!known)
      throw py::type_error(std::string(what) + "() got an unexpected keyword argument '" + key +
                           "'; its parameters are: " + field_list<P>());
  }
  for_each_field<P>([&](const auto& f) {
    using Field = std::decay_t<decltype(f)>;
    if (!kwargs.contains(f.name)) {
      if constexpr (kIsNumberField<Field>)
        if (f.required)
          throw py::type_error(std::string(what) + "() missing required keyword argument '" +
                               f.name + "'");
      return;
    }
    const py::handle v = kwargs[f.name];
    if constexpr (kIsNumberField<Field>) {
      // A Python or numpy number: not a bool (numpy's either), not an array.
      const bool numpy_bool =
          py::hasattr(v, "dtype") && std::string(py::str(v.attr("dtype").attr("kind"))) == "b";
      const bool number = (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
                           py::hasattr(v, "__float__")) &&
                          !py::isinstance<py::bool_>(v) && !numpy_bool &&
                          !(py::hasattr(v, "ndim") && v.attr("ndim").cast<int>() != 0);
      const auto not_a_number = [&] {
        return py::type_error(std::string(what) + ": " + f.name + " must be a number, not " +
                              std::string(py::str(v.get_type().attr("__name__"))));
      };
      if (py::isinstance<py::str>(v) || !number) throw not_a_number();
      double value = 0.0;
      try {
        value = v.cast<double>();
      } catch (const py::cast_error&) {
        throw py::value_error(std::string(what) + ": " + f.name + " = " + std::string(py::repr(v)) +
                              " does not fit a double");
      }
      p.*(f.member) = static_cast<typename Field::Value>(value);
    } else {
      if (!py::isinstance<py::str>(v))
        throw py::type_error(std::string(what) + ": " + f.name + " must be a string");
      const std::string text = v.cast<std::string>();
      const auto* c = f.find(text);
      if (!c) {
        std::string allowed;
        for (const auto& choice : f.choices)
          allowed += (allowed.empty() ? "" : ", ") + std::string("'") + choice.text + "'";
        throw py::value_error(std::string(Describe<P>::kOwner) + ": " + f.name + " = '" + text +
                              "' is not one of " + allowed);
      }
      p.*(f.member) = c->value;
    }
  });
  if (const ParamError e = p.validate()) throw py::value_error(to_string(e));
  return p;
}

/// "Brl(epsilon=30.0, a=0.5)".
template <class P>
std::string params_repr(const std::string& class_name, const P& p) {
  std::string out = class_name + "(";
  bool first = true;
  for_each_field<P>([&](const auto& f) {
    out +=
        (first ? "" : ", ") + std::string(f.name) + "=" + std::string(py::repr(field_value(p, f)));
    first = false;
  });
  return out + ")";
}

/// The parameters as a dict {name: value}.
template <class P>
py::dict params_dict(const P& p) {
  py::dict d;
  for_each_field<P>([&](const auto& f) { d[f.name] = field_value(p, f); });
  return d;
}

/// The class docstring: the descriptor's line and one line a field.
template <class P>
std::string params_doc(const std::string& class_name) {
  std::string doc = class_name + "(" + field_list<P>() + "): " + Describe<P>::kDoc + "\n\n";
  for_each_field<P>([&](const auto& f) {
    using Field = std::decay_t<decltype(f)>;
    doc += std::string(f.name) + ": " + f.doc;
    if constexpr (kIsNumberField<Field>) {
      if (f.unit[0] != '\0') doc += std::string(" [") + f.unit + "]";
      doc += std::string(", ") + domain_text(f.domain);
      if (f.required)
        doc += ", required";
      else
        doc += ", default " + std::string(py::repr(field_value(P{}, f)));
    } else {
      doc += ", one of";
      for (const auto& c : f.choices) doc += std::string(" '") + c.text + "'";
      doc += ", default '" + std::string(f.text_of(P{}.*(f.member))) + "'";
    }
    doc += "\n";
  });
  return doc;
}

/// Adds a read-only property for every field of P to cls, reading it through get(obj).
template <class P, class Cls, class Get>
void add_field_properties(Cls& cls, Get get) {
  for_each_field<P>([&](const auto& f) {
    cls.def_property_readonly(
        f.name, [f, get](const typename Cls::type& obj) { return field_value(get(obj), f); });
  });
}

/// The Python class name of a descriptor's owner: each word capitalised, the rest lower
/// case, the words joined ("BRL" -> "Brl", "no observer" -> "NoObserver").
inline std::string class_name_of(const char* owner) {
  std::string name;
  bool word_start = true;
  for (const char* c = owner; *c; ++c) {
    if (*c == ' ') {
      word_start = true;
      continue;
    }
    const char lower = (*c >= 'A' && *c <= 'Z') ? static_cast<char>(*c + 32) : *c;
    name += (word_start && lower >= 'a' && lower <= 'z') ? static_cast<char>(lower - 32) : lower;
    word_start = false;
  }
  return name;
}

}  // namespace adrcsm::python
