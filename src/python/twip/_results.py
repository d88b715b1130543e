"""Reading an experiment's output folder back: Table, read_csv, Results, load_results."""
import csv
import io
import json
import math
import os

import numpy as np

from ._twip import _read_input_file


def _read_text(path):
    """The text of one of twip's files, by twip's one input opener (a FIFO, device or huge
    file is refused as ValueError naming it); text that is not UTF-8 is refused naming it."""
    data = _read_input_file(os.fspath(path))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not a text file written by twip: {e}") from None


def _cell(text):
    """A CSV cell: a float when it reads as one, None when empty, else the text."""
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        return text


class Table:
    """A CSV table: ``table[column]`` is a NumPy array (float columns: empty cells are NaN;
    text columns: an array of str), ``table.records`` the rows as dicts (empty cells None),
    ``len(table)`` the row count, ``table.columns`` the header."""

    def __init__(self, columns, rows):
        self.columns = list(columns)
        self.records = [dict(zip(self.columns, (_cell(c) for c in row))) for row in rows]
        self._arrays = {}
        for name in self.columns:
            values = [r[name] for r in self.records]
            if all(v is None or isinstance(v, float) for v in values):
                self._arrays[name] = np.array([math.nan if v is None else v for v in values],
                                              dtype=float)
            else:
                self._arrays[name] = np.array(["" if v is None else str(v) for v in values])

    def __getitem__(self, column):
        return self._arrays[column]

    def __contains__(self, column):
        return column in self._arrays

    def __len__(self):
        return len(self.records)

    def __repr__(self):
        return f"twip.Table({len(self)} rows: {', '.join(self.columns)})"

    def to_pandas(self):
        import pandas  # optional: only this method needs it
        return pandas.DataFrame({name: self._arrays[name] for name in self.columns})


def read_csv(path):
    """Reads one of twip's CSV files (runs.csv, a trajectory, ...) as a Table."""
    try:
        rows = list(csv.reader(io.StringIO(_read_text(path), newline="")))
    except csv.Error as e:
        raise ValueError(f"{path}: not a CSV file written by twip: {e}") from None
    if not rows:
        raise ValueError(f"{path}: empty file: expected a header line")
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(rows[0]):
            raise ValueError(f"{path}: line {line}: {len(row)} cells, the header has "
                             f"{len(rows[0])}: not a complete table written by twip")
    return Table(rows[0], rows[1:])


def _linearizations(data):
    """linearizations.json with every A, B and K (at any depth) as NumPy arrays."""
    if isinstance(data, dict):
        return {k: (np.array(v, dtype=float) if k in ("A", "B", "K") and isinstance(v, list)
                    else _linearizations(v)) for k, v in data.items()}
    if isinstance(data, list):
        return [_linearizations(v) for v in data]
    return data


class Results:
    """An experiment's output folder (twip run / run_experiment): ``runs``, ``bisection`` and
    ``pole_splits`` as Tables (None when the study wrote none), ``experiment`` (the resolved
    experiment.json), ``linearizations`` (linearizations.json with NumPy A, B),
    ``trajectory_names`` and ``trajectory(name)`` (a Table of trajectories/NAME.csv)."""

    def __init__(self, folder):
        if not os.path.isdir(folder):
            raise ValueError(f"{folder}: not a folder: expected the output folder of twip run")
        if not os.path.lexists(os.path.join(folder, "runs.csv")):
            raise ValueError(f"{folder}: runs.csv: missing: not an output folder of twip run")
        self.folder = folder
        self.runs = read_csv(os.path.join(folder, "runs.csv"))
        self.bisection = self._optional_table("bisection.csv")
        self.pole_splits = self._optional_table("pole_splits.csv")
        self.experiment = self._optional_json("experiment.json")
        self.linearizations = _linearizations(self._optional_json("linearizations.json"))
        trajectories = os.path.join(folder, "trajectories")
        self.trajectory_names = sorted(
            name[:-4] for name in os.listdir(trajectories) if name.endswith(".csv")
        ) if os.path.isdir(trajectories) else []

    def _optional_table(self, name):
        path = os.path.join(self.folder, name)
        return read_csv(path) if os.path.lexists(path) else None

    def _optional_json(self, name):
        path = os.path.join(self.folder, name)
        if not os.path.lexists(path):
            return None
        try:
            return json.loads(_read_text(path))
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not a JSON file written by twip: {e}") from None

    def trajectory(self, name):
        """trajectories/NAME.csv (NAME as in runs.csv's trajectory column, with or without .csv)."""
        name = os.path.basename(name)
        name = name[:-4] if name.endswith(".csv") else name
        if name not in self.trajectory_names:
            raise ValueError(f"{self.folder}: trajectory: {name}: not in the folder; "
                             f"it has {len(self.trajectory_names)} trajectories")
        return read_csv(os.path.join(self.folder, "trajectories", name + ".csv"))

    def __repr__(self):
        return (f"twip.Results({self.folder!r}: {len(self.runs)} runs, "
                f"{len(self.trajectory_names)} trajectories)")


def load_results(folder):
    """Reads an experiment's output folder back: a Results object (see its doc)."""
    return Results(folder)
