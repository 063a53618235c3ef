"""Read a sortie results directory with polars, pandas and duckdb, independently.

Usage: python read_results.py DIR

Prints one JSON object to stdout:

    {"polars": {...}, "pandas": {...}, "duckdb": {...}}

each with keys rows, ok, failed (counts of the `status` values), mean_impact_range_m (mean of
`impact_range_m` over rows with status "ok", nulls ignored; null when there is none) and
trajectory_rows (rows of DIR/trajectories, or null when that folder does not exist); the
polars entry also has by_wind: per wind scenario mean, std, p50 and p99 of impact_range_m
over ok runs, compared with `sortie summarize`.
The integration test in tests/main.rs compares these numbers with its own. Any error exits
non-zero with a message on stderr.
"""

import json
import math
import os
import sys


def _num(x):
    """A JSON-safe float: None for null or NaN."""
    if x is None:
        return None
    x = float(x)
    return None if math.isnan(x) else x


def _check(d, table):
    folder = os.path.join(d, table)
    if not any(f.endswith(".parquet") for f in os.listdir(folder)):
        raise RuntimeError(f"{folder} holds no .parquet files")


def with_polars(d):
    import polars as pl

    runs = pl.read_parquet(f"{d}/runs/*.parquet")
    out = {
        "rows": runs.height,
        "ok": int((runs["status"] == "ok").sum()),
        "failed": int((runs["status"] == "failed").sum()),
        "mean_impact_range_m": _num(runs.filter(pl.col("status") == "ok")["impact_range_m"].mean()),
        "trajectory_rows": None,
        "by_wind": {},
    }
    if os.path.isdir(f"{d}/trajectories"):
        _check(d, "trajectories")
        out["trajectory_rows"] = pl.scan_parquet(f"{d}/trajectories/*.parquet").select(pl.len()).collect().item()
    # Per wind scenario statistics of impact_range_m over ok runs, to check `sortie summarize`
    # (percentiles by linear interpolation, numpy's and polars' default, Hyndman-Fan type 7).
    stats = (
        runs.filter(pl.col("status") == "ok")
        .group_by("wind_scenario")
        .agg(
            pl.col("impact_range_m").mean().alias("mean"),
            pl.col("impact_range_m").std().alias("std"),
            pl.col("impact_range_m").quantile(0.5, "linear").alias("p50"),
            pl.col("impact_range_m").quantile(0.99, "linear").alias("p99"),
        )
    )
    for row in stats.iter_rows(named=True):
        out["by_wind"][row["wind_scenario"]] = {k: _num(row[k]) for k in ("mean", "std", "p50", "p99")}
    # Impact dispersion per wind scenario with numpy: covariance of (north, east), 1-sigma
    # ellipse semi-axes (square roots of its eigenvalues) and the empirical CEP50 about the
    # mean point (median radial distance, linear interpolation).
    import numpy as np

    ok = runs.filter(pl.col("status") == "ok")
    for wind in out["by_wind"]:
        g = ok.filter(pl.col("wind_scenario") == wind)
        n, e = g["impact_n_m"].to_numpy(), g["impact_e_m"].to_numpy()
        cov = np.cov(np.vstack([n, e]))
        lam = np.linalg.eigvalsh(cov)
        r = np.hypot(n - n.mean(), e - e.mean())
        out["by_wind"][wind].update(
            {
                "semi_major_1sigma_m": float(np.sqrt(lam[1])),
                "semi_minor_1sigma_m": float(np.sqrt(lam[0])),
                "cep50_m": float(np.percentile(r, 50)),
                "r90_m": float(np.percentile(r, 90)),
            }
        )
    return out


def with_pandas(d):
    import pandas as pd

    runs = pd.read_parquet(os.path.join(d, "runs"), engine="pyarrow")
    ok = runs["status"] == "ok"
    out = {
        "rows": len(runs),
        "ok": int(ok.sum()),
        "failed": int((runs["status"] == "failed").sum()),
        "mean_impact_range_m": _num(runs.loc[ok, "impact_range_m"].mean()),
        "trajectory_rows": None,
    }
    if os.path.isdir(os.path.join(d, "trajectories")):
        _check(d, "trajectories")
        traj = pd.read_parquet(os.path.join(d, "trajectories"), engine="pyarrow", columns=["run_index"])
        out["trajectory_rows"] = len(traj)
    return out


def with_duckdb(d):
    import duckdb

    con = duckdb.connect()
    rows, ok, failed, mean = con.execute(
        "SELECT count(*), count(*) FILTER (WHERE status = 'ok'), count(*) FILTER (WHERE status = 'failed'), "
        "avg(impact_range_m) FILTER (WHERE status = 'ok') FROM read_parquet(?)",
        [f"{d}/runs/*.parquet"],
    ).fetchone()
    out = {"rows": rows, "ok": ok, "failed": failed, "mean_impact_range_m": _num(mean), "trajectory_rows": None}
    if os.path.isdir(os.path.join(d, "trajectories")):
        _check(d, "trajectories")
        (n,) = con.execute("SELECT count(*) FROM read_parquet(?)", [f"{d}/trajectories/*.parquet"]).fetchone()
        out["trajectory_rows"] = n
    con.close()
    return out


def main():
    if len(sys.argv) != 2:
        print("usage: python read_results.py DIR", file=sys.stderr)
        return 2
    d = sys.argv[1].rstrip("/") or "/"
    try:
        _check(d, "runs")
        result = {"polars": with_polars(d), "pandas": with_pandas(d), "duckdb": with_duckdb(d)}
    except Exception as e:  # noqa: BLE001 - any failure is reported the same way
        print(f"read_results.py: {d}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
