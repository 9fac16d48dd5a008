//! Issue 4: bad input of the `particle`, `rocket` and `chain` kinds. Each
//! class (a negative mass, a dry mass above the total, a burn law that ends
//! below the dry mass, an unknown key with a "did you mean", a wrong type,
//! an unknown name) is refused by `varmass check` and `varmass run` with
//! exit code 2 and one message at the file, line and column of the fault.

use crate::common::{place, scratch, varmass};

/// One bad file: its text, the text at the place the message must point to
/// (its first occurrence), and words the message must contain.
struct Case {
    name: &'static str,
    text: String,
    at: &'static str,
    says: &'static [&'static str],
}

fn particle(body: &str, streams: &str) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n\n[particle]\n{body}\n\n{streams}\n[integrator]\nrtol = 1e-9\n"
    )
}

const ENGINE: &str = "[[particle.streams]]\nname = \"engine\"\nkind = \"expel\"\nrate = { law = \"exponential\", alpha = 0.05 }\nvelocity = { relative = -2000.0 }\nreservoir = 750.0\n";

fn rocket(stage: &str, extra: &str) -> String {
    format!(
        "[scenario]\nkind = \"rocket\"\n\n[rocket]\nt_end = 100.0\n{extra}\n[[rocket.stages]]\n{stage}\n"
    )
}

const STAGE: &str = "dry_mass = 250.0\npropellant = 750.0\nexhaust_speed = 2000.0\nburn = { law = \"exponential\", alpha = 0.05 }";

