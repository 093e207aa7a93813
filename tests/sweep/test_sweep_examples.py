"""The two example experiments of python/examples, reduced: the slip threshold recovers m g / (2 mu)
within 1 %, and the fingertip error falls with the number of synergies."""
import os
import sys

from conftest import SOURCE, need_module

need_module()

sys.path.insert(0, os.path.join(SOURCE, "python", "examples"))
import slip_threshold_sweep  # noqa: E402
import synergy_error_sweep  # noqa: E402


def test_the_slip_threshold_by_bisection_is_m_g_over_2_mu_within_1_percent():
    # 2 x 2 corners of the example's 8 x 8 grid; 7 rounds close the bracket [0.9, 1.1] to 0.2 / 2^7
    df = slip_threshold_sweep.find_thresholds([0.02, 0.163], [0.3, 1.0], rounds=7, workers=0)
    assert len(df) == 4
    assert (df["bracket_width"] - 0.2 / 2 ** 7).abs().max() < 1e-12
    for _, row in df.iterrows():
        assert abs(row["threshold_ratio"] - 1) < 0.01, row.to_dict()


def test_the_fingertip_error_falls_with_the_synergies_and_the_mean_posture_is_reached():
    # target 0: the mean posture's own tips (graspsim hand pose, z = 0, in the scene's world), which
    # every synergy count can hold; the others are the example's seeded targets
    mean = ([0.00014, -0.03011, 0.08933], [-0.00009, 0.03047, 0.08964])
    targets = [mean] + synergy_error_sweep.pinch_targets(3)
    rows, table = synergy_error_sweep.evaluate(targets, [1, 4, 15], workers=0)
    assert len(rows) == 2 * 3 * 4
    for side in ("left", "right"):
        t = table[table["side"] == side].set_index("synergies")
        assert t.loc[1, "mean_mm"] > t.loc[4, "mean_mm"] > t.loc[15, "mean_mm"], t
        at_mean = rows[(rows["side"] == side) & (rows["synergies"] == 15) & (rows["target"] == 0)]
        assert at_mean["error_m"].iloc[0] < 1e-5, at_mean
