"""The bounds every engine's run is held to, whatever the engine."""

#: largest |m_domain + m_out - m0| / m0 at the end of a run that counts as mass conserved
MASS_BALANCE_LIMIT = 1e-3
#: solids fraction a run may overshoot alpha_max by and stay within bounds
ALPHA_SLACK = 0.01
