"""analysis.figures and analysis.report on a synthetic study written by the fixture generator.

Every figure must be written as a non-empty PNG and PDF; the report must carry the calibrated
values of the calibration data given, embed every figure (the HTML as data: URIs) and say where
the study differs from the paper.
"""
import argparse
import base64
import io
import math
import os
import re
import sys
import warnings

import matplotlib.image as mpimg
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_reduce import run_params, write_run  # noqa: E402

from analysis import figures  # noqa: E402
from analysis.figures import style  # noqa: E402
from analysis.figures import calibration as calibration_figure  # noqa: E402
from analysis.figures import curves as curve_figures  # noqa: E402
from analysis.figures import paper as paper_figures  # noqa: E402
from analysis.cli import results_commands  # noqa: E402
from analysis.records import calibration as calibration_record  # noqa: E402
from analysis.physics import inverse  # noqa: E402
from analysis.physics import jkr  # noqa: E402
from analysis.config import params  # noqa: E402
from analysis.records import reduce  # noqa: E402
from analysis.physics import references  # noqa: E402
from analysis.report import build as report  # noqa: E402
from analysis.report import from_results as report_command  # noqa: E402
from analysis.report import html as report_html  # noqa: E402
from analysis.findings import seed as seed_findings  # noqa: E402
from analysis.findings import selection  # noqa: E402
from analysis.findings import strain as strain_findings  # noqa: E402
from analysis.records import io as records_io  # noqa: E402
from analysis.records import schema  # noqa: E402

JKR_GAMMAS = [1e-3, 0.05, 1.0, 10.0, 170.0]
LIN_KS = [1e5, 3e5, 1e6, 3e6]


def dt_error(dt):
    """Synthetic time-step error of the tensile force: +5 dt^2 (0.2 % at 2 %, 20 % at 20 %)."""
    return 1.0 + 5.0 * dt * dt


def make_figure_study(root):
    for g in JKR_GAMMAS:
        for dt in (0.01, 0.02, 0.2):
            write_run(os.path.join(root, "jkr"), "jkr_g%g_dt%g" % (g, dt), parameter=g, dt_fraction=dt,
                      force_factor=dt_error(dt), n_rows=40)
    for g in (1e-3, 1.0, 170.0):
        for dt in (0.02, 0.2):
            write_run(os.path.join(root, "jkr_seed"), "seed_g%g_dt%g" % (g, dt), protocol="seed",
                      parameter=g, dt_fraction=dt, n_rows=40)
    for k in LIN_KS:
        for dt in (0.01, 0.025, 0.2):
            write_run(os.path.join(root, "lin"), "lin_k%g_dt%g" % (k, dt), law="linear", parameter=k,
                      dt_fraction=dt, force_factor=dt_error(dt), n_rows=40)
    for k in (1e5, 1e6):
        for dt in (0.025, 0.2):
            write_run(os.path.join(root, "lin_seed"), "linseed_k%g_dt%g" % (k, dt), law="linear",
                      protocol="seed", parameter=k, dt_fraction=dt, n_rows=40)
    write_run(os.path.join(root, "base"), "dmt", law="dmt", dt_fraction=0.02, n_rows=40)
    write_run(os.path.join(root, "base"), "hertz", law="hertz", dt_fraction=0.02, n_rows=40)
    write_run(os.path.join(root, "jkr"), "jkr_truncated", parameter=0.05, dt_fraction=0.005, log="truncated")
    write_run(os.path.join(root, "jkr"), "jkr_unstable", parameter=0.05, dt_fraction=1.0,
              outcome="unstable", stable=False)


