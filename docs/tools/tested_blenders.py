#!/usr/bin/env python3
"""The table of Blender versions the add-on is tested in, made from the records of a test run.

    tested_blenders.py RECORDS DOC [--write]

RECORDS is the folder ctest's suites write their records to (build/test-records, see
tests/run_record.py); DOC is docs/blender-addon.md, whose table sits between the lines
`<!-- tested-blenders -->` and `<!-- /tested-blenders -->`. With --write, the rows of the Blenders
that have records replace theirs (rows of Blenders not run this time are kept). Without it, the
command fails when a row of the document differs from what the records say, so the table cannot
drift from the tests: after adding tests, run the suite and then this with --write
(`cmake --build build --target tested-blenders`).
"""
import argparse
import glob
import json
import os
import re
import sys

BEGIN, END = "<!-- tested-blenders -->", "<!-- /tested-blenders -->"
HEADER = ("| Blender | Python | comes from | add-on suite (`tests/blender`) | "
          "jobs and live window (`tests/python`, marked `blender`) |\n|---|---|---|---|---|")


def outcome_text(counts, skips=None):
    parts = [f"{counts.get(k, 0)} {k}" for k in ("passed", "failed", "skipped", "error")
             if counts.get(k)]
    text = ", ".join(parts) or "none ran"
    if skips:
        text += " (" + "; ".join(f"{n} skipped: {reason}" for reason, n in sorted(skips.items())) + ")"
    return text


def rows(records):
    """{Blender version: table row} for every Blender whose add-on suite and jobs have records."""
    by_suite = {}
    for path in glob.glob(os.path.join(records, "*.json")):
        with open(path) as f:
            record = json.load(f)
        by_suite[record["suite"]] = record
    found = {}
    for suite, record in by_suite.items():
        if not suite.startswith("blender."):
            continue
        tag = suite.split(".", 1)[1]
        jobs = by_suite.get("python" if tag == "debian" else f"batch.{tag}")
        if jobs is None:
            continue             # a partial run (ctest -R): this Blender's row is not complete
        if tag == "debian":
            job_text = outcome_text(jobs["blender_marked"], jobs["blender_marked_skipped"])
        else:
            job_text = outcome_text(jobs["outcomes"], jobs["skipped"])
        origin = ("Debian 12 package `blender`" if tag == "debian"
                  else f"`bpy=={record['blender'].split()[0]}` (Python Package Index)")
        found[record["blender"]] = (f"| {record['blender']} | {record['python']} | {origin} | "
                                    f"{outcome_text(record['outcomes'], record['skipped'])} | {job_text} |")
    return found


def version_key(row):
    return tuple(int(x) for x in re.findall(r"\d+", row.split("|")[1])[:3])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("records")
    ap.add_argument("doc")
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args(argv)
    text = open(args.doc).read()
    if BEGIN not in text or END not in text:
        sys.exit(f"{args.doc}: no {BEGIN} ... {END} block")
    head, rest = text.split(BEGIN, 1)
    body, tail = rest.split(END, 1)
    documented = {row.split("|")[1].strip(): row for row in body.splitlines()
                  if row.startswith("| ") and not row.startswith("| Blender |")}
    measured = rows(args.records)
    if not measured:
        print(f"tested_blenders: no Blender ran both its suites in {args.records}; nothing to compare")
        return 0
    if args.write:
        table = sorted({**documented, **measured}.values(), key=version_key)
        with open(args.doc, "w") as f:
            f.write(head + BEGIN + "\n" + HEADER + "\n" + "\n".join(table) + "\n" + END + tail)
        print(f"tested_blenders: {len(measured)} rows written to {args.doc}")
        return 0
    stale = [row for version, row in measured.items() if documented.get(version) != row]
    for row in stale:
        print(f"{args.doc}: the tested-Blenders table should have the row\n  {row}", file=sys.stderr)
    if stale:
        print("run the test suite, then `cmake --build build --target tested-blenders`", file=sys.stderr)
        return 1
    print(f"tested_blenders: the {len(measured)} rows of this run match {args.doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
