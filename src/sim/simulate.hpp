// adrcsm simulator: the closed loop, sampled-data or continuous.
//
// mode = kSampled, for k = 0 .. N-1, t_k = k T, N = round(duration / T):
//   1. sample each channel: y and y' (x1' = x2 + g) as its sensors report them
//      (instruments.hpp; an output-only observer ignores y'), xd, xd', xd'' at t_k;
//   2-3. the controller computes e1, e2, s, e3_hat and u_k = sat((c1 e2 + xd'' + e3_hat
//      + eps K(s)) / b0) (Controller::update);
//   4. a trace row for sample k; 5. the observer steps over T by its method with u_k;
//   6. the plant advances by `substeps` classic RK4 steps of T / substeps, its input held at
//      the actuator's output for u_k (u_k itself without an actuator layer).
// mode = kContinuous: the controller sits inside the ODE, like continuous Simulink
//   blocks: plant and observer states are integrated together by the same RK4 steps,
//   the command is re-evaluated at every stage from the true (noise-free) outputs, and
//   the trace records the sample instants t_k.
// Trace e1, e2 and s are the true tracking quantities (xd - x1, xd' - x1'); e3_hat is the
// controller's estimate; e3 the true lumped disturbance where the plant knows it.
#pragma once

#include <vector>

#include "any_controller.hpp"
#include "instruments.hpp"
#include "plant.hpp"
#include "reference.hpp"
#include "run_types.hpp"

namespace adrcsm::sim {

/// Runs one closed loop; controllers[c] drives channel c. Stops early, with the time and
/// the cause, when a state goes non-finite or past the bound or a controller faults;
/// everything computed up to then has reached the sink. Progress, if given, is called
/// with the fraction done about every 1% of the run. io, if given, are the sensors and the
/// actuator between plant and controllers (instruments.hpp; reset first; mode kSampled
/// only: std::invalid_argument otherwise).
SimStatus simulate(Plant& plant, const ReferenceSignal& reference,
                   const std::vector<AnyController*>& controllers, const SimConfig& config,
                   const TraceSink& sink, const Progress& progress = {}, Instruments* io = nullptr);

}  // namespace adrcsm::sim