def make_calibration(p):
    """Calibration data by the calibrate step's contract, for both laws and both targets."""
    s = references.contact_setup(p)
    E, Rs, R = s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"], s["radius_m"]
    t = references.target_forces(p)
    results = []
    for law, pname in (("jkr", "surface_energy_J_m2"), ("linear", "energy_density_J_m3")):
        for target, F in (("F_vdW1", t["F_vdW1_N"]), ("F_vdW2", t["F_vdW2_N"])):
            a = inverse.parameter_for_force(law, F, E, Rs, R)[1]
            slope = inverse.sensitivity_log_log(law)
            sim = a * (1.0123 if law == "jkr" else 0.9871)
            runs = [{"parameter": a * f, "peak_tensile_force_N": F * f ** slope * 1.01} for f in (0.7, 0.9, 1.1, 1.3)]
            results.append({"law": law, "target": target, "target_force_N": F, "parameter_name": pname,
                            "analytic_parameter": a, "simulated_parameter": sim, "uncertainty": 0.0234 * sim,
                            "sensitivity_dlnF_dlnp": slope * 1.001, "simulated_force_N": F * 1.002,
                            "relative_error": 0.002, "runs": runs})
    return {"tolerance": 0.01, "protocol": "pulloff", "dt_fraction": 0.02, "results": results,
            "failures": [{"law": "dmt", "target": "F_vdW2", "target_force_N": t["F_vdW2_N"],
                          "reason": "not bracketed in 12 rounds"}]}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    base = tmp_path_factory.mktemp("study")
    runs = str(base / "runs")
    make_figure_study(runs)
    df = reduce.reduce_runs(runs)
    cal = make_calibration(run_params("jkr"))
    cal_path = str(base / "calibration.json")
    calibration_record.write_calibration(cal, cal_path)
    fig_dir = str(base / "figures")
    # PNG only: the PDFs double the drawing time; test_default_formats_are_png_and_pdf covers them
    with warnings.catch_warnings(), style.only_formats(["png"]):
        warnings.simplefilter("error", figures.FigureSkipped)      # nothing may be skipped here
        figs = figures.make_all_figures(df, fig_dir, calibration=cal, runs_dir=runs)
    return {"base": str(base), "runs": runs, "df": df, "cal": cal, "cal_path": cal_path,
            "fig_dir": fig_dir, "figs": figs}


def _check_files(paths, what, formats=("png",)):
    assert [os.path.splitext(p)[1] for p in paths] == ["." + f for f in formats], \
        "%s: expected the formats %s, got %s" % (what, list(formats), paths)
    magic = {"png": b"\x89PNG\r\n\x1a\n", "pdf": b"%PDF-"}
    for path, fmt in zip(paths, formats):
        with open(path, "rb") as fh:
            assert fh.read(len(magic[fmt])) == magic[fmt], "%s: %s is not a %s" % (what, path, fmt.upper())
        assert os.path.getsize(path) > 5000, "%s: %s too small to hold a figure (%d bytes)" % (
            what, path, os.path.getsize(path))


def test_every_figure_is_written(study):
    figs = study["figs"]
    # no paper-condition runs, no run of the non-adhesive-hole configuration
    expected = [n for n in figures.FIGURE_NAMES if not n.endswith(figures.PAPER_SUFFIX) and not n.startswith("holes_")]
    assert sorted(figs) == sorted(expected), "expected all of %s, got %s" % (expected, sorted(figs))
    for name, paths in figs.items():
        _check_files(paths, name)
    leftovers = [f for f in os.listdir(study["fig_dir"]) if f.startswith(".")]
    assert not leftovers, "temporary files left behind: %s" % leftovers


def _plot_cli(args):
    ap = argparse.ArgumentParser()
    results_commands.register(ap.add_subparsers(dest="cmd"))
    parsed = ap.parse_args(["plot"] + args)
    buf = io.StringIO()
    parsed.func(parsed, buf)
    return buf.getvalue()


def test_default_formats_are_png_and_pdf_and_formats_narrows_them(study, tmp_path):
    """Without --formats each figure is a PNG and a PDF; --formats png writes the PNG alone."""
    red = str(tmp_path / "reduced.csv")
    reduce.write_reduced(study["df"], red)
    _plot_cli([red, "--out", str(tmp_path / "both"), "--only", "calibration", "--calibration", study["cal_path"]])
    assert sorted(os.listdir(tmp_path / "both")) == ["calibration.pdf", "calibration.png"], os.listdir(tmp_path / "both")
    _check_files([str(tmp_path / "both" / n) for n in ("calibration.png", "calibration.pdf")], "calibration",
                 formats=("png", "pdf"))
    _plot_cli([red, "--out", str(tmp_path / "png"), "--only", "calibration", "--calibration", study["cal_path"],
               "--formats", "png"])
    assert os.listdir(tmp_path / "png") == ["calibration.png"], "expected the PNG alone, got %s" % os.listdir(
        tmp_path / "png")


def test_unknown_figure_format_is_a_usage_error(capsys):
    ap = argparse.ArgumentParser()
    results_commands.register(ap.add_subparsers(dest="cmd"))
    with pytest.raises(SystemExit) as exc:
        ap.parse_args(["plot", "reduced.csv", "--formats", "png,svgz"])
    assert exc.value.code == 2, "expected argparse's usage exit 2, got %r" % exc.value.code
    assert "svgz" in capsys.readouterr().err, "expected the bad format named in the message"


