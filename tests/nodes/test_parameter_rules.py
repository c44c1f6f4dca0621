"""A node started as `ros2 run` starts it refuses what `egress run` refuses across parameters, with the
same line (the schema's rules, applied to the values the node declares)."""

from __future__ import annotations

import pytest

from egress_flow.node import main as flow_main
from egress_msgs_py.params import SCHEMA, ParameterError
from egress_supervisor import launch
from egress_vehicle.node import main as vehicle_main


@pytest.mark.parametrize("main, name", [(flow_main, "flow_node"), (vehicle_main, "vehicle_node")])
def test_a_node_refuses_wheel_arrays_of_unequal_length_as_egress_run_does(main, name, monkeypatch, capsys):
    with pytest.raises(ParameterError) as refused:
        SCHEMA.validate({"vehicle.wheel_y_m": [1.0, -1.0]})
    with launch.ros_domain() as domain:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
        assert main([name, "--ros-args", "-p", "vehicle.wheel_y_m:=[1.0, -1.0]"]) == 2
    assert capsys.readouterr().err == f"{name}: {refused.value}\n"
