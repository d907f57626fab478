"""Reading session folders: events.jsonl -> one row per episode (the per-episode table of
episodes.csv), with the counts and warnings of the input."""

import json
import math
import os

from eyecontact_review.constants import OUTCOMES, SITUATIONS, method_order_key
from eyecontact_review.errors import InputError

# Only these record types are decoded; the prefilter keeps a long session (body, ptu, truth
# records at 10-20 Hz) cheap to read.
WANTED_TYPES = ("session_start", "episode", "session_end", "fault", "hold")
_WANTED_BYTES = tuple(t.encode() for t in WANTED_TYPES)


class Session:
    """What one events.jsonl holds that the review needs."""

    def __init__(self, folder):
        self.folder = folder
        self.start = None        # the session_start record (dict) or None
        self.end = None          # the session_end record or None
        self.episodes = []       # episode records, in file order
        self.lines = 0
        self.truncated_last_line = False
        self.bad_lines = []      # 1-based numbers of undecodable lines other than the last
        self.faults = 0          # device faults: `fault` records of a device stopping, and garbage
        self.fault_devices = set()
        self.held_s = 0.0        # time the FSM held for faults (`hold` end records)


def find_session_folders(dirs):
    """Each DIR is a session folder (holds events.jsonl) or a folder searched recursively for
    them. Returns the session folders in a stable order, each once (by real path)."""
    found, seen = [], set()
    for d in dirs:
        if not os.path.isdir(d):
            raise InputError(f"{d}: not a folder")
        here = []
        if os.path.isfile(os.path.join(d, "events.jsonl")):
            here.append(d)
        else:
            for root, subdirs, files in os.walk(d):
                subdirs.sort()
                if "events.jsonl" in files:
                    here.append(root)
                    subdirs[:] = []  # a session folder does not hold other sessions
        if not here:
            raise InputError(f"{d}: no session folder (a folder holding events.jsonl) in it")
        for f in here:
            real = os.path.realpath(f)
            if real not in seen:
                seen.add(real)
                found.append(f)
    return found


def read_session(folder):
    """Reads folder/events.jsonl. The record writer hands whole lines to the kernel, so only the
    last line can be cut short (a crash, or a session still running): an undecodable last line is
    tolerated and counted; an undecodable line elsewhere is skipped and reported."""
    s = Session(folder)
    path = os.path.join(folder, "events.jsonl")
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    if not data:
        return s
    lines = data.split(b"\n")
    ends_with_newline = lines[-1] == b""
    if ends_with_newline:
        lines.pop()
    s.lines = len(lines)
    last = len(lines) - 1
    for i, raw in enumerate(lines):
        is_last_fragment = i == last and not ends_with_newline
        if not is_last_fragment and not any(w in raw for w in _WANTED_BYTES):
            continue
        if not raw.strip():
            continue
        try:
            rec = json.loads(raw.decode("utf-8", errors="replace"))
            if not isinstance(rec, dict):
                raise ValueError("not an object")
        except ValueError:
            if is_last_fragment:
                s.truncated_last_line = True
            else:
                s.bad_lines.append(i + 1)
            continue
        typ = rec.get("type")
        if typ == "session_start" and s.start is None:
            s.start = rec
        elif typ == "episode":
            s.episodes.append(rec)
        elif typ == "session_end":
            s.end = rec
        elif typ == "fault":
            if rec.get("recovered") is False or rec.get("what") == "garbage":
                s.faults += 1
                s.fault_devices.add(str(rec.get("device")))
        elif typ == "hold" and rec.get("phase") == "end":
            s.held_s += _num(rec.get("held_s")) or 0.0
    return s