def test_seed_and_pulloff_side_by_side_and_the_plot_cli(study, tmp_path):
    """With both protocols the paper's figures have two panels: about twice as wide as the same
    figure drawn (here through the CLI) from the pulloff runs alone."""
    df = study["df"]
    red = str(tmp_path / "pulloff_only.csv")
    reduce.write_reduced(df[df["protocol"] != "seed"], red)
    ap = argparse.ArgumentParser()
    results_commands.register(ap.add_subparsers(dest="cmd"))
    args = ap.parse_args(["plot", red, "--out", str(tmp_path / "f"), "--only", "fig2a"])
    buf = io.StringIO()
    args.func(args, buf)
    assert sorted(os.listdir(tmp_path / "f")) == ["fig2a.pdf", "fig2a.png"], os.listdir(tmp_path / "f")
    assert "fig2a.png" in buf.getvalue(), buf.getvalue()
    one = mpimg.imread(str(tmp_path / "f" / "fig2a.png")).shape[1]
    for name in ("fig2a", "fig3", "fig4"):
        w = mpimg.imread(study["figs"][name][0]).shape[1]
        assert 1.5 < w / one < 2.3, "%s should have two panels, ~2x the width of one (%d vs %d px)" % (name, w, one)


def test_individual_figure_helpers(study):
    df = study["df"]
    assert selection.fig2b_surface_energy(df, 150.0) == 170.0, "nearest swept gamma to 150 is 170"
    assert selection.fig2b_surface_energy(df, 0.04) == 0.05, "nearest swept gamma to 0.04 is 0.05"
    only_one_dt = df[(df["law"] == "jkr") & (df["dt_fraction"] == 0.02)]
    assert selection.fig2b_surface_energy(only_one_dt) is None, "no gamma with two time steps: None"
    assert calibration_record.load_calibration(study["cal_path"]) == study["cal"], "calibration read from its JSON path"
    reps = strain_findings.pick_representative_runs(df, study["runs"])
    assert set(reps) == {"jkr", "linear", "dmt"}, "hertz has no tensile force so no usable run; got %s" % set(reps)
    assert [r["dt_fraction"] for r in reps["jkr"]] == [0.01, 0.2], "smallest and largest step of the median gamma"
    # a_0 / R = (4 pi gamma R*^2 / E*)^(1/3) / R with R* = 25 um, E* = 1.333e8 Pa, R = 50 um: 0.0168, 0.0622,
    # 0.168, 0.362 and 0.934 for the swept gammas: 1e-3, 0.05 and 1 are below 0.1, their median is 0.05
    small = [g for g in JKR_GAMMAS if (4 * math.pi * g * 25e-6 ** 2 / (2.5e8 / 1.875)) ** (1 / 3) / 50e-6 < 0.1]
    assert small == [1e-3, 0.05, 1.0], "a_0/R < 0.1 for gamma = 1e-3, 0.05, 1 only, got %s" % small
    assert reps["jkr"][0]["parameter"] == 0.05, "median of the small-strain gammas %s is 0.05" % small


def test_missing_data_skips_with_a_warning(study, tmp_path):
    df = study["df"]
    jkr_only = df[df["law"] == "jkr"]
    with pytest.warns(figures.FigureSkipped, match="no usable linear-cohesion runs"):
        assert paper_figures.fig4(jkr_only, str(tmp_path)) == []
    # logs without the force column: the force-overlap figure is skipped, not a crash
    runs = tmp_path / "runs"
    write_run(str(runs), "r", parameter=0.05)
    log = runs / "r.csv"
    lines = log.read_text().splitlines()
    force = schema.LOG_INDEX["normal_force_N"]
    log.write_text("\n".join(",".join(c for j, c in enumerate(l.split(",")) if j != force) for l in lines) + "\n")
    red = reduce.reduce_runs(str(runs))
    with pytest.warns(figures.FigureSkipped, match="normal_force_N"):
        assert curve_figures.fig_force_overlap(red, str(tmp_path / "f")) == []
    with pytest.warns(figures.FigureSkipped):
        assert calibration_figure.fig_calibration(None, str(tmp_path)) == []
    with pytest.raises(ValueError, match="results"):
        calibration_record.load_calibration({"tolerance": 0.01})


@pytest.fixture(scope="module")
def written_report(study):
    res = os.path.join(study["base"], "results")
    p = params.load()
    paths = report.write_report(res, study["df"], study["cal"], report_command.convergence_findings(study["df"], 1e-2),
                                study["figs"], p, runs_dir=study["runs"], calibration_path=study["cal_path"])
    with open(paths["markdown"], encoding="utf-8") as fh:
        md = fh.read()
    with open(paths["html"], encoding="utf-8") as fh:
        page = fh.read()
    return res, paths, md, page


