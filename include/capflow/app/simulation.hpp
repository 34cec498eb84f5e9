#pragma once
/// A Simulation assembled from the scene's stages: the fluid always, the capsule
/// (membrane, coupling) only when the scene has one.

#include "capflow/app/capsule_stage.hpp"
#include "capflow/app/fluid_simulation.hpp"

#include <memory>
#include <string>
#include <vector>

namespace capflow::app {

template <class Real>
class Simulation {
public:
    explicit Simulation(const io::Scene& scene,
                        parallel::Communicator comm = parallel::Communicator::world())
        : m_fluid(scene, false, comm)
    {
        if (scene.capsule)
            m_capsule = std::make_unique<CapsuleStage<Real>>(scene, m_fluid);
    }

    /// One time step: the capsule's coupling (it fills the force field), then the fluid;
    /// the coupling runs beside the fluid slices it does not force.
    void advance()
    {
        if (!m_capsule) {
            m_fluid.advance();
            return;
        }
        m_capsule->prepare(m_fluid);
        m_fluid.advance_with_coupling([this] { m_capsule->couple(m_fluid); });
    }
    /// The same step with the coupling and the fluid one after the other (the reference
    /// the overlapped step must equal, and its cost without the overlap).
    void advance_in_sequence()
    {
        if (m_capsule)
            m_capsule->advance(m_fluid);
        m_fluid.advance();
    }

    FluidSimulation<Real>& fluid() { return m_fluid; }
    const FluidSimulation<Real>& fluid() const { return m_fluid; }
    const CapsuleStage<Real>* capsule() const { return m_capsule.get(); }
    CapsuleStage<Real>* capsule() { return m_capsule.get(); }

    /// The active stages in the order a step runs them.
    std::vector<std::string> stages() const
    {
        std::vector<std::string> all;
        if (m_capsule)
            all = m_capsule->stages();
        all.insert(all.begin(), m_fluid.stages().front()); // the drive comes first
        all.insert(all.end(), m_fluid.stages().begin() + 1, m_fluid.stages().end());
        return all;
    }

private:
    FluidSimulation<Real> m_fluid;
    std::unique_ptr<CapsuleStage<Real>> m_capsule;
};

} // namespace capflow::app
