"""Figures of the bulk tensile tests: the stress-strain curves, and sigma_DEM / sigma_t(eq 2)
against the packing's porosity, per rolling resistance (analysis.findings.bulk computed them)."""

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from analysis.figures.style import save  # noqa: E402
from analysis.records import bulk_record  # noqa: E402

ROLLING_MARKERS = {"none": "o", "moment": "s", "locked": "^"}
ROLLING_COLORS = {"none": "tab:blue", "moment": "tab:orange", "locked": "tab:green"}


def save_png(fig, out_dir, name):
    """The project's one figure writer (analysis.figures.style.save: PNG and PDF, atomically); the PNG's path."""
    return next(path for path in save(fig, out_dir, name) if path.endswith(".png"))


def stress_strain(df, runs_dir, out_dir):
    """Each uniaxial and isotropic test's loading stress against strain, normalised by eq (2)'s
    strength at its porosity, coloured by rolling resistance."""
    tests = [t for t in ("uniaxial", "isotropic") if (df["test"] == t).any()]
    if not tests:
        return None
    fig, axes = plt.subplots(1, len(tests), figsize=(5 * len(tests), 4), sharey=True, squeeze=False)
    axes = axes[0]
    drawn = 0
    for ax, test in zip(axes, tests):
        sub = df[df["test"] == test]
        seen = set()
        for _, r in sub.iterrows():
            try:
                log = bulk_record.read_bulk_log(runs_dir, r["run_id"])
            except (OSError, ValueError):
                continue
            if not r["rumpf_molerus_strength_Pa"]:
                continue
            label = None if r["rolling"] in seen else "rolling: %s" % r["rolling"]
            seen.add(r["rolling"])
            ax.plot(100 * log["strain"], log["loading_stress_Pa"] / r["rumpf_molerus_strength_Pa"],
                    color=ROLLING_COLORS.get(r["rolling"], "grey"), lw=0.8, alpha=0.8, label=label)
            drawn += 1
        ax.axhline(1.0, color="k", ls="--", lw=0.8)
        ax.set_title("%s tension (%d tests)" % (test, len(sub)))
        ax.set_xscale("log")   # the contacts break within ~1e-4 of strain; the tail runs to the stop
        ax.set_xlabel("strain [%] (log)")
        ax.grid(alpha=0.3)
        if seen:
            ax.legend(fontsize=8)
    axes[0].set_ylabel("stress / eq (2)'s $\\sigma_t$ at the packing's porosity")
    axes[0].text(0.02, 0.95, "dashed: eq (2), $F(1-\\varepsilon)/(\\varepsilon d^2)$", transform=axes[0].transAxes,
                 fontsize=8, va="top")
    return save_png(fig, out_dir, "bulk_stress_strain") if drawn else None


def ratio_against_porosity(df, out_dir):
    """sigma_DEM / sigma_t(eq 2) of each test against its porosity: colour the rolling resistance,
    marker the test (circle uniaxial, diamond isotropic), hollow where the rolling resistance also
    acted in the preparation (a different, looser packing)."""
    ok = df[df["strength_ratio"].notna()]
    if not len(ok):
        return None
    fig, ax = plt.subplots(figsize=(8.2, 4.4))
    for (rolling, prep, test), g in ok.groupby(["rolling", "rolling_in_preparation", "test"]):
        color = ROLLING_COLORS.get(rolling, "grey")
        hollow = rolling != "none" and bool(prep)
        where = "" if rolling == "none" else (", from the cloud on" if prep else ", in the test only")
        ax.scatter(g["porosity"], g["strength_ratio"], marker="o" if test == "uniaxial" else "D", s=28,
                   facecolors="none" if hollow else color, edgecolors=color,
                   label="%s, rolling %s%s (%d)" % (test, rolling, where, len(g)))
    ax.axhline(1.0, color="k", ls="--", lw=0.8, label="eq (2)")
    ax.set_yscale("log")
    ax.set_xlabel("porosity $\\varepsilon$ of the unloaded packing")
    ax.set_ylabel("$\\sigma_{DEM} / \\sigma_t$(eq 2)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.set_title("Bulk strength of packings whose contacts pull off at F")
    return save_png(fig, out_dir, "bulk_ratio")


def calibration(cal, out_dir):
    """The bulk calibration's iterations: mean strength against pair force, the target line."""
    its = (cal or {}).get("iterations") or []
    if not its:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for k, it in enumerate(its):
        ax.scatter([it["pair_force_N"]] * len(it["strengths_Pa"]), it["strengths_Pa"], color="tab:blue", s=12)
        ax.scatter([it["pair_force_N"]], [it["mean_strength_Pa"]], color="k", marker="_", s=200)
        ax.annotate(str(k + 1), (it["pair_force_N"], it["mean_strength_Pa"]), fontsize=8, xytext=(4, 4),
                    textcoords="offset points")
    start = cal.get("sweep_point") or {}
    if start.get("pair_force_N") and start.get("strengths_Pa"):
        ax.scatter([start["pair_force_N"]] * len(start["strengths_Pa"]), start["strengths_Pa"], color="grey",
                   marker="x", s=20, label="the bulk sweep's seeds (start)")
    ax.axhline(cal["target_strength_Pa"], color="tab:red", ls="--", lw=1, label="measured $\\sigma_t$ (eq 1)")
    if cal.get("pair_force_F_vdW1_N"):
        ax.axvline(cal["pair_force_F_vdW1_N"], color="grey", ls=":", lw=1, label="$F_{vdW,1}$ (eq 2)")
    if cal.get("pair_force_N"):
        ax.axvline(cal["pair_force_N"], color="tab:green", lw=1, label="bulk-corrected F")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("pair pull-off force F [N]")
    ax.set_ylabel("packing strength [Pa]\n(dots: seeds, bars: mean, numbers: iteration)")
    ax.set_title("Bulk-corrected calibration")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return save_png(fig, out_dir, "bulk_calibration")


def draw(df, runs_dir, out_dir, cal=None):
    """Every bulk figure; returns {name: png path or None}."""
    return {"bulk_stress_strain": stress_strain(df, runs_dir, out_dir),
            "bulk_ratio": ratio_against_porosity(df, out_dir),
            "bulk_calibration": calibration(cal, out_dir)}
