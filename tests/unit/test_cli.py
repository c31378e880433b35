"""Command-line conventions: --version, and refusals and errors on stderr (results on
stdout), with the exit codes the README states."""
import pytest

from powderbench import __version__
from powderbench.cli import main


def test_version_names_the_release_and_the_commit(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.startswith(f"powderbench {__version__} (commit ")


def test_a_refusal_goes_to_stderr_with_exit_code_1(capsys):
    # a misspelt field is refused before any compute, naming the field
    assert main(["run", "conical_hopper", "--engine", "analytic",
                 "--set", "geometry.orifice_radius=0.01"]) == 1
    out, err = capsys.readouterr()
    assert "REFUSED conical_hopper" in err and "geometry.orifice_radius" in err
    assert "REFUSED" not in out


def test_an_invalid_scene_goes_to_stderr(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n')
    assert main(["validate", str(bad)]) == 1
    out, err = capsys.readouterr()
    assert err.startswith("INVALID") and not out


def test_scene_schema_describes_every_shipped_scene(tmp_path):
    """The JSON schema `scene-schema` writes covers the shipped scenes' keys (the top level
    and the powder, fill and operations tables: required ones present, none unknown) and
    states a field's bounds (jsonschema is not a dependency: the check reads the schema)."""
    import json
    import tomllib

    from powderbench.scenes import shipped_scenes
    out = tmp_path / "scene.schema.json"
    assert main(["scene-schema", str(out)]) == 0
    schema = json.loads(out.read_text())
    assert set(schema["required"]) <= {"name", "description", "source", "geometry", "powder",
                                       "fill", "operations", "levels", "measure", "gas", "walls"}
    defs = schema["$defs"]
    for path in shipped_scenes():
        data = tomllib.loads(path.read_text())
        assert set(schema["required"]) <= set(data), path.name
        assert set(data) <= set(schema["properties"]), path.name
        for table, model in (("powder", "Powder"), ("fill", "Fill"), ("operations", "Operations")):
            fields = defs[model]["properties"]
            assert set(defs[model].get("required", [])) <= set(data[table]), (path.name, table)
            assert set(data[table]) <= set(fields), (path.name, table)
    powder = schema["$defs"]["Powder"]["properties"]["restitution"]
    assert powder.get("exclusiveMinimum") == 0 and powder.get("maximum") == 1


def test_view_finds_the_continuum_run_of_a_dem_sweep_value(tmp_path, capsys):
    """--variant frequency_Hz_25 names the DEM's run; the continuum's runs of that value add
    their vibration representation, and the paper's (wall heat flux) is the one opened."""
    from powderbench.runs.record import results_under
    base = tmp_path / "vibrated_bed"
    for v in ("frequency_Hz_25_sinusoidal_gravity", "frequency_Hz_25_wall_heat_flux"):
        (base / "continuum" / "standard" / v / "case").mkdir(parents=True)
        (base / "continuum" / "standard" / v / "case" / "case.foam").touch()
    frames = base / "dem" / "standard" / "frequency_Hz_25" / "dumps"
    frames.mkdir(parents=True)
    (frames / "particles_100.vtk").write_text("")
    with results_under(tmp_path):
        assert main(["view", "vibrated_bed", "--level", "standard", "--variant", "frequency_Hz_25"]) == 0
    out = capsys.readouterr().out
    assert "frequency_Hz_25_wall_heat_flux/case/case.foam" in out and "particles_..vtk" in out


def test_a_sweep_value_finds_the_continuums_runs_of_it_the_papers_representation_first():
    # the continuum names a frequency's runs by its vibration representation too
    names = ["frequency_Hz_25_restitution", "frequency_Hz_250_wall_heat_flux",
             "frequency_Hz_25_wall_heat_flux", "frequency_Hz_2"]
    from powderbench import engines
    assert engines.same_sweep_value("frequency_Hz_25", names) == [
        "frequency_Hz_25_wall_heat_flux", "frequency_Hz_25_restitution"]
    assert engines.same_sweep_value("frequency_Hz_3", names) == []


def test_a_check_angle_the_powder_never_ran_is_refused_before_any_run(capsys):
    # the calibration's chute check at one angle: only the powder file's chute angles exist
    assert main(["calibrate", "glass_beads_3mm", "--check-angle", "31"]) == 2
    err = capsys.readouterr().err
    assert "--check-angle = 31 deg" in err and "24, 25, 26, 26.5, 27, 27.5, 28, 29, 30 deg" in err


def test_a_check_cell_size_the_powder_file_does_not_list_is_refused(capsys):
    # --check-cells filters the powder file's list of cell sizes: a value outside it would
    # run nothing, so it is refused before any run, naming the list and the file
    assert main(["calibrate", "glass_beads_3mm", "--check-cells", "0.7"]) == 2
    err = capsys.readouterr().err
    assert "--check-cells = 0.7 particle diameters" in err and "chute list: 1, 0.5 particle diameters" in err
    assert "powders/glass_beads_3mm.toml" in err


def test_a_seed_level_that_is_neither_a_level_nor_a_rung_is_refused(capsys):
    assert main(["seeds", "slot_hopper", "--level", "ladder9"]) == 2
    err = capsys.readouterr().err
    assert "level = 'ladder9'" in err and "ladder0" in err and "time_step_fraction_2" in err


def test_nothing_in_the_package_imports_the_command_line():
    """design.md: the command line (powderbench/cli/) calls the packages, never the other
    way round; `python -m powderbench.cli` in a child process's argv is not an import."""
    import re
    from pathlib import Path
    import powderbench
    root = Path(powderbench.__file__).parent
    pattern = re.compile(r"^\s*(from\s+(\.+cli\b|powderbench\.cli\b|powderbench\s+import\s+cli\b)"
                         r"|from\s+\.+\s+import\s+(.*,\s*)?cli\b|import\s+powderbench\.cli\b)", re.M)
    offenders = [str(p.relative_to(root)) for p in root.rglob("*.py")
                 if "cli" not in p.relative_to(root).parts[:1] and pattern.search(p.read_text())]
    assert not offenders, f"these import the command line: {offenders}"
