"""`python -m powderbench.cli ...` (what Slurm tasks and worker processes run)."""
import sys

from . import main

sys.exit(main())
