"""A small parameter study from Python: rank the bands, plot peak growth vs the varied parameter.

    pip install maturin pandas matplotlib && maturin develop --release -m crates/python/Cargo.toml
    python examples/python/study.py [OUT_DIR]

Runs the pad-stiffness study of sweeps/study-pad-stiffness.json on a coarser
grid (4 stiffnesses × 10–100 Hz in 0.1 Hz steps × N = 1..30, about 108 000
cells: a few seconds on two cores), ranks its bands by peak growth with pandas and
draws the peak growth rate of each hot-spot number against the stiffness into
OUT_DIR/peak-growth.png (matplotlib, Agg backend: no display needed).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import judder  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python-study")

spec = {
    "name": "python-study",
    "speed_hz": {"from": 10, "to": 100, "step": 0.1},
    "hot_spots": {"from": 1, "to": 30},
    "rates": {"mode": "fixed", "alpha": 1.0, "beta": 1.0},
    "vary": [{"param": ["mechanical.ki", "mechanical.ko"], "from": 3e6, "to": 1.5e7, "steps": 4, "scale": "log"}],
}


def progress(done: int, total: int) -> None:
    print(f"\r{done}/{total} cells", end="", file=sys.stderr, flush=True)


result = judder.sweep(spec, out=out, progress=progress)
print(file=sys.stderr)

# study.csv's rows: one per set, hot-spot number and series (anti-phase, in-phase, rightmost).
bands = pd.DataFrame(result.bands)
param = result.columns[0]  # mechanical.ki (ko varies with it)
verdict = bands[bands["branch"] == "rightmost"].dropna(subset=["peak_growth_per_s"])
ranked = verdict.sort_values("peak_growth_per_s", ascending=False)
print("Most dangerous bands (rightmost root of each strip, peak growth rate in 1/s):")
print(ranked[[param, "hot_spots", "peak_speed_hz", "peak_growth_per_s", "unstable_fraction"]].head(10).to_string(index=False))

# The eight hot-spot numbers with the highest peak over the study.
top = verdict.groupby("hot_spots")["peak_growth_per_s"].max().nlargest(8).index
fig, ax = plt.subplots(figsize=(7, 4.5))
for n, group in verdict[verdict["hot_spots"].isin(top)].groupby("hot_spots"):
    group = group.sort_values(param)
    ax.plot(group[param], group["peak_growth_per_s"], marker="o", label=f"N = {n}")
ax.axhline(0, color="black", linewidth=0.8)
ax.set_xscale("log")
ax.set_xlabel(f"{param} = mechanical.ko (N/m)")
ax.set_ylabel("peak growth rate σω (1/s)")
ax.set_title("Hot judder: peak growth vs pad stiffness (the 8 worst hot-spot numbers)")
ax.legend(fontsize="small", ncol=2)
fig.tight_layout()
png = out / "peak-growth.png"
fig.savefig(png, dpi=120)
print(f"wrote {png}")
