"""Recorded trajectories of one run (`Result`) and their files: CSV (names, units, then %.17g
rows) and Parquet (one float64 column per name, its unit in the field's metadata)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from aerialfmu.errors import CosimError, unknown_name_message


@dataclass
class Result:
    """Recorded trajectories: `data[:, j]` is column `names[j]` (column 0 is `time`)."""

    names: list[str]
    units: list[str]
    data: np.ndarray
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        self._index = {n: i for i, n in enumerate(self.names)}

    @property
    def time(self) -> np.ndarray:
        return self.data[:, 0]

    def __contains__(self, name: str) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(unknown_name_message("column", name, "the result", self.names)) from None

    def unit(self, name: str) -> str:
        return self.units[self._index[name]]

    def select(self, names: Sequence[str], every: int = 1) -> Result:
        """A new Result with column `time` plus `names`, every `every`-th row (the last row kept
        when it falls on the grid)."""
        cols = ["time"] + [n for n in names if n != "time"]
        idx = [self._index[n] if n in self._index else self[n] for n in cols]  # raises on unknown
        return Result(cols, [self.units[i] for i in idx], self.data[::every][:, idx].copy(), dict(self.info))

    def write_csv(self, path: str | os.PathLike) -> None:
        """CSV format: line 1 the column names, line 2 the units ('1' for dimensionless, as in
        FMI; 's' for time), then one row per recorded point, %.17g (round-trips a double)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", newline="") as f:
            f.write(",".join(self.names) + "\n")
            f.write(",".join(u or "1" for u in self.units) + "\n")
            np.savetxt(f, self.data, fmt="%.17g", delimiter=",")

    def thinned(self, every: int) -> Result:
        """Every `every`-th row (t_0, t_k, t_2k, ...) and the last row (the stop time)."""
        rows = np.arange(0, len(self.data), every)
        if rows[-1] != len(self.data) - 1:
            rows = np.append(rows, len(self.data) - 1)
        return Result(list(self.names), list(self.units), self.data[rows], dict(self.info))

    def write_parquet(self, path: str | os.PathLike) -> None:
        """Parquet (pyarrow, zstd): one float64 column per name, each unit in its field's
        metadata (b"unit"); pandas.read_parquet and pyarrow.parquet.read_table read it."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        fields = [pa.field(n, pa.float64(), metadata={"unit": u or "1"}) for n, u in zip(self.names, self.units)]
        table = pa.Table.from_arrays(
            [pa.array(self.data[:, j]) for j in range(len(self.names))], schema=pa.schema(fields)
        )
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, path, compression="zstd")

    @classmethod
    def read_parquet(cls, path: str | os.PathLike) -> Result:
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        units = [(f.metadata or {}).get(b"unit", b"1").decode() for f in table.schema]
        data = np.column_stack([table.column(j).to_numpy() for j in range(table.num_columns)])
        return cls(list(table.column_names), units, data)

    @classmethod
    def read_csv(cls, path: str | os.PathLike) -> Result:
        path = Path(path)
        with open(path) as f:
            names = f.readline().strip().split(",")
            units = f.readline().strip().split(",")
        if not names or names[0] != "time" or len(units) != len(names):
            raise CosimError(f"{path}: not a cosim CSV (names line, units line, then data)")
        data = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)
        return cls(names, units, data)
