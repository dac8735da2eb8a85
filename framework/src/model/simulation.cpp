#include <adaptsph/simulation.hpp>

namespace adaptsph {

RunError::~RunError() = default;

Simulation::Simulation(ProblemSettings settings, DeckVariables variables)
    : particles(settings.dimension), settings_(std::move(settings)), variables_(std::move(variables)) {}

}  // namespace adaptsph
