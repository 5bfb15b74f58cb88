"""Overhead of driving a Duffing continuation from Python vs the `shipcargo hbm` CLI on the same TOML.

    cargo build --release -p shipcargo-cli && python3 python/benchmarks/overhead.py [--repeat 20]

Prints the median wall time of
  * the CLI process (`shipcargo hbm duffing.toml --out r.csv`, includes start-up, TOML parse, CSV write),
  * the CLI's own reported continuation wall time (`--json` summary),
  * the Python call `System.from_toml(path).run()` in a running interpreter (includes TOML parse, JSON
    conversion, the continuation, building the Branch),
  * a fresh `python3 -c` process doing the same (includes interpreter start-up and `import shipcargo`),
and the ratios Python / CLI.
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]

# NLvib example 01 (Duffing), H = 7, N = 29, omega 0.5 -> 1.6 rad/s.
TOML = """
[system]
mass = [[1.0]]
damping = [[0.05]]
stiffness = [[1.0]]
[excitation]
cos = [0.18]
[[nonlinear]]
type = "cubic_spring"
direction = [1.0]
stiffness = 0.1
[hbm]
harmonics = 7
samples = 29
[continuation]
from = 0.5
to = 1.6
step = 0.01
"""


def median_time(fn, repeat):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--cli", default=str(ROOT / "target" / "release" / "shipcargo"))
    a = ap.parse_args()
    from shipcargo import hbm

    with tempfile.TemporaryDirectory() as d:
        p = pathlib.Path(d) / "duffing.toml"
        p.write_text(TOML)
        out = pathlib.Path(d) / "r.csv"
        cli = [a.cli, "hbm", str(p), "--out", str(out)]
        subprocess.run(cli, check=True, capture_output=True)  # warm the page cache
        t_cli = median_time(lambda: subprocess.run(cli, check=True, capture_output=True), a.repeat)
        summary = json.loads(subprocess.run(cli + ["--json"], check=True, capture_output=True, text=True).stdout)
        sys_ = hbm.System.from_toml(p)
        b = sys_.run()
        t_py = median_time(lambda: hbm.System.from_toml(p).run(), a.repeat)
        code = f"from shipcargo import hbm; hbm.System.from_toml({str(p)!r}).run()"
        t_proc = median_time(lambda: subprocess.run([sys.executable, "-c", code], check=True), max(3, a.repeat // 3))
    print(f"points: Python {len(b)}, CLI {summary.get('points')}")
    print(f"CLI process (start-up + solve + CSV)     {t_cli * 1e3:8.2f} ms")
    print(f"CLI reported continuation wall time     {float(summary.get('wall_time_s', float('nan'))) * 1e3:8.2f} ms")
    print(f"Python in-process System.run()          {t_py * 1e3:8.2f} ms   ratio {t_py / t_cli:5.2f}x CLI process")
    print(f"Python fresh process (import + run)     {t_proc * 1e3:8.2f} ms   ratio {t_proc / t_cli:5.2f}x CLI process")
    print(f"Branch.wall_time_s (Rust, from Python)  {b.wall_time_s * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
