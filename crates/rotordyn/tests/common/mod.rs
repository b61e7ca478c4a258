//! Helpers shared by the integration tests that read the ROSS reference data.
#![allow(dead_code)]

use serde_json::Value;
use std::path::PathBuf;

/// A file of tests/data/ross.
pub fn ross_data(name: &str) -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/ross")
        .join(name)
}

/// A JSON file of tests/data/ross.
pub fn ross_json(name: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(ross_data(name)).unwrap()).unwrap()
}

/// A JSON array of numbers.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}
