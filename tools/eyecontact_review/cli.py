"""The command line of eyecontact-review: argparse, the output files of --out, exit codes.

Exit codes: 0 ok, 2 bad command line or bad input (a missing folder, a folder without sessions, an
invalid questionnaire), 73 an output file cannot be written.
"""

import argparse
import os
import sys

from eyecontact_review.errors import InputError

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_CANTCREAT = 73


def write_outputs(out, report, rows, md):
    """Writes the report files into the folder `out` (created). Returns their paths; raises
    OSError."""
    from eyecontact_review import plots, tables
    from eyecontact_review.report import report_json
    os.makedirs(out, exist_ok=True)
    written = []

    def put(name, text):
        p = os.path.join(out, name)
        with open(p, "w", encoding="utf-8") as f:
            f.write(text)
        written.append(p)

    def draw(figure, data, name):
        p = os.path.join(out, name)
        figure(data, p)
        written.append(p)

    put("report.md", md)
    put("episodes.csv", tables.episodes_csv(rows))
    put("report.json", report_json(report))
    draw(plots.figure9, report, "figure9.png")
    draw(plots.figure10, report, "figure10.png")
    if report.get("questionnaire"):
        q = report["questionnaire"]
        put("table4.md", tables.render_table4_md(q) + "\n")
        put("table4.csv", tables.table4_csv(q))
        draw(plots.figure11, q, "figure11.png")
    return written


EPILOG = """\
outputs:
  stdout      --format md (default): Markdown tables (Tables 2, 3, the ANOVAs, pairwise tests,
              Table 4 with --questionnaire); csv: the per-episode table; json: one object with
              success, overall, overall_detail, gaze_time_s, anova, pairwise, counts, notes,
              warnings (and questionnaire, and paper with --compare-paper)
  --out DIR   also writes report.md, episodes.csv, report.json, figure9.png, figure10.png
              (and table4.md, table4.csv, figure11.png with --questionnaire)
  --compare-paper
              Tables 2, 3 and Figure 10 show "ours / paper" with the paper's published values
              (Table 2, the text of 6.6.1, Table 3) and the difference in units of our
              standard error (SD / sqrt(n)); figure9.png and figure10.png draw the paper's
              bars (hatched) beside ours; the JSON gets a "paper" object

questionnaire CSV: header participant,method,item,score; one row per answer; score an integer
on the Likert scale (--likert, default 1-7).

exit codes: 0 ok, 2 bad command line or input, 73 an output file cannot be written.
"""


def parser():
    """The argument parser of eyecontact-review."""
    ap = argparse.ArgumentParser(
        prog="eyecontact-review",
        description="Review eyecontactd session folders: the paper's Tables 2-4, Figures 9-10 "
                    "and the §6.6 statistics. A DIR is a session folder (holds events.jsonl) "
                    "or a folder searched recursively for session folders.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", metavar="DIR", help="session folder or folder of them")
    ap.add_argument("--out", metavar="DIR", help="write the report files into DIR (created)")
    ap.add_argument("--format", choices=("md", "csv", "json"), default="md",
                    help="what goes to stdout (default md)")
    ap.add_argument("--questionnaire", metavar="FILE.csv",
                    help="Likert answers (participant,method,item,score) for Table 4")
    ap.add_argument("--likert", metavar="MIN-MAX", default="1-7",
                    help="the questionnaire's scale (default 1-7, as in the paper)")
    ap.add_argument("--compare-paper", action="store_true",
                    help="show the paper's published values (Table 2, Figure 10, Table 3) "
                         "beside ours, with the differences in standard errors")
    return ap


def main(argv=None):
    """Runs the command line `argv` (default sys.argv[1:]); returns the exit code."""
    args = parser().parse_args(argv)
    # Imported here: --help and a bad command line need none of pandas, scipy, matplotlib.
    from eyecontact_review import tables
    from eyecontact_review.questionnaire import parse_likert
    from eyecontact_review.report import build_report, report_json
    try:
        likert = parse_likert(args.likert)
        report, rows = build_report(args.dirs, args.questionnaire, likert,
                                    args.compare_paper)
    except InputError as e:
        print(f"eyecontact-review: {e}", file=sys.stderr)
        return EXIT_USAGE
    md = tables.render_md(report)
    if args.out:
        try:
            written = write_outputs(args.out, report, rows, md)
        except OSError as e:
            print(f"eyecontact-review: cannot write in {args.out}: {e.strerror} ({e.filename})",
                  file=sys.stderr)
            return EXIT_CANTCREAT
        print("eyecontact-review: wrote " + ", ".join(written), file=sys.stderr)
    for w in report["warnings"]:
        print(f"eyecontact-review: warning: {w}", file=sys.stderr)
    if args.format == "md":
        sys.stdout.write(md)
    elif args.format == "csv":
        sys.stdout.write(tables.episodes_csv(rows))
    else:
        sys.stdout.write(report_json(report))
    return EXIT_OK
