"""The parameter schema: every scenario parameter, declared once.

A :class:`Param` names one ROS parameter (dotted name, as a ROS 2 parameter file
nests it), its type, SI unit, allowed range or choices, default, a one-line
description and ``source``: where the default comes from (a table of a paper,
or the engineering reasoning when the papers do not give it).

Subsystem tables live in sibling modules (``core``, ``wong``, ``flow``); this
module gathers them into :data:`SCHEMA` and validates values against it.
Nodes declare their parameters from the schema with ROS descriptors (see
``egress_msgs_py.ros_node``), and the ``egress`` CLI validates a whole
scenario file against it before anything starts.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .rules import Rule

KINDS = ("double", "integer", "bool", "string", "double_array", "integer_array", "string_array")
NODES = ("supervisor", "flow", "vehicle")


class ParameterError(ValueError):
    """A scenario value that the schema refuses; ``str()`` is one line for the user."""


@dataclass(frozen=True)
class Param:
    """One parameter of the schema.

    Attributes:
        name: dotted ROS parameter name, e.g. ``"tire.k_t"``.
        kind: one of :data:`KINDS`.
        default: the default value (list for arrays).
        unit: SI unit (``"-"`` when dimensionless).
        description: one line.
        source: where the default comes from: ``"egress paper Table 1"`` or the reasoning.
        nodes: the nodes that declare it (subset of :data:`NODES`).
        min, max: inclusive numeric range (each element for arrays), or None.
        choices: allowed strings for ``kind == "string"``.
        length: required length for arrays, or None for any length >= 1.
    """

    name: str
    kind: str
    default: Any
    unit: str
    description: str
    source: str
    nodes: tuple[str, ...]
    min: float | None = None
    max: float | None = None
    choices: tuple[str, ...] | None = None
    length: int | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"{self.name}: kind {self.kind!r} not in {KINDS}")
        if not set(self.nodes) <= set(NODES) or not self.nodes:
            raise ValueError(f"{self.name}: nodes {self.nodes!r} must be a non-empty subset of {NODES}")
        self.check(self.default)

    # ------------------------------------------------------------------ checks
    def allowed(self) -> str:
        """A short phrase saying what values are allowed."""
        parts: list[str] = []
        base = {
            "double": "a number",
            "integer": "an integer",
            "bool": "true or false",
            "string": "a string",
            "double_array": "a list of numbers",
            "integer_array": "a list of integers",
            "string_array": "a list of strings",
        }[self.kind]
        if self.kind.endswith("_array"):
            base += f" of length {self.length}" if self.length else " (at least one)"
        parts.append(base)
        if self.min is not None or self.max is not None:
            lo = "-inf" if self.min is None else f"{self.min:g}"
            hi = "inf" if self.max is None else f"{self.max:g}"
            parts.append(f"in [{lo}, {hi}]" + (f" {self.unit}" if self.unit not in ("-", "") else ""))
        if self.choices:
            parts.append(("each " if self.kind.endswith("_array") else "") + "one of " + ", ".join(self.choices))
        return " ".join(parts)

    def _fail(self, value: Any) -> ParameterError:
        return ParameterError(f"parameter '{self.name}' = {value!r} is not allowed: expected {self.allowed()}")

    def _check_scalar(self, value: Any, kind: str) -> Any:
        if kind == "double":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise self._fail(value)
            value = float(value)
            if not math.isfinite(value):
                raise self._fail(value)
        elif kind == "integer":
            if isinstance(value, bool) or not isinstance(value, int):
                raise self._fail(value)
        elif kind == "bool":
            if not isinstance(value, bool):
                raise self._fail(value)
        elif kind == "string":
            if not isinstance(value, str):
                raise self._fail(value)
            if self.choices and value not in self.choices:
                raise self._fail(value)
            return value
        if kind in ("double", "integer"):
            if (self.min is not None and value < self.min) or (self.max is not None and value > self.max):
                raise self._fail(value)
        return value

    def check(self, value: Any) -> Any:
        """Return ``value`` normalised (ints to floats for doubles), or raise :class:`ParameterError`."""
        if self.kind.endswith("_array"):
            if not isinstance(value, (list, tuple)) or len(value) == 0:
                raise self._fail(value)
            if self.length is not None and len(value) != self.length:
                raise self._fail(value)
            elem = self.kind[: -len("_array")]
            try:
                return [self._check_scalar(v, elem) for v in value]
            except ParameterError:
                raise self._fail(value) from None
        return self._check_scalar(value, self.kind)


class Schema:
    """An ordered, name-indexed set of :class:`Param`, with the rules that span several of them
    (:class:`~egress_msgs_py.params.rules.Rule`)."""

    def __init__(self, params: Iterable[Param], rules: Iterable[Rule] = ()):
        self._params: dict[str, Param] = {}
        for p in params:
            if p.name in self._params:
                raise ValueError(f"parameter {p.name!r} declared twice")
            self._params[p.name] = p
        self.rules = tuple(rules)
        for rule in self.rules:
            for name in rule.names:
                self.known(name)

    def __iter__(self):
        return iter(self._params.values())

    def __contains__(self, name: str) -> bool:
        return name in self._params

    def __getitem__(self, name: str) -> Param:
        return self._params[name]

    def for_node(self, node: str) -> list[Param]:
        """The parameters a node declares; the supervisor declares all (it records the resolved scenario)."""
        return [p for p in self if node == "supervisor" or node in p.nodes]

    def defaults(self) -> dict[str, Any]:
        """Every parameter at its default."""
        return {p.name: p.default for p in self}

    def validate(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """Check ``values`` (flat dotted names) and return the full set with defaults filled in.

        Raises:
            ParameterError: for an unknown name, a wrong type or a value out of range,
                naming the parameter, the value and what is allowed; or values that break a rule
                (:meth:`check_rules`).
        """
        out = self.defaults()
        for name, value in values.items():
            out[name] = self.known(name).check(value)
        self.check_rules(out)
        return out

    def check_rules(self, values: Mapping[str, Any]) -> None:
        """Apply every rule whose parameters are all in ``values`` (checked values, flat dotted names).

        Raises:
            ParameterError: the first rule broken, in one line.
        """
        for rule in self.rules:
            if all(name in values for name in rule.names):
                message = rule.violation(values)
                if message is not None:
                    raise ParameterError(message)

    def known(self, name: str) -> Param:
        """The parameter called ``name``.

        Raises:
            ParameterError: no such parameter (with the closest name, when one shares its last part).
        """
        if name not in self._params:
            close = [n for n in self._params if n.split(".")[-1] == name.split(".")[-1]]
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ParameterError(f"unknown parameter '{name}'{hint}; see docs/parameters.md for the allowed names")
        return self._params[name]


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten nested dicts to dotted names, as ROS 2 does for parameter files."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + "."))
        else:
            flat[name] = value
    return flat


def _yaml_loader():
    """PyYAML's safe loader with YAML 1.2 floats, so ``1e6`` and ``1.0e6`` are numbers (as rcl reads them), that
    refuses a key given twice in one mapping (PyYAML would keep the last silently)."""
    import re

    import yaml

    class Loader(yaml.SafeLoader):
        def construct_mapping(self, node, deep=False):
            if isinstance(node, yaml.MappingNode):
                self.flatten_mapping(node)
                seen: set[Any] = set()
                for key_node, _ in node.value:
                    key = self.construct_object(key_node, deep=True)
                    if isinstance(key, Hashable) and key in seen:
                        raise yaml.constructor.ConstructorError(None, None, f"key {key!r} is given twice",
                                                                key_node.start_mark)
                    seen.add(key)
            return super().construct_mapping(node, deep)

    Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)$|^[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?$"),
        list("-+0123456789."),
    )
    return Loader


def parse_assignment(text: str) -> tuple[str, Any]:
    """``NAME=VALUE`` (a command-line override) as (name, value), the value read as in a scenario file
    (YAML 1.2: ``10``, ``2.5e3``, ``true``, ``[left, right]``); the schema checks both afterwards.

    Raises:
        ParameterError: not of the form NAME=VALUE, or a value that is not valid YAML.
    """
    import yaml

    name, sep, raw = text.partition("=")
    name = name.strip()
    if not sep or not name or not raw.strip():
        raise ParameterError(f"--set {text!r} is not allowed: expected NAME=VALUE, e.g. flow.window_steps=10")
    try:
        return name, yaml.load(raw, Loader=_yaml_loader())  # noqa: S506 (a SafeLoader subclass)
    except yaml.YAMLError:
        raise ParameterError(f"--set {text!r}: the value {raw!r} is not valid YAML") from None


SECTIONS = {"/**": None, "supervisor": "supervisor", "flow_node": "flow", "vehicle_node": "vehicle"}
"""The sections a scenario may hold, each with the schema role of its node (``/**``: every node)."""


def declared_by(name: str) -> list[str]:
    """The node sections whose node declares parameter ``name`` (the supervisor declares every one)."""
    nodes = SCHEMA.known(name).nodes
    return [section for section, role in SECTIONS.items() if role == "supervisor" or role in nodes]


def read_scenario(path: str | Path) -> dict[str, Any]:
    """Read a ROS 2 parameter file and return its flat ``ros__parameters`` for all nodes.

    The file is UTF-8 YAML mapping section names to ``{ros__parameters: {...}}``. The sections are
    ``/**`` (every node) and the node names ``supervisor``, ``flow_node`` and ``vehicle_node`` (each also
    with a leading ``/``), each at most once. A node started by ``ros2 run`` reads ``/**`` and its own
    section only, so a parameter given in a node's section must be one that node declares, and must also
    be given to every other node that declares it (in their sections, or under ``/**``); the supervisor
    declares every parameter (it records the resolved scenario). Then every node sees the same value of
    each parameter as the merged set that ``egress run`` passes to all of them. No key may appear twice
    in a mapping, and a parameter given in two sections must have the same value in both.

    Raises:
        ParameterError: unreadable file, wrong layout, or a section rule broken, in one line.
    """
    import yaml

    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise ParameterError(f"scenario '{path}' cannot be read: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise ParameterError(f"scenario '{path}' is not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset "
                             f"{exc.start}): expected a YAML parameter file") from None
    try:
        doc = yaml.load(text, Loader=_yaml_loader())  # noqa: S506 (a SafeLoader subclass)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None)
        raise ParameterError(f"scenario '{path}' is not valid YAML{where}" + (f": {problem}" if problem else "")) \
            from None
    if not isinstance(doc, Mapping) or not doc:
        raise ParameterError(f"scenario '{path}' must map node names (or '/**') to 'ros__parameters'")
    sections: dict[str, dict[str, Any]] = {}
    for section, body in doc.items():
        name = str(section) if str(section) == "/**" else str(section).removeprefix("/")
        if name not in SECTIONS:
            raise ParameterError(f"scenario '{path}': section '{section}' is not allowed: expected one of "
                                 f"{', '.join(SECTIONS)}")
        if name in sections:
            raise ParameterError(f"scenario '{path}': section '{section}' is given twice")
        if not isinstance(body, Mapping) or set(body) != {"ros__parameters"}:
            raise ParameterError(f"scenario '{path}': section '{section}' must hold exactly one key 'ros__parameters'")
        params = body["ros__parameters"]
        if params is not None and not isinstance(params, Mapping):
            raise ParameterError(f"scenario '{path}': 'ros__parameters' of section '{section}' must map parameter "
                                 f"names to values, not {type(params).__name__} {params!r:.40}")
        sections[name] = flatten(params or {})
    merged: dict[str, Any] = {}
    for values in sections.values():
        for name, value in values.items():
            if name in merged and merged[name] != value:
                raise ParameterError(f"scenario '{path}': parameter '{name}' is given twice with different values")
            merged[name] = value
    for name in merged:
        if name in sections.get("/**", {}):
            continue
        given = [s for s in sections if name in sections[s]]
        needed = declared_by(name)
        stray = [s for s in given if s not in needed]
        if stray:
            raise ParameterError(f"scenario '{path}': parameter '{name}' in section '{stray[0]}' is not declared by "
                                 f"that node (declared by {', '.join(needed)}): give it under '/**'")
        missing = [s for s in needed if s not in given]
        if missing:
            raise ParameterError(f"scenario '{path}': parameter '{name}' in section '{given[0]}' does not reach "
                                 f"{', '.join(missing)}: every node that declares it ({', '.join(needed)}) must get it, "
                                 f"under '/**' or in its own section")
    return merged


def _build() -> Schema:
    from . import core, flow, handling, rules, wong  # here, not at the top: the tables import Param from this module

    return Schema([*core.PARAMS, *wong.PARAMS, *flow.PARAMS, *handling.PARAMS], rules.RULES)


SCHEMA = _build()

__all__ = ["Param", "ParameterError", "Schema", "SCHEMA", "SECTIONS", "declared_by", "flatten", "read_scenario",
           "KINDS", "NODES"]
