"""The duct study: the paper's section 4 findings over the whole drain (studies/duct.toml)."""
