"""The names of the continuum chute's closures (continuum_chute.CLOSURES holds what each
is), importable by the command line and the powder schema without the engine."""
CHUTE_CLOSURES = ("muI", "muITotalPressure", "muICappedG0", "muITotalPressureCappedG0")
