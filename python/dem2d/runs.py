"""Reading a dem2d run directory: its resolved profile, summary, averaged and time-resolved slab
profiles, into dataclasses of numpy arrays. Missing files and fields raise errors that name them."""
from __future__ import annotations

import csv
import math
import os
import tomllib
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def write_rows(path: str, rows: list[dict[str, Any]]) -> None:
    """A list of dicts as one CSV (columns from the first row's keys)."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


class RunError(Exception):
    """A run directory lacks a file or a field, or a file cannot be read; the message names it."""


def read_csv_columns(path: str) -> dict[str, Array]:
    """A dem2d CSV table as columns of floats by header name ('#' lines are comments; a cell that is
    not a number, e.g. nan or a text, reads as NaN)."""
    if not os.path.exists(path):
        raise RunError(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    if not rows:
        raise RunError(f"{path}: no header line")
    header, body = rows[0], rows[1:]
    columns: dict[str, list[float]] = {name: [] for name in header}
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise RunError(f"{path}: row {number} has {len(row)} cells for {len(header)} columns")
        for name, cell in zip(header, row):
            try:
                columns[name].append(float(cell))
            except ValueError:
                columns[name].append(math.nan)
    return {name: np.asarray(values, dtype=float) for name, values in columns.items()}


def read_csv_lists(path: str, missing_ok: bool = False) -> dict[str, list[float]] | None:
    """The same columns as lists of floats; None for a missing file when missing_ok."""
    if missing_ok and not os.path.exists(path):
        return None
    return {name: [float(v) for v in values] for name, values in read_csv_columns(path).items()}


def read_toml(path: str) -> dict[str, Any]:
    """A TOML file as a dict; RunError naming the file if it is missing or not TOML."""
    if not os.path.exists(path):
        raise RunError(f"{path}: no such file")
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise RunError(f"{path}: {e}") from e


@dataclass
class Profiles:
    """Slab profiles: z (d, from the cell middle) and every column by name (mean; name_err the
    standard error over blocks). Units follow the last underscore of each name."""

    z: Array
    columns: dict[str, Array]

    def __getitem__(self, name: str) -> Array:
        if name not in self.columns:
            raise RunError(f"no profile column '{name}' (have: {', '.join(sorted(self.columns))})")
        return self.columns[name]


@dataclass
class BlockProfiles:
    """Time-resolved profiles (profiles_blocks.csv): values[name] has shape (blocks, slabs)."""

    z: Array
    t_start: Array  # per block (t0)
    t_end: Array
    values: dict[str, Array]

    @property
    def blocks(self) -> int:
        return len(self.t_start)

    def __getitem__(self, name: str) -> Array:
        if name not in self.values:
            raise RunError(f"no block profile column '{name}'")
        return self.values[name]


@dataclass
class Run:
    """A finished (or checkpointed) dem2d run directory."""

    directory: str
    profile: dict[str, Any]
    summary: dict[str, Any]
    _profiles: Profiles | None = field(default=None, repr=False)
    _blocks: BlockProfiles | None = field(default=None, repr=False)

    def number(self, key: str) -> float:
        """A number of summary.toml by dotted key (e.g. 'blocking.mu_err'); RunError if absent."""
        node: Any = self.summary
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise RunError(f"{self.directory}/summary.toml: no '{key}'")
            node = node[part]
        if not isinstance(node, (int, float)) or isinstance(node, bool):
            raise RunError(f"{self.directory}/summary.toml: '{key}' is not a number")
        return float(node)

    def setting(self, key: str) -> Any:
        """A value of the resolved profile by dotted key (e.g. 'shear_cell.h_m')."""
        section, name = key.split(".", 1)
        try:
            return self.profile[section][name]
        except KeyError as e:
            raise RunError(f"{self.directory}/profile.toml: no '{key}'") from e

    @property
    def profiles(self) -> Profiles:
        if self._profiles is None:
            columns = read_csv_columns(os.path.join(self.directory, "profiles.csv"))
            z = columns.pop("z_d")
            self._profiles = Profiles(z, columns)
        return self._profiles

    @property
    def blocks(self) -> BlockProfiles:
        if self._blocks is None:
            self._blocks = read_block_profiles(os.path.join(self.directory, "profiles_blocks.csv"))
        return self._blocks


def read_block_profiles(path: str) -> BlockProfiles:
    """profiles_blocks.csv as arrays of shape (blocks, slabs)."""
    c = read_csv_columns(path)
    block = c.pop("block").astype(int)
    blocks = int(block.max()) + 1 if block.size else 0
    slabs = block.size // blocks if blocks else 0
    if blocks * slabs != block.size:
        raise RunError(f"{path}: {block.size} rows are not blocks x slabs")
    shape = (blocks, slabs)
    z = c.pop("z_d").reshape(shape)[0]
    t_start = c.pop("t_start_t0").reshape(shape)[:, 0]
    t_end = c.pop("t_end_t0").reshape(shape)[:, 0]
    return BlockProfiles(z, t_start, t_end, {name: v.reshape(shape) for name, v in c.items()})


def read_run(directory: str) -> Run:
    """The run in directory: profile.toml and summary.toml now, profiles on first use."""
    return Run(directory, read_toml(os.path.join(directory, "profile.toml")),
               read_toml(os.path.join(directory, "summary.toml")))


@dataclass
class Campaign:
    """A campaign directory of `dem2d sweep` (or its compact copy): its plan, its campaign.csv and
    every point that has a summary, by "group/point"."""

    directory: str
    plan: dict[str, Any]
    table: list[dict[str, str]]
    runs: dict[str, Run]

    def column(self, name: str) -> Array:
        """A column of campaign.csv as floats (NaN where empty or not a number); RunError if absent."""
        if self.table and name not in self.table[0]:
            raise RunError(f"{self.directory}/campaign.csv: no column '{name}'")

        def number(text: str) -> float:
            try:
                return float(text)
            except ValueError:
                return math.nan

        return np.array([number(row[name]) for row in self.table])

    def where(self, **settings: Any) -> list[Run]:
        """The runs whose resolved profile has these settings (dotted keys with '__' for '.')."""
        wanted = {k.replace("__", "."): v for k, v in settings.items()}
        return [r for r in self.runs.values() if all(r.setting(k) == v for k, v in wanted.items())]


def read_campaign(directory: str) -> Campaign:
    """plan.toml and campaign.csv if present, and every <group>/<point> with a summary.toml."""
    plan_path = os.path.join(directory, "plan.toml")
    plan = read_toml(plan_path) if os.path.exists(plan_path) else {}
    table: list[dict[str, str]] = []
    csv_path = os.path.join(directory, "campaign.csv")
    if os.path.exists(csv_path):
        with open(csv_path, newline="") as f:
            table = list(csv.DictReader(f))
    runs = {}
    for group in sorted(os.listdir(directory)):
        group_dir = os.path.join(directory, group)
        if not os.path.isdir(group_dir):
            continue
        for point in sorted(os.listdir(group_dir)):
            if os.path.exists(os.path.join(group_dir, point, "summary.toml")):
                runs[f"{group}/{point}"] = read_run(os.path.join(group_dir, point))
    if not runs and not table:
        raise RunError(f"{directory}: not a campaign directory (no campaign.csv and no <group>/<point>/summary.toml)")
    return Campaign(directory, plan, table, runs)