fn chain(variant: &str) -> String {
    format!(
        "[scenario]\nkind = \"chain\"\n\n[chain]\nbody_mass = 1.0\nlaunch_speed = 10.0\nchain_density = 0.5\ngravity = 9.81\nvariant = {variant}\n"
    )
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "negative mass",
            text: particle("mass = -5.0\nt_end = 10.0", ""),
            at: "-5.0",
            says: &["`particle.mass` must be positive, got -5"],
        },
        Case {
            name: "negative dry mass of a stage",
            text: rocket(&STAGE.replace("dry_mass = 250.0", "dry_mass = -250.0"), ""),
            at: "-250.0",
            says: &["must not be negative"],
        },
        Case {
            name: "dry mass above the total",
            text: particle("mass = 100.0\ndry_mass = 250.0\nt_end = 10.0", ""),
            at: "250.0",
            says: &["dry mass 250 kg is above the total mass 100 kg"],
        },
        Case {
            name: "a mass table that ends below the dry mass",
            text: particle(
                "mass = 1000.0\ndry_mass = 250.0\nt_end = 10.0",
                &ENGINE
                    .replace(
                        "{ law = \"exponential\", alpha = 0.05 }",
                        "{ law = \"mass_table\", times = [0.0, 10.0], masses = [0.0, 800.0] }",
                    )
                    .replace("reservoir = 750.0", "reservoir = 800.0"),
            ),
            at: "800.0\n",
            says: &["take 800 kg", "only 750 kg", "below the dry mass"],
        },
        Case {
            name: "a constant rate that moves more than its reservoir",
            text: particle(
                "mass = 1000.0\ndry_mass = 250.0\nt_end = 10.0",
                &ENGINE.replace(
                    "{ law = \"exponential\", alpha = 0.05 }",
                    "{ law = \"constant\", rate = 100.0, duration = 10.0 }",
                ),
            ),
            at: "{ law = \"constant\"",
            says: &["moves 1000 kg, more than the stream's reservoir of 750 kg"],
        },
        Case {
            name: "a thrust curve that burns more than the propellant",
            text: rocket(
                &STAGE.replace(
                    "{ law = \"exponential\", alpha = 0.05 }",
                    "{ law = \"thrust\", times = [0.0, 10.0], thrust = [200000.0, 200000.0] }",
                ),
                "",
            ),
            at: "{ law = \"thrust\"",
            says: &["burns 1000 kg", "750 kg of propellant", "below the dry mass"],
        },
        Case {
            name: "unknown key in a stage, with a suggestion",
            text: rocket(&STAGE.replace("propellant =", "propelant ="), ""),
            at: "propelant",
            says: &["unknown key `propelant`", "did you mean `propellant`?"],
        },
        Case {
            name: "unknown key in a stream, with a suggestion",
            text: particle(
                "mass = 1000.0\ndry_mass = 250.0\nt_end = 10.0",
                &ENGINE.replace("reservoir =", "reservior ="),
            ),
            at: "reservior",
            says: &["unknown key `reservior`", "did you mean `reservoir`?"],
        },
        Case {
            name: "unknown key in [chain], with a suggestion",
            text: chain("\"exact\"").replace("chain_density", "chain_densty"),
            at: "chain_densty",
            says: &["unknown key `chain_densty`", "did you mean `chain_density`?"],
        },
        Case {
            name: "wrong type: a string for an array",
            text: particle(
                "mass = 1000.0\nt_end = 10.0\nwatch = \"apogee\"",
                "",
            ),
            at: "\"apogee\"",
            says: &["wrong type for `particle.watch`: found a string"],
        },
        Case {
            name: "wrong type: a boolean for a mass",
            text: rocket(&STAGE.replace("propellant = 750.0", "propellant = true"), ""),
            at: "true",
            says: &["wrong type for `rocket.stages[0].propellant`: found a boolean"],
        },
        Case {
            name: "an array for a vector of a 1-D particle",
            text: particle(
                "mass = 1000.0\nt_end = 10.0\nposition = [0.0, 0.0, 1.0]",
                "",
            ),
            at: "[0.0, 0.0, 1.0]",
            says: &["1-D particle", "set `dimension = 3`"],
        },
        Case {
            name: "a stop_on name no event has",
            text: particle(
                "mass = 1000.0\ndry_mass = 250.0\nt_end = 10.0\nstop_on = [\"burnuot\"]",
                ENGINE,
            ),
            at: "\"burnuot\"",
            says: &["names no event of this model", "did you mean `burnout`?"],
        },
        Case {
            name: "an unknown rate law",
            text: particle(
                "mass = 1000.0\ndry_mass = 250.0\nt_end = 10.0",
                &ENGINE.replace("law = \"exponential\"", "law = \"exponentail\""),
            ),
            at: "\"exponentail\"",
            says: &["cannot be \"exponentail\"", "did you mean `exponential`?"],
        },
        Case {
            name: "an unknown force type",
            text: particle(
                "mass = 1.0\nt_end = 10.0",
                "[[particle.forces]]\ntype = \"gravty\"\ng = 9.81\n",
            ),
            at: "\"gravty\"",
            says: &["did you mean `gravity`?"],
        },
        Case {
            name: "an unknown name in a rate formula",
            text: particle(
                "mass = 1000.0\ndry_mass = 250.0\nt_end = 10.0",
                &ENGINE.replace(
                    "{ law = \"exponential\", alpha = 0.05 }",
                    "\"0.05 * mm\"",
                ),
            ),
            at: "mm\"",
            says: &["unknown name `mm`", "did you mean `m`?"],
        },
        Case {
            name: "a separation that starts an unknown stream",
            text: particle(
                "mass = 1000.0\ndry_mass = 200.0\nt_end = 10.0",
                &format!(
                    "{ENGINE}\n[[particle.separations]]\nname = \"staging\"\nat = 5.0\ndrop_mass = 10.0\nstart_streams = [\"engin\"]\n"
                ),
            ),
            at: "\"engin\"",
            says: &["names no stream", "did you mean `engine`?"],
        },
        Case {
            name: "a chain variant that does not exist",
            text: chain("\"exakt\""),
            at: "\"exakt\"",
            says: &["cannot be \"exakt\"", "did you mean `exact`?"],
        },
        Case {
            name: "a missing key of a stage",
            text: rocket(&STAGE.replace("propellant = 750.0\n", ""), ""),
            at: "[[rocket.stages]]",
            says: &["missing key `propellant`"],
        },
        Case {
            name: "an end before the start",
            text: particle("mass = 2.0\nstart_time = 5.0\nt_end = 1.0", ""),
            at: "1.0\n",
            says: &["not after its start"],
        },
    ]
}

#[test]
fn particle_kinds_refuse_bad_input_at_its_place() {
    let dir = scratch("particle-bad");
    for (k, case) in cases().iter().enumerate() {
        let path = dir.join(format!("case{k}.toml"));
        std::fs::write(&path, &case.text).unwrap();
        let (line, column) = place(&case.text, case.at);
        let shown = format!("{}:{line}:{column}:", path.display());
        for command in ["check", "run"] {
            let ran = varmass(&[command, path.to_str().unwrap()]);
            assert_eq!(
                ran.code, 2,
                "{} ({command}): exit {}\n{}",
                case.name, ran.code, ran.stderr
            );
            assert!(
                ran.stderr.contains(&shown),
                "{}: expected the place {shown}, got\n{}",
                case.name,
                ran.stderr
            );
            for words in case.says {
                assert!(
                    ran.stderr.contains(words),
                    "{}: the message does not say {words:?}:\n{}",
                    case.name,
                    ran.stderr
                );
            }
            assert_eq!(
                ran.stderr.matches("error:").count(),
                1,
                "{}: one message",
                case.name
            );
            assert!(ran.stdout.is_empty(), "{}: {}", case.name, ran.stdout);
        }
    }
}
