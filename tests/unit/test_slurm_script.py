"""The job-array script and time limit of `--executor slurm` (powderbench/slurm.py); the
real submissions are tests/cluster's."""
import math

from powderbench import slurm


def _tasks(*walls):
    return [slurm.Task(["python", "-m", "powderbench.cli", "run", "s", "--np", "2"], "s", "dem",
                       ranks=2, expected_s=w, level="smoke") for w in walls]


def test_time_limit_is_the_slowest_run_times_1_5_plus_5_min():
    assert slurm.time_limit_min(_tasks(600.0, 1200.0), slurm.ClusterOptions(), "standard") == \
        math.ceil((1.5 * 1200 + 300) / 60)
    # never run: the level's default; an explicit limit wins
    assert slurm.time_limit_min(_tasks(math.nan), slurm.ClusterOptions(), "standard") == \
        math.ceil((1.5 * slurm.DEFAULT_EXPECTED_S["standard"] + 300) / 60)
    assert slurm.time_limit_min(_tasks(600.0), slurm.ClusterOptions(time_limit_min=7), "smoke") == 7


def test_array_script_gives_ranks_limit_signal_and_hands_the_shell_to_the_run(tmp_path):
    opts = slurm.ClusterOptions(partition="short", account="proj", extra=("--mem=4G",))
    text = slurm.array_script(_tasks(60.0, 60.0, 60.0), tmp_path, "pb", 12, opts)
    for line in ("#SBATCH --array=0-2", "#SBATCH --ntasks=2", "#SBATCH --time=12",
                 "#SBATCH --signal=B:TERM@120", "#SBATCH --partition=short",
                 "#SBATCH --account=proj", "#SBATCH --mem=4G"):
        assert line in text.splitlines(), line
    # exec: Slurm's SIGTERM to the batch shell reaches the run, which records 'interrupted'
    assert text.rstrip().endswith('eval "exec ${RUNS[$SLURM_ARRAY_TASK_ID]}"')
