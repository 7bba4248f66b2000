//! The film's time bins (docs/transient.md): parsed in ns or metres of optical path, with located
//! errors for impossible values and warnings for time parameters without bins.

use std::path::Path;

fn parse(film: &str) -> Result<cherenkov_scene::Scene, String> {
    let text = format!("{film}\nWorldBegin\n");
    cherenkov_scene::parse_str(&text, "t.pbrt", Path::new(".")).map_err(|e| e.to_string())
}

#[test]
fn film_time_bins_are_read_in_ns_or_metres() {
    let s = parse(r#"Film "transient" "float timestart" [ 2 ] "float timebin" [ 0.25 ] "integer timebins" [ 16 ]"#)
        .unwrap();
    let t = s.film.time.unwrap();
    assert_eq!(
        (t.start_ns, t.bin_ns, t.bins, t.unwarped),
        (2.0, 0.25, 16, false)
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let s = parse(r#"Film "rgb" "float timebin" [ 0.299792458 ] "integer timebins" [ 4 ] "string timeunit" "m" "bool timeunwarped" true"#)
        .unwrap();
    let t = s.film.time.unwrap();
    assert!((t.bin_ns - 1.0).abs() < 1e-12);
    assert!(t.unwarped);
    assert!(parse(r#"Film "rgb""#).unwrap().film.time.is_none());
}

#[test]
fn bad_time_bins_are_located_errors_and_stray_parameters_warn() {
    for (film, expect) in [
        (
            r#"Film "rgb" "integer timebins" [ 0 ] "float timebin" [ 1 ]"#,
            "1..=100000",
        ),
        (
            r#"Film "rgb" "integer timebins" [ 8 ]"#,
            "needs \"float timebin\"",
        ),
        (
            r#"Film "rgb" "integer timebins" [ 8 ] "float timebin" [ -1 ]"#,
            "positive \"timebin\"",
        ),
        (
            r#"Film "rgb" "integer timebins" [ 8 ] "float timebin" [ 1 ] "string timeunit" "s""#,
            "timeunit",
        ),
    ] {
        let e = parse(film).unwrap_err();
        assert!(
            e.contains(expect) && e.starts_with("t.pbrt:1:"),
            "{film}: {e}"
        );
    }
    let s = parse(r#"Film "rgb" "float timestart" [ 1 ]"#).unwrap();
    assert!(s.film.time.is_none());
    assert!(
        s.warnings
            .iter()
            .any(|w| w.message.contains("without \"integer timebins\"")),
        "{:?}",
        s.warnings
    );
}
