//! Ensembles: the model run over samples of the parameter bands ([`crate::bands`]), with
//! percentiles, where the paper's figures fall, and which band drives the spread.
//!
//! | file | what it holds |
//! |---|---|
//! | `attribution.rs` | the value of one suspect alone that meets the paper's mean steering delta at 15-35 km/h |
//! | `condition.rs` | keeping only the samples that meet Table 1's speed columns (rejection sampling) |
//! | `curvature.rs` | the curvature group: each sample's course GPS-sampled and refitted |
//! | `design.rs` | the Owen-scrambled Sobol design (deterministic per seed and sample index) |
//! | `evaluate.rs` | one sample: band numbers into the files, the quasi-dynamic laps and the dynamic laps (course and course straightened) at every target |
//! | `method.rs` | which model runs: quasi, dynamic or both |
//! | `stats.rs` | percentiles, and the percentile of a published figure |
//! | `sensitivity.rs` | first-order Sobol indices from the samples (given-data estimator) |
//! | `summary.rs` | the rows (P5-P50-P95 per target and the paper's percentiles) and the sensitivity list |
//! | `samples_file.rs` | the samples file a run or shard writes, and merging shards |

pub mod attribution;
pub mod condition;
pub mod curvature;
pub mod design;
pub mod evaluate;
pub mod method;
pub mod samples_file;
pub mod sensitivity;
pub mod stats;
pub mod summary;
