//! Bad topology files get an error naming the key or range and the free members; never a panic.

use tracksim::vehicle::{TransmissionFile, BRADLEY_M2A2_TOML};

fn load_modified(from: &str, to: &str) -> String {
    assert!(
        BRADLEY_M2A2_TOML.contains(from),
        "test edit target `{from}` missing"
    );
    let text = BRADLEY_M2A2_TOML.replacen(from, to, 1);
    match TransmissionFile::load("bad.toml", &text) {
        Ok(_) => panic!("edit `{from}` -> `{to}` should fail"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unknown_member_is_named_with_its_key() {
    let e = load_modified("b = \"R.ring\"", "b = \"X.ring\"");
    assert!(
        e.contains("bad.toml") && e.contains("transmission.connection[0].b"),
        "{e}"
    );
    assert!(e.contains("unknown member `X.ring`"), "{e}");
}

#[test]
fn missing_tooth_count_is_named() {
    let e = load_modified("sun_teeth = 36", "");
    assert!(
        e.contains("transmission.planetary[2].sun_teeth") && e.contains("missing"),
        "{e}"
    );
}

#[test]
fn non_positive_tooth_count_is_rejected() {
    let e = load_modified("ring_teeth = 70", "ring_teeth = 0");
    assert!(e.contains("transmission.planetary[5].ring_teeth"), "{e}");
    let e = load_modified("teeth = [[37, 74]]", "teeth = [[37, -74]]");
    assert!(
        e.contains("transmission.gear[2].teeth[0]") && e.contains("positive"),
        "{e}"
    );
}

#[test]
fn a_range_with_nothing_engaged_names_the_free_members() {
    let e = load_modified("engaged = [\"B2\"]", "engaged = []");
    assert!(
        e.contains("range `2`") && e.contains("19 speed equations for 20"),
        "{e}"
    );
    assert!(
        e.contains("members left free:") && e.contains("L.ring") && e.contains("3.ring"),
        "{e}"
    );
}

#[test]
fn a_singular_square_range_names_the_free_members() {
    // A clutch that ties two members already on one shaft adds no information: square but singular.
    let text = BRADLEY_M2A2_TOML
        .replacen(
            "[[transmission.range]]\nname = \"2\"\nengaged = [\"B2\"]",
            "[[transmission.clutch]]\nname = \"KX\"\na = \"L.ring\"\nb = \"R.ring\"\n\n[[transmission.range]]\nname = \"2\"\nengaged = [\"KX\"]",
            1,
        );
    assert_ne!(text, BRADLEY_M2A2_TOML);
    let e = TransmissionFile::load("bad.toml", &text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("range `2`") && e.contains("singular"), "{e}");
    assert!(e.contains("3.ring"), "{e}");
}

#[test]
fn an_over_determined_range_is_rejected() {
    let e = load_modified("engaged = [\"B2\"]", "engaged = [\"B2\", \"B1\"]");
    assert!(
        e.contains("21 speed equations for 20") && e.contains("over-determined"),
        "{e}"
    );
}

#[test]
fn unknown_engaged_element_is_named() {
    let e = load_modified("engaged = [\"K3\"]", "engaged = [\"K9\"]");
    assert!(
        e.contains("unknown element `K9`") && e.contains("B1"),
        "{e}"
    );
}

#[test]
fn malformed_toml_names_the_file_and_line() {
    let text =
        BRADLEY_M2A2_TOML.replacen("final_drive_ratio = 4.0", "final_drive_ratio = = 4.0", 1);
    let e = TransmissionFile::load("bad.toml", &text)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.toml") && e.contains("line"), "{e}");
}
