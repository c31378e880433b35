"""The report from the smoke results, and one scene's failure not losing the others."""
import pandas as pd
import pytest

from powderbench.comparisons import collect, report
from powderbench.comparisons.orchestrate import Job, run_jobs

pytestmark = [pytest.mark.solver]


@pytest.fixture(scope="module")
def written(tmp_path_factory, smoke_results):
    out = tmp_path_factory.mktemp("report")
    return out, report.write_report("smoke", out=out)


def test_report_files_and_stamp(written):
    out, paths = written
    assert {p.name for p in paths} == {"report-smoke.html", "report-smoke.md", "summary-smoke.csv"}
    md = (out / "report-smoke.md").read_text()
    st = collect.stamp("smoke")
    assert f"level smoke | commit {st.commit}" in md
    assert md.count(f"commit {st.commit}") >= 3       # header, each table
    html = (out / "report-smoke.html").read_text()
    # the page travels alone: every image is embedded, none is a link to a file
    assert "<table>" in html and "<img src='data:image/png;base64," in html
    assert html.count("<img ") == html.count("<img src='data:image/png;base64,")
    assert "figures/smoke/cost_vs_error.png" in md
    pngs = {p.name for p in (out / "figures" / "smoke").glob("*.png")}
    assert {"cost_vs_error.png", "bed_height_vibrated_bed.png", "mass_conical_hopper.png",
            "mass_slot_hopper.png", "mass_hall_in625.png",
            "vibrated_bed_surface_picture.png"} <= pngs     # alpha = 0.1 over the particles
    assert all((out / "figures" / "smoke" / p).stat().st_size > 10_000 for p in pngs)


def test_summary_csv_has_rates_heights_differences_costs_models(written):
    out, _ = written
    frame = pd.read_csv(out / "summary-smoke.csv")
    for col in ("scene", "engine", "level", "status", "rate", "rate_stderr", "rate_window",
                "time_to_empty_s", "bed_mean_m", "bed_std_m", "mass_balance_error", "diff_reference",
                "diff_rate_vs_dem", "diff_bed_vs_dem", "wall_s", "cpu_s", "cpu_per_sim_s",
                "throughput", "peak_MiB", "full_run_cpu_s", "cost_ratio_dem_continuum", "models",
                "commit", "report_date"):
        assert col in frame, col
    assert set(frame.level) == {"smoke"}
    assert (frame.engine == "continuum").any()


def test_one_failing_scene_does_not_lose_the_others(tmp_path):
    jobs = [Job("continuum", "no_such_scene", 1), Job("continuum", "slot_hopper", 1)]
    run_jobs(jobs, "smoke", workers=1)
    assert jobs[0].rc != 0 and jobs[1].rc == 0
    failures = {("no_such_scene", "continuum"): "exited %d" % jobs[0].rc}
    report.write_report("smoke", ["slot_hopper", "no_such_scene"], job_failures=failures, out=tmp_path)
    frame = pd.read_csv(tmp_path / "summary-smoke.csv")
    rows = frame.set_index(["scene", "engine"])
    assert rows.loc[("no_such_scene", "continuum"), "status"] == "failed"
    assert rows.loc[("slot_hopper", "continuum"), "status"] == "complete"
    assert "no_such_scene continuum: failed" in (tmp_path / "report-smoke.md").read_text()


def test_the_report_opens_alone_in_a_browser(written, tmp_path):
    """The HTML report copied alone to another folder, opened in headless Chromium
    (Debian's package): every image decodes (naturalWidth > 0), and a screenshot of the
    page is written beside the report (report-smoke.png), for a person to look at."""
    import re
    import shutil
    import subprocess
    browser = shutil.which("chromium")
    if browser is None:
        pytest.skip("chromium is not installed (make setup installs it)")
    out, _ = written
    page = tmp_path / "alone" / "report-smoke.html"
    page.parent.mkdir()
    # a probe appended to the copy: the count of images and of those that did not decode
    probe = ("<script>window.addEventListener('load', () => { const i = [...document.images];"
             " document.body.dataset.images = i.length;"
             " document.body.dataset.broken = i.filter(x => !x.complete || x.naturalWidth === 0).length;"
             " });</script>")
    page.write_text((out / "report-smoke.html").read_text().replace("</body>", probe + "</body>"))
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=10000"]
    dom = subprocess.run([browser, *flags, "--dump-dom", page.as_uri()], capture_output=True,
                         text=True, timeout=120)
    images = re.search(r'data-images="(\d+)"', dom.stdout)
    broken = re.search(r'data-broken="(\d+)"', dom.stdout)
    assert images and broken, dom.stderr[-2000:]
    assert int(images.group(1)) >= 5 and int(broken.group(1)) == 0
    shot = out / "report-smoke.png"
    subprocess.run([browser, *flags, "--window-size=1400,5000", f"--screenshot={shot}",
                    page.as_uri()], capture_output=True, timeout=120)
    assert shot.exists() and shot.stat().st_size > 50_000
