//! Property tests over the model reader and the speed parsers (issue 15): mutated example
//! texts and arbitrary option strings give Ok or a clean Err, never a panic. Bounded to a
//! few hundred cases per property so the suite runs in seconds in CI.

use proptest::prelude::*;
use rotordyn::assembly::Rotor;
use rotordyn::model::{examples, Model};
use rotordyn::units;

/// The model texts that are mutated: native FE, native lumped (BRSB) and a ROSS file.
const TEXTS: [&str; 3] = [
    examples::FRISWELL_TOML,
    examples::BRSB_TOML,
    include_str!("../../../tests/data/ross/features.toml"),
];

/// Values a hostile user or a fuzzer puts into a numeric field.
const HOSTILE: [&str; 16] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "18446744073709551615",
    "100000",
    "1.8e308",
    "\"x\"",
    "[]",
    "0.5",
    "3",
];

/// Replaces the `k`-th number-like token of `text` (counted over all lines) by `v`.
fn replace_number(text: &str, k: usize, v: &str) -> String {
    let mut count = 0;
    let mut out = String::with_capacity(text.len() + 16);
    for line in text.lines() {
        let code = line.split('#').next().unwrap_or("");
        let mut done = line.to_string();
        if let Some((key, val)) = code.split_once('=') {
            let t = val.trim();
            if t.parse::<f64>().is_ok() {
                if count == k {
                    done = format!("{key}= {v}");
                }
                count += 1;
            }
        }
        out.push_str(&done);
        out.push('\n');
    }
    out
}

/// Reads `text`; on success assembles the rotor too. Either may fail, neither may panic.
fn read_and_assemble(text: &str) {
    if let Ok(m) = Model::from_toml_str(text, "mutated.toml") {
        let _ = Rotor::assemble(&m);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_numbers_in_model_files_never_panic(t in 0usize..3, k in 0usize..80, v in 0usize..16) {
        read_and_assemble(&replace_number(TEXTS[t], k, HOSTILE[v]));
    }

    #[test]
    fn dropped_or_repeated_lines_never_panic(t in 0usize..3, k in 0usize..200, repeat in any::<bool>()) {
        let lines: Vec<&str> = TEXTS[t].lines().collect();
        let k = k % lines.len();
        let mut out: Vec<&str> = lines[..k].to_vec();
        if repeat {
            out.push(lines[k]);
            out.push(lines[k]);
        }
        out.extend_from_slice(&lines[k + 1..]);
        read_and_assemble(&out.join("\n"));
    }

    #[test]
    fn truncated_model_files_never_panic(t in 0usize..3, cut in 0usize..4000) {
        let text = TEXTS[t];
        let mut cut = cut.min(text.len());
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        read_and_assemble(&text[..cut]);
    }

    #[test]
    fn speed_parsers_give_bounded_values_or_errors(s in "\\PC{0,24}") {
        if let Ok(w) = units::parse_speed(&s) {
            prop_assert!(w == 0.0 || (units::MIN_SPEED_RAD_S..=units::MAX_SPEED_RAD_S).contains(&w));
        }
        if let Ok(v) = units::parse_speed_range(&s) {
            prop_assert!(v.len() <= units::MAX_RANGE_COUNT);
        }
    }

    #[test]
    fn structured_speed_ranges_give_bounded_values_or_errors(
        a in prop::sample::select(vec!["0", "1e308", "1e-300", "-1", "nan", "6000rpm", "10hz", "300rad/s", ""]),
        b in prop::sample::select(vec!["0", "1e308", "1e-300", "6000rpm", "50hz", "1e6rad/s", "inf", "x"]),
        n in prop::sample::select(vec!["0", "1", "2", "61", "100000", "100001", "4294967296", "18446744073709551615", "-3", "1.5"]),
    ) {
        if let Ok(v) = units::parse_speed_range(&format!("{a}:{b}:{n}")) {
            prop_assert!(!v.is_empty() && v.len() <= units::MAX_RANGE_COUNT);
            prop_assert!(v.iter().all(|w| w.is_finite() && *w <= units::MAX_SPEED_RAD_S));
        }
    }
}
