//! What the `particle`, `rocket` and `chain` kinds share: the motion keys
//! (`dimension`, `position`, `velocity`, `start_time`), the time limit, the
//! built-in watches and `stop_on`, the places of the library's
//! [`ModelError`]s in the file, and [`ParticleSimulation`], the
//! [`Simulation`] of a library [`ParticleSystem`] with its diagnostics.

use std::ops::Range;

use varmass::integrate::{DynState, OdeSystem, State};
use varmass::math::Vec3;
use varmass::model::{
    Condition, Dimension, Model, ModelAction, ModelError, Particle, ParticleSystem, Planet,
    StreamKind, Watch,
};

use crate::error::{InputError, SolveFailure};
use crate::kinds::model::ModelRunner;
use crate::kinds::refusal;
use crate::kinds::{laws, non_finite};
use crate::number::{format_number, format_rounded};
use crate::output::summary::{Summary, TEXT_DIGITS};
use crate::scenario::reader::{Node, Result, Table};
use crate::scenario::Context;
use crate::simulation::{Quantity, RunEnd, RunObserver, RunSettings, Simulation, UserEvents};
use crate::source::Source;

/// The built-in watches: `apogee` (the vertical velocity falls through 0)
/// and `impact` (the height falls through `ground`).
pub const WATCHES: &[&str] = &["apogee", "impact"];

/// Where and how a body starts.
#[derive(Debug, Clone, Copy)]
pub struct Motion {
    /// 1-D or 3-D.
    pub dimension: Dimension,
    /// Initial position, m.
    pub position_m: Vec3,
    /// Initial velocity, m/s.
    pub velocity_m_s: Vec3,
    /// Initial time, s.
    pub start_time_s: f64,
    /// The round planet (3-D only), or `None` for a flat Earth.
    pub planet: Option<Planet>,
}

impl Motion {
    /// A particle of mass `mass_kg` starting so.
    pub fn particle(&self, mass_kg: f64) -> Particle {
        let mut p = match self.dimension {
            Dimension::One => {
                Particle::one_dimensional(self.position_m.z, self.velocity_m_s.z, mass_kg)
            }
            Dimension::Three => {
                Particle::three_dimensional(self.position_m, self.velocity_m_s, mass_kg)
            }
        };
        p.start_time_s = self.start_time_s;
        p.planet = self.planet;
        p
    }
}

/// `dimension` (1 or 3, default 1), `position`, `velocity` (default 0),
/// `start_time` (s, default 0), and in 3-D `planet` and `launch_site` (see
/// `particle/planet.rs`) of `table`.
pub fn read_motion(table: &Table<'_>, context: &Context<'_>) -> Result<Motion> {
    let dimension = match table.get("dimension") {
        None => Dimension::One,
        Some(node) => match node.count() {
            Ok(1) => Dimension::One,
            Ok(3) => Dimension::Three,
            _ => {
                return Err(node
                    .error(format!("`{}` must be 1 or 3", node.path))
                    .expected(
                        "`dimension = 1` (the vertical line) or `dimension = 3` (space, z up)",
                    ))
            }
        },
    };
    let vector = |key: &str, unit: &str| -> Result<Vec3> {
        match table.get(key) {
            Some(node) => laws::constant_vector(&node, context, dimension, unit),
            None => Ok(Vec3::zeros()),
        }
    };
    let start_time_s = match table.get("start_time") {
        Some(node) => context.constant(&node)?,
        None => 0.0,
    };
    let planet = super::planet::read_planet(table, context, dimension)?;
    let launched = match &planet {
        Some(planet) => super::planet::read_launch(table, context, planet, start_time_s)?,
        None => None,
    };
    let (position_m, velocity_m_s) = match launched {
        Some(state) => state,
        None => (vector("position", "m")?, vector("velocity", "m/s")?),
    };
    Ok(Motion {
        dimension,
        position_m,
        velocity_m_s,
        start_time_s,
        planet,
    })
}

