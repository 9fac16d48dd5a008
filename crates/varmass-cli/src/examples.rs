//! The example scenarios bundled into the binary from the repository's
//! `examples/` folder, for `varmass examples`.

/// One bundled example.
#[derive(Debug, Clone, Copy)]
pub struct Example {
    /// Its name: the file name without `.toml`.
    pub name: &'static str,
    /// The whole file.
    pub text: &'static str,
}

impl Example {
    /// The first line of its opening comment block.
    pub fn title(&self) -> &'static str {
        self.text
            .lines()
            .find_map(|l| l.strip_prefix('#'))
            .map_or("", str::trim)
    }
}

macro_rules! example {
    ($name:literal) => {
        Example {
            name: $name,
            text: include_str!(concat!("../../../examples/", $name, ".toml")),
        }
    };
}

/// Every bundled example, by name.
pub const EXAMPLES: &[Example] = &[
    example!("ode-oscillator"),
    example!("ode-raindrop"),
    example!("ode-tsiolkovsky-burn"),
    example!("tsiolkovsky-free"),
    example!("tsiolkovsky-vertical"),
    example!("mc-tsiolkovsky"),
    example!("ascent-3dof"),
    example!("two-stage"),
    example!("model-rocket-parachute"),
    example!("gravity-turn-round-earth"),
    example!("absorb-and-expel"),
    example!("chain-heap"),
    example!("chain-heap-chapter"),
    example!("chain-heap-support"),
    example!("drum-rope"),
    example!("drum-rope-chapter"),
    example!("rigid-body-spin"),
    example!("rigid-body-separation"),
    example!("rigid-body-rail"),
    example!("orbit-round-earth"),
    example!("calisto"),
    example!("mc-calisto"),
    example!("bella-lui"),
    example!("ndrt-2020"),
    example!("valetudo"),
];
