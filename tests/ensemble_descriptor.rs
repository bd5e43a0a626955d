//! `tracksim ensemble --course-descriptor FILE`: each sample drives its own generated course,
//! the same one in any shard, so merged shards give exactly the one run's numbers.

use tracksim::cli::VehicleSource;
use tracksim::ensemble::samples_file::Shard;
use tracksim::jobs::ensemble::{merge_texts, run, samples_text, EnsembleOptions};

const DESCRIPTOR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/courses/munson-like.toml");

fn options(shard: Shard) -> EnsembleOptions {
    let mut o = EnsembleOptions::new(4, 5, vec![15.0, 45.0]);
    o.course_descriptor = Some(DESCRIPTOR.into());
    // Only the course varies, so different results between samples come from their courses.
    o.vary = vec!["course".into()];
    o.shard = shard;
    o.threads = Some(1);
    o
}

#[test]
fn each_sample_drives_its_own_course_and_shards_merge_to_the_one_run() {
    let vehicle = VehicleSource::from_arg(None).unwrap();
    let one = run(&vehicle, &options(Shard::WHOLE)).expect("runs");
    assert!(
        one.course_name.contains("munson-like"),
        "{}",
        one.course_name
    );
    assert!(one.file.parameters.is_empty(), "no course-file bands");
    let r = &one.file.results;
    assert_eq!(r.len(), 4);
    assert!(r.iter().all(|s| s.error.is_none()), "{r:?}");
    let deltas: Vec<f64> = r.iter().map(|s| s.targets[1].steer_delta_pct).collect();
    assert!(
        deltas.windows(2).any(|w| w[0] != w[1]),
        "the courses differ between samples: {deltas:?}"
    );
    let shards: Vec<(String, String)> =
        [Shard { index: 2, count: 2 }, Shard { index: 1, count: 2 }]
            .into_iter()
            .map(|sh| {
                let part = run(&vehicle, &options(sh)).expect("shard runs");
                (
                    format!("shard {}", sh.index),
                    samples_text(&part.file).unwrap(),
                )
            })
            .collect();
    let merged = merge_texts(&shards).expect("merges");
    // Everything but the wall time, which is not a result.
    let key = |v: &[tracksim::ensemble::evaluate::SampleResult]| {
        v.iter()
            .map(|s| {
                (
                    s.index,
                    s.values.clone(),
                    s.targets.clone(),
                    s.error.clone(),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(key(&merged.results), key(&one.file.results));
    // A different descriptor is a different input: its shards do not merge with these.
    let mut other = options(Shard { index: 1, count: 2 });
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("d.toml");
    std::fs::write(
        &p,
        std::fs::read_to_string(DESCRIPTOR).unwrap().replace(
            "clearance_m = { value = 15.0,",
            "clearance_m = { value = 14.0,",
        ),
    )
    .unwrap();
    other.course_descriptor = Some(p);
    let o = run(&vehicle, &other).expect("runs");
    let mixed = vec![
        shards[0].clone(),
        ("other".to_string(), samples_text(&o.file).unwrap()),
    ];
    assert!(merge_texts(&mixed).is_err());
}
