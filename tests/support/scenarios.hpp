// The scenario files that tests write and run, as TOML text: one definition each. Tests that
// edit single lines (scenario_test's replace_line) or expect an error at a given line rely on
// the layout written here.
#pragma once

#include <string>
#include <string_view>

namespace adrcsm_test {

/// The paper's nominal plant tracking xd = sin(t) for 1 s at T = 1 ms: the [simulation],
/// [plant] and [reference] tables of the nominal scenarios below (no name, no controller).
inline const std::string kNominalSineTables = R"([simulation]
duration = 1.0
sample_time = 1e-3

[plant]
model = "paper-nominal"

[reference]
signal = "sine"
)";

/// The paper's nominal plant at T = 1 ms for `duration` seconds: the [simulation] and [plant]
/// tables, the [reference] table with `reference` as its lines (a unit step by default), and
/// `more` (further tables) after it; no name, no controller.
inline std::string nominal_tables(std::string_view duration,
                                  std::string_view reference = "signal = \"step\"\nvalue = 1.0\n",
                                  std::string_view more = "") {
  std::string text = "[simulation]\nduration = ";
  text.append(duration).append("\nsample_time = 0.001\n[plant]\nmodel = \"paper-nominal\"\n");
  return text.append(more).append("[reference]\n").append(reference);
}

/// One [[controller]] table: its name, c1 and the law table's fields, with the model observer
/// (e3 from the plant model).
inline std::string model_controller(std::string_view name, std::string_view c1,
                                    std::string_view law) {
  std::string text = "[[controller]]\nname = \"";
  text.append(name).append("\"\nc1 = ").append(c1).append("\nlaw = { ").append(law);
  return text.append(" }\nobserver = { type = \"model\" }\n");
}

/// "SPRL" (eps = 100, alpha = delta = 0.5) and "BRL-safe" (BRL eps = 100, a = 0.5, the
/// sampled-safe cap by the rule), both c1 = 30 with the model observer: the pair the noise
/// studies compare.
inline const std::string kSprlAndSafeBrl =
    model_controller("SPRL", "30.0",
                     R"(type = "sprl", epsilon = 100.0, alpha = 0.5, delta = 0.5)") +
    model_controller("BRL-safe", "30.0",
                     R"(type = "brl", epsilon = 100.0, a = 0.5, sampled_safe = true)");

/// The [sensor.y] table of a 17-bit encoder (131072 counts a revolution) and a [sensor.y_dot]
/// table with Gaussian noise of standard deviation `rate_noise`.
inline std::string encoder_and_noisy_rate(std::string_view rate_noise) {
  std::string text = "[sensor.y]\ncounts_per_rev = 131072\n[sensor.y_dot]\nnoise = ";
  return text.append(rate_noise).append("\n");
}

/// Two controllers on kNominalSineTables, the scenario named `name` and described by
/// `description` on lines 1 and 2: "BRL" (c1 = 30, BRL law eps = 100, a = 0.5, no observer)
/// and "RESO" (c1 = 10, BRL law eps = 30, a = 0.5, RESO omega0 = 10, whose law is on line 22).
inline std::string nominal_pair(std::string_view name, std::string_view description) {
  std::string text = "name = \"";
  text.append(name).append("\"\ndescription = \"").append(description).append("\"\n\n");
  text.append(kNominalSineTables).append(R"(
[[controller]]
name = "BRL"
c1 = 30
law = { type = "brl", epsilon = 100, a = 0.5 }

[[controller]]
name = "RESO"
c1 = 10
law = { type = "brl", epsilon = 30, a = 0.5 }
observer = { type = "reso", omega0 = 10 }
)");
  return text;
}

/// "motor": a DC-motor position loop written from its physical parameters,
/// J theta'' = -B theta' + K u: b = K / J and h = -(B / J) x2, J = 0.01, B = 0.1, K = 0.5
/// (b = 50); a unit step for 1 s at 1 ms under "BRL" (c1 = 10, BRL eps = 30, a = 0.5, RESO
/// omega0 = 20, b0 = 50), metrics over the last 0.5 s.
inline const std::string kDcMotor = R"(name = "motor"
[simulation]
duration = 1.0
sample_time = 1e-3

[plant]
model = "expression"
b = "K / J"
h = "-(B / J) * x2"

[plant.parameters]
J = 0.01
B = 0.1
K = 0.5

[reference]
signal = "step"

[metrics]
steady_window = 0.5

[[controller]]
name = "BRL"
c1 = 10.0
b0 = 50.0
law = { type = "brl", epsilon = 30.0, a = 0.5 }
observer = { type = "reso", omega0 = 20.0 }
)";

/// "base": one controller on kNominalSineTables, "BRL" (c1 = 10, BRL law eps = 30, a = 0.5)
/// with the model observer (e3 from the plant model).
inline const std::string kNominalBrl =
    std::string("name = \"base\"\n").append(kNominalSineTables).append(R"(
[[controller]]
name = "BRL"
c1 = 10.0
law = { type = "brl", epsilon = 30.0, a = 0.5 }
observer = { type = "model" }
)");

/// "s": two controllers on the paper's unmatched plant tracking sin(t) for 0.5 s at 1 ms, the
/// steady window the last 0.2 s: "BRL" (c1 = 10, BRL law eps = 30, a = 0.5) with a RESO
/// (omega0 = 10), and "CRL" (c1 = 10, CRL law eps = 30) without an observer.
inline const std::string kUnmatchedPair = R"(name = "s"
[simulation]
duration = 0.5
sample_time = 0.001
[plant]
model = "paper-unmatched"
[reference]
signal = "sine"
[metrics]
steady_window = 0.2
[[controller]]
name = "BRL"
c1 = 10.0
law = { type = "brl", epsilon = 30.0, a = 0.5 }
observer = { type = "reso", omega0 = 10.0 }
[[controller]]
name = "CRL"
c1 = 10.0
law = { type = "crl", epsilon = 30.0 }
)";

/// "reach": a [reaching] scenario, s' = law(s) from s0 = 6 for 2 s under "CRL" (eps = 5) and
/// "PRL" (eps = 5, alpha = 0.25), one law a line.
inline const std::string kReachingPair = R"(name = "reach"

[reaching]
s0 = 6
duration = 2
laws = [
  { name = "CRL", type = "crl", epsilon = 5 },
  { name = "PRL", type = "prl", epsilon = 5, alpha = 0.25 },
]
)";

/// "blowup": x2' = x2^3 + u (an expression plant) from x2(0) = 1 under one saturated CRL
/// controller, |u| <= 0.1: the state blows up in finite time near t = 0.52, within the 2 s run.
inline const std::string kBlowUp = R"(name = "blowup"

[simulation]
duration = 2.0
sample_time = 1e-3

[plant]
model = "expression"
h = "x2*x2*x2"
x0 = [0.0, 1.0]

[reference]
signal = "step"
value = 0.0

[[controller]]
name = "CRL"
c1 = 1
u_max = 0.1
law = { type = "crl", epsilon = 1 }
)";

}  // namespace adrcsm_test
