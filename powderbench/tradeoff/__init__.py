"""Cost against accuracy: resolution ladders, error estimates, the trade-off report.

rungs.py turns a scene's [ladder] into ordinary levels; sweep.py runs them through the
engines' own run_scene; gci.py is Richardson extrapolation and Roache's GCI; analysis.py
reads the rungs' run.json and timeseries.csv into errors, Pareto fronts, break-evens and
cost fits; report.py writes reports/tradeoff.{md,html}.
"""
