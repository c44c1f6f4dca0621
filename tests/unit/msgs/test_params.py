"""The parameter schema: validation messages, defaults, scenario files."""

from __future__ import annotations

import pytest

from egress_msgs_py.params import SCHEMA, Param, ParameterError, declared_by, flatten, read_scenario


def test_every_default_validates_and_carries_its_source():
    values = SCHEMA.validate({})
    assert values == SCHEMA.defaults()
    for p in SCHEMA:
        assert p.source.strip(), p.name
        assert p.description.strip() and "\n" not in p.description, p.name
        assert p.unit, p.name


def test_out_of_range_names_parameter_value_and_range():
    with pytest.raises(ParameterError) as exc:
        SCHEMA.validate({"sim.dt_s": -0.002})
    msg = str(exc.value)
    assert "sim.dt_s" in msg and "-0.002" in msg and "[1e-05, 0.05]" in msg and "\n" not in msg


def test_wrong_type_and_unknown_key():
    with pytest.raises(ParameterError, match=r"'run.duration_s' = 'long'.*a number"):
        SCHEMA.validate({"run.duration_s": "long"})
    with pytest.raises(ParameterError, match=r"unknown parameter 'run.duraton_s'"):
        SCHEMA.validate({"run.duraton_s": 1.0})
    with pytest.raises(ParameterError, match=r"'vehicle.model' = 'tank'.*one of wong, linear"):
        SCHEMA.validate({"vehicle.model": "tank"})
    with pytest.raises(ParameterError, match=r"hull_inertia_kgm2.*length 3"):
        SCHEMA.validate({"vehicle.hull_inertia_kgm2": [1.0, 2.0]})
    with pytest.raises(ParameterError, match=r"true or false"):
        SCHEMA.validate({"run.stop_on_outcome": 1})


def test_integers_are_accepted_for_doubles_but_bools_are_not():
    assert SCHEMA.validate({"run.duration_s": 3})["run.duration_s"] == 3.0
    with pytest.raises(ParameterError):
        SCHEMA.validate({"run.duration_s": True})


def test_param_refuses_a_bad_default():
    with pytest.raises(ParameterError):
        Param("x.y", "double", 5.0, "m", "d", "s", ("flow",), min=0.0, max=1.0)


def test_read_scenario_merges_sections_and_flattens(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("/**:\n  ros__parameters:\n    run:\n      duration_s: 2.0\n"
                 "vehicle_node:\n  ros__parameters:\n    vehicle.model: linear\n    linear.tire_c_Nspm: 100.0\n"
                 "/supervisor:\n  ros__parameters:\n    vehicle: {model: linear, }\n    linear.tire_c_Nspm: 100.0\n")
    assert read_scenario(f) == {"run.duration_s": 2.0, "vehicle.model": "linear", "linear.tire_c_Nspm": 100.0}
    assert flatten({"a": {"b": {"c": 1}}, "d": 2}) == {"a.b.c": 1, "d": 2}


def test_a_node_section_must_reach_every_node_that_declares_the_parameter():
    """The sections a node started by ros2 run reads (/** and its own) give it what egress run gives it."""
    assert declared_by("outcome.kind") == ["supervisor"]
    assert declared_by("flow.window_steps") == ["supervisor", "flow_node"]
    assert declared_by("sim.dt_s") == ["supervisor", "flow_node", "vehicle_node"]


@pytest.mark.parametrize("text, match", [
    ("- 1\n- 2\n", "must map node names"),
    ("/**:\n  params: {}\n", "exactly one key 'ros__parameters'"),
    ("/**: [\n", "not valid YAML"),
    ("/**:\n  ros__parameters: {x: 1}\nflow_node:\n  ros__parameters: {x: 2}\n", "given twice with different"),
    ("/**:\n  ros__parameters: 5\n", "must map parameter names to values, not int 5"),
    ("/**:\n  ros__parameters: [run, sim]\n", "must map parameter names to values, not list"),
    ("/**:\n  ros__parameters: {run: {duration_s: 1.0}}\n/**:\n  ros__parameters: {}\n", "'/\\*\\*' is given twice"),
    ("flow_node:\n  ros__parameters: {}\n/flow_node:\n  ros__parameters: {}\n", "'/flow_node' is given twice"),
    ("/**:\n  ros__parameters:\n    run:\n      duration_s: 1.0\n      duration_s: 2.0\n",
     "line 5: key 'duration_s' is given twice"),
    ("flow:\n  ros__parameters: {}\n", "section 'flow' is not allowed: expected one of /\\*\\*, supervisor, flow_node"),
    ("flow_node:\n  ros__parameters: {outcome.kind: swim}\n",
     "'outcome.kind' in section 'flow_node' is not declared by that node \\(declared by supervisor\\)"),
    ("flow_node:\n  ros__parameters: {flow.window_steps: 5}\n",
     "'flow.window_steps' in section 'flow_node' does not reach supervisor"),
    ("supervisor:\n  ros__parameters: {sim.dt_s: 0.001}\nflow_node:\n  ros__parameters: {sim.dt_s: 0.001}\n",
     "'sim.dt_s' in section 'supervisor' does not reach vehicle_node"),
])
def test_read_scenario_refuses_bad_files(tmp_path, text, match):
    f = tmp_path / "s.yaml"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match):
        read_scenario(f)


