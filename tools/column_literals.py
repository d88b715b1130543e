#!/usr/bin/python3
"""Counts string literals naming a column of the run tables outside the record table.

`tools/column_literals.py RUN_FOLDER [FILE...]`: the column names are read from the headers of
RUN_FOLDER's runs.csv, bisection.csv and pole_splits.csv; every quoted occurrence ("name" or
'name', or a literal prefix of a concatenated name such as "max_diff_vs_full_") in the given
files (default: src/experiment/**/*.cpp and *.hpp, src/io/*.py) is listed and counted.
Issue 10 asks for the count before and after the typed run record.
"""
import csv, glob, os, re, sys

folder = sys.argv[1]
files = sys.argv[2:] or sorted(glob.glob("src/experiment/**/*.[ch]pp", recursive=True) + glob.glob("src/io/*.py"))
names = set()
for table in ("runs.csv", "bisection.csv", "pole_splits.csv"):
    p = os.path.join(folder, table)
    if os.path.exists(p):
        with open(p, newline="") as f:
            names.update(next(csv.reader(f)))
prefixes = {n.rsplit("_", 1)[0] + "_" for n in names if "_vs_full_" in n}
total = 0
for path in files:
    for number, line in enumerate(open(path, encoding="utf-8"), 1):
        for literal in re.findall(r"\"([^\"\\]*)\"|'([^'\\]*)'", line):
            text = literal[0] or literal[1]
            if text in names or text in prefixes:
                total += 1
                print(f"{path}:{number}: {text}")
print(f"total {total}")
