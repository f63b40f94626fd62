#include "factories.hpp"

namespace adrcsm::scenario {

std::unique_ptr<sim::Plant> make_plant(const Scenario& sc) {
  auto plant = make_plant(sc.plant);
  if (!sc.instruments.wraps_plant()) return plant;
  return std::make_unique<sim::ActuatedPlant>(std::move(plant), sc.instruments);
}

std::unique_ptr<sim::Instruments> make_instruments(const Scenario& sc, const sim::Plant& plant) {
  if (!sc.instruments.samples_anything()) return nullptr;
  return std::make_unique<sim::Instruments>(sc.instruments, plant.channels(),
                                            sc.simulation.sample_time, sc.simulation.seed);
}

std::unique_ptr<sim::ReferenceSignal> make_reference(const ReferenceSpec& spec) {
  return std::visit(
      []<class P>(const P& p) -> std::unique_ptr<sim::ReferenceSignal> {
        if constexpr (std::is_same_v<P, sim::StepParams>)
          return std::make_unique<sim::StepReference>(p);
        else if constexpr (std::is_same_v<P, sim::SineParams>)
          return std::make_unique<sim::SineReference>(p);
        else if constexpr (std::is_same_v<P, sim::ExpressionReferenceParams>)
          return std::make_unique<sim::ExpressionReference>(p);
        else if constexpr (std::is_same_v<P, sim::DataReferenceParams>)
          return std::make_unique<sim::DataReference>(p);
        else
          static_assert(sizeof(P) == 0, "make_reference: an alternative without a reference");
      },
      spec);
}

double channel_b0(const ControllerSpec& spec, const sim::Plant& plant, int c) {
  if (spec.b0_from_plant) return plant.nominal_b(c);
  if (!spec.b0_per_channel.empty()) return spec.b0_per_channel.at(static_cast<std::size_t>(c));
  return spec.params.b0;
}

std::vector<std::unique_ptr<sim::AnyController>> make_controllers(const ControllerSpec& spec,
                                                                  const sim::Plant& plant) {
  std::vector<std::unique_ptr<sim::AnyController>> out;
  for (int c = 0; c < plant.channels(); ++c) {
    ControllerParams<double> p = spec.params;
    p.b0 = channel_b0(spec, plant, c);
    out.push_back(sim::make_controller(p, spec.law, spec.observer, spec.sampled));
  }
  return out;
}

}  // namespace adrcsm::scenario
