"""From the stages' simulation output to the numbers the claims test (nothing simulated here).

members(stage)        per front member of the typical run (or the champion): its size, distances,
                      coordination (`sandbox.studies.analysis`) and path measures (`sandbox.studies.paper.measures`)
worlds(stage)         per robustness condition: the path measures and the pattern similarity to
                      the unchanged world's path
claims_of(...)        the eight claims' results for one subject
"""

from __future__ import annotations

import pathlib
import types

import numpy as np

from sandbox.files import MAYBE_NUMBER, Items, check_shape, read_json
from sandbox.studies.paper import claims, measures
from sandbox.studies.paper.stages import load_records


def recorded_coordination(joint_angle: np.ndarray, touch: np.ndarray) -> dict:
    """`sandbox.studies.analysis.coordination` of one recorded creature (it reads only these two arrays)."""
    from sandbox.studies.analysis import coordination as analyse

    report = analyse(types.SimpleNamespace(joint_angle=joint_angle, touch=touch))
    return {**report, "correlations": report["correlations"].tolist()}


def members(stage: pathlib.Path, kind: str) -> list[dict]:
    """Each simulated member of DIR/typical (`kind` "typical") or DIR/champion (`kind` "champion")."""
    path = stage / f"{kind}.json"
    info = read_json(path, f"{kind} file", {"steps": int})
    steps = info["steps"]
    member = {"hidden_units": int, f"distance_{steps}": MAYBE_NUMBER}
    shape = {"members": Items({**member, "distance": MAYBE_NUMBER}, least=1)} if kind == "typical" else member
    check_shape(info, shape, path, f"{kind} file")
    records = load_records(stage / "records.npz")
    rows = info["members"] if kind == "typical" else [{"hidden_units": info["hidden_units"], "distance": None,
                                                         f"distance_{steps}": info[f"distance_{steps}"]}]
    out = []
    for k, row in enumerate(rows):
        out.append({"hidden_units": row["hidden_units"], "distance": row["distance"],
                    "distance_long": row[f"distance_{steps}"], "torso_path": records["torso_path"][k],
                    **recorded_coordination(records["joint_angle"][k], records["touch"][k]),
                    "measures": measures.describe(records["torso_path"][k])})
    return out


def worlds(stage: pathlib.Path) -> tuple[dict, dict]:
    """(condition -> measures with "similarity", condition -> torso path) of a robustness stage."""
    with np.load(stage / "paths.npz") as data:
        paths = {str(name): data["torso_path"][k] for k, name in enumerate(data["conditions"])}
    return world_measures(paths), paths


def world_measures(paths: dict) -> dict:
    """condition -> the measures of its torso path, with "similarity" to the unchanged world's."""
    reference = measures.smoothed_xy(paths["unchanged"])
    out = {}
    for name, path in paths.items():
        described = measures.describe(path)
        described["similarity"] = measures.pattern_similarity(measures.smoothed_xy(path), reference)
        out[name] = described
    return out


def claims_of(subject_members: list[dict], smaller: list[dict], world_measures: dict) -> dict[int, dict]:
    """Claims 4 to 8 for a subject: its best member against `smaller`, and its robustness worlds."""
    best = max(subject_members, key=lambda m: m["distance_long"] if m["distance"] is None else m["distance"])
    results = {4: claims.claim_4(best, smaller)}
    for number, claim in claims.ROBUSTNESS_CLAIMS.items():
        results[number] = claim(world_measures)
    return results
