//! Issue 4 (review): event names. `stop_on` is checked against every event
//! the model will have, the built-in watches `apogee` and `impact`
//! included, in its "expected one of" list and its "did you mean"; a user
//! `[[events]]` entry may not take the name of one of the model's events.

use std::fs;

use crate::common::{place, position, scratch, varmass};

/// `varmass check` and `varmass run` of `text`: both must agree; returns
/// the exit code and stderr of `check`.
fn check(tag: &str, text: &str) -> (i32, String) {
    let dir = scratch(tag);
    let path = dir.join("case.toml");
    fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap();
    let checked = varmass(&["check", path]);
    let ran = varmass(&["run", path]);
    assert_eq!(checked.code, ran.code, "{}\n{}", checked.stderr, ran.stderr);
    (checked.code, checked.stderr)
}

const STAGE: &str = "[[rocket.stages]]\ndry_mass = 100.0\npropellant = 100.0\nexhaust_speed = 1000.0\nburn = { law = \"constant\", duration = 10.0 }\n";

fn rocket(keys: &str, rest: &str) -> String {
    format!(
        "[scenario]\nkind = \"rocket\"\n[rocket]\nt_end = 100.0\n{keys}\n{STAGE}[[rocket.forces]]\ntype = \"gravity\"\ng = 9.81\n{rest}"
    )
}

fn particle(keys: &str, rest: &str) -> String {
    format!(
        "[scenario]\nkind = \"particle\"\n[particle]\nmass = 10.0\nvelocity = 10.0\nt_end = 10.0\n{keys}\n[[particle.forces]]\ntype = \"gravity\"\ng = 9.81\n{rest}"
    )
}

#[test]
fn stop_on_lists_and_suggests_the_built_in_watches() {
    let text = rocket("stop_on = [\"impakt\"]", "");
    let (code, stderr) = check("impakt", &text);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(position(&stderr), place(&text, "\"impakt\""), "{stderr}");
    assert!(
        stderr.contains("= expected one of \"burnout\", \"apogee\" or \"impact\""),
        "{stderr}"
    );
    assert!(stderr.contains("did you mean `impact`?"), "{stderr}");
    // A two-stage rocket lists `staging` once.
    let text = rocket("stop_on = [\"stagin\"]", STAGE);
    let (code, stderr) = check("stagin", &text);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("= expected one of \"staging\", \"burnout\", \"apogee\" or \"impact\""),
        "{stderr}"
    );
    assert!(stderr.contains("did you mean `staging`?"), "{stderr}");
    // A particle with no stream: only the watches.
    let text = particle("stop_on = [\"apogie\"]", "");
    let (code, stderr) = check("apogie", &text);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("= expected one of \"apogee\" or \"impact\""),
        "{stderr}"
    );
    assert!(stderr.contains("did you mean `apogee`?"), "{stderr}");
    // The names listed are accepted.
    for name in ["impact", "apogee", "burnout"] {
        let (code, stderr) = check(name, &rocket(&format!("stop_on = [\"{name}\"]"), ""));
        assert_eq!(code, 0, "{name}: {stderr}");
    }
}

#[test]
fn a_user_event_may_not_reuse_a_model_event_name() {
    let event = |name: &str| format!("[[events]]\nname = \"{name}\"\nat = 3.0\n");
    // The review's case: `burnout` in a rocket.
    let text = rocket("", &event("burnout"));
    let (code, stderr) = check("burnout", &text);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(position(&stderr), place(&text, "\"burnout\""), "{stderr}");
    assert!(
        stderr.contains("the model already has an event named \"burnout\""),
        "{stderr}"
    );
    // A two-stage rocket's `staging`, a watch, a stream's own event name.
    let text = rocket("", &format!("{STAGE}{}", event("staging")));
    assert_eq!(check("staging", &text).0, 2);
    let text = rocket("watch = [\"apogee\"]", &event("apogee"));
    let (code, stderr) = check("apogee", &text);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(
        position(&stderr),
        place(&text, "\"apogee\"\nat"),
        "{stderr}"
    );
    let text = rocket("stop_on = [\"impact\"]", &event("impact"));
    assert_eq!(check("impact", &text).0, 2);
    let stream = "[[particle.streams]]\nname = \"tank\"\nkind = \"expel\"\nrate = { law = \"constant\", rate = 1.0, duration = 5.0 }\nvelocity = { relative = -100.0 }\nempty_event = \"dry\"\n";
    let text = particle("dry_mass = 5.0", &format!("{stream}{}", event("dry")));
    let (code, stderr) = check("dry", &text);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(position(&stderr), place(&text, "\"dry\"\nat"), "{stderr}");
    // A watch the model does not keep leaves its name free.
    let text = rocket("", &event("apogee"));
    let (code, stderr) = check("free", &text);
    assert_eq!(code, 0, "{stderr}");
    // The drum's `unwound`.
    let drum = "[scenario]\nkind = \"drum\"\n[drum]\nrope_mass = 2.0\nrope_length = 10.0\ndrum_radius = 0.1\ndrum_inertia = 0.06\ngravity = 9.81\ninitial_angle = 1.0\nvariant = \"exact\"\nt_end = 100.0\n";
    let text = format!("{drum}{}", event("unwound"));
    let (code, stderr) = check("unwound", &text);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(position(&stderr), place(&text, "\"unwound\""), "{stderr}");
}
