"""eyecontact_review: turn eyecontactd session folders into the paper's tables, figures and
statistics (Tables 2, 3, 4, Figures 9, 10 and 11, §6.6).

The command is `eyecontact-review` (tools/eyecontact-review, a launcher of `cli.main`), or
`python3 -m eyecontact_review`. What is computed and why: docs/review.md.

Modules, in the order the data flows:
  constants      the study design and the paper's published values
  errors         InputError (bad command line or bad input: exit code 2)
  load           session folders (events.jsonl) -> one row per episode
  questionnaire  the Likert CSV -> Table 4's data
  stats          the statistical tests, on plain arrays
  analysis       episode rows -> Tables 2 and 3, Figure 10, the ANOVAs, the pairwise tests
  compare        --compare-paper: the published values beside ours
  report         everything above as one JSON-ready report
  tables         the report as Markdown and CSV
  plots          Figures 9, 10 and 11 (PNG)
  cli            the command line: argparse, main()
"""
