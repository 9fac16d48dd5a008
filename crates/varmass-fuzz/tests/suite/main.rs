//! The fuzzer's tests: a fixed seed and count of mutated examples with no
//! finding, and property tests of the formula parser and the reader's
//! numbers.

mod fixed_seed_run;
mod formula_properties;
mod reader_numbers;