/// `t_end` of `table` (required), s, after `start_time_s`.
pub fn read_time_limit(table: &Table<'_>, context: &Context<'_>, start_time_s: f64) -> Result<f64> {
    let node = table.required("t_end", "1000.0 (s: the run's time limit)")?;
    let end = context.constant(&node)?;
    if end <= start_time_s {
        return Err(node
            .error(format!(
                "the run ends at {} s, not after its start at {} s",
                format_number(end),
                format_number(start_time_s)
            ))
            .expected("an `t_end` after `start_time`"));
    }
    Ok(end)
}

/// The built-in watches and the events that end the run.
#[derive(Debug, Clone)]
pub struct Outcomes<'a> {
    watches: Vec<String>,
    stop_on: Option<Node<'a>>,
    stop_names: Vec<String>,
    ground_m: f64,
}

/// `watch` (built-in events recorded), `stop_on` (events that end the run;
/// a built-in watch named there is watched) and `ground` (m, default 0)
/// of `table`.
pub fn read_outcomes<'a>(table: &Table<'a>, context: &Context<'_>) -> Result<Outcomes<'a>> {
    let mut watches: Vec<String> = match table.get("watch") {
        Some(node) => laws::name_list(&node, WATCHES, "built-in watch")?
            .into_iter()
            .map(str::to_string)
            .collect(),
        None => Vec::new(),
    };
    let stop_on = table.get("stop_on");
    let mut stop_names = Vec::new();
    if let Some(node) = &stop_on {
        for item in node.array()? {
            let name = item.string()?.to_string();
            if WATCHES.contains(&name.as_str()) && !watches.contains(&name) {
                watches.push(name.clone());
            }
            stop_names.push(name);
        }
    }
    let ground_m = match table.get("ground") {
        Some(node) => context.constant(&node)?,
        None => 0.0,
    };
    Ok(Outcomes {
        watches,
        stop_on,
        stop_names,
        ground_m,
    })
}

impl Outcomes<'_> {
    /// Adds the watches to `particle` and makes it stop on `stop_on`.
    pub fn add_watches(&self, particle: &mut Particle, stop_on: &[String]) {
        for name in &self.watches {
            particle.watches.push(Watch {
                name: name.clone(),
                condition: if name == "apogee" {
                    Condition::Apogee
                } else {
                    Condition::Impact {
                        ground_altitude_m: self.ground_m,
                    }
                },
                stop: false,
            });
        }
        particle.stop_on = stop_on.to_vec();
    }

    /// Builds the system with `make(stop_on)`: first without stops, to learn
    /// the model's event names and check `stop_on` against them, then with.
    pub fn build(
        &self,
        context: &Context<'_>,
        places: &Places,
        make: impl Fn(&[String]) -> std::result::Result<ParticleSystem, ModelError>,
    ) -> Result<ParticleSystem> {
        let probe = make(&[]).map_err(|e| places.error(context.source, &e))?;
        // Every event the model will have: its own (a stream's emptying, a
        // separation, a watch), and the built-in watches, which `stop_on`
        // adds when it names them.
        let mut names: Vec<&str> = Vec::new();
        let own = (0..probe.event_count()).map(|i| probe.event(i).name);
        for name in own.chain(WATCHES.iter().copied()) {
            if !names.contains(&name) {
                names.push(name);
            }
        }
        if let Some(node) = &self.stop_on {
            laws::name_list(node, &names, "event of this model")?;
        }
        make(&self.stop_names).map_err(|e| places.error(context.source, &e))
    }
}

/// Where the parameters a library [`ModelError`] names (`streams[0]`,
/// `stages[1].propellant_mass_kg`, ...) are written in the file, and how
/// the file names them (`rocket.stages[1].propellant`).
#[derive(Debug, Clone)]
pub struct Places {
    default: Range<usize>,
    section: String,
    /// The section's keys: a refused parameter outside them is the
    /// model's own, not a key of the file.
    keys: Vec<&'static str>,
    /// (library prefix, place, the file's path of that place, whether that
    /// path names every parameter under the prefix).
    entries: Vec<(String, Range<usize>, String, bool)>,
}

