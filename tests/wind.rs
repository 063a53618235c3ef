//! Wind scenarios and data files through the whole pipeline.

use crate::util::*;

#[test]
fn every_mean_wind_model_runs_and_pushes_the_impact() {
    let t = tempdir();
    let c = campaign("wind_profiles.yaml");
    sortie_ok(
        t.path(),
        &["run", c.to_str().unwrap(), "--out", "w", "--set", "runs=3", "--set", "integrator.dt_s=0.05"],
    );
    let b = read_dataset(&t.path().join("w/runs"));
    let wind = str_column(&b, "wind_scenario");
    let east = f64_column(&b, "impact_e_m");
    assert!(str_column(&b, "status").iter().all(|s| s.as_deref() == Some("ok")));
    for (w, e) in wind.iter().zip(&east) {
        let e = e.unwrap();
        match w.as_deref().unwrap() {
            // Launched due north in still air: no east displacement.
            "calm" => assert!(e.abs() < 1e-6, "{e}"),
            // A westerly makes the rocket weathercock into the wind, and the impact moves west.
            other => assert!(e < -100.0, "{other}: {e}"),
        }
    }
}

#[test]
fn bad_data_files_name_the_file_and_line() {
    let t = tempdir();
    let src = std::fs::read_to_string(campaign("wind_profiles.yaml"))
        .unwrap()
        .replace("../atmosphere/example_wind_profile.csv", "wind.csv")
        .replace("../atmosphere/example_sounding.csv", "air.csv")
        .replace(
            "vehicles/sounding_rocket.yaml",
            &campaign("vehicles/sounding_rocket.yaml").display().to_string(),
        );
    let c = write_campaign(t.path(), "c.yaml", &src);
    std::fs::write(
        t.path().join("air.csv"),
        "alt_m,temperature_k,pressure_pa\n0,288,101325\n1000,281,89876\n",
    )
    .unwrap();
    let cases = [
        ("agl_m,speed_mps,from_deg\n0,1,2\n10,2,NaN\n", "wind.csv:3"),
        ("agl_m,speed_mps,from_deg\n0,1,2\n0,2,3\n", "wind.csv:3"),
        ("# c\nagl_m,speed_mps\n0,1\n10,2\n", "expected columns"),
        ("agl_m,speed_mps,from_deg\n0,1,2\n10,2\n", "wind.csv:3"),
    ];
    for (body, want) in cases {
        std::fs::write(t.path().join("wind.csv"), body).unwrap();
        let out = sortie(t.path(), &["validate", c.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{want}");
        assert!(text(&out).contains(want), "{want}: {}", text(&out));
    }
    std::fs::write(t.path().join("wind.csv"), "alt_m,north_mps,east_mps\n0,1,2\n5000,2,3\n").unwrap();
    sortie_ok(t.path(), &["validate", c.to_str().unwrap()]);
    std::fs::write(t.path().join("air.csv"), "alt_m,temperature_k,density_kgpm3\n0,288,1.2\n-5,281,1.1\n")
        .unwrap();
    let out = sortie(t.path(), &["validate", c.to_str().unwrap()]);
    assert!(text(&out).contains("air.csv:3"), "{}", text(&out));
}

#[test]
fn the_spec_hash_covers_data_file_contents() {
    let t = tempdir();
    let src = std::fs::read_to_string(campaign("wind_profiles.yaml"))
        .unwrap()
        .replace("../atmosphere/example_wind_profile.csv", "wind.csv")
        .replace(
            "../atmosphere/example_sounding.csv",
            &campaign("../atmosphere/example_sounding.csv").display().to_string(),
        )
        .replace(
            "vehicles/sounding_rocket.yaml",
            &campaign("vehicles/sounding_rocket.yaml").display().to_string(),
        );
    let c = write_campaign(t.path(), "c.yaml", &src);
    std::fs::write(t.path().join("wind.csv"), "agl_m,speed_mps,from_deg\n0,1,270\n1000,5,270\n").unwrap();
    let args = ["run", c.to_str().unwrap(), "--out", "h", "--set", "runs=1", "--set", "integrator.dt_s=0.1"];
    sortie_ok(t.path(), &args);
    std::fs::write(t.path().join("wind.csv"), "agl_m,speed_mps,from_deg\n0,1,270\n1000,6,270\n").unwrap();
    let out = sortie(t.path(), &args);
    assert!(text(&out).contains("different campaign spec"), "{}", text(&out));
}
