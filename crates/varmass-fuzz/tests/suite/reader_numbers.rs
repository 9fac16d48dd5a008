//! Property tests of the reader's numbers (`[parameters]` values, read as
//! every number of a scenario is, by `scenario::reader::Node::number`): any
//! finite f64 written in TOML, shortest round-trip (`{:?}`), in exponent form
//! (`{:e}`) or with underscores between its digits, reads back to the same
//! bits; any i64 reads back as `i as f64`; an integer outside i64 is refused
//! at its place (line 4, column 5) as such (it was "must be a finite
//! number" before).

use proptest::prelude::*;
use varmass_cli::error::InputError;
use varmass_cli::kinds;
use varmass_cli::source::{Position, Source};

fn scenario(value: &str) -> Source {
    Source::new(
        "numbers.toml",
        format!(
            "[scenario]\nkind = \"ode\"\n[parameters]\nk = {value}\n[ode]\nvariables = [\"x\"]\ninitial = [1.0]\nrhs = [\"-x\"]\nspan = [0.0, 1.0]\n"
        ),
    )
}

/// What `k = value` reads as, or the refusal.
fn read(value: &str) -> Result<f64, InputError> {
    kinds::load_source(&scenario(value)).map(|s| s.parameters.entries[0].1)
}

/// `text` with `_` put between some of the digits of its mantissa.
fn with_underscores(text: &str, mask: u64) -> String {
    let mut out = String::new();
    let mut previous_digit = false;
    let mut exponent = false;
    for (i, c) in text.chars().enumerate() {
        exponent |= c == 'e';
        if c.is_ascii_digit() && previous_digit && !exponent && mask >> (i % 64) & 1 == 1 {
            out.push('_');
        }
        previous_digit = c.is_ascii_digit();
        out.push(c);
    }
    out
}

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        prop::sample::select(vec![
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            1e-300
        ]),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn a_float_reads_back_to_its_bits(x in finite(), mask in any::<u64>()) {
        let shortest = format!("{x:?}");
        for text in [shortest.clone(), format!("{x:e}"), with_underscores(&shortest, mask)] {
            let read = read(&text).map_err(|e| TestCaseError::fail(format!("`{text}`: {e}")))?;
            prop_assert_eq!(read.to_bits(), x.to_bits(), "`{}`", text);
        }
    }

    #[test]
    fn an_integer_reads_back_as_its_float(i in any::<i64>()) {
        let read = read(&i.to_string()).map_err(|e| TestCaseError::fail(format!("{i}: {e}")))?;
        prop_assert_eq!(read.to_bits(), (i as f64).to_bits());
    }

    #[test]
    fn an_integer_beyond_i64_is_refused_at_its_place(
        i in prop_oneof![(i64::MAX as i128 + 1)..i128::MAX, i128::MIN..(i64::MIN as i128)]
    ) {
        let error = read(&i.to_string()).err().ok_or_else(|| TestCaseError::fail(format!("{i} read")))?;
        prop_assert_eq!(error.position, Some(Position { line: 4, column: 5 }), "{}", error);
        prop_assert!(error.message.contains("integer outside the 64-bit range"), "{}", error);
    }
}
