//! Example 8.2 of the chapter: a body thrown up pulls a chain off a heap
//! (theory §6.2), as a configuration of the particle model.
//!
//! The body (mass m) moves on the vertical line; the chain (lambda kg per m)
//! lies heaped at rest on the ground and its links join the moving part from
//! rest: an absorbed stream at rate lambda · max(v, 0) with absolute velocity
//! u2 = 0, so (8.23) applies: d(M v)/dt = F with M = m + lambda x. The lifted
//! chain is taken to move as a whole with the body (the assumption of the
//! chapter, kept here). Two variants of F:
//! - [`ChainVariant::Exact`]: the weight of everything lifted, F = −M g.
//! - [`ChainVariant::Chapter`]: as printed, only the body's weight, F = −m g.
//!
//! The run stops at the height of rest, the event `apogee` (v falls to 0).
//!
//! The system lifts its links off a [`Heap`], so that it publishes, after
//! the particle's quantities, the `tension` in the chain just above the
//! heap, T = lambda v² (v > 0), and the floor's `support_force` on the heap
//! (theory (V.27)): with the chain's whole length L known
//! ([`ChainHeap::chain_length_m`]), N = d(M v)/dt + (m + lambda L) g, which
//! is the weight of the chain still on the floor, lambda (L − x) g, in the
//! exact model and lambda L g (all of it, as if the lifted chain weighed
//! nothing) in the chapter's; without L, the reaction beyond the resting
//! heap's own weight (0 in the exact model). With L, the chain runs out at
//! x = L (the event `chain empty`; then N = 0 in the exact model).

use super::error::{positive, ModelError};
use super::particle::{Particle, Watch};
use super::stream::{MassStream, RateLaw, StateQuantity, StreamVelocity};
use super::{Force, ParticleSystem};
use crate::math::Vec3;

/// Which equation of motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChainVariant {
    /// The chapter's model: only the body's weight.
    Chapter,
    /// The weight of the body and of the lifted chain (theory §6.2, erratum).
    Exact,
}

/// The chain-off-a-heap problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainHeap {
    /// Mass of the body, kg.
    pub body_mass_kg: f64,
    /// Speed the body is thrown up with, m/s.
    pub launch_speed_m_s: f64,
    /// Mass of the chain per unit length, kg/m.
    pub chain_density_kg_m: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// Which model.
    pub variant: ChainVariant,
    /// The whole length L of the chain, heaped at the start, m (> 0), or
    /// `None` for a heap that does not run out (the support force then
    /// leaves out the heap's own weight).
    pub chain_length_m: Option<f64>,
}

/// A heap of chain resting on a support (a floor, a table), from which a
/// 1-D particle's absorbed stream takes its links from rest
/// ([`ParticleSystem::with_heap`]): what the support force and the tension
/// of theory (V.27) need to know besides the particle.
#[derive(Debug, Clone, PartialEq)]
pub struct Heap {
    /// The name of the stream that takes links off the heap.
    pub stream: String,
    /// The chain's mass on the heap at the start, kg, or `None` when it is
    /// not known (the support force is then the reaction in excess of the
    /// resting heap's weight).
    pub mass_kg: Option<f64>,
    /// Gravity g, m/s²: the weight of the body, the moving chain and the
    /// heap in the balance of the whole, whatever forces the model applies
    /// (the chapter's variant applies only the body's weight).
    pub gravity_m_s2: f64,
}

impl ChainHeap {
    /// The particle: state (x, v, m, transferred_chain); with a chain length,
    /// the stream's reservoir is the whole chain, lambda L.
    pub fn particle(&self) -> Result<Particle, ModelError> {
        positive("body_mass_kg", self.body_mass_kg)?;
        positive("launch_speed_m_s", self.launch_speed_m_s)?;
        positive("chain_density_kg_m", self.chain_density_kg_m)?;
        positive("gravity_m_s2", self.gravity_m_s2)?;
        if let Some(length) = self.chain_length_m {
            positive("chain_length_m", length)?;
        }
        let weight = match self.variant {
            ChainVariant::Exact => Force::UniformGravity {
                gravity_m_s2: self.gravity_m_s2,
            },
            ChainVariant::Chapter => {
                Force::Constant(Vec3::new(0.0, 0.0, -self.body_mass_kg * self.gravity_m_s2))
            }
        };
        Ok(
            Particle::one_dimensional(0.0, self.launch_speed_m_s, self.body_mass_kg)
                .stream(MassStream::absorb(
                    "chain",
                    RateLaw::Proportional {
                        coefficient: self.chain_density_kg_m,
                        quantity: StateQuantity::UpwardVelocity,
                    },
                    StreamVelocity::Absolute(Vec3::zeros()),
                    self.heap_mass_kg(),
                ))
                .force(weight)
                .watch(Watch::apogee(true)),
        )
    }

    /// The chain's whole mass lambda L, kg, when its length is known.
    pub fn heap_mass_kg(&self) -> Option<f64> {
        self.chain_length_m.map(|l| self.chain_density_kg_m * l)
    }

    /// The heap the chain leaves (its stream `chain`).
    pub fn heap(&self) -> Heap {
        Heap {
            stream: "chain".into(),
            mass_kg: self.heap_mass_kg(),
            gravity_m_s2: self.gravity_m_s2,
        }
    }

    /// Checks the parameters and builds the system, lifting off
    /// [`heap`](Self::heap).
    pub fn build(&self) -> Result<ParticleSystem, ModelError> {
        Ok(self
            .particle()?
            .build()?
            .with_heap(self.heap())?
            .lifted_chain(self.chain_density_kg_m))
    }
}
