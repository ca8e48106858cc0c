#!/usr/bin/python3
"""Checks an output folder left by a killed uavsec command (kill_test.sh).

Usage: kill_check.py OLD NEW ACTUAL [--journal CKPT REFERENCE_CKPT] [--ignore FILE]

OLD is the folder's complete earlier version (or '-' for none), NEW the
complete version an uninterrupted run writes, ACTUAL the folder after the
kill. Every file of ACTUAL must be OLD's version of that file or NEW's,
whole: a CSV or JSON file equal to one of them once the wall times are
left out (columns and keys ending in time_s: no two runs share them), any
other file (a figure) byte for byte. A file in neither is a torn
output. A named temporary FILE.tmp.PID (AtomicFileWriter names a finished,
synced file so just before renaming it over FILE: a kill in that moment
leaves one) must be a whole version of FILE, and there is none at all
after a run that finished (OLD '-'): the next claim of the folder removes
them. The manifest (.uavsec-output.json) must be whole and name
only files of the two runs. run-info.json, the run's own record (its wall times, the
trials or points it took from a checkpoint), must be whole JSON.

--journal: CKPT, an append-only checkpoint after the kill, must be the
reference checkpoint's header followed by whole lines of the reference
(an uninterrupted run's; the order of lines may differ, as trials finish in
another order when resumed), at most its last line torn (the reader cuts it
off: a kill between the write of a line's first and last byte).

--ignore FILE (a path relative to ACTUAL, repeatable): not compared as an
output (a checkpoint inside the folder, checked with --journal instead).

Exit 0 if all holds, 1 naming every file that does not.
"""
import csv
import io
import json
import os
import re
import sys

SKIP = "time_s"
RUN_INFO = "run-info.json"
MANIFEST = ".uavsec-output.json"


def normalized(path, name=None):
    """The file's content without wall times, or its bytes; None if
    unreadable. `name`: the file name that decides its kind (a temporary's
    target), else the path's."""
    with open(path, "rb") as f:
        data = f.read()
    name = name or path
    if name.endswith(".json"):
        try:
            return ("json", strip(json.loads(data.decode("utf-8"))))
        except (ValueError, UnicodeDecodeError):
            return ("torn", data)
    if name.endswith(".csv"):
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            return ("torn", data)
        if text and not text.endswith("\n"):
            return ("torn", data)
        lines = [line for line in text.splitlines(keepends=True) if not line.startswith("#")]
        rows = list(csv.reader(io.StringIO("".join(lines))))
        if not rows:
            return ("csv", [])
        keep = [i for i, h in enumerate(rows[0]) if not h.endswith(SKIP)]
        comments = [line for line in text.splitlines() if line.startswith("#")]
        return ("csv", (comments, [[r[i] if i < len(r) else None for i in keep] + [len(r)] for r in rows]))
    return ("bytes", data)


def strip(o):
    """o without wall times; a CSV held in a string (a sweep checkpoint's
    compare table) without its wall-time columns."""
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if not k.endswith(SKIP)}
    if isinstance(o, list):
        return [strip(v) for v in o]
    if isinstance(o, str) and "\n" in o and "," in o:
        rows = list(csv.reader(io.StringIO(o)))
        keep = [i for i, h in enumerate(rows[0]) if not h.endswith(SKIP)]
        return [[r[i] for i in keep if i < len(r)] for r in rows]
    return o


def journal_line(line):
    """A checkpoint line without wall times (a JSON line), or its bytes."""
    try:
        return json.dumps(strip(json.loads(line.decode("utf-8"))), sort_keys=True)
    except (ValueError, UnicodeDecodeError):
        return line


def files(root):
    out = []
    for d, _, names in os.walk(root):
        for n in names:
            out.append(os.path.relpath(os.path.join(d, n), root))
    return sorted(out)


def check_journal(ckpt, reference, bad):
    with open(reference, "rb") as f:
        ref = f.read().split(b"\n")
    with open(ckpt, "rb") as f:
        got = f.read().split(b"\n")
    # The header: the lines before the first trial line are the reference's.
    ref_lines = set(journal_line(r) for r in ref)
    if not got or got[0] != ref[0]:
        bad.append(f"{ckpt}: its first line is not the reference's")
        return
    # The text ends in '\n' unless a line is torn: the last piece is then
    # the torn part (allowed once, at the end), else empty.
    body, tail = got[:-1], got[-1]
    for i, line in enumerate(body, start=1):
        if journal_line(line) not in ref_lines:
            bad.append(f"{ckpt}:{i}: not a line of the uninterrupted run's checkpoint: {line[:80]!r}")
    # A sweep's JSON lines hold wall times: a torn one is the start of a
    # JSON object that does not parse; a Monte Carlo line, the start of one.
    if tail.startswith(b"{"):
        torn_ok = journal_line(tail) == tail
    else:
        torn_ok = any(r.startswith(tail) for r in ref)
    if tail and not torn_ok:
        bad.append(f"{ckpt}: its torn last line is not the start of a reference line: {tail[:80]!r}")


def main(argv):
    args = argv[1:]
    journal = None
    ignore = set()
    while "--ignore" in args:
        i = args.index("--ignore")
        ignore.update(args[i + 1:i + 2])
        del args[i:i + 2]
    if "--journal" in args:
        i = args.index("--journal")
        journal = args[i + 1:i + 3]
        del args[i:i + 3]
    if len(args) != 3 or (journal is not None and len(journal) != 2):
        print(__doc__, file=sys.stderr)
        return 2
    old, new, actual = args
    bad = []
    if os.path.isdir(actual):
        for rel in files(actual):
            if rel in ignore:
                continue
            where = os.path.join(actual, rel)
            temporary = re.fullmatch(r"(.+)\.tmp\.[0-9]+", rel)
            if temporary:
                if old == "-":
                    bad.append(f"{where}: a temporary left by a run that finished")
                    continue
                rel = temporary.group(1)  # checked as the file it was about to become
            got = normalized(where, rel)
            if rel == MANIFEST:
                # The folder's record of its files: whole, naming only
                # files of the earlier or the new run (after a failed
                # figure step it lists the new data files alone).
                known = set()
                for v in (old, new):
                    m = os.path.join(v, MANIFEST)
                    if v != "-" and os.path.isfile(m):
                        known.update(json.load(open(m, encoding="utf-8"))["files"])
                if got[0] != "json" or not set(got[1].get("files", [None])) <= known:
                    bad.append(f"{where}: torn, or names a file of neither run")
                continue
            if os.path.basename(rel) == RUN_INFO:
                # The run's own record (wall times, trials taken from the
                # checkpoint): whole, whatever the run did.
                if got[0] != "json":
                    bad.append(f"{where}: torn")
                continue
            versions = [normalized(os.path.join(v, rel)) for v in (old, new)
                        if v != "-" and os.path.isfile(os.path.join(v, rel))]
            if got not in versions:
                kind = "torn" if got[0] == "torn" else "in neither version"
                bad.append(f"{where}: {kind} ({len(versions)} complete version(s) to match)")
    if journal is not None and os.path.exists(journal[0]):
        check_journal(journal[0], journal[1], bad)
    for b in bad:
        print("kill_check: " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
