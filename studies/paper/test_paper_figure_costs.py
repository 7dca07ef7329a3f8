"""The CPU time behind each paper figure: its campaigns' points summed from their campaign.csv."""
from __future__ import annotations

import os

from studies.paper import paper_figures


def test_figure_costs_sum_the_points_of_each_figures_campaigns(tmp_path: "os.PathLike[str]") -> None:
    for name, rows in (("microrheometer_Ym", "f0.4,a,100\nf0.0,b,50\n"), ("microrheometer_Hb", "Hb7,c,3600\n")):
        os.makedirs(os.path.join(tmp_path, name))
        with open(os.path.join(tmp_path, name, "campaign.csv"), "w") as f:
            f.write("group,point,wall_time_s\n" + rows)
    costs = {fig: (n, hours) for fig, _, n, hours in paper_figures.figure_costs(str(tmp_path), str(tmp_path))}
    assert costs["fig3b_collapse"] == (2, (100 + 3600) / 3600)  # the f0.4 ladder and every H_b point
    assert costs["fig4_profiles"] == (2, 150 / 3600)
    assert costs["fig3a_linearity"] == (0, 0.0)  # a campaign not there costs nothing
    assert os.path.exists(os.path.join(tmp_path, "cpu_time.csv"))
