"""Calibration of one powder for both engines: DEM tests run with the powder's
one DEM parameter set, fitted to the continuum's mu(I) and wall friction."""
