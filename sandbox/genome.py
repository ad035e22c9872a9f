"""The paper's chromosome: the network weights Omega and the hidden-unit switches rho.

A genome file is an `.npz` with
  w_ih  float32 (13, 15): input-to-hidden weights; rows 0..11 are the 12 sensors, row 12 the bias
  w_ho  float32 (16, 8):  hidden-to-output weights; rows 0..14 are the hidden units, row 15 the bias
  rho   int8    (15,):    1 if the hidden unit exists, 0 if it is switched off
and, optionally (absent: the paper's layered network; files without them load as before):
  w_io  float32 (12, 8):  direct sensor-to-output weights, not gated by rho (connectivity "direct")
  w_ch  float32 (2, 15):  clock-to-hidden weights: rows sin, cos of the clock (SimConfig.clock_frequency,
                          beyond the paper), gated by rho like w_ih's columns
  w_co  float32 (2, 8):   clock-to-output weights, only with both w_io and w_ch
The clock's weights are separate arrays rather than more rows of w_ih and w_io, so the paper's three
arrays keep their shapes and meaning whatever else a genome carries. Output o computes
  b_o + sum_h rho_h act(a_h) w_ho[h, o] + sum_i w_io[i, o] s_i + sum_c w_co[c, o] clock_c,
hidden unit h  a_h = w_ih[12, h] + sum_i w_ih[i, h] s_i + sum_c w_ch[c, h] clock_c.
  sim   str     ():       optional: the world the genome was evolved or tuned in, the JSON of its
                          SimConfig; the commands replay it there (a file without it: the default world),
                          checked as the command line's world options are. A file records its world,
                          not its body: its `mjcf` is not read, the replay's creature is the shipped
                          one unless `--mjcf` names another on the command line
Weights are float32 because that is what the simulator computes with: a saved genome re-simulates
bit for bit. A batch of n genomes is the same arrays with a leading axis n.

A Genomes' arrays are its own copies and read-only: `g.rho[0, 0] = 7` raises ValueError, and so do
`g.w_ih.setflags(write=True)` (each array is a view of a read-only copy) and `g.rho = ...` (the
dataclass is frozen), so a genome stays as it was checked; build a new one (`g.replace(w_ih=...)`)
to change it.

Validity: a file is rejected on load (one line naming the file and the entry) when a weight is not
finite or overflows float32, a switch is not exactly 0 or 1, an array holds no real numbers, or it
has more than 15 hidden units. In the Python API a genome with a non-finite weight is invalid:
`evaluate_genomes` scores it invalid without simulating it, and `acting_weights` (the simulator's
way in) refuses it. The weights of switched-off units never reach the simulation, so even extreme
values there cannot change a result (0 * inf would be NaN).
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from sandbox.errors import UsageError

SENSOR_COUNT = 12
INPUT_COUNT = SENSOR_COUNT + 1  # with the bias input
HIDDEN_MAX = 15
OUTPUT_COUNT = 8
CLOCK_COUNT = 2  # sin, cos
EXTRAS = ("w_io", "w_ch", "w_co")  # the optional arrays, in their flat-vector and random-draw order
CONNECTIVITIES = ("layered", "direct")  # without and with w_io
FLOAT32_MAX = float(np.finfo(np.float32).max)
# The largest std of the initial weights: a draw beyond 1000 standard deviations never happens, so
# every initial weight fits float32 (3.4e38) and no genome of the first generation is invalid.
INIT_SCALE_MAX = 1.0e35
_REAL_KINDS = "biuf"  # bool, signed and unsigned integers, floats: no strings, complex or objects


def _real(name: str, values) -> np.ndarray:
    array = np.asarray(values)
    if array.dtype.kind not in _REAL_KINDS:
        raise UsageError(f"genome {name} must hold real numbers, not {array.dtype}")
    return array


def _float32(array: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore"):  # beyond float32's range becomes inf: a non-finite, invalid genome
        return np.array(array, dtype=np.float32, order="C")  # a copy, always


def _read_only(array: np.ndarray) -> np.ndarray:
    """A read-only view of `array` (made read-only too): numpy lets an array that owns its data be
    made writable again (setflags(write=True)), but never a view of a read-only base."""
    array.setflags(write=False)
    view = array.view()
    view.setflags(write=False)
    return view


def check_init_scale(value) -> float:
    """The std of the initial weights if it is a number in (0, INIT_SCALE_MAX], else a UsageError."""
    real = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, (bool, np.bool_))
    if not (real and 0 < value <= INIT_SCALE_MAX):
        raise UsageError(f"init_scale must be a positive number of at most {INIT_SCALE_MAX:g}, so that every "
                         f"initial weight fits float32, not {value!r}")
    return float(value)


@dataclasses.dataclass(frozen=True)
class Genomes:
    """A batch of n genomes (n may be 1); frozen, its arrays read-only views, so that what was
    checked is what is simulated."""

    w_ih: np.ndarray  # float32 (n, 13, H)
    w_ho: np.ndarray  # float32 (n, H + 1, 8)
    rho: np.ndarray  # int8 (n, H)
    # Optional (None: absent), see the module docstring.
    w_io: np.ndarray | None = dataclasses.field(default=None, kw_only=True)  # float32 (n, 12, 8)
    w_ch: np.ndarray | None = dataclasses.field(default=None, kw_only=True)  # float32 (n, 2, H)
    w_co: np.ndarray | None = dataclasses.field(default=None, kw_only=True)  # float32 (n, 2, 8)

    def __post_init__(self):
        w_ih, w_ho, rho = _real("w_ih", self.w_ih), _real("w_ho", self.w_ho), _real("rho", self.rho)
        if w_ih.ndim != 3 or w_ho.ndim != 3 or rho.ndim != 2:
            raise UsageError(f"genome shapes w_ih {w_ih.shape}, w_ho {w_ho.shape}, rho {rho.shape} "
                             f"do not fit (n, 13, H), (n, H+1, 8), (n, H)")
        n, inputs, hidden = w_ih.shape
        if inputs != INPUT_COUNT or w_ho.shape != (n, hidden + 1, OUTPUT_COUNT) or rho.shape != (n, hidden):
            raise UsageError(f"genome shapes w_ih {w_ih.shape}, w_ho {w_ho.shape}, rho {rho.shape} "
                             f"do not fit (n, 13, H), (n, H+1, 8), (n, H)")
        if hidden > HIDDEN_MAX:
            raise UsageError(f"a genome has at most {HIDDEN_MAX} hidden units, got {hidden}")
        if not np.all((rho == 0) | (rho == 1)):  # before the cast, which would turn 0.5 into 0 and 257 into 1
            raise UsageError("genome rho must hold only 0 and 1")
        # Own copies, read-only: the checks above hold for the genome's life (an edit in place, by the
        # caller or by a method, would simulate weights nobody checked), and the caller's arrays
        # stay theirs. A change is a new Genomes (`replace`).
        arrays = {"w_ih": _float32(w_ih), "w_ho": _float32(w_ho), "rho": np.array(rho, dtype=np.int8)}
        shapes = extra_shapes(hidden)
        for name in EXTRAS:
            value = getattr(self, name)
            if value is not None:
                value = _real(name, value)
                if value.shape != (n,) + shapes[name]:
                    raise UsageError(f"genome {name} has shape {value.shape}, not {(n,) + shapes[name]}")
                arrays[name] = _float32(value)
        if self.w_co is not None and (self.w_io is None or self.w_ch is None):
            raise UsageError("genome w_co (clock to output) needs both w_io and w_ch")
        for name, array in arrays.items():
            object.__setattr__(self, name, _read_only(array))  # frozen: set once, here

    def extras(self) -> dict[str, np.ndarray]:
        """The optional arrays this batch has, name -> array, in EXTRAS order."""
        return {name: getattr(self, name) for name in EXTRAS if getattr(self, name) is not None}

    @property
    def connectivity(self) -> str:
        return "direct" if self.w_io is not None else "layered"

    def replace(self, **arrays) -> "Genomes":
        """A copy with some arrays replaced (w_ih=..., w_ho=..., rho=..., or an optional one), checked again."""
        return Genomes(**{name: arrays.get(name, getattr(self, name)) for name in ("w_ih", "w_ho", "rho", *EXTRAS)})

    def __len__(self) -> int:
        return self.w_ih.shape[0]

    @property
    def hidden_max(self) -> int:
        return self.w_ih.shape[2]

    @property
    def hidden_units(self) -> np.ndarray:
        """Number of active hidden units of each genome, (n,) int."""
        return self.rho.astype(np.int64).sum(axis=1)

    @property
    def finite(self) -> np.ndarray:
        """(n,) bool: every weight of the genome is finite; the others are invalid, never simulated."""
        finite = np.isfinite(self.w_ih).all(axis=(1, 2)) & np.isfinite(self.w_ho).all(axis=(1, 2))
        for values in self.extras().values():
            finite &= np.isfinite(values).all(axis=(1, 2))
        return finite

    def __getitem__(self, index) -> "Genomes":
        index = np.atleast_1d(np.arange(len(self))[index])
        return Genomes(self.w_ih[index], self.w_ho[index], self.rho[index],
                       **{name: values[index] for name, values in self.extras().items()})

    @staticmethod
    def concatenate(parts: list["Genomes"]) -> "Genomes":
        names = list(parts[0].extras())
        if any(list(p.extras()) != names for p in parts):
            raise ValueError("cannot concatenate genomes with different optional weights")
        return Genomes(
            np.concatenate([p.w_ih for p in parts]),
            np.concatenate([p.w_ho for p in parts]),
            np.concatenate([p.rho for p in parts]),
            **{name: np.concatenate([getattr(p, name) for p in parts]) for name in names},
        )

    @staticmethod
    def random(rng: np.random.Generator, n: int, hidden_max: int = HIDDEN_MAX, connectivity: str = "layered",
               init_scale: float = 1.0, clock: bool = False) -> "Genomes":
        """The paper's initial population: weights N(0, init_scale) (the paper's N(0, 1) at the default),
        each rho_h = 1 with probability 0.5. Direct connections (w_io) and clock weights (w_ch, and
        w_co with both) are drawn after the paper's arrays, so the paper's stream is unchanged."""
        check_init_scale(init_scale)

        def normal(shape):
            x = rng.standard_normal(shape)
            return x if init_scale == 1.0 else init_scale * x

        w_ih = normal((n, INPUT_COUNT, hidden_max))
        w_ho = normal((n, hidden_max + 1, OUTPUT_COUNT))
        rho = (rng.uniform(size=(n, hidden_max)) < 0.5).astype(np.int8)
        wanted = {"w_io": connectivity == "direct", "w_ch": clock, "w_co": clock and connectivity == "direct"}
        shapes = extra_shapes(hidden_max)
        extras = {name: normal((n,) + shapes[name]) for name in EXTRAS if wanted[name]}
        return Genomes(w_ih, w_ho, rho, **extras)


def extra_shapes(hidden: int) -> dict[str, tuple]:
    """The shape of one genome's optional arrays, name -> shape."""
    return {"w_io": (SENSOR_COUNT, OUTPUT_COUNT), "w_ch": (CLOCK_COUNT, hidden), "w_co": (CLOCK_COUNT, OUTPUT_COUNT)}


