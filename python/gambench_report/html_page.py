"""Self-contained HTML pages: an experiment's report.html (its figures inline, its
tables from table.md, the run's context block) and results/index.html linking every
experiment. No scripts, no external files."""

import base64
import html
import re

STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
code { background: #f4f4f4; padding: 0 0.2em; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; }
figcaption { font-size: 0.85em; color: #555; }
dl.context { display: grid; grid-template-columns: max-content auto; gap: 0.2em 1em; font-size: 0.85em; }
dl.context dt { font-weight: bold; }
"""


def _inline(text):
    """Markdown's inline code and bold, on escaped text."""
    text = html.escape(text, quote=False)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", text)


def markdown_to_html(markdown):
    """The Markdown `gambench report` writes: headings, paragraphs and pipe tables."""
    out, table, paragraph = [], [], []

    def flush():
        if paragraph:
            out.append("<p>" + _inline(" ".join(paragraph)) + "</p>")
            paragraph.clear()
        if table:
            header, body = table[0], [r for r in table[1:] if not re.fullmatch(r"\|?[\s:|-]+\|?", r)]
            cells = lambda line: [c.strip() for c in line.strip().strip("|").split("|")]
            out.append("<table><thead><tr>" + "".join(f"<th>{_inline(c)}</th>" for c in cells(header)) +
                       "</tr></thead><tbody>" +
                       "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in cells(r)) + "</tr>" for r in body) +
                       "</tbody></table>")
            table.clear()

    for line in markdown.splitlines():
        heading = re.match(r"(#{1,6}) (.*)", line)
        if heading:
            flush()
            level = len(heading.group(1))
            out.append(f"<h{level}>{_inline(heading.group(2))}</h{level}>")
        elif line.startswith("|"):
            if paragraph:
                flush()
            table.append(line)
        elif not line.strip():
            flush()
        else:
            if table:
                flush()
            paragraph.append(line)
    flush()
    return "\n".join(out)


def _context(report):
    context = report.get("context", {})
    experiment = report.get("data", {}).get("experiment", {})
    wall = experiment.get("run_wall_seconds", context.get("wall_seconds"))
    # The tables may be rebuilt later than the cells ran: name the commits the cells came from.
    cell_commits = sorted({c.get("context", {}).get("git_commit", "?") +
                           (" (dirty)" if c.get("context", {}).get("git_dirty") else "")
                           for c in report.get("data", {}).get("cells", [])})
    items = [
        ("tables from", f"{context.get('git_commit', '?')}{' (dirty)' if context.get('git_dirty') else ''}"),
        ("cells from", ", ".join(cell_commits) or "no cells"),
        ("build", context.get("build_fingerprint", "?")),
        ("command", context.get("command", "?")),
        ("training seeds", ", ".join(map(str, experiment.get("training_seeds", [])))),
        ("noise seeds", ", ".join(map(str, experiment.get("noise_seeds", [])))),
        ("demos per task", str(experiment.get("demos_per_task", "?"))),
        ("run wall time", f"{wall:.0f} s" if isinstance(wall, (int, float)) else "not recorded"),
        ("written", context.get("end_time", "?")),
    ]
    return "<dl class=\"context\">" + "".join(f"<dt>{html.escape(k)}</dt><dd>{html.escape(str(v))}</dd>"
                                              for k, v in items) + "</dl>"


def _page(title, body):
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head><body>\n{body}\n</body></html>\n")


def experiment_page(results, figures):
    """report.html of one results directory."""
    parts = [f"<h1>{html.escape(results.title)}</h1>"]
    if results.experiment.get("question"):
        parts.append(f"<p><em>{html.escape(results.experiment['question'])}</em></p>")
    parts.append(_context(results.report))
    for figure in figures:
        png = (results.directory / "figures" / f"{figure.stem}.png").read_bytes()
        parts.append(f"<figure><img alt=\"{html.escape(figure.caption)}\" src=\"data:image/png;base64,"
                     f"{base64.b64encode(png).decode()}\"><figcaption>{html.escape(figure.caption)} "
                     f"(figures/{figure.stem}.svg)</figcaption></figure>")
    table = results.directory / "table.md"
    if table.exists():
        tables = markdown_to_html(table.read_text())
        # The page has its own title: the table's first heading repeats it.
        parts.append(re.sub(r"^<h1>.*?</h1>\n?", "", tables, count=1))
    return _page(results.title, "\n".join(parts))


def index_page(entries):
    """results/index.html: `entries` are (relative link, title, question, cells text)."""
    rows = "".join(f"<tr><td><a href=\"{html.escape(link)}\">{html.escape(title)}</a></td>"
                   f"<td>{html.escape(question)}</td><td>{html.escape(cells)}</td></tr>"
                   for link, title, question, cells in entries)
    body = ("<h1>gambench results</h1><p>Each experiment's report: figures, tables and the context of its run. "
            "The findings against the paper's claims are in README.md beside this page.</p>"
            f"<table><thead><tr><th>experiment</th><th>question</th><th>cells</th></tr></thead><tbody>{rows}"
            "</tbody></table>")
    return _page("gambench results", body)