LAW_WORDS = {"jkr": "JKR", "linear": "linear cohesion"}
PAPER_DT_PERCENT = {"jkr": "2", "linear": "2.5"}   # Lupo et al. (2019): the steps the paper says are needed


def _percent(fraction):
    return "%g" % (100.0 * fraction)


@pytest.mark.parametrize("law, protocol", [("jkr", "pulloff"), ("jkr", "seed"), ("linear", "pulloff"),
                                           ("linear", "seed")])
def test_time_step_section_states_the_convergence_tables_numbers(study, written_report, law, protocol):
    """The report's time-step bullet of a law and protocol: its group count, the largest step every
    group converged at and the first divergent step are those of the convergence table, and it
    quotes the paper's step (2 % JKR, 2.5 % linear cohesion)."""
    _, _, md, _ = written_report
    section = md[md.index("### Time step: 2 % and 2.5 %"):]
    bullets = [ln for ln in section.splitlines() if ln.startswith("- %s, protocol %s:" % (LAW_WORDS[law], protocol))]
    assert len(bullets) == 1, "expected one bullet for %s %s, got %s" % (law, protocol, bullets)
    t = report_command.convergence_findings(study["df"], 1e-2)["table"]
    g = t[(t["law"] == law) & (t["protocol"] == protocol)]
    want = ["in all %d groups" % len(g), "for every dt <= %s %% of dt_R" % _percent(g["largest_converged_dt_fraction"].min()),
            "the paper says %s %% is needed" % PAPER_DT_PERCENT[law]]
    divergent = g["first_divergent_dt_fraction"].dropna()
    if len(divergent):
        want.append("first leaves that band at %s %%" % _percent(divergent.min()))
    for text in want:
        assert text in bullets[0], "expected %r (from the convergence table) in: %s" % (text, bullets[0])


def test_report_has_the_calibrated_values(study, written_report):
    _, _, md, page = written_report
    for r in study["cal"]["results"]:
        for value, what in ((r["simulated_parameter"], "calibrated"), (r["analytic_parameter"], "analytic"),
                            (r["uncertainty"], "uncertainty")):
            text = "%.4g" % value if what != "uncertainty" else "%.2g" % value
            assert text in md, "report must give the %s %s of %s/%s: %s" % (what, text, r["law"], r["target"], text)
            assert text in page, "HTML must give %s of %s/%s" % (text, r["law"], r["target"])
    assert "F_vdW1" in md and "F_vdW2" in md
    assert "**Not calibrated**: dmt, target F_vdW2" in md and "not bracketed in 12 rounds" in md, \
        "a failed calibration must be reported"
    assert "python -m analysis calibrate --params params/default.yaml --runs-dir" in md \
        and "--set simulation.dt_fraction=0.02" in md, \
        "the command regenerating the calibration must be given, with the report's parameter file"


