//! `sortie report`: the HTML page holds non-empty inline SVG plots and the PNG impact plots are
//! PNG files; headless Chromium opens the page and draws it.
//!
//! The Chromium test uses `/usr/bin/chromium` (or `$SORTIE_CHROMIUM`). Without it the test is
//! skipped with a note, unless `SORTIE_REQUIRE_CHROMIUM=1` (set by `scripts/test.sh` and so by
//! CI), where it fails.

use crate::util::*;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs a small quickstart (50 samples x 2 winds, with trajectories and a few failed runs)
/// into `dir/q` and reports it; returns the HTML path.
fn small_report(dir: &Path) -> PathBuf {
    let c = campaign("quickstart.yaml");
    let mut args = vec!["run", c.to_str().unwrap(), "--out", "q", "--set", "runs=50"];
    args.extend(SMALL);
    // A wide dry-mass spread makes some runs' inputs invalid, so the failures table has rows.
    args.extend(["--set", "dispersions[0].normal.std=5"]);
    sortie_ok(dir, &args);
    let out = sortie_ok(dir, &["report", "q", "--resamples", "50", "--out", "q/r.html"]);
    assert!(text(&out).contains("report:"), "{}", text(&out));
    dir.join("q/r.html")
}

/// The `<svg ...>...</svg>` elements of a page.
fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(a) = rest.find("<svg") {
        let end = rest[a..].find("</svg>").expect("a closed svg") + a + "</svg>".len();
        out.push(&rest[a..end]);
        rest = &rest[end..];
    }
    out
}

#[test]
fn report_has_svg_plots_and_png_impact_plots() {
    let t = tempdir();
    let html_path = small_report(t.path());
    let html = std::fs::read_to_string(&html_path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(!html.contains("<script"), "the page needs no scripts");
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"), "no remote assets");
    let plots = svgs(&html);
    assert!(plots.len() >= 4, "{} svg elements", plots.len());
    for (k, s) in plots.iter().enumerate() {
        let drawn = ["<circle", "<polyline", "<path", "<rect", "<polygon", "<line"]
            .iter()
            .map(|e| s.matches(e).count())
            .sum::<usize>();
        assert!(drawn >= 5, "svg {k} has {drawn} drawn elements");
        assert!(s.contains("<text"), "svg {k} has no text");
    }
    // One impact plot per wind scenario, with 1-3 sigma ellipses and CEP.
    for label in ["wind_scenario=calm", "wind_scenario=westerly_bl"] {
        assert!(html.contains(&format!("Impact points, grid_cell=0,{label}")), "{label}");
    }
    for needle in [
        "1-sigma ellipse",
        "3-sigma ellipse",
        "CEP50",
        "launch point",
        "empirical CDF",
        "convergence",
        "Ground track",
        "Altitude against range",
        "Failures",
    ] {
        assert!(html.contains(needle), "no `{needle}` in the page");
    }
    assert!(html.contains("<th>run_index</th>"), "the failed runs are listed");
    for k in 0..2 {
        let png = std::fs::read(t.path().join(format!("q/r-impact-{k}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        assert!(png.len() > 10_000, "{} bytes", png.len());
    }
}

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SORTIE_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let p = PathBuf::from("/usr/bin/chromium");
    p.exists().then_some(p)
}

#[test]
fn headless_chromium_renders_the_report() {
    let Some(chrome) = chromium() else {
        assert!(
            std::env::var("SORTIE_REQUIRE_CHROMIUM").is_err(),
            "SORTIE_REQUIRE_CHROMIUM is set but no Chromium was found"
        );
        eprintln!("skipped: no /usr/bin/chromium and no SORTIE_CHROMIUM");
        return;
    };
    let t = tempdir();
    let html = small_report(t.path());
    let url = format!("file://{}", html.canonicalize().unwrap().display());
    let profile = t.path().join("profile");
    let base = |c: &mut Command| {
        c.args(["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"])
            .arg(format!("--user-data-dir={}", profile.display()))
            .current_dir(t.path());
    };
    let mut dump = Command::new(&chrome);
    base(&mut dump);
    let out = dump.args(["--dump-dom", &url]).output().expect("chromium runs");
    assert!(out.status.success(), "chromium --dump-dom: {}", String::from_utf8_lossy(&out.stderr));
    let dom = String::from_utf8_lossy(&out.stdout);
    let plots = svgs(&dom);
    assert!(plots.len() >= 4, "{} svg elements in the DOM", plots.len());
    for s in &plots {
        let head = &s[..s.find('>').unwrap()];
        for attr in ["width=\"", "height=\""] {
            let v: f64 = head
                .split(attr)
                .nth(1)
                .and_then(|r| r.split('"').next())
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("no numeric {attr} in {head}"));
            assert!(v > 0.0, "{head}");
        }
        assert!(s.contains("<polyline") || s.contains("<path") || s.contains("<circle"), "an empty svg");
    }
    let shot = t.path().join("shot.png");
    let mut cap = Command::new(&chrome);
    base(&mut cap);
    let out = cap
        .arg(format!("--screenshot={}", shot.display()))
        .args(["--window-size=1200,3000", &url])
        .output()
        .expect("chromium runs");
    assert!(out.status.success(), "chromium --screenshot: {}", String::from_utf8_lossy(&out.stderr));
    let png = std::fs::read(&shot).expect("a screenshot");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // A blank 1200x3000 page compresses to a few KB; the drawn plots make it far larger.
    assert!(png.len() > 50_000, "screenshot of {} bytes", png.len());
}
