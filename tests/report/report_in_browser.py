"""The HTML pages as a reader's browser shows them: `gambench report` and `report
--summary` write report.html and index.html for a fabricated results directory;
headless Chromium renders each page, and the test checks that the page logs no console
error, that every figure loaded, and that the screenshot is not blank. A broken page
(a missing image, a console error) must be caught by the same checks.

  report_in_browser.py GAMBENCH [CHROMIUM]
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib.image

HERE = Path(__file__).resolve().parent


def chromium_command(chromium, *arguments):
    # Root in a container has no user namespace for the sandbox.
    return [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--allow-file-access-from-files", "--enable-logging=stderr", "--v=0", *arguments]


def console_errors(chromium, page):
    result = subprocess.run(chromium_command(chromium, "--dump-dom", page.as_uri()), capture_output=True,
                            text=True, timeout=120)
    # Chromium logs the page's console as ...:CONSOLE(line)] "message", source: url; a
    # resource that fails to load is logged as a console error too.
    return [line for line in result.stderr.splitlines() if ":CONSOLE" in line]


def figures_loaded(chromium, page, scratch):
    """(loaded, total) images of `page`, measured by a wrapper page that loads it in a frame."""
    wrapper = scratch / f"wrapper_{page.parent.name}_{page.stem}.html"
    wrapper.write_text(f"""<!DOCTYPE html><html><body><iframe id="f" src="{page.as_uri()}" width="1280" height="900">
</iframe><script>
document.getElementById("f").addEventListener("load", () => {{
  const images = [...document.getElementById("f").contentDocument.images];
  const loaded = images.filter(i => i.complete && i.naturalWidth > 0).length;
  const out = document.createElement("pre");
  out.id = "result";
  out.textContent = "figures " + loaded + "/" + images.length;
  document.body.appendChild(out);
}});
</script></body></html>""")
    result = subprocess.run(chromium_command(chromium, "--virtual-time-budget=10000", "--dump-dom", wrapper.as_uri()),
                            capture_output=True, text=True, timeout=120)
    found = re.search(r'<pre id="result">figures (\d+)/(\d+)</pre>', result.stdout)
    if found is None:
        raise AssertionError(f"{page}: the frame's images could not be counted; chromium said:\n{result.stderr[-2000:]}")
    return int(found.group(1)), int(found.group(2))


def screenshot_is_blank(chromium, page, scratch):
    shot = scratch / f"shot_{page.parent.name}_{page.stem}.png"
    subprocess.run(chromium_command(chromium, "--window-size=1280,1600", f"--screenshot={shot}", page.as_uri()),
                   capture_output=True, text=True, timeout=120, check=True)
    pixels = matplotlib.image.imread(shot)[..., :3]
    inked = (pixels.min(axis=-1) < 0.9).mean()  # fraction of pixels that are not near white
    return inked < 0.002, inked


def check_page(chromium, page, scratch, expect_figures):
    problems = []
    errors = console_errors(chromium, page)
    if errors:
        problems.append("console errors:\n  " + "\n  ".join(errors))
    loaded, total = figures_loaded(chromium, page, scratch)
    if loaded != total or total < expect_figures:
        problems.append(f"{loaded} of {total} figures loaded (expected at least {expect_figures})")
    blank, inked = screenshot_is_blank(chromium, page, scratch)
    if blank:
        problems.append(f"the screenshot is blank ({100 * inked:.2f}% of pixels inked)")
    return problems


def main(argv):
    gambench = argv[1]
    chromium = argv[2] if len(argv) > 2 else shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("chromium not found (Debian: apt-get install chromium)", file=sys.stderr)
        return 1
    sys.path.insert(0, str(HERE))
    from fabricated import write_results  # noqa: E402

    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        root = scratch / "results"
        rows = [("default", "gam", {"loss.lambda_vel": 2.0}, ""), ("low", "gam", {"loss.lambda_vel": 0.1}, "default")]
        directory = write_results(root / "sensitivity", rows, {("default", "a", 0): 20, ("low", "a", 0): 6})
        # gambench report needs the description the pipeline writes; the fabricated
        # report.json already has it.
        experiment = json.loads((directory / "report.json").read_text())["data"]["experiment"]
        experiment["cells"] = []
        (directory / "experiment.json").write_text(json.dumps(experiment))
        env = dict(os.environ)
        for command in ([gambench, "report", str(directory)], [gambench, "report", "--summary", str(root)]):
            result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
            if result.returncode != 0 or "warning:" in result.stderr:
                failures.append(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr}")
        for page, figures in ((directory / "report.html", 3), (root / "index.html", 0)):
            if not page.exists():
                failures.append(f"{page} was not written")
                continue
            failures += [f"{page}: {p}" for p in check_page(chromium, page, scratch, figures)]

        # The checks must catch a broken page.
        broken = scratch / "broken" / "report.html"
        broken.parent.mkdir()
        broken.write_text('<!DOCTYPE html><html><body><h1>Broken</h1><img src="missing.png">'
                          '<script>console.error("deliberate");</script></body></html>')
        caught = check_page(chromium, broken, scratch, 1)
        if not any("console errors" in p for p in caught) or not any("figures loaded" in p for p in caught):
            failures.append(f"a broken page passed the checks: {caught}")
    for failure in failures:
        print("FAIL:", failure, file=sys.stderr)
    print("report pages render in chromium" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