@pytest.mark.parametrize("content, match", [
    (b"\x80", "is not UTF-8 text \\(byte 0x80 at offset 0\\)"),
    (bytes(range(256)), "is not UTF-8 text"),
    (b"/**:\n  ros__parameters: {run: \x00}\n", "not valid YAML"),
])
def test_read_scenario_refuses_files_that_are_not_text(tmp_path, content, match):
    f = tmp_path / "s.yaml"
    f.write_bytes(content)
    with pytest.raises(ParameterError, match=match):
        read_scenario(f)


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="cannot be read"):
        read_scenario(tmp_path / "nope.yaml")


def test_supervisor_declares_everything_and_nodes_their_own():
    assert len(SCHEMA.for_node("supervisor")) == len(list(SCHEMA))
    flow = {p.name for p in SCHEMA.for_node("flow")}
    assert "vehicle.hull_mass_kg" in flow and "linear.tire_c_Nspm" not in flow


def test_parameter_reference_is_up_to_date():
    from pathlib import Path

    from egress_msgs_py.params.__main__ import markdown

    doc = Path(__file__).resolve().parents[3] / "docs" / "parameters.md"
    assert doc.read_text() == markdown(), "regenerate: .venv/bin/python -m egress_msgs_py.params > docs/parameters.md"


def test_exponent_floats_are_numbers_as_in_yaml_1_2(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("/**:\n  ros__parameters:\n    linear:\n      tire_k_Npm: 1.5e5\n      suspension_k_Npm: 2e4\n"
                 "      suspension_c_Nspm: 2.0E+3\n")
    values = SCHEMA.validate(read_scenario(f))
    assert values["linear.tire_k_Npm"] == 1.5e5 and values["linear.suspension_k_Npm"] == 2e4
    assert values["linear.suspension_c_Nspm"] == 2000.0


def test_rules_across_parameters_refuse_in_one_line():
    with pytest.raises(ParameterError, match=r"^vehicle.wheel_x_m, vehicle.wheel_y_m and vehicle.wheel_z_m have "
                                             r"8, 2 and 8 entries: expected the same length, one entry per wheel$"):
        SCHEMA.validate({"vehicle.wheel_y_m": [1.0, -1.0]})
    with pytest.raises(ParameterError, match=r"^ramp slope of 0.1 m in x is not allowed: expected more than half "
                                             r"the transition width 0.3 m \(substrate.transition_m\)$"):
        SCHEMA.validate({"substrate.angle_deg": 45.0, "substrate.height_m": 0.1, "substrate.transition_m": 0.3})



@pytest.mark.parametrize("values, line", [
    # default grid 40 m / 160 cells by 8 m / 32 cells: 0.25 m cells, so the plate needs 0.375 m
    ({"flow.enabled": True, "substrate.angle_deg": 25.0, "substrate.height_m": 4.5, "flow.ramp.thickness": 0.3},
     r"^flow.ramp.thickness 0.3 m is not allowed: expected >= 1.5 cells \(0.375 m on this grid\) so the penalised "
     r"plate blocks the flow$"),
    ({"flow.enabled": True, "substrate.angle_deg": 25.0, "substrate.height_m": 4.5, "substrate.foot_x_m": 0.0,
      "flow.domain.x0_m": -25.0, "flow.domain.length": 30.0, "flow.grid.cells_x": 120},
     r"^flow.domain.x0_m \+ flow.domain.length = 5 m is not allowed with the ramp's inflection point at x = 9.65028 m: "
     r"expected the flow domain to reach past it"),
    ({"flow.water_level": 9.0}, r"^flow.water_level 9.0 m is not allowed: expected in \(0, 8\] m"),
    ({"flow.damping.zone_front": 25.0}, r"^flow.damping.zone_aft and zone_front \(0.0, 25.0\) m are not allowed: "
                                         r"expected two widths in \[0, 20\] m"),
    ({"flow.telemetry_downsample": 17}, r"^flow.telemetry_downsample: down-sampling factor 17 is not allowed: "
                                        r"expected an integer in \[1, 16\] for a grid of 160 x 32 cells$"),
])
def test_rules_of_the_flow_domain_refuse_in_one_line(values, line):
    with pytest.raises(ParameterError, match=line):
        SCHEMA.validate(values)


def test_the_plate_rule_needs_the_water_and_a_ramp():
    thin = {"flow.ramp.thickness": 0.3, "substrate.angle_deg": 25.0, "substrate.height_m": 4.5}
    SCHEMA.validate(thin)  # dry: no plate
    SCHEMA.validate({**thin, "flow.enabled": True, "substrate.angle_deg": 0.0})  # open water: no plate
    SCHEMA.validate({**thin, "flow.enabled": True, "flow.grid.cells_x": 320, "flow.grid.cells_z": 64})  # 0.125 m


def test_a_rule_applies_where_all_its_parameters_are_declared():
    flow = {p.name: p.default for p in SCHEMA.for_node("flow")}
    assert "substrate.transition_m" not in flow
    SCHEMA.check_rules({**flow, "substrate.height_m": 0.1, "substrate.angle_deg": 45.0})
    with pytest.raises(ParameterError, match="one entry per wheel"):
        SCHEMA.check_rules({**flow, "vehicle.wheel_z_m": [0.0]})
