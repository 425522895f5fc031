import json
import re
import subprocess
import sys

import pytest

from gymnast_mj.cli import main


def test_plan_default_is_the_dive(capsys):
    assert main(["plan"]) == 0
    out = capsys.readouterr().out
    assert "t1 = 0.0625 s" in out and "t2 = 0.9628 s" in out and "T = 1.9256 s" in out


def test_plan_json(capsys):
    assert main(["plan", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"t1", "t2", "T", "phases"} <= set(data)
    assert round(data["T"], 4) == 1.9256


def test_options_override_case_file(tmp_path, capsys):
    path = tmp_path / "case.json"
    path.write_text(json.dumps({"P0": 60.0, "u_max": 5.0}))
    assert main(["plan", "--case", str(path), "--u-max", "6", "--x0", "-0.5", "0", "-0.5pi",
                 "--xr", "0.1", "-0.1", "2.5pi", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["P0"] == 60.0 and data["u_max"] == 6.0
    assert data["xr"] == [0.1, -0.1, pytest.approx(7.853981633974483)]


def test_extra_turns_option(capsys):
    assert main(["plan", "--xr", "0", "0", "-2.2", "--extra-turns", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["turns"] == 1


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (["plan", "--p0", "0"], "P0 = 0"),
        (["plan", "--u-max", "-1"], "u_max"),
        (["plan", "--u-max", "nan"], "u_max.*finite"),
        (["plan", "--xr", "0", "0", "-2.2"], "unreachable"),
        (["plan", "--x0", "1", "2"], "--x0: expected 3"),
        (["plan", "--case", "/no/such/case.toml"], "cannot read"),
        (["plan", "--x0", "a", "b", "c"], "not an angle"),
        ([], "required"),
    ],
)
def test_errors_are_one_line_exit_2(capsys, argv, pattern):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("gymnast-mj: error: ")
    assert re.search(pattern, lines[0])


def test_console_script_no_traceback():
    result = subprocess.run([sys.executable, "-m", "gymnast_mj.cli", "plan", "--p0", "0"],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert result.stderr.count("\n") == 1


def test_importing_the_package_does_not_import_mujoco():
    code = "import sys, gymnast_mj; gymnast_mj.plan; print('mujoco' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_verify_passes_on_the_dive(capsys):
    assert main(["verify"]) == 0
    out = capsys.readouterr().out
    assert "PASS" in out and "model error" in out and "t2 = 0.9628 s" in out


def test_verify_json_and_save(tmp_path, capsys):
    path = tmp_path / "dive.npz"
    assert main(["verify", "--json", "--save", str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"final_error", "max_theta_deviation", "model_error", "momentum_drift"} <= set(data)
    assert data["passed"] is True and path.exists()


def test_verify_exit_1_on_failed_check(capsys):
    assert main(["verify", "--integrator", "implicitfast"]) == 1
    assert "FAIL" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [(["verify", "--timestep", "0"], "timestep"),
     (["verify", "--integrator", "magic"], "integrator"),
     (["verify", "--bandwidth", "-5"], "bandwidth"),
     (["verify", "--p0", "0"], "P0 = 0")],
)
def test_verify_bad_input_exit_2(capsys, argv, pattern):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and re.search(pattern, err[0])


def test_figures_command(tmp_path, capsys):
    assert main(["figures", "-o", str(tmp_path / "figs"), "--timestep", "2e-3"]) == 0
    written = capsys.readouterr().out.split()
    assert len(written) == 5 and all(tmp_path.joinpath("figs", w.split("/")[-1]).stat().st_size
                                      for w in written)


def test_figures_unwritable_folder(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["figures", "-o", str(blocker / "figs"), "--timestep", "2e-3"]) == 2
    assert "cannot" in capsys.readouterr().err


def test_render_gif_defaults_to_a_gif_frame_rate(tmp_path, capsys):
    path = tmp_path / "dive.gif"
    assert main(["render", "-o", str(path), "--width", "160", "--height", "96",
                 "--timestep", "2e-3"]) == 0
    assert path.stat().st_size > 0