def acting_weights(genomes: Genomes) -> tuple[np.ndarray, np.ndarray]:
    """(w_ih, w_ho) as the simulator gets them: a switched-off unit's input column and output row zeroed.

    The network multiplies a unit's output by rho = 0, but 0 * inf (an overflowed activation) is NaN,
    so the dead weights are removed rather than multiplied away. Refuses a genome with a non-finite
    weight: it is invalid and must not be simulated.
    """
    if not genomes.finite.all():
        bad = np.flatnonzero(~genomes.finite)
        raise UsageError(f"genome {int(bad[0])} of the batch has a non-finite weight; it is invalid and not simulated")
    on = genomes.rho.astype(bool)
    w_ih = np.where(on[:, None, :], genomes.w_ih, np.float32(0))
    w_ho = genomes.w_ho.copy()
    w_ho[:, :-1] = np.where(on[:, :, None], w_ho[:, :-1], np.float32(0))  # the bias row always acts
    return w_ih, w_ho


@dataclasses.dataclass
class Scores:
    """What genomes score: the simulator's `evaluate_genomes` returns it, every method's `tell` reads it
    (any object with these two attributes will do)."""

    distance: np.ndarray  # [m] float64 (n,): horizontal torso distance after the rollout, 0 where invalid
    valid: np.ndarray  # bool (n,): False when the simulation blew up; such creatures score 0


