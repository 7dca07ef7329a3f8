"""Reading dem2d's CSV outputs (profiles.csv, timeseries.csv, analyze's tables) for the plot
scripts: '#' lines are comments, the first other line names the columns, cells that are not
numbers (nan) read as NaN."""
import csv
import math
import os


def read_csv(path, missing_ok=False):
    """Columns by name, as lists of floats; None for a missing file when missing_ok."""
    if missing_ok and not os.path.exists(path):
        return None
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    reader = csv.DictReader(rows)
    data = {name: [] for name in reader.fieldnames}
    for row in reader:
        for name in reader.fieldnames:
            try:
                data[name].append(float(row[name]))
            except ValueError:
                data[name].append(math.nan)
    return data
