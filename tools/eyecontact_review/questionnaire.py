"""The questionnaire (Table 4): a strict reader of the Likert answers' CSV and its analysis,
per item: mean (SD) per method, the repeated-measures ANOVA across methods and
Bonferroni-corrected paired t-tests."""

import csv
import io
import re

import pandas as pd

from eyecontact_review import stats
from eyecontact_review.constants import sorted_methods
from eyecontact_review.errors import InputError

ID_RE = re.compile(r"^[A-Za-z0-9_.\-]+$")
COLUMNS = ("participant", "method", "item", "score")


def parse_likert(text):
    """--likert MIN-MAX -> (MIN, MAX)."""
    m = re.fullmatch(r"\s*(-?\d+)\s*[-:.]{1,2}\s*(-?\d+)\s*", text or "")
    if not m or int(m.group(1)) >= int(m.group(2)):
        raise InputError(f"--likert {text!r}: expected MIN-MAX with MIN < MAX, e.g. 1-7")
    return int(m.group(1)), int(m.group(2))


def load_questionnaire(path, likert):
    """Strict reader: header participant,method,item,score (any order, nothing else); every
    row complete; score an integer on the Likert scale; one answer per participant, method and
    item. Every problem names file and line; any problem is an input error (exit 2)."""
    lo, hi = likert
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[:e.start].count(b"\n") + 1
        raise InputError(f"{path}:{line}: not UTF-8 text ({e.reason})")
    reader = csv.reader(io.StringIO(text), strict=True)
    errors, rows, seen = [], [], {}
    want = COLUMNS
    header = None
    try:
        for fields in reader:
            line = reader.line_num
            if not fields or all(not x.strip() for x in fields):
                continue  # blank line
            if header is None:
                names = [x.strip().lower() for x in fields]
                unknown = [x for x in names if x not in want]
                missing = [x for x in want if x not in names]
                dup = sorted({x for x in names if names.count(x) > 1})
                if unknown or missing or dup:
                    parts = []
                    if missing:
                        parts.append("missing column(s) " + ", ".join(missing))
                    if unknown:
                        parts.append("unknown column(s) " + ", ".join(repr(x) for x in unknown))
                    if dup:
                        parts.append("repeated column(s) " + ", ".join(dup))
                    raise InputError(f"{path}:{line}: bad header: " + "; ".join(parts) +
                                     " (expected: participant,method,item,score)")
                header = {n: i for i, n in enumerate(names)}
                continue
            if len(fields) != len(header):
                errors.append(f"{path}:{line}: {len(fields)} field(s), expected {len(header)}")
                continue
            v = {k: fields[i].strip() for k, i in header.items()}
            bad = []
            for k in ("participant", "method"):
                if not v[k]:
                    bad.append(f"empty {k}")
                elif not ID_RE.match(v[k]):
                    bad.append(f"{k} {v[k]!r} is not an id (letters, digits, _ - .)")
            if not v["item"]:
                bad.append("empty item")
            elif any(ord(c) < 32 for c in v["item"]):
                bad.append("item holds control characters")
            if not re.fullmatch(r"[+-]?\d+", v["score"]):
                bad.append(f"score {v['score']!r} is not an integer")
            elif not lo <= int(v["score"]) <= hi:
                bad.append(f"score {v['score']} outside the Likert scale {lo}..{hi}")
            if not bad:
                key = (v["participant"], v["method"], v["item"])
                if key in seen:
                    bad.append(f"second answer of {key[0]} for {key[1]} / {key[2]!r} "
                               f"(first on line {seen[key]})")
                else:
                    seen[key] = line
            if bad:
                errors.append(f"{path}:{line}: " + "; ".join(bad))
                continue
            rows.append((v["participant"], v["method"], v["item"], int(v["score"])))
    except csv.Error as e:
        errors.append(f"{path}:{reader.line_num}: {e}")
    if header is None and not errors:
        raise InputError(f"{path}: empty file (expected the header participant,method,item,"
                         f"score)")
    if errors:
        more = f"\n({len(errors) - 20} more)" if len(errors) > 20 else ""
        raise InputError("\n".join(errors[:20]) + more)
    if not rows:
        raise InputError(f"{path}: no answers after the header")
    return rows



def analyse_questionnaire(rows, path, likert):
    """Table 4's data: per item the mean (SD) of each method over the participants who rated
    it, the one-way repeated-measures ANOVA across methods (participants who rated every
    method) and the paired t-tests between methods, Bonferroni-corrected per item."""
    answers = pd.DataFrame(rows, columns=list(COLUMNS)).astype({"score": float})
    methods = sorted_methods(answers["method"])
    items = list(answers["item"].unique())  # in the file's order
    res = {"file": path, "likert": list(likert), "methods": methods, "items": items,
           "answers": len(rows), "table": {}, "anova": {}, "pairwise": {}}
    for it in items:
        # participants x methods, NaN where a participant did not rate a method
        wide = (answers[answers["item"] == it]
                .pivot(index="participant", columns="method", values="score")
                .reindex(columns=methods))
        res["table"][it] = {}
        for m in methods:
            d = stats.summary(wide[m].dropna())
            res["table"][it][m] = {"mean": d["mean"], "sd": d["sd"], "n": d["n"]}
        complete = wide.dropna()
        an = {"test": "one-way repeated-measures ANOVA across methods",
              "participants": len(complete),
              "excluded_participants": sorted(set(wide.index) - set(complete.index))}
        if len(methods) < 2 or len(complete) < 2:
            an["error"] = "needs at least 2 methods and 2 participants who rated all of them"
        else:
            e = stats.split_plot_anova({"all": complete.to_numpy()}, methods)["effects"]
            an.update({k: e["within"][k] for k in ("SS", "df", "MS", "F", "df_error", "p",
                                                   "eta2", "partial_eta2", "gg_epsilon",
                                                   "p_gg")})
        res["anova"][it] = an
        tests = []
        for a, b in stats.pairs(methods):
            both = wide[[a, b]].dropna()
            t = stats.paired_t(both[a], both[b])
            t.update(a=a, b=b)
            tests.append(t)
        res["pairwise"][it] = stats.bonferroni(tests)
    return res