# -- flat weight vectors: w_ih (13, H) then w_ho (H + 1, 8), row-major, then the optional arrays a
# genome has (w_io, w_ch, w_co, in that order); the order of every gradient, estimator perturbation,
# Guided ES subspace and NSGA-II encoding.


def flat_weights(w_ih: np.ndarray, w_ho: np.ndarray, *extras: np.ndarray) -> np.ndarray:
    """(m, 13 H + 8 (H + 1) [+ extras]): each genome's w_ih, w_ho, then `extras`, row-major, in their dtype."""
    return np.concatenate([a.reshape(len(a), -1) for a in (w_ih, w_ho, *extras)], axis=1)


def flatten(genomes: Genomes) -> np.ndarray:
    """(m, weights) float64: the genomes' weights, optional arrays included, in `flat_weights` order."""
    return flat_weights(genomes.w_ih, genomes.w_ho, *genomes.extras().values()).astype(np.float64)


def unflatten_all(flat: np.ndarray, hidden: int, extras: tuple[str, ...] = ()) -> tuple[np.ndarray, np.ndarray, dict]:
    """(w_ih, w_ho, {name: array}) of weights in `flatten` order with the optional arrays `extras`."""
    shapes, n, cut = extra_shapes(hidden), len(flat), weight_count(hidden)
    w_ih, w_ho = unflatten(flat[:, :cut], hidden)
    arrays = {}
    for name in (e for e in EXTRAS if e in extras):
        size = int(np.prod(shapes[name]))
        arrays[name] = flat[:, cut:cut + size].reshape((n,) + shapes[name])
        cut += size
    return w_ih, w_ho, arrays


