"""The side-by-side robustness table as data (a DataFrame) and as a heat map, on a synthetic result:
the same numbers the markdown table shows, in the same rows and columns."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from sandbox.sim.worlds import PAPER_CONDITIONS  # noqa: E402
from sandbox.studies.robustness import (KEPT, group_medians, kept_count, plot_shares,  # noqa: E402
                                        side_by_side_frame, side_by_side_markdown)

NAMES = [c.name for c in PAPER_CONDITIONS]


def synthetic_row(label: str, group, unchanged: float, rng) -> dict:
    distance = {name: (unchanged if name == "unchanged" else float(rng.uniform(0, 1.3 * unchanged))) for name in NAMES}
    share = {name: (d / unchanged if unchanged > 0 else None) for name, d in distance.items()}
    return {"label": label, "group": group, "distance": distance, "share": share,
            "kept": kept_count(share, PAPER_CONDITIONS)}


@pytest.fixture
def result():
    rng = np.random.default_rng(3)
    rows = [synthetic_row("champion", None, 30.0, rng), synthetic_row("still", None, 0.0, rng),
            synthetic_row("r0", "robust", 8.0, rng), synthetic_row("r1", "robust", 6.0, rng)]
    return {"steps": 5000, "kept_share": KEPT, "conditions": NAMES, "controllers": rows,
            "groups": group_medians(rows, PAPER_CONDITIONS)}


def test_the_frame_holds_the_markdown_tables_rows_columns_and_numbers(result):
    frame = side_by_side_frame(result)
    assert list(frame.columns) == ["champion", "still", "robust (median of 2)"]
    assert list(frame.index) == ["unchanged [m]", *NAMES[1:], "kept (of 14)"]
    champion, robust = result["controllers"][0], result["groups"][0]
    assert frame.loc["unchanged [m]", "champion"] == 30.0 and frame.loc["unchanged [m]", "robust (median of 2)"] == 7.0
    assert frame.loc["moon", "champion"] == champion["share"]["moon"]
    assert frame.loc["mars", "robust (median of 2)"] == robust["median_share"]["mars"]
    assert frame["still"].iloc[1:-1].isna().all()  # no share without an unchanged distance
    assert list(frame.loc["kept (of 14)"]) == [champion["kept"], 0, robust["kept"]]
    table = side_by_side_markdown(result)  # the markdown shows these numbers, rounded
    assert f"| moon | {champion['share']['moon']:.2f} | - | {robust['median_share']['moon']:.2f} |" in table
    assert f"| kept (of 14) | {champion['kept']} | 0 | {robust['kept']} |" in table


def test_the_heat_map_has_a_cell_per_perturbed_condition_and_column_each_written(result):
    ax = plot_shares(result)
    try:
        image = ax.get_images()[0]
        frame = side_by_side_frame(result)
        np.testing.assert_array_equal(np.ma.filled(image.get_array(), np.nan), frame.iloc[1:-1].to_numpy())
        assert [t.get_text() for t in ax.get_yticklabels()] == NAMES[1:]
        assert [t.get_text() for t in ax.get_xticklabels()][0] == f"champion\nkept {result['controllers'][0]['kept']}"
        texts = [t.get_text() for t in ax.texts]
        assert len(texts) == 14 * 3 and texts.count("-") == 14
        assert image.norm(KEPT) == 0.5 and image.norm(2.0) == 1.0  # red below a half, green above
    finally:
        plt.close(ax.figure)