impl Places {
    /// Places within `table`, whose keys are `keys` (errors without a
    /// better place point at it).
    pub fn new(table: &Table<'_>, keys: &[&'static str]) -> Self {
        Self {
            default: table.span.clone(),
            section: table.path.clone(),
            keys: keys.to_vec(),
            entries: Vec::new(),
        }
    }

    /// The parameter path `prefix` is written at `node`.
    pub fn add(&mut self, prefix: &str, node: &Node<'_>) {
        self.entries.push((
            prefix.to_string(),
            node.span.clone(),
            node.path.clone(),
            false,
        ));
    }

    /// Every parameter under the library's `prefix` is set by the file's
    /// key at `node` (a rocket's `streams[0].rate_kg_s` is computed from
    /// its stage's `burn.duration`): refusals name that key.
    pub fn add_source(&mut self, prefix: &str, node: &Node<'_>) {
        self.entries.push((
            prefix.to_string(),
            node.span.clone(),
            node.path.clone(),
            true,
        ));
    }

    /// Each element of the array at `node` is `prefix[i]`.
    pub fn add_items(&mut self, prefix: &str, node: Option<&Node<'_>>) {
        if let Some(items) = node.and_then(|n| n.array().ok()) {
            for (i, item) in items.iter().enumerate() {
                self.add(&format!("{prefix}[{i}]"), item);
            }
        }
    }

    /// The bad-input error of `error`, at the place of the longest known
    /// prefix of the parameter it names, which the message names as the
    /// file does.
    pub fn error(&self, source: &Source, error: &ModelError) -> InputError {
        let parameter = refusal::parameter(error).unwrap_or("");
        let found = self
            .entries
            .iter()
            .filter(|(prefix, ..)| parameter.starts_with(prefix.as_str()))
            .max_by_key(|(prefix, ..)| prefix.len());
        let (span, name) = match found {
            Some((prefix, span, path, true)) => {
                // The refused quantity is derived from the key at `path`
                // (the stream's rate from the burn's duration): name both.
                let derived =
                    refusal::file_spelling(parameter[prefix.len()..].trim_start_matches('.'));
                let message = if derived.is_empty() {
                    refusal::describe(error, path)
                } else {
                    format!(
                        "`{path}` makes the model's {derived} unusable: {}",
                        refusal::describe(error, &derived)
                    )
                };
                return source.error(
                    span.clone(),
                    format!("the model cannot be built: {message}"),
                );
            }
            Some((prefix, span, path, false)) => (
                span.clone(),
                format!(
                    "{path}{}",
                    refusal::file_spelling(&parameter[prefix.len()..])
                ),
            ),
            None => {
                let spelled = refusal::file_spelling(parameter);
                let key = spelled.split(['.', '[']).next().unwrap_or("");
                if !parameter.is_empty() && !self.keys.contains(&key) {
                    // Not a key of the file: say whose it is, and where
                    // in the file it comes from.
                    return source.error(
                        self.default.clone(),
                        format!(
                            "the model cannot be built: [{}] makes the model's {spelled} unusable: {}",
                            self.section,
                            refusal::describe(error, &spelled)
                        ),
                    );
                }
                (self.default.clone(), format!("{}.{spelled}", self.section))
            }
        };
        source.error(
            span,
            format!(
                "the model cannot be built: {}",
                refusal::describe(error, &name)
            ),
        )
    }
}

/// The unit of a particle's state variable.
fn unit_of(name: &str) -> &'static str {
    match name {
        "x" | "y" | "z" => "m",
        "v" | "vx" | "vy" | "vz" => "m/s",
        "m" => "kg",
        _ if name.starts_with("transferred_") => "kg",
        _ if name.starts_with("impulse") => "N s",
        _ => "",
    }
}

/// A library particle (a particle, a rocket, a chain) ready to run.
pub struct ParticleSimulation {
    kind: &'static str,
    runner: ModelRunner<ParticleSystem>,
    variables: Vec<Quantity>,
    span: (f64, f64),
}