def weight_count(hidden: int) -> int:
    """Weights of the paper's arrays w_ih, w_ho for `hidden` units."""
    return INPUT_COUNT * hidden + (hidden + 1) * OUTPUT_COUNT


def unflatten(flat: np.ndarray, hidden: int) -> tuple[np.ndarray, np.ndarray]:
    """(w_ih (m, 13, H), w_ho (m, H + 1, 8)) of weights in `flat_weights` order."""
    n, cut = len(flat), INPUT_COUNT * hidden
    return flat[:, :cut].reshape(n, INPUT_COUNT, hidden), flat[:, cut:].reshape(n, hidden + 1, OUTPUT_COUNT)


def active_mask(rho: np.ndarray, extras: tuple[str, ...] = ()) -> np.ndarray:
    """(m, weights) bool in `flat_weights` order: the weights that act (those of switched-on units,
    the output biases, and of the optional arrays `extras` (names, EXTRAS order) w_io and w_co all,
    w_ch those of switched-on units)."""
    n, hidden = rho.shape
    on = rho.astype(bool)
    ih = np.broadcast_to(on[:, None, :], (n, INPUT_COUNT, hidden))
    ho = np.concatenate([np.broadcast_to(on[:, :, None], (n, hidden, OUTPUT_COUNT)),
                         np.ones((n, 1, OUTPUT_COUNT), bool)], axis=1)
    shapes = extra_shapes(hidden)
    masks = [np.broadcast_to(on[:, None, :], (n,) + shapes[name]) if name == "w_ch" else np.ones((n,) + shapes[name], bool)
             for name in extras]
    return flat_weights(ih, ho, *masks)


