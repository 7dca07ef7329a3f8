"""dem2d's results as Python objects: run and campaign directories, slab profiles (averaged and per
block) as numpy arrays, the rheology models, and the figure and report scripts as entry points
(``/usr/bin/python3 -m dem2d.<module> --help``)."""

from .runs import Campaign, Profiles, Run, read_campaign, read_csv_columns, read_run

__all__ = ["Campaign", "Profiles", "Run", "read_campaign", "read_csv_columns", "read_run"]
