"""The shear test's figure: tau against sigma_n, the DEM yield points and their fitted loci (one
per pair force) beside the measured locus tau = C + sigma tan(phi) (analysis.findings.shear).
Stresses positive in compression (normal) and against the shear, as a shear tester gives them."""
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from analysis.figures.bulk import save_png  # noqa: E402

COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown")


def yield_loci(loci, out_dir):
    """Yield points (dots: one per run), pre-shear points (open squares), the pooled DEM loci
    (solid, extended to their tensile intercept -C / tan phi) and the measured one (dashed)."""
    if not loci:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    top = 0.0
    for k, loc in enumerate(loci):
        color = COLORS[k % len(COLORS)]
        pts = loc["points"]
        sig = [q["normal_stress_Pa"] for q in pts]
        tau = [q["shear_stress_Pa"] for q in pts]
        top = max([top] + sig)
        label = "%s (N = %d, seeds %s)" % (loc["force_label"], loc["n_spheres"], ",".join(map(str, loc["seeds"])))
        ax.scatter(sig, tau, color=color, s=16, label=label)
        if loc.get("preshear_point"):
            ax.scatter(*loc["preshear_point"], facecolors="none", edgecolors=color, marker="s", s=40)
            top = max(top, loc["preshear_point"][0])
        fit = loc.get("pooled")
        if fit:
            lo = -fit["cohesion_Pa"] / fit["tan_phi"] if fit["tan_phi"] > 0 else 0.0
            xs = [min(0.0, lo), top * 1.05]
            ax.plot(xs, [fit["cohesion_Pa"] + fit["tan_phi"] * x for x in xs], color=color, lw=1.2,
                    label="fit: C = %.3g Pa, $\\varphi$ = %.3g°" % (fit["cohesion_Pa"], fit["friction_angle_deg"]))
    C, phi = loci[0]["measured_cohesion_Pa"], loci[0]["measured_friction_angle_deg"]
    st = loci[0]["measured_tensile_strength_Pa"]
    xs = [-st, top * 1.05]
    ax.plot(xs, [C + math.tan(math.radians(phi)) * x for x in xs], color="k", ls="--", lw=1,
            label="measured: C = %.3g Pa, $\\varphi$ = %.3g°" % (C, phi))
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.axvline(0.0, color="grey", lw=0.5)
    ax.set_xlabel("normal stress $\\sigma_n$ [Pa] (compression positive)")
    ax.set_ylabel("shear stress $\\tau$ [Pa]")
    ax.set_title("Yield loci: DEM packings against the measured powder")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    return save_png(fig, out_dir, "shear_yield_locus")


def draw(loci, out_dir):
    """Every shear figure; returns {name: png path or None}."""
    return {"shear_yield_locus": yield_loci(loci, out_dir)}