def save_genome(path: str | os.PathLike, genomes: Genomes, index: int = 0, sim=None) -> None:
    """Write genome `index` of the batch to `path` atomically (temporary file, then rename). `sim`
    (a SimConfig) is the world the genome was evolved or tuned in: stored as JSON text in the entry
    `sim`, so that a replay of the file uses it (`sandbox.sim.genome_files.load_genome_world`)."""
    from sandbox.files import atomic_file, to_json

    entries = {"w_ih": genomes.w_ih[index], "w_ho": genomes.w_ho[index], "rho": genomes.rho[index]}
    if sim is not None:
        entries["sim"] = np.array(to_json(sim.to_dict(), indent=None))  # a unicode string: loads without pickle
    with atomic_file(path, "wb") as handle:
        np.savez(handle, **entries, **{name: values[index] for name, values in genomes.extras().items()})


def _entry(name: str, array: np.ndarray, bad: np.ndarray) -> str:
    """'w_ih[2, 4] is nan': the first bad entry of an array, for an error message."""
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    return f"{name}[{', '.join(map(str, index))}] is {array[index].item()}"


def check_genome_arrays(arrays: dict, where: str) -> None:
    """The file-level checks of a genome's three arrays, each failure one line naming `where` and the entry."""
    for name, array in arrays.items():
        if array.dtype.kind not in _REAL_KINDS:
            raise UsageError(f"{where}: {name} holds {array.dtype} values, not real numbers")
    if arrays["w_ih"].ndim != 2 or arrays["w_ho"].ndim != 2 or arrays["rho"].ndim != 1:
        raise UsageError(f"{where}: w_ih, w_ho must be 2-D and rho 1-D")
    hidden = arrays["rho"].shape[0]
    if hidden > HIDDEN_MAX:
        raise UsageError(f"{where} has {hidden} hidden units; at most {HIDDEN_MAX} are supported")
    rho = arrays["rho"]
    if not np.all((rho == 0) | (rho == 1)):
        raise UsageError(f"{where}: {_entry('rho', rho, ~((rho == 0) | (rho == 1)))}, not 0 or 1")
    for name in ("w_ih", "w_ho", *(e for e in EXTRAS if e in arrays)):
        weights = arrays[name]
        if not np.isfinite(weights).all():
            raise UsageError(f"{where}: {_entry(name, weights, ~np.isfinite(weights))}; weights must be finite")
        if np.any(np.abs(weights) > FLOAT32_MAX):
            raise UsageError(f"{where}: {_entry(name, weights, np.abs(weights) > FLOAT32_MAX)}, "
                             f"beyond float32's range (+-{FLOAT32_MAX:.4g})")


SIM_TEXT_MAX = 1 << 16  # [characters] of the entry sim: a world's JSON takes about 1,000


def _npz_headers(path) -> dict[str, tuple[tuple, np.dtype]]:
    """entry -> (shape, dtype) of every array of the .npz at `path`, read from the .npy headers
    alone, so that a file whose arrays would inflate to gigabytes is refused before any is read."""
    import zipfile

    headers = {}
    with zipfile.ZipFile(path) as archive:
        for info in archive.infolist():
            with archive.open(info) as member:
                version = np.lib.format.read_magic(member)
                if version == (1, 0):
                    shape, _, dtype = np.lib.format.read_array_header_1_0(member)
                elif version == (2, 0):
                    shape, _, dtype = np.lib.format.read_array_header_2_0(member)
                else:
                    raise ValueError(f"entry {info.filename} is of .npy version {version}, which a genome never is")
            headers[info.filename.removesuffix(".npy")] = (shape, dtype)
    return headers


def _expected_shapes(hidden: int) -> dict[str, tuple]:
    return {"w_ih": (INPUT_COUNT, hidden), "w_ho": (hidden + 1, OUTPUT_COUNT), "rho": (hidden,),
            **extra_shapes(hidden)}