def test_report_embeds_every_figure(study, written_report):
    res, _, md, page = written_report
    for name, paths in study["figs"].items():
        rel = os.path.relpath(paths[0], res).replace(os.sep, "/")
        assert "](%s)" % rel in md, "report.md must embed %s as ![..](%s)" % (name, rel)
        assert "--only %s" % name in md, "report.md must give the command regenerating %s" % name
    uris = re.findall(r'<img alt="[^"]*" src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert len(uris) == len(study["figs"]), "expected %d embedded PNGs, found %d" % (len(study["figs"]), len(uris))
    with open(study["figs"]["fig2a"][0], "rb") as fh:
        assert base64.b64decode(uris[0]) == fh.read(), "the first data URI must be fig2a's PNG, byte for byte"
    assert not re.search(r'src="(?!data:)', page), "the HTML must not link any external file"


def test_report_says_where_it_differs_from_the_paper(study, written_report):
    _, _, md, page = written_report
    p = reduce.params_from_table(study["df"])
    s = references.contact_setup(p)
    F170 = jkr.JKRCurve(170.0, s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"]).pulloff_force
    assert "%.3g N" % F170 in md, "gamma = 170 J/m2 gives F_c = %.3g N; the report must say so" % F170
    assert abs(F170 - 0.040) < 0.001, "docs/physics.md#worked-numbers: F_c(170 J/m2, R* = 25 um) = 0.040 N, got %g" % F170
    assert "3πγR\\*" in md and "eq (8)" in md and "1.5πγR\\*" in md, "the factor of two must be discussed"
    assert "orders of magnitude" in md
    assert "%.3g N" % s["weight_N"] in md, "the seed section must compare with the weight %.3g N" % s["weight_N"]
    # the synthetic pull-offs reproduce 3 pi gamma R* (x dt error), not eq (8)
    m = re.search(r"median ([0-9.]+)\), i\.e\. ([0-9.]+) × the eq \(8\)", md)
    assert m and abs(float(m.group(1)) - 1.0) < 0.02 and abs(float(m.group(2)) - 2.0) < 0.05, \
        "expected simulated/F_c ~ 1 and /eq(8) ~ 2, got %s" % (m.groups() if m else None)
    # the generator's seed runs stay seated (bottom_contact 1 throughout): every one is classified
    # seated, its largest tension at a seated step, and the groups table says so
    seed = seed_findings.seed_analysis(study["df"], p, study["runs"])
    assert len(seed["runs"]) == 10, "the study has 6 JKR + 4 linear seed runs, got %d" % len(seed["runs"])
    for r in seed["runs"]:
        assert r["course"] == seed_findings.SEATED and r["peak_at"] == seed_findings.PEAK_SEATED, \
            "%s: expected seated with its peak seated, got %s, %s" % (r["run_id"], r["course"], r["peak_at"])
        assert r["peak_N"] == pytest.approx(r["seated_peak_N"], rel=1e-9), \
            "%s: the summary's peak %.6g N must be the log's seated peak %.6g N" % (r["run_id"], r["peak_N"],
                                                                                r["seated_peak_N"])
    assert "| jkr | seated | 6 | pulled-off 6 |" in md and "| linear | seated | 4 | pulled-off 4 |" in md, \
        "Table S1 must count 6 JKR and 4 linear seated runs"
    assert "- **Lift-off**: no run left its socket." in md, "no generator run leaves its socket"
    assert "weight of the hanging sphere" not in md, "the old, unsupported seed claim must be gone"


def test_report_parameter_table_flags_assumptions(written_report):
    _, _, md, _ = written_report
    row = [l for l in md.splitlines() if l.startswith("| particle.youngs_modulus_Pa ")]
    assert row and "**assumed**" in row[0], "Young's modulus must be flagged assumed: %s" % row
    row = [l for l in md.splitlines() if l.startswith("| material.cohesion_Pa ")]
    assert row and "table1" in row[0], row
    row = [l for l in md.splitlines() if l.startswith("| jkr.surface_energy_J_m2 ")]
    assert row and "swept: 5 values" in row[0], "the runs swept 5 JKR surface energies: %s" % row
    assert "Table 2 of the paper" in md


def _listing(folder):
    return sorted(os.listdir(folder))


def _read_bytes(path):
    with open(path, "rb") as fh:
        return fh.read()


def test_report_files_are_written_atomically(study, tmp_path, monkeypatch):
    """A normal write leaves report.md and report.html and nothing else; a failure while
    rendering, or in the middle of writing either file, leaves the previous file byte for byte
    and no temporary file."""
    res = str(tmp_path / "results")
    findings = report_command.convergence_findings(study["df"], 1e-2)

    def write(cal):
        return report.write_report(res, study["df"], cal, findings, {}, params.load(), runs_dir=study["runs"])

    paths = write(study["cal"])
    assert _listing(res) == ["report.html", "report.md"], "a normal write leaves only the two files: %s" % _listing(res)
    before = {k: _read_bytes(v) for k, v in paths.items()}
    other = report.build_markdown(res, study["df"], None, findings, {}, params.load(), runs_dir=study["runs"])
    assert (other + "\n").encode("utf-8") != before["markdown"], "the second write must have other content to test"

    def fail_rendering(*_args, **_kw):
        raise RuntimeError("rendering failed")
    with monkeypatch.context() as m:
        m.setattr(report, "markdown_to_html", fail_rendering)
        with pytest.raises(RuntimeError, match="rendering failed"):
            write(None)
    for k, v in paths.items():
        assert _read_bytes(v) == before[k], "%s changed although rendering failed" % v
    assert _listing(res) == ["report.html", "report.md"], "temporary files left: %s" % _listing(res)

    for failing_call, unchanged in ((1, ("markdown", "html")), (2, ("html",))):
        calls = []

        def fail_fsync(fd, failing_call=failing_call):
            calls.append(fd)     # the temporary file is complete here, the target not yet replaced
            if len(calls) == failing_call:
                raise OSError("disk full")
        with monkeypatch.context() as m:
            m.setattr(records_io.os, "fsync", fail_fsync)
            with pytest.raises(OSError, match="disk full"):
                write(None)
        for k in unchanged:
            assert _read_bytes(paths[k]) == before[k], \
                "%s changed although its write failed (failing write %d)" % (paths[k], failing_call)
        assert _listing(res) == ["report.html", "report.md"], "temporary files left: %s" % _listing(res)
    assert _read_bytes(paths["markdown"]) == (other + "\n").encode("utf-8"), \
        "report.md whose write succeeded before the HTML's failed must be the new text"


# the smallest valid PNG: one transparent pixel
ONE_PIXEL_PNG = base64.b64decode("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg==")


def test_html_comes_from_python_markdown(tmp_path):
    """The body is Python-Markdown's rendering (tables, fenced code, heading anchors) of the
    text, the images embedded as data: URIs of the files' bytes."""
    import markdown
    text = ("# T\n\nA *b* **c** `d<e` R\\*.\n\n| x | y |\n|---|---|\n| 1 \\| 3 | 2 |\n\n- one\n- two\n\n"
            "```sh\na < b\n```\n")
    page = report_html.markdown_to_html(text, str(tmp_path), title="A & B")
    expected = markdown.markdown(text, extensions=["tables", "fenced_code", "toc"], output_format="html")
    assert "<body>\n%s\n</body>" % expected in page, "the body must be Python-Markdown's output:\n%s" % page
    assert page.startswith("<!DOCTYPE html>") and "<title>A &amp; B</title>" in page and report_html.CSS in page
    for frag in ('<h1 id="t">T</h1>', "<td>1 | 3</td>", "<th>x</th>", "<li>one</li>",
                 '<pre><code class="language-sh">a &lt; b\n</code></pre>', "<code>d&lt;e</code> R*."):
        assert frag in page, "expected %r in\n%s" % (frag, page)
    (tmp_path / "figs").mkdir()
    (tmp_path / "figs" / "dot.png").write_bytes(ONE_PIXEL_PNG)
    page = report_html.markdown_to_html("Text.\n\n![a dot](figs/dot.png)\n\n![gone](nope.png)\n", str(tmp_path))
    m = re.search(r'<figure><img alt="a dot" src="data:image/png;base64,([A-Za-z0-9+/=]+)">'
                  r'<figcaption>dot.png</figcaption>\s*</figure>', page)
    assert m, "an image alone in its paragraph must become a figure with a data: URI:\n%s" % page
    assert base64.b64decode(m.group(1)) == ONE_PIXEL_PNG, "the data URI must hold the file's bytes"
    assert "<em>[figure missing: nope.png]</em>" in page and not re.search(r'src="(?!data:)', page), page
    # relative to a results folder that does not exist yet (the report renders before it writes)
    page = report_html.markdown_to_html("![a dot](../figs/dot.png)\n", str(tmp_path / "results"))
    assert "data:image/png;base64,%s" % base64.b64encode(ONE_PIXEL_PNG).decode() in page, page
    # the effective radius and modulus R* and E* are text, as on GitHub; *x* is emphasis
    page = report_html.markdown_to_html("With R* = 1 m, E* = 2 Pa and *x*.", str(tmp_path))
    assert "<p>With R* = 1 m, E* = 2 Pa and <em>x</em>.</p>" in page, page


def test_cli_report(study, tmp_path):
    red = str(tmp_path / "reduced.csv")
    reduce.write_reduced(study["df"], red)
    ap = argparse.ArgumentParser()
    results_commands.register(ap.add_subparsers(dest="cmd"))
    args = ap.parse_args(["report", red, "--calibration", str(tmp_path / "nope.json")])
    with pytest.raises(OSError, match="does not exist"):
        args.func(args, io.StringIO())
    args = ap.parse_args(["report", red, "--no-plot", "--figures", str(tmp_path / "nofigs")])
    with pytest.raises(OSError, match="no figures"):
        args.func(args, io.StringIO())
    args = ap.parse_args(["report", red, "--tolerance", "0"])
    with pytest.raises(ValueError, match="tolerance"):
        args.func(args, io.StringIO())
    # --no-plot embeds the figures already drawn (drawing them all again would only cost time)
    args = ap.parse_args(["report", red, "--calibration", study["cal_path"], "--runs", study["runs"],
                          "--no-plot", "--figures", study["fig_dir"]])
    buf = io.StringIO()
    args.func(args, buf)
    assert os.path.isfile(tmp_path / "report.html") and os.path.isfile(tmp_path / "report.md"), buf.getvalue()
    with open(tmp_path / "report.md", encoding="utf-8") as fh:
        md = fh.read()
    assert "reduced.csv --out" in md and "--only fig2a" in md, "the commands must name the table and each figure"
    with open(tmp_path / "report.html", encoding="utf-8") as fh:
        assert fh.read().count("data:image/png;base64,") == len([n for n in figures.FIGURE_NAMES
                                                                 if not n.endswith(figures.PAPER_SUFFIX)
                                                                 and not n.startswith("holes_")])


def _axes_with_ylabel(fig, label):
    return [ax for ax in fig.axes if ax.get_ylabel() == label]


def test_residual_panels_show_f_over_f_ref_minus_one(study):
    """Figs 2a and 4: below each force panel a residual panel whose marked lines are, per dt
    fraction, the runs' F/F_ref - 1 (here the generator's time-step error 5 dt^2, within the
    sampling of its curve), read back from the figure."""
    import matplotlib.pyplot as plt
    import numpy as np
    from analysis.figures import style
    df = reduce.reduce_runs(study["runs"])
    good = df[reduce.usable(df)]
    for draw, law in ((paper_figures.draw_fig2a, "jkr"), (paper_figures.draw_fig4, "linear")):
        fig, why = draw(df, run_params(law))
        assert fig is not None, why
        res_axes = _axes_with_ylabel(fig, style.RESIDUAL_LABEL)
        assert len(res_axes) == 2, "%s: one residual panel per protocol (pulloff, seed), got %d" % (law, len(res_axes))
        pulloff = good[(good["law"] == law) & (good["protocol"] == "pulloff")]
        if law == "jkr":
            pulloff = pulloff[pulloff["breakoff"] == "edem"]
        lines = [l for l in res_axes[0].get_lines() if l.get_marker() not in (None, "None", "")]
        assert len(lines) == pulloff["dt_fraction"].nunique(), "%s: one residual line per dt fraction" % law
        for line, (dt, runs) in zip(lines, sorted(pulloff.groupby("dt_fraction"))):
            runs = runs.sort_values("parameter")
            expected = (runs["peak_tensile_force_N"] / runs["reference_force_N"] - 1.0).to_numpy(float)
            assert np.allclose(line.get_xdata(), runs["parameter"].to_numpy(float), rtol=1e-12), law
            assert np.allclose(line.get_ydata(), expected, rtol=1e-12, atol=0), \
                "%s, dt %g: residuals %s, expected F/F_ref - 1 = %s" % (law, dt, line.get_ydata(), expected)
            # the generator scales the same sampled curve by 1 + 5 dt^2: against the smallest step the
            # residuals give that factor exactly
            if dt == pulloff["dt_fraction"].min():
                base = expected
            factor = (1 + 5 * dt * dt) / (1 + 5 * pulloff["dt_fraction"].min() ** 2)
            assert np.allclose((1 + expected) / (1 + base), factor, rtol=1e-9), \
                "%s, dt %g: (1 + r) / (1 + r_min) must be (1 + 5 dt^2) / (1 + 5 dt_min^2) = %.9g, got %s" % (
                    law, dt, factor, (1 + expected) / (1 + base))
        plt.close(fig)


def test_fig2b_panels_share_the_force_scale_and_show_the_runs_that_differ(study, tmp_path):
    """Both panels of Fig 2b have the same y limits, every run drawn lies inside them, and a
    lifted-off seed run at gamma = 170 (its peak the snap-in, (8/9) F_c) is drawn and visible."""
    import matplotlib.pyplot as plt
    import pandas as pd
    from analysis.figures import style
    p = run_params("jkr")
    F_c = 3 * math.pi * 170.0 * 25e-6
    write_run(str(tmp_path / "lifted"), "lifted170", protocol="seed", parameter=170.0, dt_fraction=0.2,
              outcome="lifted-off", summary_changes={"peak_tensile_force_N": 8 / 9 * F_c, "relative_error": 1 / 9})
    df = pd.concat([study["df"], reduce.reduce_runs(str(tmp_path / "lifted"))], ignore_index=True)
    fig, why = paper_figures.draw_fig2b(df, p)
    assert fig is not None, why
    force_axes = _axes_with_ylabel(fig, style.FORCE_LABEL)
    assert len(force_axes) == 2, "two force panels (pulloff, seed), got %d" % len(force_axes)
    assert force_axes[0].get_ylim() == force_axes[1].get_ylim(), \
        "the force panels must share the y limits: %s vs %s" % (force_axes[0].get_ylim(), force_axes[1].get_ylim())
    lo, hi = force_axes[0].get_ylim()
    for line in (l for ax in force_axes for l in ax.get_lines() if l.get_marker() not in (None, "None", "")):
        assert all(lo <= v <= hi for v in line.get_ydata()), "%s: points %s outside the shared limits %s" % (
            line.get_label(), list(line.get_ydata()), (lo, hi))
    lifted = [l for l in force_axes[1].get_lines() if "lifted-off" in str(l.get_label())]
    assert lifted and lifted[0].get_ydata()[0] == pytest.approx(8 / 9 * F_c, rel=1e-9), \
        "the lifted-off run must be drawn at (8/9) F_c = %.4g N" % (8 / 9 * F_c)
    assert len(_axes_with_ylabel(fig, style.RESIDUAL_LABEL)) == 2, "a residual panel under each force panel"
    plt.close(fig)


def test_force_overlap_flags_runs_outside_the_small_strain_range(study, monkeypatch):
    """With only gamma >= 10 J/m2 (a_0/R = 0.168 and more, by hand) no JKR run is in the small-strain
    range: the median of all is shown, flagged in the figure and by strain_of_runs."""
    df = study["df"]
    big = df[(df["law"] != "jkr") | (df["parameter"] >= 10.0)]
    p = run_params("jkr")
    strain = [x for x in strain_findings.strain_of_runs(big, study["runs"], p) if x["law"] == "jkr"]
    a0 = (4 * math.pi * 170.0 * 25e-6 ** 2 / (2.5e8 / 1.875)) ** (1 / 3) / 50e-6
    assert [x["parameter"] for x in strain] == [170.0, 170.0], "median of 10, 170 -> 170, got %s" % strain
    assert all(x["outside"] and x["a0_over_R"] == pytest.approx(a0, rel=1e-12) for x in strain), \
        "a_0/R = %.4g >= 0.1 must be flagged: %s" % (a0, strain)
    inside = [x for x in strain_findings.strain_of_runs(df, study["runs"], p) if x["law"] == "jkr"]
    assert inside and not any(x["outside"] for x in inside), "gamma = 0.05 is within the range: %s" % inside
    drawn = {}
    monkeypatch.setattr(curve_figures, "save", lambda fig, *_: drawn.update(
        texts=[t.get_text() for ax in fig.axes for t in ax.texts]) or [])
    curve_figures.fig_force_overlap(big, "unused", study["runs"], p)
    assert any("outside small-strain range" in t for t in drawn["texts"]), "flag missing: %s" % drawn["texts"]
    curve_figures.fig_force_overlap(df, "unused", study["runs"], p)
    assert not any("outside small-strain range" in t for t in drawn["texts"]), "no flag expected within the range"
    census = strain_findings.small_strain_census(df, p)
    assert census["jkr"] == (8, 21, 10.0), "usable JKR runs at gamma 10, 170 (6 pulloff, 2 seed) of 21: %s" % census
    note = "\n".join(report.sections.strain_note(strain, census))
    assert "**outside**" in note and "2 of the 2 runs shown lie outside" in note and "JKR: 8 of 21" in note, note


def test_tabor_parameter_against_a_hand_computation(written_report):
    """mu = (R* w^2 / (E*^2 z0^3))^(1/3), w = 2 gamma, by logarithms with the file's z0, R* = 25 um, E* =
    2.5e8/1.875 Pa, gamma = 4.54e-3 J/m2: about 24; about 0.6 with real glass (docs/physics.md#tabor)."""
    from analysis.physics import contact
    z0 = params.load()["material.separation_distance_m"]     # Table 1: 2e-10 m
    gamma, Rs, E = 4.54e-3, 25e-6, 2.5e8 / 1.875
    hand = math.exp((math.log(Rs) + 2 * math.log(2 * gamma) - 2 * math.log(E) - 3 * math.log(z0)) / 3)
    assert contact.tabor_parameter(gamma, Rs, E, z0) == pytest.approx(hand, rel=1e-12), "expected %.12g" % hand
    assert 23 < hand < 25, "about 24 with the assumed E, got %g" % hand
    E_glass = 63e9 / (2 * (1 - 0.23 ** 2))
    hand_glass = (Rs * (2 * gamma) ** 2 / (E_glass ** 2 * z0 ** 3)) ** (1 / 3)
    assert contact.tabor_parameter(gamma, Rs, E_glass, z0) == pytest.approx(hand_glass, rel=1e-12)
    assert 0.55 < hand_glass < 0.65, "about 0.6 with real glass, got %g" % hand_glass
    _, _, md, _ = written_report
    assert "### Tabor parameter" in md and "Tabor 1977" in md and "*Bracketing* is the numerical bracketing only" in md
    for r in (x for x in make_calibration(run_params("jkr"))["results"] if x["law"] == "jkr"):
        mu = contact.tabor_parameter(r["simulated_parameter"], Rs, E, z0)
        assert "%.3g (JKR)" % mu in md, "the report must give mu = %.3g for %s" % (mu, r["target"])