impl std::fmt::Debug for ParticleSimulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParticleSimulation")
            .field("kind", &self.kind)
            .field("variables", &self.variables)
            .field("span", &self.span)
            .finish_non_exhaustive()
    }
}

impl ParticleSimulation {
    /// The simulation of `system` for the kind `kind`, until `end_time_s`;
    /// `table` is the kind's section (for an internal error's place).
    pub fn new(
        kind: &'static str,
        system: ParticleSystem,
        end_time_s: f64,
        _table: &Table<'_>,
    ) -> Result<Self> {
        let variables: Vec<Quantity> = system
            .state_names()
            .into_iter()
            .map(|name| {
                let unit = unit_of(&name);
                Quantity::new(name, unit)
            })
            .collect();
        let span = (system.config().start_time_s, end_time_s);
        Ok(Self {
            kind,
            runner: ModelRunner::new(system),
            variables,
            span,
        })
    }

    /// The library's system.
    pub fn system(&self) -> &ParticleSystem {
        self.runner.inner()
    }
}

impl ParticleSimulation {
    /// The key of stream `k`'s `field` (`rate`, `velocity`) as the file
    /// writes it: a particle's stream, a rocket's stage (its `burn` and
    /// exhaust), the chain's pick-up.
    fn stream_key(&self, k: usize, field: &str) -> String {
        match self.kind {
            "particle" => format!("particle.streams[{k}].{field}"),
            "rocket" if field == "rate" => format!("rocket.stages[{k}].burn"),
            "rocket" => format!("rocket.stages[{k}].exhaust_speed"),
            kind => kind.to_string(),
        }
    }

    /// Names the streams and forces that are not finite where a solve
    /// failed so, and a mass that is not positive (a cold path; see
    /// [`non_finite::explain`]).
    fn explain(&self, failure: &mut SolveFailure) {
        let mut system = self.system().clone();
        let derivative = |t: f64, y: &[f64]| -> Vec<f64> {
            match DynState::from_slice(y) {
                Ok(state) => {
                    let mut dydt = state;
                    system.rhs(t, &state, &mut dydt);
                    dydt.as_slice().to_vec()
                }
                Err(_) => vec![f64::NAN],
            }
        };
        let direction = if self.span.1 >= self.span.0 {
            1.0
        } else {
            -1.0
        };
        non_finite::explain(failure, direction, derivative, |t, y| {
            let system = self.system();
            let Ok(state) = DynState::from_slice(y) else {
                return Vec::new();
            };
            let kin = system.kinematics(t, &state);
            let mut found = Vec::new();
            if !(kin.mass_kg > 0.0 && kin.mass_kg.is_finite()) {
                found.push(format!(
                    "the mass `m` is {} kg, so the acceleration F / m is not finite",
                    format_number(kin.mass_kg)
                ));
            }
            let vector = |v: Vec3| {
                (!v.iter().all(|c| c.is_finite())).then(|| {
                    let parts: Vec<String> = v.iter().map(|c| format_number(*c)).collect();
                    format!("[{}]", parts.join(", "))
                })
            };
            for (k, stream) in system.config().streams.iter().enumerate() {
                let q = system.stream_rate_kg_s(k, &kin);
                if let Some(v) = non_finite::not_finite(q) {
                    found.push(format!(
                        "`{}` (stream \"{}\") gives a rate of {v} kg/s",
                        self.stream_key(k, "rate"),
                        stream.name
                    ));
                } else if q != 0.0 {
                    if let Some(v) = vector(stream.velocity.relative_m_s(&kin)) {
                        found.push(format!(
                            "`{}` (stream \"{}\") gives a velocity of {v} m/s",
                            self.stream_key(k, "velocity"),
                            stream.name
                        ));
                    }
                }
            }
            for (f, force) in system.config().forces.iter().enumerate() {
                if let Some(v) = vector(force.force_n(&kin)) {
                    found.push(format!(
                        "`{}.forces[{f}]` gives a force of {v} N",
                        self.kind
                    ));
                }
            }
            found
        });
    }
}

