//! Building a [`ParticleSystem`] from a [`Particle`]: the state layout,
//! the events of its streams, separations and watches, checked once.

use super::{EventEntry, ParticleSystem, Role};
use crate::integrate::{EventSpec, DYN_CAPACITY};
use crate::math::Vec3;
use crate::model::error::ModelError;
use crate::model::particle::{Condition, Particle, Trigger};
use crate::model::simulation::{EventAction, Model};
use crate::model::stream::StreamKind;

impl ParticleSystem {
    /// The system of `config` (already validated by [`Particle::build`]).
    pub(crate) fn new(config: Particle) -> Result<Self, ModelError> {
        let d = config.dimension.count();
        let n = config.streams.len();
        let mass = 2 * d;
        let transferred = mass + 1;
        let impulse = config.track_impulse.then_some(transferred + n);
        let len = transferred + n + if config.track_impulse { d } else { 0 };
        if len > DYN_CAPACITY {
            return Err(ModelError::TooLarge {
                needed: len,
                capacity: DYN_CAPACITY,
            });
        }
        let mut triggered = vec![Vec::new(); n];
        let mut starts = Vec::new();
        for (j, sep) in config.separations.iter().enumerate() {
            if let Trigger::StreamEmpty(name) = &sep.trigger {
                triggered[config.stream_index(name).expect("validated")].push(j);
            }
            starts.push(
                sep.start_streams
                    .iter()
                    .map(|name| config.stream_index(name).expect("validated"))
                    .collect(),
            );
        }
        let stop = |name: &str, default: EventAction| {
            if config.stop_on.iter().any(|s| s == name) {
                EventAction::Stop
            } else {
                default
            }
        };
        let expelled = config
            .streams
            .iter()
            .filter(|s| s.kind == StreamKind::Expel)
            .count();
        let mut events = Vec::new();
        for (k, s) in config.streams.iter().enumerate() {
            if s.rate.end_time_s().is_none() && s.reservoir_kg.is_none() {
                continue;
            }
            let name = match (&s.empty_event_name, triggered[k].first()) {
                (Some(name), _) => name.clone(),
                (None, Some(&j)) => config.separations[j].name.clone(),
                (None, None) if expelled == 1 && s.kind == StreamKind::Expel => {
                    "burnout".to_string()
                }
                (None, None) => format!("{} empty", s.name),
            };
            let action = stop(&name, EventAction::Transition);
            events.push(EventEntry {
                name,
                role: Role::StreamEmpty(k),
                action,
            });
        }
        for (j, sep) in config.separations.iter().enumerate() {
            if let Trigger::Time(_) = sep.trigger {
                events.push(EventEntry {
                    name: sep.name.clone(),
                    role: Role::SeparationAtTime(j),
                    action: stop(&sep.name, EventAction::Transition),
                });
            }
        }
        for (w, watch) in config.watches.iter().enumerate() {
            let default = if watch.stop {
                EventAction::Stop
            } else {
                EventAction::Record
            };
            let round = config.planet.is_some()
                && matches!(
                    watch.condition,
                    Condition::Apogee | Condition::Impact { .. }
                );
            events.push(EventEntry {
                name: watch.name.clone(),
                role: if round {
                    Role::RoundWatch(w)
                } else {
                    Role::Watch(w)
                },
                action: stop(&watch.name, default),
            });
        }
        for name in &config.stop_on {
            if !events.iter().any(|e| &e.name == name) {
                return Err(ModelError::UnknownReference {
                    parameter: "stop_on".into(),
                    name: name.clone(),
                });
            }
        }
        let fired = vec![false; events.len()];
        let specs = vec![EventSpec::time(f64::INFINITY, false); events.len()];
        let force_labels = config.force_labels();
        let planet = config.planet;
        let start_fixed_m = planet.map_or(Vec3::zeros(), |p| {
            p.to_planet_fixed(config.start_time_s, &config.position_m)
        });
        let mut system = Self {
            force_factor: vec![1.0; force_labels.len()],
            forces_scaled: false,
            force_labels,
            planet,
            start_fixed_m,
            heap: None,
            built_streams: None,
            law_outlasts_reservoir: vec![false; n],
            action_dropped_kg: 0.0,
            impulse_failure: None,
            lifted_chain_density_kg_m: None,
            fired,
            predicted_end_s: vec![None; n],
            specs,
            d,
            mass,
            transferred,
            impulse,
            len,
            active: vec![false; n],
            started_at_s: vec![f64::INFINITY; n],
            events,
            triggered,
            starts,
            config,
        };
        system.start();
        Ok(system)
    }
}
