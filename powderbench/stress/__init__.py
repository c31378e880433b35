"""The stability matrix: the shipped scenes at the extremes, through both
engines, each case with its written expectation (matrix.py), run through the engines'
own entry points (runner.py), reported as reports/stability.{md,csv} (table.py)."""