impl Simulation for ParticleSimulation {
    fn kind(&self) -> &'static str {
        self.kind
    }

    /// `{ switch_stream = "<name>", rate = ..., velocity = ... }`: the new
    /// law and velocity read as a stream's are (their formulas see the
    /// kinematics); a constant rate without a `duration` runs until the
    /// reservoir is empty.
    fn stream_switch(&self, table: &Table<'_>, context: &Context<'_>) -> Result<ModelAction> {
        let name = table
            .required("switch_stream", "<stream name>")?
            .label()?
            .to_string();
        let dimension = self.system().config().dimension;
        let namespace = laws::kinematics_namespace(context, dimension, table.span.clone())?;
        let rate = match table.get("rate") {
            Some(node) => {
                Some(laws::read_rate(&node, context, &namespace, None)?.into_law(dimension))
            }
            None => None,
        };
        let velocity = match table.get("velocity") {
            Some(node) => Some(
                laws::read_velocity(&node, context, &namespace, dimension)?
                    .into_stream_velocity(dimension),
            ),
            None => None,
        };
        Ok(ModelAction::SwitchStream {
            name,
            rate,
            velocity,
        })
    }

    fn span(&self) -> (f64, f64) {
        self.span
    }

    /// Height, speed and mass: `x, v, m` in 1-D, `z, speed, m` in 3-D;
    /// about a round planet `altitude, downrange, speed, m`.
    fn default_plots(&self) -> Vec<String> {
        if self.system().planet().is_some() {
            return ["altitude", "downrange", "speed", "m"]
                .map(String::from)
                .to_vec();
        }
        match self.system().config().dimension {
            Dimension::One => vec!["x".into(), "v".into(), "m".into()],
            Dimension::Three => vec!["z".into(), "speed".into(), "m".into()],
        }
    }

    crate::model_kind_methods!();

    /// Propellant left at `burnout`: a stream whose law (a thrust, rate or
    /// mass table) ended before its reservoir was empty also burns out.
    fn notes(&self, summary: &Summary) -> Vec<String> {
        let streams = &self.system().config().streams;
        let expelled = streams
            .iter()
            .filter(|s| s.kind == StreamKind::Expel)
            .count();
        let mut notes = Vec::new();
        for event in summary.events.iter().filter(|e| e.name == "burnout") {
            for stream in streams {
                // Only a law with an end of its own can end first (an
                // exponential burn's end is where its reservoir is empty).
                let named = stream.rate.end_time_s().is_some()
                    && (stream.empty_event_name.as_deref() == Some("burnout")
                        || (stream.empty_event_name.is_none()
                            && expelled == 1
                            && stream.kind == StreamKind::Expel));
                let moved = event.state.get(&format!("transferred_{}", stream.name));
                let (true, Some(reservoir), Some(moved)) = (named, stream.reservoir_kg, moved)
                else {
                    continue;
                };
                let left = reservoir - moved;
                // A law that moves the whole reservoir did not end first: a
                // burn within round-off of its start is applied at its end
                // (the event's state is the one before).
                let law_empties = stream
                    .rate
                    .total_mass_kg()
                    .is_some_and(|total| total >= reservoir * (1.0 - 1e-9));
                if left > 1e-9 * reservoir && !law_empties {
                    notes.push(format!(
                        "at burnout (t = {} s), `{}` still held {} kg of its {} kg: its burn law ended first",
                        format_rounded(event.t, TEXT_DIGITS),
                        stream.name,
                        format_rounded(left, TEXT_DIGITS),
                        format_rounded(reservoir, TEXT_DIGITS)
                    ));
                }
            }
        }
        notes
    }

    fn run(
        &mut self,
        settings: &RunSettings,
        events: &UserEvents,
        observer: &mut dyn RunObserver,
    ) -> std::result::Result<RunEnd, SolveFailure> {
        self.runner
            .run(self.span.1, &self.variables, settings, events, observer)
            .map_err(|mut failure| {
                self.explain(&mut failure);
                failure
            })
    }
}
