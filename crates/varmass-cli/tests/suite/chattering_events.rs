//! A run whose events keep firing (an event whose action puts the state
//! back just before its own zero, so that it fires again at once, 10 000
//! times) stops at the library's phase limit before its end: that is not an
//! answer, so `varmass run` fails with exit code 1, the time and the state,
//! and names the event, instead of exit 0 with `"stop": "phase_limit"`.

use std::fs;

use crate::common::{example, scratch, varmass_in};

#[test]
fn events_that_keep_firing_fail_with_exit_1_naming_the_event() {
    let mut text = fs::read_to_string(example("tsiolkovsky-free")).unwrap();
    text.push_str(
        r#"
[[events]]
name = "ping"
when = "x - 100"
direction = "rising"
actions = [{ set = { x = "99.9999" } }]
"#,
    );
    let dir = scratch("chatter");
    fs::write(dir.join("s.toml"), &text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--out", "out"]);
    assert_eq!(ran.code, 1, "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("the events kept firing: 10000 events (`ping` 10000 times)"),
        "{}",
        ran.stderr
    );
    assert!(ran.stderr.contains("state there:"), "{}", ran.stderr);
    assert!(!dir.join("out").exists(), "no output for a failed run");
    // Fired once (its action moves the state away for good), the same
    // event is an ordinary answer.
    fs::write(
        dir.join("once.toml"),
        text.replace(r#"x = "99.9999""#, r#"x = "0""#),
    )
    .unwrap();
    let ran = varmass_in(&dir, &["run", "once.toml"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
}
