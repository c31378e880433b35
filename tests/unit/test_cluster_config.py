"""The [cluster] table of the config file ($POWDERBENCH_CONFIG, else
~/.config/powderbench/config.toml): its values are the defaults of the --executor slurm
flags, a flag overrides it, and a bad entry stops the command before any submission with
the key, its value, what is allowed and the unit."""
from types import SimpleNamespace

import pytest

from powderbench import slurm


def _args(**kw):
    base = dict(partition=None, account=None, time_limit_min=None, sbatch_option=[])
    return SimpleNamespace(**{**base, **kw})


def test_config_then_flags(tmp_path, monkeypatch):
    conf = tmp_path / "config.toml"
    conf.write_text('[cluster]\npartition = "compute"\naccount = "am-lab"\ntime_limit_min = 90\n'
                    'signal_lead_s = 300\nsbatch_options = ["--qos=short"]\n')
    monkeypatch.setenv("POWDERBENCH_CONFIG", str(conf))
    got = slurm.options_from(_args())
    assert (got.partition, got.account, got.time_limit_min, got.signal_lead_s, got.extra) == \
        ("compute", "am-lab", 90, 300, ("--qos=short",))
    got = slurm.options_from(_args(partition="debug", sbatch_option=["--mem=4G"]))
    assert got.partition == "debug" and got.extra == ("--qos=short", "--mem=4G")


def test_bad_entry_is_refused(tmp_path, monkeypatch, capsys):
    conf = tmp_path / "config.toml"
    conf.write_text("[cluster]\ntime_limit_min = -5\n")
    monkeypatch.setenv("POWDERBENCH_CONFIG", str(conf))
    with pytest.raises(SystemExit) as stop:
        slurm.options_from(_args())
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "cluster.time_limit_min = -5" in err and "allowed > 0" in err and "unit min" in err
