"""The plot helpers draw labelled axes (smoke test with the Agg backend)."""

import matplotlib

matplotlib.use("Agg")

from shipcargo import hbm, plot  # noqa: E402


def test_frequency_response_plot(tmp_path):
    s = hbm.System([[1.0]], [[0.05]], [[1.0]], nonlinear=[dict(type="cubic_spring", direction=[1.0], stiffness=0.1)],
                   excitation=dict(cos=[0.18]))
    b = s.continue_frequency(0.5, 1.6, 0.02, harmonics=3)
    ax = plot.frequency_response(b, dof=0)
    labels = {t.get_text() for t in ax.get_legend().get_texts()}
    assert {"DOF 1 stable", "DOF 1 unstable", "fold"} <= labels
    assert "rad/s" in ax.get_xlabel()
    ax.figure.savefig(tmp_path / "fr.png")