def _num(v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def load_episodes(dirs):
    """Reads every session folder under `dirs`. Returns (rows, info): one dict per episode
    (the columns of episodes.csv), sorted by participant, method, session and time; info holds
    the input's counts and warnings."""
    folders = find_session_folders(dirs)
    rows, warnings = [], []
    counts = {
        "folders": len(folders), "sessions": 0, "empty_records": 0, "without_session_start": 0,
        "without_episode": 0, "without_session_end": 0, "truncated_last_lines": 0,
        "undecodable_lines": 0, "episodes": 0, "aborted": 0, "no_situation": 0,
        "situation_mismatch_sim": 0, "records_lost_sessions": 0, "sessions_with_faults": 0,
    }
    session_ids = {}
    for folder in folders:
        s = read_session(folder)
        if s.truncated_last_line:
            counts["truncated_last_lines"] += 1
            warnings.append(f"{folder}: last line of events.jsonl is cut short (ignored)")
        if s.bad_lines:
            counts["undecodable_lines"] += len(s.bad_lines)
            shown = ", ".join(str(n) for n in s.bad_lines[:5])
            warnings.append(f"{folder}: events.jsonl line(s) {shown} are not JSON (skipped)")
        if s.lines == 0:
            counts["empty_records"] += 1
            warnings.append(f"{folder}: events.jsonl is empty (skipped)")
            continue
        if s.start is None:
            counts["without_session_start"] += 1
            warnings.append(f"{folder}: no session_start record (skipped)")
            continue
        counts["sessions"] += 1
        st = s.start
        sid = str(st.get("session") or os.path.basename(os.path.normpath(folder)))
        if sid in session_ids:
            warnings.append(f"{folder}: session id {sid} also in {session_ids[sid]}")
        session_ids.setdefault(sid, folder)
        if s.end is None:
            counts["without_session_end"] += 1
        elif (_num(s.end.get("records_lost")) or 0) > 0:
            counts["records_lost_sessions"] += 1
            warnings.append(f"{folder}: the daemon lost {int(s.end['records_lost'])} record(s)")
        if s.faults:
            counts["sessions_with_faults"] += 1
            warnings.append(f"{folder}: {s.faults} device fault(s) "
                            f"({', '.join(sorted(s.fault_devices))}); the robot held still for "
                            f"{s.held_s:.1f} s")
        if not s.episodes:
            counts["without_episode"] += 1
            continue
        sim = bool(st.get("sim"))
        participant = st.get("participant")
        participant = str(participant) if participant not in (None, "") else "(none)"
        condition = st.get("condition")
        scripted = st.get("situation")
        for ep in s.episodes:
            counts["episodes"] += 1
            method = ep.get("method") or condition
            if ep.get("method") and condition and ep.get("method") != condition:
                warnings.append(f"{folder}: episode method {ep.get('method')} differs from the "
                                f"session's condition {condition}; using {method}")
            ep_situation = ep.get("situation")
            # Sim: the situation the virtual participant was scripted into is the design's
            # (between-participant) group; on the robot the recognised one is all there is.
            situation = scripted if (sim and scripted) else ep_situation
            if sim and scripted and ep_situation and ep_situation != scripted:
                counts["situation_mismatch_sim"] += 1
            if situation not in SITUATIONS:
                situation = None
            outcome = ep.get("outcome")
            if outcome not in OUTCOMES:
                warnings.append(f"{folder}: episode outcome {outcome!r} unknown (treated as "
                                f"aborted)")
                outcome = "aborted"
            if outcome == "aborted":
                counts["aborted"] += 1
            elif situation is None:
                counts["no_situation"] += 1
            actions = ep.get("actions") if isinstance(ep.get("actions"), list) else []
            censored = ep.get("gaze_censored")
            rows.append({
                "session": sid,
                "participant": participant,
                "method": str(method) if method else "(none)",
                "situation": situation,
                "episode_situation": ep_situation,
                "sim": sim,
                "seed": st.get("seed"),
                "outcome": outcome,
                "actions": " ".join(str(a) for a in actions),
                "response_action": ep.get("response_action"),
                "response_latency_s": _num(ep.get("response_latency_s")),
                "gaze_time_s": _num(ep.get("gaze_time_s")),
                "gaze_censored": censored if isinstance(censored, bool) else None,
                "t_s": _num(ep.get("t")),
                "faults": s.faults,
                "held_s": round(s.held_s, 3),
                "folder": folder,
            })
    rows.sort(key=lambda r: (r["participant"], method_order_key(r["method"]), r["session"],
                             r["t_s"] or 0.0))
    return rows, {"counts": counts, "warnings": warnings}
