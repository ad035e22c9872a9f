"""The paper's chromosome: the network weights Omega and the hidden-unit switches rho.

A genome file is an `.npz` with
  w_ih  float32 (13, 15): input-to-hidden weights; rows 0..11 are the 12 sensors, row 12 the bias
  w_ho  float32 (16, 8):  hidden-to-output weights; rows 0..14 are the hidden units, row 15 the bias
  rho   int8    (15,):    1 if the hidden unit exists, 0 if it is switched off
Weights are float32 because that is what the simulator computes with: a saved genome re-simulates
bit for bit. A batch of n genomes is the same three arrays with a leading axis n.
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
import tempfile

import numpy as np

from sandbox.errors import UsageError

SENSOR_COUNT = 12
INPUT_COUNT = SENSOR_COUNT + 1  # with the bias input
HIDDEN_MAX = 15
OUTPUT_COUNT = 8


@dataclasses.dataclass
class Genomes:
    """A batch of n genomes (n may be 1)."""

    w_ih: np.ndarray  # float32 (n, 13, H)
    w_ho: np.ndarray  # float32 (n, H + 1, 8)
    rho: np.ndarray  # int8 (n, H)

    def __post_init__(self):
        self.w_ih = np.ascontiguousarray(self.w_ih, dtype=np.float32)
        self.w_ho = np.ascontiguousarray(self.w_ho, dtype=np.float32)
        self.rho = np.ascontiguousarray(self.rho, dtype=np.int8)
        n, inputs, hidden = self.w_ih.shape
        if inputs != INPUT_COUNT or self.w_ho.shape != (n, hidden + 1, OUTPUT_COUNT) or self.rho.shape != (n, hidden):
            raise UsageError(
                f"genome shapes w_ih {self.w_ih.shape}, w_ho {self.w_ho.shape}, rho {self.rho.shape} "
                f"do not fit (n, 13, H), (n, H+1, 8), (n, H)"
            )
        if not np.all((self.rho == 0) | (self.rho == 1)):
            raise UsageError("genome rho must hold only 0 and 1")

    def __len__(self) -> int:
        return self.w_ih.shape[0]

    @property
    def hidden_max(self) -> int:
        return self.w_ih.shape[2]

    @property
    def hidden_units(self) -> np.ndarray:
        """Number of active hidden units of each genome, (n,) int."""
        return self.rho.astype(np.int64).sum(axis=1)

    def __getitem__(self, index) -> "Genomes":
        index = np.atleast_1d(np.arange(len(self))[index])
        return Genomes(self.w_ih[index], self.w_ho[index], self.rho[index])

    @staticmethod
    def concatenate(parts: list["Genomes"]) -> "Genomes":
        return Genomes(
            np.concatenate([p.w_ih for p in parts]),
            np.concatenate([p.w_ho for p in parts]),
            np.concatenate([p.rho for p in parts]),
        )

    @staticmethod
    def random(rng: np.random.Generator, n: int, hidden_max: int = HIDDEN_MAX) -> "Genomes":
        """The paper's initial population: weights N(0, 1), each rho_h = 1 with probability 0.5."""
        w_ih = rng.standard_normal((n, INPUT_COUNT, hidden_max))
        w_ho = rng.standard_normal((n, hidden_max + 1, OUTPUT_COUNT))
        rho = (rng.uniform(size=(n, hidden_max)) < 0.5).astype(np.int8)
        return Genomes(w_ih, w_ho, rho)


def save_genome(path: str | os.PathLike, genomes: Genomes, index: int = 0) -> None:
    """Write genome `index` of the batch to `path` atomically (temporary file, then rename)."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".npz")
    try:
        with os.fdopen(fd, "wb") as handle:
            np.savez(handle, w_ih=genomes.w_ih[index], w_ho=genomes.w_ho[index], rho=genomes.rho[index])
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_genome(path: str | os.PathLike) -> Genomes:
    """Read a genome file into a batch of one; a bad file raises `UsageError`."""
    try:
        with np.load(path) as data:
            arrays = {key: data[key] for key in ("w_ih", "w_ho", "rho")}
    except FileNotFoundError:
        raise UsageError(f"genome file not found: {path}") from None
    except KeyError as exc:
        raise UsageError(f"genome file {path} lacks array {exc}") from None
    except Exception as exc:  # zipfile/pickle errors on a corrupt file
        raise UsageError(f"cannot read genome file {path}: {exc}") from None
    if arrays["w_ih"].ndim != 2 or arrays["w_ho"].ndim != 2 or arrays["rho"].ndim != 1:
        raise UsageError(f"genome file {path}: w_ih, w_ho must be 2-D and rho 1-D")
    return Genomes(arrays["w_ih"][None], arrays["w_ho"][None], arrays["rho"][None])
