"""The colcon workspace builds the ament_python packages; the installed executables start."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    if shutil.which("colcon") is None and not (Path(sys.executable).parent / "colcon").exists():
        pytest.fail("colcon is not installed (requirements.txt pins colcon-core, colcon-ros, colcon-python-setup-py)")
    colcon = shutil.which("colcon") or str(Path(sys.executable).parent / "colcon")
    ws = tmp_path_factory.mktemp("ws")
    res = subprocess.run([colcon, "build", "--base-paths", str(ROOT / "ros2_ws"), "--build-base", str(ws / "build"),
                          "--install-base", str(ws / "install")], cwd=ws, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    return ws / "install"


def sourced(install: Path, command: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", f"source {install}/setup.bash && {command}"], capture_output=True, text=True,
                          **kw)


def test_packages_are_installed_as_ros2_run_expects(workspace):
    for pkg, exes in {"egress_flow": ["flow_node"], "egress_vehicle": ["vehicle_node"],
                      "egress_supervisor": ["supervisor_node", "egress"], "egress_msgs_py": []}.items():
        assert (workspace / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg).exists()
        assert (workspace / pkg / "share" / pkg / "package.xml").exists()
        for exe in exes:
            assert (workspace / pkg / "lib" / pkg / exe).exists(), exe
    data = workspace / "egress_flow" / "lib" / "python3.11" / "site-packages" / "egress_flow" / "data"
    assert (data / "wageningen_b_series.csv").exists()
    assert (data.parent / "validation" / "data" / "koshizuka_oka_1996_surge_front.csv").exists()


def test_installed_node_refuses_a_bad_parameter_by_name(workspace):
    res = sourced(workspace, f"{workspace}/egress_flow/lib/egress_flow/flow_node --ros-args -p sim.dt_s:=-1.0",
                  timeout=60)
    assert res.returncode == 2
    assert "sim.dt_s" in res.stderr and "[1e-05, 0.05]" in res.stderr


def test_installed_egress_runs_the_drop_test(workspace, tmp_path):
    exe = workspace / "egress_supervisor" / "lib" / "egress_supervisor" / "egress"
    res = sourced(workspace, f"{exe} run {ROOT}/scenarios/drop_test.yaml --out {tmp_path} && "
                             f"python -c 'import egress_flow; print(egress_flow.__file__)'", timeout=300)
    assert res.returncode == 0, res.stderr
    assert str(workspace) in res.stdout.strip().splitlines()[-1]  # the installed copy, not the source tree
    run_dir = next(tmp_path.iterdir())
    assert json.loads((run_dir / "summary.json").read_text())["status"] == "succeeded"


def test_installed_nodes_run_as_ros2_run_starts_them(workspace, tmp_path):
    """The three executables started separately with the same parameter file, as `ros2 run` would."""
    params = ROOT / "scenarios" / "drop_test.yaml"
    env = f"ROS_DOMAIN_ID=101 ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST EGRESS_BAG_DIR={tmp_path}"
    lib = {pkg: workspace / pkg / "lib" / pkg for pkg in ("egress_flow", "egress_vehicle", "egress_supervisor")}
    cmd = (f"export {env}; "
           f"{lib['egress_flow']}/flow_node --ros-args --params-file {params} & "
           f"{lib['egress_vehicle']}/vehicle_node --ros-args --params-file {params} & "
           f"{lib['egress_supervisor']}/supervisor_node --ros-args --params-file {params}; code=$?; wait; exit $code")
    res = sourced(workspace, cmd, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    run_dir = next(tmp_path.iterdir())
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "succeeded" and summary["outcome"]["settled"]