def check_genome_headers(headers: dict, where: str) -> None:
    """What a genome file's headers must say before its arrays are read: real numbers (no objects:
    np.load refuses pickles anyway), the three arrays of one genome of at most HIDDEN_MAX units in
    their shapes, and a sim entry of bounded text."""
    missing = [key for key in ("w_ih", "w_ho", "rho") if key not in headers]
    if missing:
        raise UsageError(f"{where} lacks array {', '.join(missing)}")
    for name, (shape, dtype) in headers.items():
        if name in ("w_ih", "w_ho", "rho", *EXTRAS) and dtype.kind not in _REAL_KINDS:
            raise UsageError(f"{where}: {name} holds {dtype} values, not real numbers")
    if "rho" in headers and len(headers["rho"][0]) == 1 and headers["rho"][0][0] > HIDDEN_MAX:
        raise UsageError(f"{where} has {headers['rho'][0][0]} hidden units; at most {HIDDEN_MAX} are supported")
    rho_shape = headers.get("rho", ((0,), None))[0]
    hidden = rho_shape[0] if len(rho_shape) == 1 else 0
    for name, expected in _expected_shapes(hidden).items():
        if name in headers and headers[name][0] != expected:
            raise UsageError(f"{where}: {name} has shape {headers[name][0]}, not {expected} "
                             f"(a genome of {hidden} hidden units)")
    if "sim" in headers:
        shape, dtype = headers["sim"]
        if shape != () or dtype.kind != "U" or dtype.itemsize // 4 > SIM_TEXT_MAX:
            raise UsageError(f"{where}: entry sim is not the JSON of a world (text of at most {SIM_TEXT_MAX} "
                             "characters)")


def load_genome(path: str | os.PathLike) -> Genomes:
    """Read a genome file into a batch of one; a bad file raises `UsageError` naming the file and the
    entry. Each array's header (shape, dtype) is checked before the array is read."""
    try:
        check_genome_headers(_npz_headers(path), f"genome file {path}")
        with np.load(path) as data:
            missing = [key for key in ("w_ih", "w_ho", "rho") if key not in data.files]
            arrays = {key: data[key] for key in ("w_ih", "w_ho", "rho", *EXTRAS) if key in data.files}
    except FileNotFoundError:
        raise UsageError(f"genome file not found: {path} (the shipped controller: --genome champion)") from None
    except UsageError:
        raise
    except Exception as exc:  # zipfile/pickle errors on a corrupt file, a directory
        raise UsageError(f"cannot read genome file {path}: {exc}") from None
    if missing:
        raise UsageError(f"genome file {path} lacks array {', '.join(missing)}")
    check_genome_arrays(arrays, f"genome file {path}")
    try:
        return Genomes(arrays["w_ih"][None], arrays["w_ho"][None], arrays["rho"][None],
                       **{name: arrays[name][None] for name in EXTRAS if name in arrays})
    except UsageError as exc:
        raise UsageError(f"genome file {path}: {exc}") from None


def load_genome_sim(path: str | os.PathLike) -> dict | None:
    """The settings saved in a genome file's entry `sim` (the JSON object of its world's SimConfig),
    or None for a file without one; `sandbox.sim.genome_files.load_genome_world` makes them a world."""
    import json

    try:
        check_genome_headers(_npz_headers(path), f"genome file {path}")
        with np.load(path) as data:
            if "sim" not in data.files:
                return None
            text = data["sim"]
    except UsageError:
        raise
    except Exception as exc:  # load_genome has read the file already; this is a race or a damaged entry
        raise UsageError(f"cannot read genome file {path}: {exc}") from None
    try:
        settings = json.loads(str(text.item()) if text.dtype.kind == "U" and text.ndim == 0 else "")
        if not isinstance(settings, dict):
            raise ValueError("not a JSON object")
    except ValueError as exc:
        raise UsageError(f"genome file {path}: entry sim is not the JSON of a world ({exc})") from None
    return settings
